/* lanes.h - internal: the vector kernels, which evaluate many blades or
 * vehicles together in structure-of-arrays form, one lane a blade station,
 * a blade angle, a blade or a vehicle, vectorised across the lanes (lanes.c):
 *
 * - the main rotor's blade-element stations (paper Eqs. 51-55, 5-point
 *   Gauss-Legendre, the 360-degree airfoil table, hs_airfoil_eval's
 *   interpolation) of every blade: those of one vehicle (the single-vehicle
 *   derivative, main_rotor.c) or of a block of vehicles (the batch's vector
 *   path), the model's only blade-element code (blade_element_lanes.inc).
 *   With its own branch-free polynomial atan2 and log (a few units in the
 *   last place from libm's), which the compiler can vectorise;
 *   tests/c/test_lanes.c checks it against the sections evaluated with
 *   libm and hs_airfoil_eval;
 * - the coupled linear solve of every vehicle of the block
 *   (dense_solve_lanes.inc), bit for bit hs_bordered_solve's;
 * - Johnson's induced inflow, hs_inflow_lambda_emp, of the tail rotors of the
 *   block, one evaluation of each vehicle's inflow solve at a time
 *   (inflow_lanes.inc), bit for bit hs_inflow_lambda_emp's;
 * - the blades' flap-lag terms (the generated flaplag_gen.inc, its lane
 *   loop), bit for bit hs_blade_dynamics_terms';
 * - the blades' shares of every vehicle's coupled system
 *   (coupled_blades_lanes.inc; the single vehicle's too, with one lane);
 * - the sines and cosines of the blades' angles (trig_lanes.inc), within 2
 *   ulp of libm's;
 * - the blades' kinematics (blade_kinematics_lanes.inc; the single
 *   vehicle's too), the model's only code for them.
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
#include "flaplag_gen.h"

#define HS_LANES_MAX (HS_LANE_VEHICLES * HS_MAX_BLADES)   /* blades of a block, a multiple of 8 */
_Static_assert(HS_LANES_MAX <= HS_FL_LANES_CAP, "the flap-lag lanes hold a block's blades");
_Static_assert(HS_BE_LANES_MAX % 8 == 0, "blade-element lanes come in whole vectors of 8");

/* The blade-element lanes: one lane a station of a blade, HS_BE_STATIONS
 * lanes a blade (hs_model_t.be_*: the station of lane l is l mod
 * HS_BE_STATIONS, lift stations and drag stations alternating, station i of
 * each quadrature at 2 i and 2 i + 1).  Inputs, the lane's blade's: its air
 * velocity in its own frame at span r, U0 + r U1 - v_i Uz (x and z
 * components), and the induced velocity v_i = ORv (lam0 + (r/R) lam1)
 * (Eq. 65; lam1 = lambda_s sin psi + lambda_c cos psi).  Outputs: the
 * station's aerodynamic force per unit span [N/m], blade frame (x, z).
 * The arrays are the caller's (hs_be_lanes_bind), 64-byte aligned, room for
 * n rounded up to a multiple of 8 lanes. */
typedef struct hs_be_lanes {
    int n;   /* lanes in use, <= HS_BE_LANES_MAX */
    double *U0x, *U0z, *U1x, *U1z, *Uzx, *Uzz, *ORv, *lam0, *lam1;
    double *fx, *fz;
} hs_be_lanes_t;

#define HS_BE_NARRAYS 11
/* Point the arrays of L into store, HS_BE_NARRAYS * cap doubles, 64-byte
 * aligned, cap a multiple of 8; sets n = 0. */
void hs_be_lanes_bind(hs_be_lanes_t *L, double *store, int cap);

/* HS_LANE_VEHICLES bordered block-diagonal systems A x = b of one size
 * n <= HS_DENSE_MAXN with a border of n0 rows (dense_solve.h; n0 = n: dense
 * systems), structure of arrays: entry (i, j) of system l at
 * A[(i n + j) HS_LANE_VEHICLES + l], b[i] at b[i HS_LANE_VEHICLES + l].
 * hs_lu_lanes_solve solves systems [0, nl) in place (b receives x) exactly
 * as hs_bordered_solve(n0, (n - n0) / 2, .) would, bit for bit; status[l] is
 * HS_OK or HS_ESINGULAR. */
typedef struct hs_lu_lanes {
    int n, n0, nl;
    _Alignas(64) double A[HS_DENSE_MAXN * HS_DENSE_MAXN * HS_LANE_VEHICLES];
    _Alignas(64) double b[HS_DENSE_MAXN * HS_LANE_VEHICLES];
    int status[HS_LANE_VEHICLES];
} hs_lu_lanes_t;

