/* model.h - internal: the immutable model object (model.c). */
#ifndef HS_MODEL_H
#define HS_MODEL_H

#include "helisim.h"
#include "empennage.h"
#include "ground.h"

/* Gauss-Legendre stations along the blade, precomputed at model creation. */
typedef struct hs_quadrature {
    double r[5], w[5];          /* distance from the flap hinge [m], weight [m] */
    double cos_tw[5], sin_tw[5];/* twist at the station (Eq. 24) */
    double xr[5];               /* (Delta_e + r) / R_rot: radial station for Eq. 65 */
} hs_quadrature_t;

struct hs_model {
    hs_params_t p;      /* validated parameters, read-only after creation */
    hs_derived_t d;     /* derived constants */
    hs_options_t opt;   /* options; opt.airfoil points at af below */
    hs_airfoil_t af;    /* main-rotor airfoil, arrays owned by the model */
    double *af_data;    /* storage of af.re, af.cl, af.cd, af.cm, af.log_re */
    hs_quadrature_t q_lift;  /* r_c .. B R_bl */
    hs_quadrature_t q_drag;  /* r_c .. R_bl */
    double C_shaft[9];       /* body axes -> F_HB, Ry(gamma_s) (main_rotor.c) */
    double c_body_HB[3];     /* d.c_body in F_HB: C_shaft c_body (main_rotor.c) */
    double I_body_HB[9];     /* d.inertia_body in F_HB: C_shaft I C_shaft^T */
    hs_fuselage_table_t fus; /* fuselage table, arrays owned by the model */
    double *fus_data;
    hs_tail_surface_t ht, vt;    /* horizontal and vertical tails */
    hs_ground_params_t ground;   /* skid contact */
};

/* hs_derivative and hs_loads in one call (loads may be NULL). */
int hs_model_evaluate(const hs_model_t *m, double t, const double *x, const hs_input_t *in,
                      double *xdot, hs_loads_t *loads);

/* hs_derivative of nv <= HS_LANE_VEHICLES vehicles (the model is autonomous:
 * no time), the main rotor's blade elements and the coupled solves of all of
 * them evaluated together by the vector kernel `kernel` (resolved, not
 * SCALAR); status[v] receives what hs_derivative would return for vehicle v
 * (xdot[v] is meaningful only when it is HS_OK).  work: scratch of
 * hs_block_work_size() bytes, 64-byte aligned, one per concurrent caller. */
typedef struct hs_block_work hs_block_work_t;
size_t hs_block_work_size(void);
void hs_derivative_block(const hs_model_t *m, int kernel, hs_block_work_t *work, int nv,
                         const double *const *x, const hs_input_t *const *in, double *const *xdot,
                         int *status);

#endif
