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

/* The sines and cosines of the blade angles (azimuth, pitch, flap, lag; those
 * of hs_blade_azimuth and hs_blade_angles) of nv <= HS_LANE_VEHICLES vehicles,
 * states x[v] and blade-pitch controls controls[v], into trig[v][k], by the
 * lanes' sin and cos with kernel (lanes.h; within 2 ulp of libm's, the same
 * bits with every kernel): the same numbers for
 * one vehicle (the single-vehicle derivative) and for a block (the vector
 * path), once per derivative. */
void hs_blade_trig(const hs_model_t *m, int kernel, int nv, const double *const *x,
                   const double *const *controls, hs_fl_trig_t (*trig)[HS_MAX_BLADES]);

/* Kinematics of blade k, with sc the sines and cosines of its angles
 * (hs_blade_trig). */
void hs_blade_kin_env(const hs_model_t *m, const hs_rotor_env_t *env, const double *x,
                      int k, const hs_fl_trig_t *sc, hs_blade_kin_t *kin);

/* Phase 1 of the main rotor, everything that does not depend on
 * accelerations: kinematics, inflow (quasi-steady uniform inflow solved here,
 * or the dynamic inflow states), blade aerodynamics, generalized gravity
 * forces and the required power.  controls: blade-pitch positions
 * (theta_0, theta_1c, theta_1s) as the actuators deliver them. */
typedef struct hs_rotor_work {
    hs_rotor_env_t env;
    hs_attitude_t att;             /* T_ob and the Euler-rate matrix, once per derivative */
    hs_blade_kin_t kin[HS_MAX_BLADES];
    hs_fl_trig_t trig[HS_MAX_BLADES];   /* sin, cos of each blade's angles */
    hs_blade_aero_t aero[HS_MAX_BLADES];
    double Qg[HS_MAX_BLADES][2];   /* generalized gravity forces (beta, zeta) */
    double Fa[3], Ma_hub[3];       /* aerodynamic force, moment about the hub */
    double Vh[3];                  /* hub velocity relative to the air, F_HB */
    double ORv, mu, mu_z;          /* Omega R, advance ratio, axial inflow ratio */
    double torque, P_req;          /* aerodynamic torque opposing rotation, power (Eq. 72) */
    int iters;                     /* quasi-steady inflow iterations */
} hs_rotor_work_t;

int hs_main_rotor_aero(const hs_model_t *m, const double *x, const hs_input_t *in,
                       const double controls[HS_NU], hs_rotor_work_t *w);

/* hs_main_rotor_aero in three parts, so that the vector path (model.c) can
 * evaluate the blades of many vehicles together between them:
 * begin: attitude, the rotor's environment, blade kinematics, the inflow;
 * blades: each blade's aerodynamics, lane_in, hs_be_lanes_eval and lane_out
 * below for the vehicle's blades (zero when the rotor aerodynamics is switched
 * off: hs_main_rotor_aero_on);
 * end: the rotor's aerodynamic sums, gravity forces, torque and power.
 * trig (one entry a blade): the sines and cosines of the blade angles from
 * the caller's hs_blade_trig (the vector path's, for its whole block), or
 * NULL: computed here. */
int hs_main_rotor_begin(const hs_model_t *m, const double *x, const hs_input_t *in,
                        const double controls[HS_NU], const hs_fl_trig_t *trig,
                        hs_rotor_work_t *w);

/* The angles of blade k that hs_blade_kin_env takes the sines and cosines of:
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

/* The lane inputs of one blade, the HS_BE_STATIONS lanes of blade b of L, and
 * its loads from their forces (hs_blade_aero_t): a blade's aerodynamics is
 * lane_in, hs_be_lanes_eval, lane_out, for one vehicle's blades
 * (hs_main_rotor_blades) or for those of a block of vehicles (the vector
 * path, model.c). */
void hs_blade_aero_lane_in(const hs_model_t *m, const hs_rotor_env_t *env,
                           const hs_blade_kin_t *kin, const hs_fl_trig_t *sc, hs_be_lanes_t *L,
                           int b);
void hs_blade_aero_lane_out(const hs_model_t *m, const hs_blade_kin_t *kin,
                            const hs_fl_trig_t *sc, const hs_be_lanes_t *L, int b,
                            hs_blade_aero_t *a);

/* Where the vector path wants one vehicle's coupled system (7 + 2 N_b
 * unknowns): entry k of the row-major A at A[k stride], of the right-hand side
 * at z[k stride]; hs_main_rotor_eval sets n and n0. */
#define HS_NZ_MAX (7 + 2 * HS_MAX_BLADES)
typedef struct hs_rotor_system {
    int n, n0;   /* size, border (hs_bordered_solve: the blades' 2 x 2 blocks follow) */
    double *A, *z;
    size_t stride;
} hs_rotor_system_t;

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
 * defer (A and z at stride `stride`; on entry zero but for the blades'
 * shares, hs_cb_lanes_eval's, to which it adds the rest); the caller solves
 * it (z receives the accelerations) and hs_main_rotor_apply writes them into
 * xdot, as hs_main_rotor_eval would. */
void hs_main_rotor_apply(const hs_model_t *m, const hs_rotor_work_t *w, const double *z, double *xdot);

/* The input of the generated flap-lag code for blade k after
 * hs_main_rotor_begin (accelerations zero: they are the coupled solve's
 * unknowns), for a caller that evaluates many blades at once. */
void hs_main_rotor_flaplag_in(const hs_model_t *m, const hs_rotor_work_t *w, int k,
                              hs_flaplag_in_t *fi);

/* Blade k's generalized loads after its aerodynamics (hs_main_rotor_end):
 * q[0] = Q_beta, q[ld] = Q_zeta [N m] (aerodynamic, gravity, hinge spring
 * and damper), q[2 ld], q[3 ld] = beta_dot, zeta_dot [rad/s]: hs_cb_lanes_t's q. */
void hs_main_rotor_blade_q(const hs_model_t *m, const hs_rotor_work_t *w, int k, double *q,
                           size_t ld);

#endif
