/* main_rotor.h - internal: the articulated Pitch-Lag-Flap main rotor
 * (paper Section 3): blade-element kinematics, aerodynamics, generalized
 * forces, flap-lag accelerations and hub loads (main_rotor.c). */
#ifndef HS_MAIN_ROTOR_H
#define HS_MAIN_ROTOR_H

#include "helisim.h"
#include "model.h"
#include "flaplag_gen.h"
#include "frames.h"
#include "lanes.h"

/* Rotor-level quantities shared by the blades in one evaluation. */
typedef struct hs_rotor_env {
    double Omega;               /* rotor speed [rad/s] */
    double V_b[3], omega[3];    /* body velocity, rates (in F_HB: body axes turned by gamma_s) */
    double wind_HB[3];          /* wind velocity in F_HB [m/s] */
    double g_HB[3];             /* gravity acceleration in F_HB [m/s^2] */
    double lambda[3];           /* inflow (lambda_0, lambda_s, lambda_c) in hub axes [-] */
    const double *controls;     /* theta_0, theta_1c, theta_1s (theta_TR unused) [rad] */
    double r_H[3];              /* hub position wrt the CG in F_HB [m] */
} hs_rotor_env_t;

/* Aerodynamic loads of one blade (Eqs. 51-59, 66). */
typedef struct hs_blade_aero {
    double F[3];                /* force on the blade, F_HB [N] */
    double M_hub[3];            /* its moment about the hub centre H [N m] */
    double Q_beta, Q_zeta;      /* generalized forces (Eqs. 56-59) [N m] */
    double T_s, T_c;            /* first-harmonic thrust moments sum (r/R) sin/cos(psi) dT [N] */
} hs_blade_aero_t;

/* Precompute the quadrature stations (called once by hs_model_create). */
void hs_main_rotor_init(hs_model_t *m);

/* Kinematics of blade k with the given blade-pitch controls. */
void hs_main_rotor_kinematics(const hs_model_t *m, const double *x, const hs_input_t *in,
                              const double controls[HS_NU], int k, hs_blade_kin_t *out);

/* Phase 1 of the main rotor, everything that does not depend on
 * accelerations: kinematics, inflow (quasi-steady uniform inflow solved here,
 * or the dynamic inflow states), blade aerodynamics, generalized gravity
 * forces and the required power.  controls: blade-pitch positions
 * (theta_0, theta_1c, theta_1s) as the actuators deliver them. */
typedef struct hs_rotor_work {
    hs_rotor_env_t env;
    hs_attitude_t att;             /* T_ob and the Euler-rate matrix, once per derivative */
    /* the blade lanes (lanes.h) that hold the blades' flap-lag inputs, sines
     * and cosines, kinematics: row r of blade k at rows[r ld + lane0 + k lstep]
     * (the vehicle's own store, or its lanes in the vector path's block) */
    double *rows;
    size_t ld;
    int lane0, lstep;
    hs_blade_aero_t aero[HS_MAX_BLADES];   /* one vehicle's (hs_main_rotor_blades) */
    /* one vehicle's blades' generalized gravity forces (beta: Qg[k], zeta:
     * Qg[HS_MAX_BLADES + k]) and generalized loads (hs_cb_lanes_t's q, row r
     * of blade k at q[r HS_MAX_BLADES + k]): hs_main_rotor_end */
    double Qg[2 * HS_MAX_BLADES], q[4 * HS_MAX_BLADES];
    double Fa[3], Ma_hub[3];       /* aerodynamic force, moment about the hub */
    double Ts, Tc;                 /* first-harmonic thrust moments, all blades [N] */
    double Vh[3];                  /* hub velocity relative to the air, F_HB */
    double ORv, mu, mu_z;          /* Omega R, advance ratio, axial inflow ratio */
    double torque, P_req;          /* aerodynamic torque opposing rotation, power (Eq. 72) */
    /* the dynamic inflow's forcing (hs_main_rotor_dyn_inflow): in-plane advance ratios
     * in hub axes, C_T, its normalisation rho pi R^2 (Omega R)^2 [N], and
     * Johnson's V_T,eff of them */
    double dyn_mu_x, dyn_mu_y, dyn_C_T, dyn_norm, vt;
    /* its first-harmonic loading moments Cs, Cc (hs_inflow_dynamic_rates),
     * the ground effect's k, and the inflow states' rates where
     * hs_dyn_inflow_lanes computed them (dlam_ok; else hs_main_rotor_eval
     * calls hs_inflow_dynamic_rates) */
    double dyn_Cs, dyn_Cc, k_ge, dlam[3];
    int dlam_ok;
    int iters;                     /* quasi-steady inflow iterations */
} hs_rotor_work_t;

