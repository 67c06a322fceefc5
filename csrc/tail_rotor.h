/*
 * tail_rotor.h - Bailey-type tail rotor (paper Section 4, Eqs. 74-80).
 *
 * Internal header of the C core (not part of the public ABI in
 * include/helisim.h).  Pure functions: no allocation, no global or static
 * mutable state, safe to call from any thread.
 *
 * Sources
 *  [B41]  F. J. Bailey Jr., "A Simplified Theoretical Method of Determining
 *         the Characteristics of a Lifting Rotor in Forward Flight",
 *         NACA Report 716, 1941 (uniform inflow, tip loss B, no twist).
 *  [J05]  W. Johnson, "Model for Vortex Ring State Influence on Rotorcraft
 *         Flight Dynamics", NASA/TP-2005-213477, 2005 (induced inflow in the
 *         vortex-ring and windmill states, via inflow.h).
 *  Paper: Eqs. 74-80 (the model being reproduced); C_Q after [B41] as
 *         restated in shared/reference/MODEL_NOTES.md.
 *
 * Frames and signs (body axes x forward, y right, z down)
 *  - The tail-rotor disk normal is the body y axis.  The anti-torque
 *    direction is t = (0, Gamma, 0): to port (-y) for the clockwise T-REX
 *    rotor (Gamma = -1), to starboard for a CCW rotor (Gamma = +1).
 *  - The main rotor spins about -Gamma z_b (main_rotor.c), so its
 *    aerodynamic torque puts the yaw moment Gamma Q_MR (Q_MR > 0) on the
 *    body; the tail-rotor yaw moment x_TR Gamma T_TR (x_TR < 0) opposes it
 *    whenever T_TR > 0.
 *  - Pitch: theta_TR > 0 is the pitch that gives thrust T_TR > 0 along t,
 *    i.e. in the anti-torque direction.  F_b = (0, Gamma T_TR, 0) (Eq. 78).
 *  - V_hub = V_air_b + omega_b x r_TR, r_TR = (x_TR, y_TR, z_TR): velocity of
 *    the hub relative to the air.
 *  - mu_z = -(V_hub . t) / (Omega_TR R_TR): positive when the hub moves
 *    AGAINST the thrust direction (the tail-rotor analogue of a main rotor in
 *    descent: the free stream adds angle of attack).  mu_z < 0 is "climb".
 *  - mu_xy = |V_hub - (V_hub . y) y| / (Omega_TR R_TR) >= 0, in-plane.
 *  - lambda_TR = lambda_dw - mu_z (Eq. 77): total flow through the disk, in
 *    the wake direction -t, over Omega_TR R_TR; lambda_dw: induced part.
 *    lambda_TR < 0 is reversed (windmill) flow.
 *  - torque Q_TR > 0 absorbs power; the body moment is M = r_TR x F +
 *    (0, Q_TR, 0), the sign of paper Eq. 80 (it corresponds to a tail rotor
 *    spinning about -y_b; Table 1 does not give the sense of rotation).
 */
#ifndef HS_TAIL_ROTOR_H
#define HS_TAIL_ROTOR_H

#include "helisim.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Iteration limits of the inflow solve (see hs_tail_rotor). */
#define HS_TR_MAX_ITER 50
/* Tolerance on lambda_dw: |F(lambda) - lambda| <= HS_TR_TOL * max(1, mu_tot),
 * mu_tot = |V_hub| / (Omega_TR R_TR).  1e-10 is ~5e-9 of the T-REX hover
 * inflow (0.02-0.06) and ~1e6 ulps of O(1) numbers, so it is reached in a
 * few secant steps; the max(1, .) keeps it attainable when the free stream
 * is many tip speeds (an almost stopped rotor). */
#define HS_TR_TOL 1.0e-10
/* Tip speeds below this [m/s] count as a stopped rotor: zero loads (the
 * azimuth-averaged Bailey model assumes a turning rotor). */
#define HS_TR_TIP_SPEED_MIN 1.0e-3

