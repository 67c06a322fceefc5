/* lanes.h - internal: the vector kernels of the batch's vector path, which
 * evaluate a block of vehicles together in structure-of-arrays form, one
 * lane a blade or a vehicle, vectorised across the lanes (lanes.c):
 *
 * - the main rotor's blade-element stations (paper Eqs. 51-55, 5-point
 *   Gauss-Legendre, the 360-degree airfoil table) of every blade of the
 *   block (blade_element_lanes.inc).  They compute what section_force() and
 *   the station loop of hs_blade_aero() compute for one blade (main_rotor.c),
 *   up to rounding: a multiplication by a reciprocal where those divide, and
 *   the kernel's own branch-free polynomial atan2 and log (a few units in
 *   the last place from libm's), which the compiler can vectorise;
 * - the coupled linear solve of every vehicle of the block
 *   (dense_solve_lanes.inc), bit for bit hs_dense_solve's;
 * - Johnson's induced inflow, hs_inflow_lambda_emp, of the tail rotors of the
 *   block, one evaluation of each vehicle's inflow solve at a time
 *   (inflow_lanes.inc), bit for bit hs_inflow_lambda_emp's;
 * - the sines and cosines of the blades' angles (trig_lanes.inc), within 2
 *   ulp of libm's.
 *
 * Each kernel is compiled for several instruction sets and one is picked at
 * run time (enum hs_kernel in helisim.h).  Every variant gives the same
 * result bit for bit: no FMA contraction (ISO C mode), no reassociation,
 * lanes independent. */
#ifndef HS_LANES_H
#define HS_LANES_H

#include "helisim.h"
#include "model.h"
#include "dense_solve.h"

/* Vehicles evaluated together by the vector path (integrate.c, model.c). */
#define HS_LANE_VEHICLES 16
#define HS_LANES_MAX (HS_LANE_VEHICLES * HS_MAX_BLADES)   /* a multiple of 8 */

/* One lane per blade.  Inputs: the blade's air velocity in its own frame at
 * span r, U0 + r U1 - v_i Uz (x and z components), and the induced velocity
 * v_i = ORv (lam0 + (r/R) lam1) (Eq. 65; lam1 = lambda_s sin psi + lambda_c
 * cos psi).  Outputs, blade frame (x, z): sum w f, sum w r f, sum w (r/R) f
 * over the lift and drag stations. */
typedef struct hs_be_lanes {
    int n;   /* lanes in use, <= HS_LANES_MAX (hs_be_lanes_eval pads to a multiple of 8) */
    _Alignas(64) double U0x[HS_LANES_MAX];
    _Alignas(64) double U0z[HS_LANES_MAX];
    _Alignas(64) double U1x[HS_LANES_MAX];
    _Alignas(64) double U1z[HS_LANES_MAX];
    _Alignas(64) double Uzx[HS_LANES_MAX];
    _Alignas(64) double Uzz[HS_LANES_MAX];
    _Alignas(64) double ORv[HS_LANES_MAX];
    _Alignas(64) double lam0[HS_LANES_MAX];
    _Alignas(64) double lam1[HS_LANES_MAX];
    _Alignas(64) double B0x[HS_LANES_MAX];
    _Alignas(64) double B0z[HS_LANES_MAX];
    _Alignas(64) double B1x[HS_LANES_MAX];
    _Alignas(64) double B1z[HS_LANES_MAX];
    _Alignas(64) double Bxx[HS_LANES_MAX];
    _Alignas(64) double Bxz[HS_LANES_MAX];
} hs_be_lanes_t;

/* HS_LANE_VEHICLES dense systems A x = b of one size n <= HS_DENSE_MAXN,
 * structure of arrays: entry (i, j) of system l at A[(i n + j) HS_LANE_VEHICLES
 * + l], b[i] at b[i HS_LANE_VEHICLES + l].  hs_lu_lanes_solve solves systems
 * [0, nl) in place (b receives x) exactly as hs_dense_solve would, bit for
 * bit; status[l] is HS_OK or HS_ESINGULAR. */
typedef struct hs_lu_lanes {
    int n, nl;
    _Alignas(64) double A[HS_DENSE_MAXN * HS_DENSE_MAXN * HS_LANE_VEHICLES];
    _Alignas(64) double b[HS_DENSE_MAXN * HS_LANE_VEHICLES];
    int status[HS_LANE_VEHICLES];
} hs_lu_lanes_t;

void hs_lu_lanes_solve(int kernel, hs_lu_lanes_t *S);

/* Evaluate lanes [0, L->n) with kernel (a resolved enum hs_kernel other than
 * HS_KERNEL_SCALAR, available on this CPU: see hs_kernel_resolve). */
void hs_be_lanes_eval(const hs_model_t *m, int kernel, hs_be_lanes_t *L);

/* lam[l] = hs_inflow_lambda_emp(mu[l], mu_z[l], C[l]) for l < n <=
 * HS_LANE_VEHICLES, bit for bit, with kernel (resolved, not SCALAR). */
void hs_lambda_emp_lanes(int kernel, int n, const double *mu, const double *mu_z,
                         const double *C, double *lam);

/* s[l], c[l] = sin x[l], cos x[l] for l < n (any n), within 2 ulp of libm
 * (measured; trig_lanes.inc), the same bits with every kernel (resolved, not
 * SCALAR). */
void hs_sincos_lanes(int kernel, int n, const double *x, double *s, double *c);

/* The kernel's atan2 and log, for the tests (the generic variant). */
double hs_be_atan2(double y, double x);
double hs_be_log(double x);

#endif