/* Phase 1 in parts, so that the vector path (model.c) can evaluate the
 * blades of many vehicles together between them:
 * env: attitude and the rotor's environment (w->env, w->att);
 * lanes: the blade lanes of nv vehicles (w[v]: env done, rows, ld, lane0 and
 * lstep set, all in one store; their blades fill lanes [0, nl) of it): the
 * blades' flap-lag inputs other than the model's (hs_main_rotor_model_rows,
 * the caller's),
 * the wind, the sines and cosines of the blade angles by the lanes' sin and
 * cos (lanes.h; within 2 ulp of libm's), the kinematics
 * (hs_bk_lanes_eval), with kernel (resolved, not SCALAR);
 * inflow: the hub's air velocity, mu, mu_z, and the inflow (the dynamic
 * inflow states, or the quasi-steady uniform inflow solved here);
 * begin: the three for one vehicle, its blade lanes in rows
 * (HS_BL_NROWS x HS_FL_LANES_ONE doubles, 64-byte aligned: bind_one);
 * blades: each blade's aerodynamics (below) for the vehicle's blades (zero when the rotor aerodynamics is switched
 * off: hs_main_rotor_aero_on);
 * end: the rotor's aerodynamic sums, gravity forces, torque and power.
 * env's att_sc: the Euler angles' sines and cosines as hs_attitude_sc takes
 * them (the batch's, for a block at once), or NULL: env takes them. */
void hs_main_rotor_env(const hs_model_t *m, const double *x, const hs_input_t *in,
                       const double controls[HS_NU], const double *att_sc, hs_rotor_work_t *w);
void hs_main_rotor_bind_one(double *rows, hs_rotor_work_t *w);
void hs_main_rotor_lanes(const hs_model_t *m, int kernel, int nv, const double *const *x,
                         hs_rotor_work_t *const *w, int nl);
/* The blade lanes' rows that are the same for every blade of the model (the
 * flap-lag inputs e_P, e_L, e_F, M_bl, C0, I_beta, Gamma, r_H and the zero
 * accelerations), lanes [0, nl) of rows (row stride ld), which
 * hs_main_rotor_lanes expects filled: once per store and model (the
 * batch's blocks keep them between derivatives, key: the ten values of
 * hs_main_rotor_model_rows_key). */
#define HS_MR_MODEL_ROWS_KEY 10
void hs_main_rotor_model_rows(const hs_model_t *m, double *rows, size_t ld, int nl);
void hs_main_rotor_model_rows_key(const hs_model_t *m, double key[HS_MR_MODEL_ROWS_KEY]);
int hs_main_rotor_inflow(const hs_model_t *m, const double *x, hs_rotor_work_t *w);
int hs_main_rotor_begin(const hs_model_t *m, const double *x, const hs_input_t *in,
                        const double controls[HS_NU], double *rows, hs_rotor_work_t *w);

/* The angles of blade k that the blade lanes take the sines and cosines of:
 * hs_blade_azimuth its azimuth psi; hs_blade_angles, given psi and its sine
 * and cosine, ang = (theta, beta, zeta): pitch (Eq. 23 with the swashplate
 * phase and the pitch-flap and pitch-lag couplings), geometric flap angle
 * and lag angle [rad]. */
double hs_blade_azimuth(const hs_model_t *m, const double *x, int k);
void hs_blade_angles(const hs_model_t *m, const double *x, const double controls[HS_NU], int k,
                     double psi, double s_psi, double c_psi, double ang[3]);
int hs_main_rotor_aero_on(const hs_model_t *m);
void hs_main_rotor_blades(const hs_model_t *m, hs_rotor_work_t *w);
void hs_main_rotor_end(const hs_model_t *m, hs_rotor_work_t *w);
/* The rotor's loads from its blades' aerodynamics (rows HS_BL_AERO) of nv
 * vehicles (their blades in lanes k nv + j of w[0]'s blade lanes: the
 * batch's block, or one vehicle with nv = 1) by hs_rotor_loads_lanes with
 * kernel (resolved, not SCALAR): w[j]'s Fa, Ma_hub, Ts, Tc, torque and
 * P_req; the blades' generalized gravity forces and generalized loads at
 * qg[r ldq + lane], q[r ldq + lane] (hs_cb_lanes_t's q).  hs_main_rotor_end
 * is it for one vehicle, into w->Qg and w->q. */