typedef struct hs_tail_rotor_out {
    double F_b[3], M_b[3];  /* body axes; moment about the CG [N, N m] */
    double thrust;          /* T_TR along (0, Gamma, 0), Eq. 79 [N] */
    double torque;          /* Q_TR, induced + profile, > 0 absorbing power [N m] */
    double power;           /* Q_TR Omega_TR [W] */
    double lambda_dw;       /* induced inflow (Eq. 76) [-] */
    double lambda_TR;       /* total inflow lambda_dw - mu_z (Eq. 77) [-] */
    double mu_xy, mu_z;     /* in-plane and axial advance ratios (see above) [-] */
    double Omega_TR;        /* tail-rotor speed [rad/s] */
    double theta_eff;       /* total pitch theta~_TR of Eq. 74 [rad] */
    int iterations;         /* iterations of the inflow solve (residual evaluations
                               after the two at the bracket ends) */
    int converged;          /* 1 when the tolerance was met, else 0 */
} hs_tail_rotor_out_t;

/*
 * Tail-rotor loads (paper Eqs. 74-80).
 *   Omega_TR = Omega_MR * Omega_TR_nom / Omega_nom (geared to the main rotor).
 *   sigma_TR = N_b_TR c_TR / (pi R_TR), a = cl_alpha_TR, B = B_TR.
 *   t1 = B^2/2 + mu_xy^2/4, t2 = B^3/3 + B mu_xy^2/2 (Eq. 75, as printed).
 *   C_T = (a sigma/2) (theta~ t2 - lambda_TR t1)   (blade element; the form
 *         of which Eq. 76 is the fixed point)
 *       = 2 lambda_dw sqrt(mu_xy^2 + lambda_TR^2)  (momentum, Eq. 79) in the
 *         normal working state; in general lambda_dw = lambda_i(C_T) of
 *         Johnson's model (below).
 *   theta~ = theta_TR + theta_bias_TR - T_TR dbeta0_dT_TR tan(delta3_TR)
 *         (Eq. 74); since C_T is linear in theta~ at fixed inflow, the
 *         coupling is solved exactly inside every residual evaluation.
 *   T_TR = C_T rho pi Omega_TR^2 R_TR^4.
 *   C_Q = lambda_TR (a sigma/2)(theta~ B^3/3 - lambda_TR B^2/2)   (induced,
 *         blade-element torque of [B41] with zero twist; = lambda_TR C_T in
 *         hover: the momentum-theory power T (v_i + V_c))
 *       + (sigma CD_TR / 8)(1 + 4.6 mu_xy^2)                      (profile, Eq. 80)
 *   Q_TR = C_Q rho pi Omega_TR^2 R_TR^5, power = Q_TR Omega_TR.
 *   M_b = r_TR x F_b + (0, Q_TR, 0); r_TR x F_b equals the paper's
 *   (x_TR, 0, z_TR) x F_b exactly because F_b is along y.
 *
 * Induced inflow outside momentum theory (departure from the paper).  The
 * paper's Eqs. 76-77 are uniform momentum theory, C_T = 2 lambda_dw
 * sqrt(mu_xy^2 + lambda_TR^2).  When the hub moves against its thrust at about
 * the induced velocity (the tail rotor's vortex-ring state: starboard
 * sideward flight of the CW T-REX, yaw rates) that equation has up to three
 * roots, and the thrust jumped by ~4x between them at 22-33 m/s of axial
 * flow and was not monotonic in pitch at 9.5-11 m/s.  Here the induced
 * inflow is Johnson's empirical model, the same one the main rotor uses
 * (W. Johnson, NASA/TP-2005-213477, 2005; inflow.h, hs_inflow_lambda_emp):
 *   lambda_dw = lambda_i(C_T) = C_T / (2 V_T,eff(mu_xy, -mu_z, C_T)),
 * Johnson's "climb" velocity being the hub's motion along the thrust,
 * -mu_z; negative thrust is the mirror image.  It equals momentum theory
 * (hence the paper's Eqs. 76-77) in the normal working state (hub moving
 * with the thrust, hover) and for in-plane speeds above Johnson's
 * Vx = 0.95 v_h, and replaces the multi-valued branch by the measured
 * vortex-ring / turbulent-wake / windmill curve.
 *   C_T = (a sigma/2)(theta~ t2 - lambda_TR t1)   (blade element, the form of
 *         which Eq. 76 is the fixed point), lambda_TR = lambda_dw - mu_z.
 * Inflow solve: the root of r(C) = C - C_BE(lambda_i(C)).  lambda_i is
 * continuous and non-decreasing in C (checked on a dense grid by the tests:
 * thrust monotonic in pitch), and C_BE decreases with lambda_dw, so r is
 * increasing with one root, which lies between 0 and c N (N = theta' t2 +
 * mu_z t1, r(0) = -c N, r(c N) = c t1 lambda_i(c N)).  It starts from
 * momentum theory at the rotor's own flow, 2 lambda V = C_BE(lambda),
 * V = |(mu, lambda - mu_z)|, solved by Newton steps from the exact hover root
 * without evaluating lambda_i (Johnson's inflow is momentum theory outside
 * the vortex-ring state: there the start is the root to the tolerance);
 * then a first Newton step with momentum theory's slope
 * dlambda/dC = 1 / (2 V + 2 lambda (lambda - mu_z) / V), then secant
 * steps on the last two iterates while they stay inside the bracket, Illinois
 * regula falsi on the bracket when they do not (r(c N) evaluated only then),
 * and a bisection step every eighth iteration (never leaves the bracket,
 * cannot diverge); it stops at
 * |r| <= tol c t1 max(1, mu_tot) (an error of at most tol in lambda_dw).
 * The thrust is therefore single-valued, continuous in the flow and
 * monotonic in pitch.  The outputs satisfy the blade-element equation
 * exactly (T from lambda_dw) and the induced-inflow law to the tolerance.
 * Measured on the tests' 29,265-case grid (mu up to 0.5 in any direction,
 * pitch -20..20 deg): all converge, 95.8 % in one iteration, mean 1.22, at
 * most 13 (one residual evaluation each, plus the c N end where a
 * regula-falsi step needs it; from the hover root alone: median 5, at most 14).
 *
 * Fin blockage (b_t1, v_bl of Table 1) is NOT applied: the paper's Section
 * 4.1, assumption 2, neglects it, and neither the paper nor the sources we
 * found give the formula those two constants belong to.  They are unused.
 *
 * Returns HS_OK; HS_ENOCONV when the tolerance was not met in HS_TR_MAX_ITER
 * evaluations (out is still fully filled, finite, from the last iterate, with
 * converged = 0); HS_EINVAL for a NULL pointer or Omega_MR < 0;
 * HS_ENONFINITE for a non-finite input; HS_EPARAM for tail-rotor parameters
 * that make the model meaningless (R_TR, c_TR, B_TR, cl_alpha_TR, Omega_nom
 * not > 0, N_b_TR < 1, |Gamma| != 1); HS_EDOMAIN for a pitch-coning feedback
 * that reverses the sign of the thrust slope at this speed (it grows with
 * Omega^2, so it depends on the state).  On every error except HS_ENOCONV
 * out (when not NULL) is zeroed.  A tip speed below HS_TR_TIP_SPEED_MIN gives
 * zero loads with converged = 1 and HS_OK.
 */