void hs_lu_lanes_solve(int kernel, hs_lu_lanes_t *S);

/* Evaluate lanes [0, L->n) with kernel (a resolved enum hs_kernel other than
 * HS_KERNEL_SCALAR, available on this CPU: see hs_kernel_resolve).  The lanes
 * up to the next multiple of 8 are padding (no force). */
void hs_be_lanes_eval(const hs_model_t *m, int kernel, hs_be_lanes_t *L);

/* lam[l] = hs_inflow_lambda_emp(mu[l], mu_z[l], C[l]) for l < n <=
 * HS_LANE_VEHICLES, bit for bit, with kernel (resolved, not SCALAR). */
void hs_lambda_emp_lanes(int kernel, int n, const double *mu, const double *mu_z,
                         const double *C, double *lam);

/* vt[l] = hs_inflow_vt_eff(mu[l], mu_z[l], C[l]) for l < n <= HS_LANE_VEHICLES,
 * bit for bit, with kernel (resolved, not SCALAR): the main rotors'
 * dynamic inflow (hs_main_rotor_dyn_inflow). */
void hs_vt_eff_lanes(int kernel, int n, const double *mu, const double *mu_z, const double *C,
                     double *vt);

/* The inflow states' rates of n <= HS_LANE_VEHICLES rotors' dynamic inflow
 * (hs_main_rotor_dyn_inflow), each lane by hs_inflow_dynamic_rates_e
 * (inflow.h: hs_inflow_dynamic_rates's arithmetic, the same bits) with
 * kernel (resolved, not SCALAR): argument r of lane l at
 * in[r HS_LANE_VEHICLES + l] (the rows below; g = +-1 the rotation
 * direction), rate i at out[i HS_LANE_VEHICLES + l], ok[l] its flag (0: the
 * caller calls hs_inflow_dynamic_rates for that lane). */
enum {
    HS_DYN_L0, HS_DYN_LS, HS_DYN_LC,       /* the inflow states, hub axes */
    HS_DYN_MUX, HS_DYN_MUY, HS_DYN_MUZ,    /* advance ratios, climb positive */
    HS_DYN_CT, HS_DYN_CS, HS_DYN_CC,       /* thrust and first-harmonic loading */
    HS_DYN_KGE, HS_DYN_OMEGA, HS_DYN_VT,   /* ground effect k, rotor speed, V_T,eff */
    HS_DYN_N
};
void hs_dyn_inflow_lanes(int kernel, int n, double g, const double *in, double *out, int *ok);

/* s[l], c[l] = sin x[l], cos x[l] for l < n (any n), within 2 ulp of libm
 * (measured; trig_lanes.inc), the same bits with every kernel (resolved, not
 * SCALAR). */
void hs_sincos_lanes(int kernel, int n, const double *x, double *s, double *c);

/* hs_blade_dynamics_terms (flaplag_gen.h) of the blades in lanes [0, L->n)
 * of L, with kernel (resolved, not SCALAR): the same bits as the one-blade
 * function, with every kernel (the generated kernels of flaplag_gen.inc). */
void hs_fl_lanes_eval(int kernel, hs_fl_lanes_t *L);

/* The blades' shares of the coupled systems A z = b of na vehicles
 * (main_rotor.c; coupled_blades_lanes.inc), nb blades each, from their
 * flap-lag terms: row r of blade k of vehicle j at [r ld + k na + j] of fl
 * (hs_flaplag_out_t's fields, G1 and G2 entry by entry), inertia
 * (hs_blade_inertia_t's, row by row) and q (the generalized aerodynamic,
 * gravity, spring and damper loads Q_beta, Q_zeta [N m], then beta_dot,
 * zeta_dot [rad/s]); rH the hub in F_HB [m] (from O, the CG), G = Gamma;
 * dyn = 0: blades frozen.  Entry (i, e) of vehicle j's system at
 * A[(i n + e) sA + j], z[i] at z[i sA + j], n = 7 + 2 nb: every entry of
 * lanes j < na written (nothing read: the sums of rows 0-6 start from 0.0,
 * the bits of adding into zeros), the entries no blade loads set to zero. */
typedef struct hs_cb_lanes {
    int na, nb, dyn;
    double G, rH[3];
    const double *fl, *inertia, *q;
    size_t ld;
    double *A, *z;
    size_t sA;
} hs_cb_lanes_t;

/* The above with kernel (resolved, not SCALAR): the same bits with every
 * kernel and every na.  one_vehicle != 0 (the single-vehicle derivative):
 * na = 1 with constant strides, ld = HS_MAX_BLADES (row r of blade k at
 * [r HS_MAX_BLADES + k]) and sA = 1 (A and z contiguous), the same
 * expressions without the loops; the layout is the caller's statement, not
 * inferred from na (a block of one vehicle has the block's strides). */