void hs_main_rotor_loads(const hs_model_t *m, int kernel, int nv, hs_rotor_work_t *const *w,
                         double *q, double *qg, size_t ldq);

/* After end, before phase 2: the dynamic inflow of nv rotors (x[v]: their
 * vehicles' states), HS_LANE_VEHICLES at a time with kernel (resolved, not
 * SCALAR): the total velocity w[v]->vt (Johnson's V_T,eff of the rotor's
 * thrust and flow, hs_inflow_vt_eff) by hs_vt_eff_lanes, the forcing and the
 * ground effect, then the inflow states' rates by hs_dyn_inflow_lanes (where
 * it can: w[v]->dlam_ok).  One vehicle's derivative calls it with nv = 1,
 * the vector path with its block.  Nothing without dynamic inflow. */
void hs_main_rotor_dyn_inflow(const hs_model_t *m, int kernel, int nv, const double *const *x,
                              hs_rotor_work_t *const *w);

/* The blade lanes' inflow rows (HS_BL_INFLOW: Omega R, lambda_0, lambda_1 of
 * each blade, Eq. 65) from w->env, as hs_main_rotor_inflow leaves them; blade
 * k's loads from its HS_BL_AERO rows.  A blade's aerodynamics: the inflow
 * rows, the blade-element lanes (hs_be_lanes_eval and hs_be_loads_eval, one
 * vehicle's blades: hs_main_rotor_blades; hs_be_blades_eval, those of a block
 * of vehicles: the vector path, model.c), get. */
void hs_main_rotor_inflow_rows(const hs_model_t *m, hs_rotor_work_t *w);
void hs_blade_aero_get(const hs_rotor_work_t *w, int k, hs_blade_aero_t *a);

/* Where the vector path wants one vehicle's coupled system (7 + 2 N_b
 * unknowns): entry k of the row-major A at A[k stride], of the right-hand side
 * at z[k stride]; hs_main_rotor_eval sets n and n0. */
#define HS_NZ_MAX (7 + 2 * HS_MAX_BLADES)
typedef struct hs_rotor_system {
    int n, n0;   /* size, border (hs_bordered_solve: the blades' 2 x 2 blocks follow) */
    double *A, *z;
    size_t stride;
    double *in;        /* the body's share's inputs, in[r in_stride] (hs_cbody_lanes_t's) */
    size_t in_stride;
} hs_rotor_system_t;

/* hs_cbody_lanes_t's constants (everything but the lanes, the inputs and the
 * system): the model's, rH the hub in F_HB [m]. */
struct hs_cbody_lanes;
void hs_main_rotor_cbody(const hs_model_t *m, const double rH[3], struct hs_cbody_lanes *c);

/* Phase 2: the dynamic inflow rates and the accelerations of the whole vehicle
 * in one linear solve: body accelerations, rotor acceleration Omega_dot and the
 * flap-lag accelerations of every blade (see main_rotor.c).  omega_free = 0: the
 * governor holds the rotor speed relative to the body (Omega_dot = 0); otherwise
 * Q_drive [N m] is the drive torque on the rotor (engine minus tail-rotor load).
 * F_other, M_other: the other components' and the external loads (about the CG,
 * body axes, without gravity).  Writes the rigid-body, Omega, inflow and blade parts
 * of xdot; fills loads (may be NULL). */
int hs_main_rotor_eval(const hs_model_t *m, const double *x, hs_rotor_work_t *w, int omega_free,
                       double Q_drive, const double F_other[3], const double M_other[3],
                       double *xdot, hs_loads_t *loads, hs_rotor_system_t *defer);

/* The vector path's split of hs_main_rotor_eval: with defer != NULL (and
 * loads NULL) it stops before the solve and leaves the system A z = b in
 * defer (A and z at stride `stride`, on entry the blades' shares,
 * hs_cb_lanes_eval's) and the body's share's inputs at defer->in;
 * the caller adds the body's shares (hs_cbody_lanes_eval, hs_main_rotor_cbody),
 * solves the system (z receives the accelerations, z[i zs]) and hs_main_rotor_apply
 * writes them into xdot, as hs_main_rotor_eval would. */
void hs_main_rotor_apply(const hs_model_t *m, const hs_rotor_work_t *w, const double *z,
                         size_t zs, double *xdot);

#endif