int hs_tail_rotor(const hs_params_t *p, double Omega_MR, const double V_air_b[3],
                  const double omega_b[3], double theta_TR, hs_tail_rotor_out_t *out);

/* As hs_tail_rotor with an explicit iteration limit (>= 1) and tolerance
 * (> 0, the factor that replaces HS_TR_TOL); for tests and studies. */
int hs_tail_rotor_ex(const hs_params_t *p, double Omega_MR, const double V_air_b[3],
                     const double omega_b[3], double theta_TR, int max_iter, double tol,
                     hs_tail_rotor_out_t *out);

/* The same computation for many tail rotors at once, in steps, so that a
 * caller can evaluate their starts and induced inflow together (the
 * batch's vector path), the solves' state in structure-of-arrays form, one
 * lane a rotor (hs_tail_rotor_ex is this with one lane: the same
 * arithmetic, the same bits):
 *   hs_tail_rotor_lanes_begin(p, 0, n, ...);   checks and set-up of lanes [0, n)
 *   hs_tail_rotor_lanes_starts(&T);             the starts
 *   while some T.pending[l]:                    one lambda_i a step and lane:
 *       hs_tail_rotor_lanes_advance(&T, l, hs_inflow_lambda_emp(T.mu_xy[l], -T.mu_z[l], T.C_req[l]));
 *   hs_tail_rotor_lanes_end(&T, out);           the loads
 * Lane l's inputs: Omega_MR[l], theta_TR[l], V_air_b[l + i ld] and
 * omega_b[l + i ld] (component i); its result out[l] and status T.status[l]
 * after end (where T.final[l] is set after begin, out[l] is already the
 * result and T.status[l] its status; a lane that wanted its start and never
 * got it ends in HS_EINVAL).  p_checked: the caller has checked the
 * parameters (hs_tail_rotor_params_check; a caller that evaluates many tail
 * rotors of one model checks them once).  The starts: momentum theory at the
 * rotor's own flow, 2 lambda V = c (N - lambda t1), V = |(mu, lambda -
 * mu_z)|, by Newton steps from the exact hover root (the start where a step
 * fails), HS_TR_START_LANES lanes at a time, the same bits whatever n. */