void hs_cb_lanes_eval(int kernel, int one_vehicle, const hs_cb_lanes_t *c);

/* The body's share of the same systems (coupled_body_lanes.inc), added to
 * the blades' (hs_cb_lanes_eval first), then the rows replaced by known
 * accelerations: what hs_main_rotor_eval adds for one vehicle, entry by
 * entry in its order.  Vehicle j's inputs at in[r ldi + j], r = HS_CBI_*
 * (body axes of the hub frame F_HB, SI units): body rates omega, velocity
 * V, gravity g [m/s^2], the other components' force F_o and moment M_o
 * about the CG, the rotor's aerodynamic force F_a and hub moment, the
 * aerodynamic torque, the drive torque Q_drive [N m], Omega [rad/s],
 * omega_free (nonzero: the rotor speed is free, else governed: the row held
 * at Omega_dot = 0) and, for a held body (held != 0), its six given
 * accelerations.  Blade k's kinematics rows P0, P1 (HS_BL_KIN + 9 ..) at
 * kin[r ld + k kst + j] (kin: row HS_BL_KIN + 9 of the blade lanes, at the
 * first vehicle's lane); the constants as hs_main_rotor_eval's: m_B, c_B,
 * I_B of the body without its blades, the vehicle's mass, I_hub, Gamma,
 * M_bl, C0 and r_H (F_HB).  A and z as hs_cb_lanes_t's.  rot_row (one
 * vehicle, else NULL): the rotor row's n entries and its right-hand side
 * less Q_drive (at [n]) before the replacement, for the loads. */
enum { HS_CBI_OM = 0, HS_CBI_V = 3, HS_CBI_G = 6, HS_CBI_FO = 9, HS_CBI_MO = 12,
       HS_CBI_FA = 15, HS_CBI_MAH = 18, HS_CBI_TORQUE = 21, HS_CBI_QDRIVE = 22,
       HS_CBI_OMEGA = 23, HS_CBI_FREE = 24, HS_CBI_AB = 25, HS_CBI_N = 31 };
#define HS_CB_Z_OMEGA 6   /* the rotor-azimuth row and unknown */
typedef struct hs_cbody_lanes {
    int na, nb, loads_on, held;
    double mB, mass, I_hub, G, M_bl, C0, cB[3], IB[9], rH[3];
    const double *in;
    size_t ldi;
    const double *kin;
    size_t ld, kst;
    double *A, *z;
    size_t sA;
    double *rot_row;
} hs_cbody_lanes_t;

/* The above with kernel (resolved, not SCALAR): the same bits with every
 * kernel and every na.  one_vehicle != 0: na = 1, ldi = 1, the blade lanes
 * of one vehicle (ld = HS_FL_LANES_ONE, kst = 1), sA = 1. */
void hs_cbody_lanes_eval(int kernel, int one_vehicle, const hs_cbody_lanes_t *c);

/* The blade lanes: the flap-lag lanes' rows (flaplag_gen.h: the inputs in
 * rows 0-29, the sines and cosines of the blade angles in 30-37, the
 * outputs in 38-119) and the rows below, in one store of HS_BL_NROWS rows,
 * row r of lane l at [r ld + l] (ld: HS_FL_LANES_CAP in the batch's blocks,
 * blade k of the j-th vehicle going on in lane k na + j; HS_FL_LANES_ONE
 * for one vehicle, blade k in lane k). */
#define HS_BL_WIND HS_FL_LANES_NROWS   /* the wind in F_HB [m/s]: 3 rows */
#define HS_BL_KIN (HS_BL_WIND + 3)     /* hs_blade_kin_t's T_bl to dzeta1, in order: 36 rows */
#define HS_BL_AIR (HS_BL_KIN + 36)     /* the air velocity in the blade frame without the
                                          induced flow, U0 + r U1: U0x, U0z, U1x, U1z */
#define HS_BL_INFLOW (HS_BL_AIR + 4)   /* the induced velocity's factors (Eq. 65): Omega R,
                                          lambda_0 and lambda_s sin psi + lambda_c cos psi */
#define HS_BL_AERO (HS_BL_INFLOW + 3)  /* the blade's aerodynamic loads, hs_blade_aero_t's
                                          fields in order: 10 rows */
#define HS_BL_NROWS (HS_BL_AERO + 10)

/* The kinematics of the blades in lanes [0, n) of the blade lanes rows (row
 * stride ld), from their flap-lag input rows, sines and cosines and wind:
 * rows HS_BL_KIN and HS_BL_AIR (blade_kinematics_lanes.inc), with kernel
 * (resolved, not SCALAR): the same bits with every kernel and stride. */
