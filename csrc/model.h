/* model.h - internal: the immutable model object (model.c). */
#ifndef HS_MODEL_H
#define HS_MODEL_H

#include "helisim.h"

#include <stdint.h>
#include <string.h>
#include "empennage.h"
#include "ground.h"

/* Gauss-Legendre stations along the blade, precomputed at model creation. */
typedef struct hs_quadrature {
    double r[5], w[5];          /* distance from the flap hinge [m], weight [m] */
    double cos_tw[5], sin_tw[5];/* twist at the station (Eq. 24) */
    double xr[5];               /* (Delta_e + r) / R_rot: radial station for Eq. 65 */
} hs_quadrature_t;

/* Vehicles evaluated together by the vector path (integrate.c, model.c),
 * HS_BATCH_BLOCK of the public header: 32 gave 8 % more throughput than 16
 * and the same as 64 (1024 vehicles, one thread, AVX-512: the kernels' fixed
 * costs a call spread over more vehicles) */
#define HS_LANE_VEHICLES HS_BATCH_BLOCK
/* Blade-element stations of a blade: 5 lift and 5 drag (Gauss-Legendre) */
#define HS_BE_STATIONS 10
/* Blade-element lanes of one vehicle's blades (lanes.h, hs_be_lanes_t: one
 * lane a station of a blade), a multiple of 8 */
#define HS_BE_LANES_MAX (HS_MAX_BLADES * HS_BE_STATIONS)

struct hs_model {
    hs_params_t p;      /* validated parameters, read-only after creation */
    hs_derived_t d;     /* derived constants */
    hs_options_t opt;   /* options; opt.airfoil points at af below */
    hs_airfoil_t af;    /* main-rotor airfoil, arrays owned by the model */
    double *af_data;    /* storage of af.re, af.cl, af.cd, af.cm, af.log_re */
    hs_quadrature_t q_lift;  /* r_c .. B R_bl */
    hs_quadrature_t q_drag;  /* r_c .. R_bl */
    double C_shaft[9];       /* body axes -> F_HB, Ry(gamma_s) (main_rotor.c) */
    int shaft_tilted;        /* gamma_s != 0: C_shaft not the identity */
    double c_body_HB[3];     /* d.c_body in F_HB: C_shaft c_body (main_rotor.c) */
    double I_body_HB[9];     /* d.inertia_body in F_HB: C_shaft I C_shaft^T */
    double psi_blade[HS_MAX_BLADES];   /* blade k's azimuth from blade 0's, 2 pi k / N_b */
    int be_kernel;           /* the lanes kernel of one vehicle's blade elements:
                              * hs_kernel_resolve(HS_KERNEL_AUTO); every kernel
                              * gives the same bits (lanes.h) */
    /* the blade-element lanes' station constants (lanes.h), lane l's station
     * l mod HS_BE_STATIONS (one vehicle's blades, hs_be_lanes_t; the first
     * HS_BE_STATIONS are the stations' own, for hs_be_blades_eval): span r
     * [m], r/R, cos and sin of the twist, lift (1) or drag (0), the index of
     * its table's first cell in af_cells (the lift's 0, the drag's after
     * them); and the quadrature weight [m] (main_rotor.c) */
    double be_r[HS_BE_LANES_MAX], be_xr[HS_BE_LANES_MAX];
    double be_ct[HS_BE_LANES_MAX], be_st[HS_BE_LANES_MAX], be_lift[HS_BE_LANES_MAX];
    int32_t be_off[HS_BE_LANES_MAX];
    double be_w[HS_BE_STATIONS];
    const double *af_inv_dlog_re;   /* 1 / (log re[j+1] - log re[j]), j < n_re - 1
                                     * (one entry 0 for a single row), in af_data */
    /* the blade-element lanes' table (copy_airfoil, model.c): cell (t, j, i),
     * t = 0 for c_l, 1 for c_d, of Re row j < max(n_re - 1, 1) and alpha
     * interval i < n_alpha - 1, at 4 ((t rows + j) (n_alpha - 1) + i): the
     * four values of its bilinear interpolation, c[j][i], c[j][i+1],
     * c[j'][i], c[j'][i+1] (j' = j + 1, or j for one row): one 32-byte load
     * a lane (64-byte aligned) */
    double *af_cells;
    hs_fuselage_table_t fus; /* fuselage table, arrays owned by the model */
    double *fus_data;
    hs_tail_surface_t ht, vt;    /* horizontal and vertical tails */
    hs_ground_params_t ground;   /* skid contact */
};

/* 1 if v[0..n) are all finite, else 0 (the checks run on every state and
 * derivative): on the bits, without an early exit or a compare, so that the
 * compiler vectorises it (SSE2 included): a double is infinite or NaN when
 * its exponent field is all ones, and exactly then adding 1 to that field
 * carries into the sign bit. */
static inline int hs_all_finite(const double *v, int n)
{
    uint64_t carry = 0;
    for (int i = 0; i < n; ++i) {
        uint64_t u;
        memcpy(&u, v + i, sizeof u);
        carry |= (u & UINT64_C(0x7FF0000000000000)) + UINT64_C(0x0010000000000000);
    }
    return (carry >> 63) == 0;
}

/* Every double of the inputs finite (controls, wind, external loads). */
static inline int hs_input_finite(const hs_input_t *in)
{
    return hs_all_finite(in->controls, HS_NU) && hs_all_finite(in->wind_E, 3)
        && hs_all_finite(in->force_b, 3) && hs_all_finite(in->moment_b, 3);
}

/* hs_derivative and hs_loads in one call (loads may be NULL). */
int hs_model_evaluate(const hs_model_t *m, double t, const double *x, const hs_input_t *in,
                      double *xdot, hs_loads_t *loads);

/* hs_derivative of nv <= HS_LANE_VEHICLES vehicles (the model is autonomous:
 * no time), the main rotor's blade elements and the coupled solves of all of
 * them evaluated together by the vector kernel `kernel` (resolved, not
 * SCALAR); status[v] receives what hs_derivative would return for vehicle v
 * (xdot[v] is meaningful only when it is HS_OK).  work: scratch of
 * hs_block_work_size() bytes, 64-byte aligned, one per concurrent caller.
 * finite: 1 where the caller has checked that every x[v] and in[v] is
 * finite (the RK4 step: the envelope's checks, the inputs once a call), 0
 * to check them here. */
typedef struct hs_block_work hs_block_work_t;
size_t hs_block_work_size(void);
/* Prepare a new work area (before its first hs_derivative_block). */
void hs_block_work_init(hs_block_work_t *work);
void hs_derivative_block(const hs_model_t *m, int kernel, hs_block_work_t *work, int nv,
                         const double *const *x, const hs_input_t *const *in, double *const *xdot,
                         int finite, int *status);

#endif