#define HS_TR_LANES 32
#define HS_TR_START_LANES 16
typedef struct hs_tr_lanes {
    int n;                /* lanes in use, <= HS_TR_LANES */
    int max_iter;
    /* the parameters' constants, every lane's (tail_rotor.c) */
    double a, sigma, B, R, k_cpl, cc, sc, G, CD, r3[3];
    /* lane l's state */
    int status[HS_TR_LANES];
    int final[HS_TR_LANES];        /* 1: out[l] already holds the result (error, stopped rotor) */
    int wants_start[HS_TR_LANES];  /* 1 after begin until hs_tail_rotor_lanes_starts */
    int pending[HS_TR_LANES];      /* nonzero while the solve waits for lambda_i at C_req[l] */
    int side[HS_TR_LANES], it[HS_TR_LANES], conv[HS_TR_LANES];
    double C_req[HS_TR_LANES];     /* thrust coefficient of the requested evaluation */
    double mu_xy[HS_TR_LANES], mu_z[HS_TR_LANES];   /* its arguments: lambda_i(mu_xy, -mu_z, C_req) */
    double c[HS_TR_LANES], t1[HS_TR_LANES], N[HS_TR_LANES], tolC[HS_TR_LANES];
    double C[HS_TR_LANES], lo[HS_TR_LANES], hi[HS_TR_LANES], r_lo[HS_TR_LANES],
        r_hi[HS_TR_LANES], C_prev[HS_TR_LANES], r_prev[HS_TR_LANES], r[HS_TR_LANES],
        lam[HS_TR_LANES];
    double A[HS_TR_LANES], theta_p[HS_TR_LANES], mu2[HS_TR_LANES], Om[HS_TR_LANES];
} hs_tr_lanes_t;

/* hs_tail_rotor's checks of the parameters it reads: HS_OK, HS_EPARAM (or
 * HS_EINVAL for NULL). */
int hs_tail_rotor_params_check(const hs_params_t *p);
void hs_tail_rotor_lanes_begin(const hs_params_t *p, int p_checked, int n, const double *Omega_MR,
                               const double *V_air_b, const double *omega_b, size_t ld,
                               const double *theta_TR, int max_iter, double tol,
                               hs_tr_lanes_t *T, hs_tail_rotor_out_t *out);
void hs_tail_rotor_lanes_starts(hs_tr_lanes_t *T);
void hs_tail_rotor_lanes_advance(hs_tr_lanes_t *T, int l, double lambda_i);
void hs_tail_rotor_lanes_end(hs_tr_lanes_t *T, hs_tail_rotor_out_t *out);

#ifdef __cplusplus
}
#endif
#endif /* HS_TAIL_ROTOR_H */