void hs_bk_lanes_eval(int kernel, double *rows, size_t ld, int n);

/* The aerodynamic loads of the blades in lanes lane0 + j lstep (j < n) of
 * the blade lanes rows (row stride ld; kinematics rows filled) from their
 * stations' forces, blade j's at fx, fz + HS_BE_STATIONS j (a
 * hs_be_lanes_t's): rows HS_BL_AERO (blade_element_lanes.inc), with kernel
 * (resolved, not SCALAR): the same bits with every kernel and layout. */
void hs_be_loads_eval(const hs_model_t *m, int kernel, double *rows, size_t ld, size_t lane0,
                      size_t lstep, int n, const double *fx, const double *fz);

/* The blade-element stations and loads of the blades in lanes [0, n) of
 * the blade lanes rows (row stride ld >= n rounded up to a multiple of 8),
 * station by station across the blades: from their rows HS_BL_AIR,
 * HS_BL_KIN (Uz = T_bl^T z_HB, entries 6 and 8) and HS_BL_INFLOW, rows
 * HS_BL_AERO, the same bits as hs_be_lanes_eval with hs_be_loads_eval give
 * for the blades one by one (the same expressions, the station sums in the
 * same order), with kernel (resolved, not SCALAR).  No input is replicated
 * over a blade's stations: the layout of the batch's blocks, whose lanes
 * fill whole vectors.  The input rows' lanes [n, n rounded up to 8) are
 * padding, set to zero here. */
void hs_be_blades_eval(const hs_model_t *m, int kernel, double *rows, size_t ld, int n);

/* The main rotor's loads from its blades' aerodynamics (rows HS_BL_AERO) of
 * na vehicles, nb blades each (rotor_loads_lanes.inc): blade k of vehicle j
 * in lane k na + j of the blade lanes rows (row stride ld); each blade's
 * generalized gravity forces (Q_beta, Q_zeta at qg[r ldq + lane]) and the
 * generalized loads of its rows of the coupled system (hs_cb_lanes_t's q:
 * Q_beta, Q_zeta, beta_dot, zeta_dot at q[r ldq + lane]); each vehicle's
 * sums over its blades, F (3), M_hub (3), T_s, T_c at sums[r ldv + j]; the
 * vehicle's gravity in F_HB at g[i ldv + j].  The same bits with every
 * kernel and layout (resolved, not SCALAR). */
typedef struct hs_rl_lanes {
    int na, nb;
    const double *rows;
    size_t ld;
    const double *g;
    size_t ldv;
    double M_bl, C0, K_D_beta, K_S_beta, beta_P, K_D_zeta, K_S_zeta;
    double *q, *qg;
    size_t ldq;
    double *sums;
} hs_rl_lanes_t;
void hs_rotor_loads_lanes(int kernel, const hs_rl_lanes_t *c);

/* The fuselage loads of n vehicles (fuselage.h, hs_fuselage_lane; the same
 * bits as hs_fuselage_loads with every kernel): V_air_b and omega_b of
 * vehicle l at V[i ld + l], w[i ld + l] (i = 0..2), F_b and M_b at
 * out[k ld + l] (k = 0..5); kq = 0.5 rho S_ref (that product), L_ref, r the
 * aerodynamic centre from the CG, body axes, SI units.  Kernel resolved, not
 * SCALAR. */
void hs_fuselage_lanes(int kernel, const hs_fuselage_table_t *t, double kq, double L_ref,
                       const double r[3], int n, const double *V, const double *w, size_t ld,
                       double *out);

/* The integrator's arithmetic on whole state vectors (state_lanes.inc),
 * with kernel (resolved, not SCALAR), the widest the CPU has for the
 * single-vehicle paths (hs_model_t.be_kernel): hs_finite_lanes is
 * hs_all_finite (model.h); hs_stage_lanes y = x + h k (an RK4 stage
 * state), hs_rk4_sum_lanes y = x + dt6 (k1 + 2 k2 + 2 k3 + k4) (the
 * result, dt6 = dt / 6), element by element as integrate.c writes them:
 * the same bits with every kernel. */
int hs_finite_lanes(int kernel, const double *v, int n);
void hs_stage_lanes(int kernel, int n, const double *x, double h, const double *k, double *y);
void hs_rk4_sum_lanes(int kernel, int n, const double *x, double dt6, const double *k1,
                      const double *k2, const double *k3, const double *k4, double *y);

/* The kernel's atan2 and log, for the tests (the generic variant). */
double hs_be_atan2(double y, double x);
double hs_be_log(double x);

#endif
