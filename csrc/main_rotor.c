/*
 * main_rotor.c - the articulated Pitch-Lag-Flap main rotor, paper Section 3.
 *
 * Per blade and per call (not rotor-averaged, so the N_b/rev loads appear):
 *  - kinematics (Eqs. 9, 18-24): position and inertial velocity of a blade
 *    element, linear in its distance r from the flap hinge, for the hinge
 *    sequence T_HB6(psi) Ry(theta) Rz(zeta) Rx(-beta) with the three offsets
 *    e_P, e_L, e_F kept separate and either rotation direction Gamma;
 *  - blade-element aerodynamics (Eqs. 51-59): section velocity relative to
 *    the air (induced velocity of Eq. 65 and wind removed; spanwise flow
 *    ignored, Section 3.1), angle of attack in all four quadrants, 360-degree
 *    airfoil table, 5-point Gauss-Legendre quadrature from the root cut-out
 *    to B R_bl for lift and to R_bl for drag;
 *  - generalized forces: aerodynamic (Eqs. 56-59), gravity (Eqs. 47-50, in
 *    the exact form int g . dP/dq dm), hinge springs and dampers (60-61);
 *  - flap-lag accelerations from the symbolically derived Lagrange equations
 *    (flaplag_gen.c, tools/derive_flaplag.py).
 *
 * Precone beta_P (Eq. 9 with the flap hinge coned): the flap state beta is the
 * deflection from the preconed position; the hinge spring (Eq. 60) and the
 * pitch-flap coupling act on it, the geometry (and hs_blade_kin_t.beta, the TPP
 * fit) on the geometric angle beta_P + beta.  beta_P = 0 is the paper's rotor.
 *
 * Rotor-body coupling (issue 9).  The body, the rotor azimuth and the blades are
 * one mechanical system.  Its equations of motion, linear in the accelerations
 * z = (udot, vdot, wdot, pdot, qdot, rdot, Omega_dot, beta_ddot_k, zeta_ddot_k), are
 * solved together in every call (one solve of size 7 + 2 N_b, hs_bordered_solve
 * in dense_solve.c: a blade's rows couple only to the body, the rotor speed and
 * itself, so its 2 x 2 block is eliminated first):
 *  - Newton-Euler of the whole vehicle about the reference point O (the vehicle
 *    CG of Table 1, blades at zero flap and lag): the body without the blades
 *    (mass, CG and inertia of hs_derived_t: Table 1 minus the blades' share, see
 *    params.c) plus every blade at its actual position, int a dm and
 *    int rho x a dm with a the inertial acceleration of the element
 *    (hs_blade_inertial_terms: every inertial term, the blades' instantaneous
 *    inertia included); external loads: aerodynamics, the other components,
 *    gravity on the whole vehicle (its moment about O through the first moment);
 *  - the Lagrange equations of each blade (Eqs. 25-35; hs_flaplag_terms, with the
 *    body accelerations and Omega_dot as unknowns through G1, G2);
 *  - the Lagrange equation of the rotor azimuth psi, i.e. the rotor's angular
 *    momentum about the shaft with the shaft's inertial rate:
 *    sum_k int a . dP/dpsi dm + I_hub (Omega_dot - Gamma rdot) = Q_aero + Q_drive
 *    + Q_grav, dP/dpsi = -Gamma z_HB x P, Q_aero = -torque (Eq. 72), Q_drive the
 *    engine torque P_shaft / Omega less the driven tail rotor's P_TR / Omega
 *    (powerplant.c).  The governed engine replaces this row by Omega_dot = 0
 *    (it supplies whatever torque that takes, reported as loads.torque_shaft).
 * Engine torque and the hub bearings are internal: the body feels the rotor only
 * through the solve.  Blade pitch is held constant in time (theta_dot = 0, paper
 * after Eq. 24), the only approximation in the mechanics.
 *
 * Loads reported: F_MR_inertial, M_MR_inertial_hub are the reaction of the blade
 * motion relative to the body, -int (P'' + 2 omega x P') dm = -int (a - a_rigid) dm,
 * at the solved accelerations (a_rigid: the element frozen to the body), so that
 * F_MR = aero + inertial is the rotor's load on a body that would carry the
 * blades frozen; momentum_b, angmom_b, kinetic_energy, spring_energy are the whole
 * vehicle's.  The TPP angles (Eq. 38) are diagnostics: least squares on beta_k and
 * beta_dot_k / Omega of all blades.
 *
 * Shaft tilt.  F_HB is body axes turned nose-down by gamma_s about y_b (C_SB =
 * Ry(gamma_s), the identity for the T-REX).  The rotor's view of the body
 * (velocity, rates, wind, gravity, hub position) is turned into F_HB where it is
 * formed (rotor_env), and the coupled solve is written in F_HB: the body data
 * (CG and inertia of the body without blades, the other components' loads, the
 * held-body accelerations) are turned in, the solved accelerations and the
 * momenta turned back.  F_MR_aero, M_MR_aero_hub, F_MR_inertial and
 * M_MR_inertial_hub are reported in F_HB, the other loads in body axes.
 */
#include "main_rotor.h"

#include <math.h>
#include <string.h>

#include "dense_solve.h"
#include "flaplag_gen.h"
#include "frames.h"
#include "inflow.h"
#include "lanes.h"
#include "rigid_body.h"

#define PI 3.14159265358979323846

/* State indices of the body accelerations (udot, vdot, wdot, pdot, qdot, rdot), the
 * order of the coupling matrices (G1, G2) and of hs_loads_t.accel_b: the Euler angles
 * sit between w and p in the state, so HS_U + j is not this list. */
static const int BODY_ACC[6] = {HS_U, HS_V, HS_W, HS_P, HS_Q, HS_R};

/* 5-point Gauss-Legendre nodes and weights on [-1, 1] (Abramowitz & Stegun 25.4.30). */
static const double GL_X[5] = {-0.9061798459386639927976, -0.5384693101056830910363, 0.0,
                               0.5384693101056830910363, 0.9061798459386639927976};
static const double GL_W[5] = {0.2369268850561890875143, 0.4786286704993664680413,
                               0.5688888888888888888889, 0.4786286704993664680413,
                               0.2369268850561890875143};

/* Body axes -> F_HB: C_SB = Ry(gamma_s) (forward tilt, the shaft axis leans
 * ahead), computed once by hs_main_rotor_init. */
static void shaft_rotation(const hs_model_t *m, double C[9])
{
    memcpy(C, m->C_shaft, sizeof m->C_shaft);
}

/* y = C_shaft x (body axes to F_HB), and y = C_shaft^T x (back): x itself
 * where the shaft is not tilted (the identity's products give x too, up to
 * the sign of a zero component) */
static inline void to_hub_axes(const hs_model_t *m, const double x[3], double y[3])
{
    if (m->shaft_tilted) {
        hs_mat3_vec(m->C_shaft, x, y);
    } else {
        y[0] = x[0];
        y[1] = x[1];
        y[2] = x[2];
    }
}

static inline void from_hub_axes(const hs_model_t *m, const double x[3], double y[3])
{
    if (m->shaft_tilted) {
        hs_mat3T_vec(m->C_shaft, x, y);
    } else {
        y[0] = x[0];
        y[1] = x[1];
        y[2] = x[2];
    }
}

static void mat3_mul(const double A[9], const double B[9], double C[9])
{
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            C[3 * i + j] = A[3 * i] * B[j] + A[3 * i + 1] * B[3 + j] + A[3 * i + 2] * B[6 + j];
}

static double dot3(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/* blade pitch at the flap hinge (Eq. 23 without the twist term); sp, cp the
 * sine and cosine of psi, those of psi + psi_PA without a call when the phase
 * angle is zero (psi + 0 = psi exactly) */
static double blade_pitch(const hs_params_t *p, const double *u, double psi, double sp, double cp,
                          double beta, double zeta)
{
    double ca = cp, sa = sp;
    if (p->psi_PA != 0.0) {
        const double a = psi + p->psi_PA;
        ca = cos(a);
        sa = sin(a);
    }
    return u[HS_THETA_0] + u[HS_THETA_1C] * ca + u[HS_THETA_1S] * sa
         - p->K_theta_beta * beta - p->K_theta_zeta * zeta;
}

double hs_blade_azimuth(const hs_model_t *m, const double *x, int k)
{
    return x[HS_PSI_ROTOR] + m->psi_blade[k];
}

void hs_blade_angles(const hs_model_t *m, const double *x, const double controls[HS_NU], int k,
                     double psi, double s_psi, double c_psi, double ang[3])
{
    const hs_params_t *p = &m->p;
    const int o = HS_X_BLADE0 + HS_BL_NSTATE * k;
    const double beta_s = x[o + HS_BL_BETA], zeta = x[o + HS_BL_ZETA];
    ang[0] = blade_pitch(p, controls, psi, s_psi, c_psi, beta_s, zeta);
    /* precone: the flap state is the deflection from the preconed position, on which
     * the hinge spring acts (and the pitch-flap coupling); the geometry (Eq. 9) sees
     * the geometric flap angle beta_P + beta */
    ang[1] = beta_s + p->beta_P;
    ang[2] = zeta;
}

/* row r of blade k of the vehicle of w in its blade lanes */
static inline double *brow(const hs_rotor_work_t *w, int r, int k)
{
    return w->rows + (size_t)r * w->ld + (size_t)(w->lane0 + k * w->lstep);
}
#define BR(w, r, k) (*brow((w), (r), (k)))

void hs_main_rotor_model_rows(const hs_model_t *m, double *rows, size_t ld, int nl)
{
    double same[HS_MR_MODEL_ROWS_KEY];
    hs_main_rotor_model_rows_key(m, same);
    for (int i = 0; i < 17; ++i) {
        double *restrict row = rows + (size_t)(i < 10 ? i : 13 + i) * ld;
        const double val = i < HS_MR_MODEL_ROWS_KEY ? same[i] : 0.0;
        for (int l = 0; l < nl; ++l) row[l] = val;
    }
}

void hs_main_rotor_model_rows_key(const hs_model_t *m, double key[HS_MR_MODEL_ROWS_KEY])
{
    const hs_params_t *p = &m->p;
    double rH[3];   /* C_shaft r_H: the model's, every vehicle's (hs_main_rotor_env) */
    const double rH_b[3] = {p->x_H, p->y_H, p->z_H};
    to_hub_axes(m, rH_b, rH);
    const double same[HS_MR_MODEL_ROWS_KEY] = {p->e_P, p->e_L, p->e_F, p->M_bl, m->d.C0,
                                               m->d.I_beta, (double)p->Gamma, rH[0], rH[1],
                                               rH[2]};
    memcpy(key, same, sizeof same);
}

void hs_main_rotor_lanes(const hs_model_t *m, int kernel, int nv, const double *const *x,
                         hs_rotor_work_t *const *w, int nl)
{
    const hs_params_t *p = &m->p;
    const int nb = p->N_b;
    if (nv <= 0 || nl <= 0) return;
    double *const rows = w[0]->rows;
    const size_t ld = w[0]->ld;
    /* the flap-lag inputs (accelerations zero: the unknowns of the coupled
     * solve, entering through the generated coefficients), the wind: the
     * rows that are the same for every blade of the model (its constants,
     * the hub, the zero accelerations) are the caller's
     * (hs_main_rotor_model_rows), the others blade by blade */
    for (int v = 0; v < nv; ++v) {
        const hs_rotor_work_t *wv = w[v];
        const hs_rotor_env_t *env = &wv->env;
        const double *xv = x[v];
        for (int k = 0; k < nb; ++k) {
            const int o = HS_X_BLADE0 + HS_BL_NSTATE * k;
            const double in[13] = {hs_blade_azimuth(m, xv, k),   /* row 10; angles below */
                                   xv[o + HS_BL_BETA_DOT], xv[o + HS_BL_ZETA_DOT],
                                   env->V_b[0], env->V_b[1], env->V_b[2],
                                   env->omega[0], env->omega[1], env->omega[2], env->Omega,
                                   env->wind_HB[0], env->wind_HB[1], env->wind_HB[2]};
            BR(wv, 10, k) = in[0];
            for (int r = 14; r < 23; ++r) BR(wv, r, k) = in[r - 13];
            for (int i = 0; i < 3; ++i) BR(wv, HS_BL_WIND + i, k) = in[10 + i];
        }
    }
    /* the sines and cosines: of the azimuth, then of the pitch (which takes
     * them: Eq. 23), flap and lag, all of the lanes in one call each */
    hs_sincos_lanes(kernel, nl, rows + 10 * ld, rows + 30 * ld, rows + 31 * ld);
    for (int v = 0; v < nv; ++v) {
        const hs_rotor_work_t *wv = w[v];
        for (int k = 0; k < nb; ++k) {
            double ang[3];
            hs_blade_angles(m, x[v], wv->env.controls, k, BR(wv, 10, k), BR(wv, 30, k),
                            BR(wv, 31, k), ang);
            for (int i = 0; i < 3; ++i) BR(wv, 11 + i, k) = ang[i];   /* theta, beta, zeta */
        }
    }
    hs_sincos_lanes(kernel, nl, rows + 11 * ld, rows + 32 * ld, rows + 33 * ld);
    hs_sincos_lanes(kernel, nl, rows + 12 * ld, rows + 34 * ld, rows + 35 * ld);
    hs_sincos_lanes(kernel, nl, rows + 13 * ld, rows + 36 * ld, rows + 37 * ld);
    hs_bk_lanes_eval(kernel, rows, ld, nl);
}

/* blade k's kinematics from its lanes, as a struct (the loads, the C API) */
static void blade_kin(const hs_rotor_work_t *w, int k, hs_blade_kin_t *kin)
{
    kin->psi = BR(w, 10, k);
    kin->theta = BR(w, 11, k);
    kin->beta = BR(w, 12, k);
    kin->zeta = BR(w, 13, k);
    kin->beta_dot = BR(w, 14, k);
    kin->zeta_dot = BR(w, 15, k);
    double *f[] = {kin->T_bl, kin->P0, kin->P1, kin->Pd0, kin->Pd1, kin->V0, kin->V1,
                   kin->dbeta1, kin->dzeta0, kin->dzeta1};
    for (int i = 0; i < 9; ++i) kin->T_bl[i] = BR(w, HS_BL_KIN + i, k);
    for (size_t a = 1; a < sizeof f / sizeof f[0]; ++a)
        for (int i = 0; i < 3; ++i) f[a][i] = BR(w, HS_BL_KIN + 6 + 3 * (int)a + i, k);
}

enum { KIN_T = 0, KIN_P0 = 9 };   /* blade kinematics rows T_bl, P0 (from HS_BL_KIN) */

void hs_main_rotor_init(hs_model_t *m)
{
    m->be_kernel = hs_kernel_resolve(HS_KERNEL_AUTO);
    for (int k = 0; k < HS_MAX_BLADES; ++k)
        m->psi_blade[k] = 2.0 * PI * (double)k / (double)m->p.N_b;
    const double c = cos(m->p.gamma_s), s = sin(m->p.gamma_s);
    const double C[9] = {c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c};
    memcpy(m->C_shaft, C, sizeof C);
    m->shaft_tilted = m->p.gamma_s != 0.0;
    /* the body's first moment and inertia in F_HB, for hs_main_rotor_eval */
    {
        double CI[9], Ct[9];
        hs_mat3_vec(C, m->d.c_body, m->c_body_HB);
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) Ct[3 * i + j] = C[3 * j + i];
        mat3_mul(C, m->d.inertia_body, CI);
        mat3_mul(CI, Ct, m->I_body_HB);
    }
    const double r0 = m->p.r_c;
    const double ends[2] = {m->p.B_tip * m->d.R_bl, m->d.R_bl};
    hs_quadrature_t *q[2] = {&m->q_lift, &m->q_drag};
    for (int j = 0; j < 2; ++j)
        for (int i = 0; i < 5; ++i) {
            const double r = 0.5 * (ends[j] + r0) + 0.5 * (ends[j] - r0) * GL_X[i];
            const double twist = m->p.theta_wash * r / m->d.R_bl;   /* Eq. 24 */
            q[j]->r[i] = r;
            q[j]->w[i] = 0.5 * (ends[j] - r0) * GL_W[i];
            q[j]->cos_tw[i] = cos(twist);
            q[j]->sin_tw[i] = sin(twist);
            q[j]->xr[i] = (m->d.Delta_e + r) / m->p.R_rot;
        }
    /* the blade-element lanes' stations (lanes.h): station s = 2 i + j, station i
     * of the lift (j = 0) or drag (j = 1) quadrature, repeated every
     * HS_BE_STATIONS lanes */
    /* the drag's cells after the lift's (model.h, af_cells) */
    const int32_t off_cd = (int32_t)((m->af.n_re > 1 ? m->af.n_re - 1 : 1) * (m->af.n_alpha - 1));
    for (int l = 0; l < HS_BE_LANES_MAX; ++l) {
        const int st = l % HS_BE_STATIONS, i = st / 2, j = st % 2;
        m->be_r[l] = q[j]->r[i];
        m->be_xr[l] = q[j]->xr[i];
        m->be_ct[l] = q[j]->cos_tw[i];
        m->be_st[l] = q[j]->sin_tw[i];
        m->be_lift[l] = j == 0 ? 1.0 : 0.0;
        m->be_off[l] = j == 0 ? 0 : off_cd;
        if (l < HS_BE_STATIONS) m->be_w[l] = q[j]->w[i];
    }
}

void hs_main_rotor_inflow_rows(const hs_model_t *m, hs_rotor_work_t *w)
{
    /* Eq. 65: v_i = Omega R (lambda_0 + (r/R) (lambda_s sin psi + lambda_c cos psi)),
     * induced velocity along +z_HB (down) */
    const hs_rotor_env_t *env = &w->env;
    const double ORv = env->Omega * m->p.R_rot, lam0 = env->lambda[0];
    for (int k = 0; k < m->p.N_b; ++k) {
        BR(w, HS_BL_INFLOW, k) = ORv;
        BR(w, HS_BL_INFLOW + 1, k) = lam0;
        BR(w, HS_BL_INFLOW + 2, k) = env->lambda[1] * BR(w, 30, k) + env->lambda[2] * BR(w, 31, k);
    }
}

/* The lane inputs of blade k of w, replicated over the HS_BE_STATIONS lanes
 * of blade b of L (one vehicle's blades: blades_aero). */
static void blade_aero_lane_in(const hs_rotor_work_t *w, int k, hs_be_lanes_t *L, int b)
{
    /* the blade's air velocity in its frame, affine in r along the span:
     * T_bl^T (V0 + r V1 - wind - v_i z_HB) = U0 + r U1 - v_i Uz (x and z
     * components; the spanwise flow is ignored, Section 3.1), U0 and U1 from
     * the blade kinematics lanes, Uz = T_bl^T z_HB, v_i from the inflow rows */
    const double U0x = BR(w, HS_BL_AIR, k), U0z = BR(w, HS_BL_AIR + 1, k);
    const double U1x = BR(w, HS_BL_AIR + 2, k), U1z = BR(w, HS_BL_AIR + 3, k);
    const double Uzx = BR(w, HS_BL_KIN + KIN_T + 6, k), Uzz = BR(w, HS_BL_KIN + KIN_T + 8, k);
    const double ORv = BR(w, HS_BL_INFLOW, k), lam0 = BR(w, HS_BL_INFLOW + 1, k);
    const double lam1 = BR(w, HS_BL_INFLOW + 2, k);
    for (int l = HS_BE_STATIONS * b; l < HS_BE_STATIONS * (b + 1); ++l) {
        L->U0x[l] = U0x;
        L->U0z[l] = U0z;
        L->U1x[l] = U1x;
        L->U1z[l] = U1z;
        L->Uzx[l] = Uzx;
        L->Uzz[l] = Uzz;
        L->ORv[l] = ORv;
        L->lam0[l] = lam0;
        L->lam1[l] = lam1;
    }
}

void hs_blade_aero_get(const hs_rotor_work_t *w, int k, hs_blade_aero_t *a)
{
    for (int i = 0; i < 3; ++i) {
        a->F[i] = BR(w, HS_BL_AERO + i, k);
        a->M_hub[i] = BR(w, HS_BL_AERO + 3 + i, k);
    }
    a->Q_beta = BR(w, HS_BL_AERO + 6, k);
    a->Q_zeta = BR(w, HS_BL_AERO + 7, k);
    a->T_s = BR(w, HS_BL_AERO + 8, k);
    a->T_c = BR(w, HS_BL_AERO + 9, k);
}

/* The aerodynamic loads of the nb blades of one vehicle (Eqs. 51-59): lift
 * from r_c to B R_bl (tip loss), drag from r_c to R_bl, 5-point Gauss-Legendre
 * each, by the blade-element lanes (lanes.h, one lane a station of a blade;
 * the same kernel evaluates the blades of many vehicles on the batch's vector
 * path).
 * The loads are linear in the section force and in r (P = P0 + r P1,
 * dP/dzeta = dzeta0 + r dzeta1, dP/dbeta = r dbeta1): the lanes' three sums in
 * the blade frame, sum w f, sum w r f and sum w (r/R) f, serve them all. */
static void blades_aero(const hs_model_t *m, hs_rotor_work_t *w, hs_blade_aero_t *a)
{
    enum { CAP = HS_MAX_BLADES * HS_BE_STATIONS };   /* a multiple of 8 */
    _Alignas(64) double store[HS_BE_NARRAYS * CAP];
    const int nb = m->p.N_b;
    hs_be_lanes_t L;
    hs_be_lanes_bind(&L, store, CAP);
    hs_main_rotor_inflow_rows(m, w);   /* the inflow of w->env */
    for (int k = 0; k < nb; ++k) blade_aero_lane_in(w, k, &L, k);
    L.n = HS_BE_STATIONS * nb;
    hs_be_lanes_eval(m, m->be_kernel, &L);
    hs_be_loads_eval(m, m->be_kernel, w->rows, w->ld, (size_t)w->lane0, (size_t)w->lstep, nb,
                     L.fx, L.fz);
    for (int k = 0; k < nb; ++k) hs_blade_aero_get(w, k, &a[k]);
}

/* Total aerodynamic thrust (up, N) of all blades for the inflow of w->env. */
static double rotor_thrust(const hs_model_t *m, hs_rotor_work_t *w)
{
    hs_blade_aero_t a[HS_MAX_BLADES];
    blades_aero(m, w, a);
    double T = 0.0;
    for (int k = 0; k < m->p.N_b; ++k) T -= a[k].F[2];
    return T;
}

/* Quasi-steady uniform inflow: lambda_0 such that the momentum (Johnson)
 * inflow of the blade-element thrust reproduces itself.  Safeguarded secant
 * on h(l) = l - lambda_emp(C_T(l)); returns the iteration count. */
#define HS_QS_MAXIT 30
#define HS_QS_TOL 1e-9   /* on lambda_0 (~0.03 in hover): 3e-8 relative */
static int solve_uniform_inflow(const hs_model_t *m, hs_rotor_work_t *w, double mu, double mu_z,
                                double guess)
{
    hs_rotor_env_t *env = &w->env;
    const double R = m->p.R_rot, ORv = env->Omega * R;
    const double norm = m->p.rho * PI * R * R * ORv * ORv;
    if (!(norm > 0.0)) {
        env->lambda[0] = 0.0;
        return 0;
    }
    env->lambda[1] = env->lambda[2] = 0.0;
#define H_OF(l) (env->lambda[0] = (l), \
                 (l) - hs_inflow_lambda_emp(mu, mu_z, rotor_thrust(m, w) / norm))
    double l0 = isfinite(guess) ? guess : 0.0;
    double h0 = H_OF(l0);
    double l1 = l0 - h0;   /* one fixed-point step */
    double h1 = H_OF(l1);
    int it = 2;
    while (fabs(h1) > HS_QS_TOL && it < HS_QS_MAXIT) {
        double l2;
        const double dh = h1 - h0;
        /* secant, falling back to a damped fixed-point step when the slope is
         * flat or the step grows */
        if (fabs(dh) > 1e-14 && fabs(h1 * (l1 - l0) / dh) < 0.5) l2 = l1 - h1 * (l1 - l0) / dh;
        else l2 = l1 - 0.5 * h1;
        if (fabs(l2 - l1) < HS_QS_TOL) {   /* converged: the caller evaluates the loads at l2 */
            l1 = l2;
            break;
        }
        l0 = l1;
        h0 = h1;
        l1 = l2;
        h1 = H_OF(l1);
        ++it;
    }
#undef H_OF
    env->lambda[0] = l1;
    return it;
}

_Static_assert(HS_FL_LANES_ONE == HS_MAX_BLADES, "one vehicle's blades in the flap-lag lanes");
_Static_assert(sizeof(hs_flaplag_out_t) == 22 * sizeof(double)
               && sizeof(hs_blade_inertia_t) == 60 * sizeof(double),
               "the flap-lag outputs are rows of doubles (hs_cb_lanes_t)");
_Static_assert(sizeof(hs_flaplag_in_t) == 30 * sizeof(double)
               && sizeof(hs_fl_trig_t) == 8 * sizeof(double),
               "the flap-lag inputs are rows 0-29 of the blade lanes, the sines and cosines 30-37");

/* Add a hub load (force F, moment about the hub M) to the CG totals. */
static void hub_to_cg(const hs_model_t *m, const double F_HB[3], const double M_HB[3],
                      double Fcg[3], double Mcg[3])
{
    /* F, M in F_HB: turned to body axes, moment about the CG added */
    const hs_params_t *p = &m->p;
    const double rH[3] = {p->x_H, p->y_H, p->z_H};
    double C[9], F[3], M[3], rxF[3];
    shaft_rotation(m, C);
    hs_mat3T_vec(C, F_HB, F);
    hs_mat3T_vec(C, M_HB, M);
    hs_cross(rH, F, rxF);
    for (int i = 0; i < 3; ++i) {
        Fcg[i] += F[i];
        Mcg[i] += M[i] + rxF[i];
    }
}

void hs_main_rotor_env(const hs_model_t *m, const double *x, const hs_input_t *in,
                       const double controls[HS_NU], const double *att_sc, hs_rotor_work_t *w)
{
    /* the rotor's view of the vehicle state: body motion, wind and gravity in F_HB */
    hs_rotor_env_t *env = &w->env;
    if (att_sc != NULL) hs_attitude_sc(att_sc, &w->att);
    else hs_attitude(x[HS_PHI], x[HS_THETA], x[HS_PSI], &w->att);
    const double *T = w->att.T;
    /* every field written (no memset: its stores, read back at once, wait) */
    env->Omega = x[HS_OMEGA];
    env->lambda[0] = env->lambda[1] = env->lambda[2] = 0.0;   /* hs_main_rotor_inflow's */
    double wind_b[3], g_b[3];
    const double rH_b[3] = {m->p.x_H, m->p.y_H, m->p.z_H};
    to_hub_axes(m, x + HS_U, env->V_b);
    to_hub_axes(m, x + HS_P, env->omega);
    to_hub_axes(m, rH_b, env->r_H);
    hs_mat3T_vec(T, in->wind_E, wind_b);
    to_hub_axes(m, wind_b, env->wind_HB);
    for (int i = 0; i < 3; ++i) g_b[i] = m->p.g * T[6 + i];
    to_hub_axes(m, g_b, env->g_HB);
    env->controls = controls;
}

void hs_main_rotor_kinematics(const hs_model_t *m, const double *x, const hs_input_t *in,
                              const double controls[HS_NU], int k, hs_blade_kin_t *out)
{
    _Alignas(64) double rows[HS_BL_NROWS * HS_FL_LANES_ONE];
    hs_rotor_work_t w;
    hs_main_rotor_env(m, x, in, controls, NULL, &w);
    hs_main_rotor_bind_one(rows, &w);
    hs_main_rotor_model_rows(m, rows, HS_FL_LANES_ONE, m->p.N_b);
    hs_rotor_work_t *wp = &w;
    hs_main_rotor_lanes(m, m->be_kernel, 1, &x, &wp, m->p.N_b);
    blade_kin(&w, k, out);
}

void hs_main_rotor_bind_one(double *rows, hs_rotor_work_t *w)
{
    w->rows = rows;
    w->ld = HS_FL_LANES_ONE;
    w->lane0 = 0;
    w->lstep = 1;
}

int hs_main_rotor_inflow(const hs_model_t *m, const double *x, hs_rotor_work_t *w)
{
    const hs_params_t *p = &m->p;
    hs_rotor_env_t *env = &w->env;
    /* hub velocity relative to the air, advance ratio and axial inflow ratio */
    double wxr[3];
    hs_cross(env->omega, env->r_H, wxr);
    for (int i = 0; i < 3; ++i) w->Vh[i] = env->V_b[i] + wxr[i] - env->wind_HB[i];
    w->ORv = env->Omega * p->R_rot;
    w->mu = w->mu_z = 0.0;
    w->iters = 0;
    if (w->ORv > 0.0) {
        w->mu = sqrt(w->Vh[0] * w->Vh[0] + w->Vh[1] * w->Vh[1]) / w->ORv;
        w->mu_z = -w->Vh[2] / w->ORv;   /* climb positive */
        /* a tip speed so small against the air speed that the ratios overflow
         * (a rotor turning at a denormal speed): computed values non-finite,
         * on every path (the loads report them) */
        if (!isfinite(w->mu) || !isfinite(w->mu_z)) return HS_ENONFINITE;
    }
    if (hs_main_rotor_aero_on(m)) {
        if (m->opt.inflow == HS_INFLOW_DYNAMIC) {
            for (int i = 0; i < 3; ++i) env->lambda[i] = x[HS_LAMBDA_0 + i];
        } else {
            w->iters = solve_uniform_inflow(m, w, w->mu, w->mu_z, x[HS_LAMBDA_0]);
            if (!isfinite(env->lambda[0])) return HS_ENONFINITE;
        }
        hs_main_rotor_inflow_rows(m, w);
    }
    return HS_OK;
}

int hs_main_rotor_begin(const hs_model_t *m, const double *x, const hs_input_t *in,
                        const double controls[HS_NU], double *rows, hs_rotor_work_t *w)
{
    hs_main_rotor_env(m, x, in, controls, NULL, w);
    hs_main_rotor_bind_one(rows, w);
    hs_main_rotor_model_rows(m, rows, HS_FL_LANES_ONE, m->p.N_b);
    hs_rotor_work_t *wp = w;
    hs_main_rotor_lanes(m, m->be_kernel, 1, &x, &wp, m->p.N_b);
    return hs_main_rotor_inflow(m, x, w);
}

int hs_main_rotor_aero_on(const hs_model_t *m)
{
    return (m->opt.components & HS_COMP_ROTOR_AERO) != 0;
}

void hs_main_rotor_blades(const hs_model_t *m, hs_rotor_work_t *w)
{
    if (hs_main_rotor_aero_on(m)) {
        blades_aero(m, w, w->aero);
    } else {   /* no aerodynamics: zero loads, in the blade lanes too */
        memset(w->aero, 0, (size_t)m->p.N_b * sizeof w->aero[0]);
        for (int k = 0; k < m->p.N_b; ++k)
            for (int r = 0; r < 10; ++r) BR(w, HS_BL_AERO + r, k) = 0.0;
    }
}

void hs_main_rotor_loads(const hs_model_t *m, int kernel, int nv, hs_rotor_work_t *const *w,
                         double *q, double *qg, size_t ldq)
{
    const hs_params_t *p = &m->p;
    enum { L = HS_LANE_VEHICLES };
    if (nv <= 0) return;
    if (nv > L) nv = L;   /* a block at most */
    double g[3 * L], sums[8 * L];
    for (int j = 0; j < nv; ++j)
        for (int i = 0; i < 3; ++i) g[i * L + j] = w[j]->env.g_HB[i];
    const hs_rl_lanes_t c = {nv, p->N_b, w[0]->rows, w[0]->ld, g, L, p->M_bl, m->d.C0,
                             p->K_D_beta, p->K_S_beta, p->beta_P, p->K_D_zeta, p->K_S_zeta,
                             q, qg, ldq, sums};
    hs_rotor_loads_lanes(kernel, &c);
    for (int j = 0; j < nv; ++j) {
        hs_rotor_work_t *wj = w[j];
        for (int i = 0; i < 3; ++i) {
            wj->Fa[i] = sums[i * L + j];
            wj->Ma_hub[i] = sums[(3 + i) * L + j];
        }
        wj->Ts = sums[6 * L + j];
        wj->Tc = sums[7 * L + j];
        /* the rotation vector of the rotor is -Gamma Omega z_HB: the torque opposing the
         * rotation is Gamma M_z (P = M_z Omega > 0 when the rotor absorbs power, Eq. 72) */
        wj->torque = (double)p->Gamma * wj->Ma_hub[2];
        wj->P_req = wj->torque * wj->env.Omega;
    }
}

void hs_main_rotor_end(const hs_model_t *m, hs_rotor_work_t *w)
{
    hs_main_rotor_loads(m, m->be_kernel, 1, &w, w->q, w->Qg, HS_FL_LANES_ONE);
}

void hs_main_rotor_dyn_inflow(const hs_model_t *m, int kernel, int nv, const double *const *x,
                              hs_rotor_work_t *const *w)
{
    const hs_params_t *p = &m->p;
    const unsigned comp = m->opt.components;
    if (!(comp & HS_COMP_ROTOR_AERO) || m->opt.inflow != HS_INFLOW_DYNAMIC) return;
    const double rH_b[3] = {p->x_H, p->y_H, p->z_H};   /* body axes */
    const size_t L = HS_LANE_VEHICLES;
    for (int v0 = 0; v0 < nv; v0 += HS_LANE_VEHICLES) {
        double mu[HS_LANE_VEHICLES], mu_z[HS_LANE_VEHICLES], C[HS_LANE_VEHICLES];
        double vt[HS_LANE_VEHICLES];
        hs_rotor_work_t *who[HS_LANE_VEHICLES];
        const double *xw[HS_LANE_VEHICLES];
        int n = 0;
        /* the forcing's arguments, for hs_main_rotor_eval too */
        for (int v = v0; v < nv && v < v0 + HS_LANE_VEHICLES; ++v) {
            hs_rotor_work_t *wv = w[v];
            const double ORv = wv->ORv;
            wv->vt = NAN;
            wv->dlam_ok = 0;
            if (!(ORv > 0.0)) continue;
            wv->dyn_norm = p->rho * PI * p->R_rot * p->R_rot * ORv * ORv;
            wv->dyn_mu_x = wv->Vh[0] / ORv;
            wv->dyn_mu_y = wv->Vh[1] / ORv;
            wv->dyn_C_T = -wv->Fa[2] / wv->dyn_norm;
            /* hs_inflow_dynamic_rates's advance ratio */
            mu[n] = sqrt(wv->dyn_mu_x * wv->dyn_mu_x + wv->dyn_mu_y * wv->dyn_mu_y);
            mu_z[n] = wv->mu_z;
            C[n] = wv->dyn_C_T;
            xw[n] = x[v];
            who[n++] = wv;
        }
        if (n == 0) continue;
        hs_vt_eff_lanes(kernel, n, mu, mu_z, C, vt);
        /* the dynamic inflow forced by the instantaneous blade loads (Eq. 62):
         * its arguments in rows (lane j the j-th rotor), the rates of all together */
        double in[HS_DYN_N * HS_LANE_VEHICLES], out[3 * HS_LANE_VEHICLES];
        int ok[HS_LANE_VEHICLES];
        for (int j = 0; j < n; ++j) {
            hs_rotor_work_t *wv = who[j];
            const hs_rotor_env_t *env = &wv->env;
            wv->vt = vt[j];
            wv->dyn_Cs = wv->Ts / wv->dyn_norm;
            wv->dyn_Cc = wv->Tc / wv->dyn_norm;
            double k_ge = 1.0;
            if (comp & HS_COMP_GROUND_EFFECT) {
                double rHo[3];
                hs_mat3_vec(wv->att.T, rH_b, rHo);
                const double height = -(xw[j][HS_X_Z] + rHo[2]);   /* hub above the ground (z = 0) */
                const double li = fabs(env->lambda[0]) > 1e-6 ? fabs(env->lambda[0]) : 1e-6;
                k_ge = hs_inflow_ground_effect(height / p->R_rot, wv->mu / li);
            }
            wv->k_ge = k_ge;
            const double row[HS_DYN_N] = {env->lambda[0], env->lambda[1], env->lambda[2],
                                          wv->dyn_mu_x, wv->dyn_mu_y, wv->mu_z, wv->dyn_C_T,
                                          wv->dyn_Cs, wv->dyn_Cc, k_ge, env->Omega, wv->vt};
            for (int r = 0; r < HS_DYN_N; ++r) in[(size_t)r * L + (size_t)j] = row[r];
        }
        hs_dyn_inflow_lanes(kernel, n, p->Gamma >= 0 ? 1.0 : -1.0, in, out, ok);
        for (int j = 0; j < n; ++j) {
            hs_rotor_work_t *wv = who[j];
            wv->dlam_ok = ok[j];
            for (int i = 0; i < 3; ++i) wv->dlam[i] = out[(size_t)i * L + (size_t)j];
        }
    }
}

/* Unknowns of the coupled solve, in this order: the body accelerations
 * (udot, vdot, wdot, pdot, qdot, rdot), the rotor acceleration Omega_dot, then
 * (beta_ddot, zeta_ddot) of each blade. */
#define Z_OMEGA 6
#define Z_BLADE(k) (7 + 2 * (k))
_Static_assert(HS_NZ_MAX <= HS_DENSE_MAXN, "the coupled solve must fit hs_bordered_solve");

/* int a_rigid dm and int HP x a_rigid dm of a blade, a_rigid being the
 * acceleration of the element if it were frozen to the body at its place:
 * a_O + omega_dot x rho + omega x (omega x rho), rho = r_H + P0 + r P1. */
static void rigid_load(const hs_model_t *m, const double rH[3], const hs_blade_kin_t *kin,
                       const double aO[3], const double om[3], const double omd[3], double L[6])
{
    const double Mb = m->p.M_bl, C0 = m->d.C0, Ib = m->d.I_beta;
    const double rho0[3] = {rH[0] + kin->P0[0], rH[1] + kin->P0[1], rH[2] + kin->P0[2]};
    double A0[3], A1[3], t[3], u[3];
    hs_cross(omd, rho0, t);
    hs_cross(om, rho0, u);
    hs_cross(om, u, A0);
    for (int i = 0; i < 3; ++i) A0[i] += aO[i] + t[i];
    hs_cross(omd, kin->P1, t);
    hs_cross(om, kin->P1, u);
    hs_cross(om, u, A1);
    for (int i = 0; i < 3; ++i) A1[i] += t[i];
    double a[3], b[3], c[3];
    hs_cross(kin->P0, A0, a);
    hs_cross(kin->P0, A1, b);
    hs_cross(kin->P1, A0, c);
    hs_cross(kin->P1, A1, u);
    for (int i = 0; i < 3; ++i) {
        L[i] = Mb * A0[i] + C0 * A1[i];
        L[3 + i] = Mb * a[i] + C0 * (b[i] + c[i]) + Ib * u[i];
    }
}

/* Momentum, angular momentum about O and kinetic energy of the whole vehicle. */
static void vehicle_momentum(const hs_model_t *m, const double *x, const hs_rotor_env_t *env,
                             const double c_body[3], const double I_body[9],
                             const hs_blade_kin_t *kin, hs_loads_t *loads)
{
    /* in F_HB (body data c_body, I_body given there); momenta turned to body axes at the end */
    const hs_derived_t *d = &m->d;
    const double Mb = m->p.M_bl, C0 = d->C0, Ib = d->I_beta, mB = d->mass_body;
    const double *V = env->V_b, *om = env->omega, *rH = env->r_H;
    double wc[3], Iw[3], cV[3];
    hs_cross(om, c_body, wc);
    hs_mat3_vec(I_body, om, Iw);
    hs_cross(c_body, V, cV);
    double T = 0.5 * mB * dot3(V, V) + mB * dot3(V, wc) + 0.5 * dot3(om, Iw);
    for (int i = 0; i < 3; ++i) {
        loads->momentum_b[i] = mB * (V[i] + wc[i]);
        loads->angmom_b[i] = Iw[i] + mB * cV[i];
    }
    for (int k = 0; k < m->p.N_b; ++k) {
        const hs_blade_kin_t *b = &kin[k];
        const double rho0[3] = {rH[0] + b->P0[0], rH[1] + b->P0[1], rH[2] + b->P0[2]};
        double h0[3], h1[3], h2[3], h3[3];
        hs_cross(rho0, b->V0, h0);
        hs_cross(rho0, b->V1, h1);
        hs_cross(b->P1, b->V0, h2);
        hs_cross(b->P1, b->V1, h3);
        for (int i = 0; i < 3; ++i) {
            loads->momentum_b[i] += Mb * b->V0[i] + C0 * b->V1[i];
            loads->angmom_b[i] += Mb * h0[i] + C0 * (h1[i] + h2[i]) + Ib * h3[i];
        }
        T += 0.5 * (Mb * dot3(b->V0, b->V0) + 2.0 * C0 * dot3(b->V0, b->V1) + Ib * dot3(b->V1, b->V1));
        const double bs = b->beta - m->p.beta_P;
        loads->spring_energy += 0.5 * (m->p.K_S_beta * bs * bs + m->p.K_S_zeta * b->zeta * b->zeta);
    }
    /* the hub's relative spin */
    const double Om = x[HS_OMEGA], G = (double)m->p.Gamma;
    loads->angmom_b[2] += -G * m->p.I_hub * Om;
    loads->kinetic_energy = T + m->p.I_hub * (0.5 * Om * Om - G * om[2] * Om);
    double C[9], v[3];
    shaft_rotation(m, C);
    hs_mat3T_vec(C, loads->momentum_b, v);
    memcpy(loads->momentum_b, v, sizeof v);
    hs_mat3T_vec(C, loads->angmom_b, v);
    memcpy(loads->angmom_b, v, sizeof v);
    (void)x;
}

void hs_main_rotor_cbody(const hs_model_t *m, const double rH[3], hs_cbody_lanes_t *c)
{
    const hs_params_t *p = &m->p;
    const unsigned comp = m->opt.components;
    const int body_free = (comp & HS_COMP_RIGID_BODY) != 0;
    const int loads_on = (comp & HS_COMP_ROTOR_LOADS) != 0;
    c->nb = p->N_b;
    c->loads_on = loads_on;
    c->held = !body_free || !loads_on;
    c->mB = m->d.mass_body;
    c->mass = p->mass;
    c->I_hub = p->I_hub;
    c->G = (double)p->Gamma;
    c->M_bl = p->M_bl;
    c->C0 = m->d.C0;
    for (int i = 0; i < 3; ++i) {
        c->cB[i] = m->c_body_HB[i];
        c->rH[i] = rH[i];
    }
    for (int i = 0; i < 9; ++i) c->IB[i] = m->I_body_HB[i];
    c->rot_row = NULL;
}

void hs_main_rotor_apply(const hs_model_t *m, const hs_rotor_work_t *w, const double *z,
                         size_t zs, double *xdot)
{
    const int nb = m->p.N_b;
    const double a[6] = {z[0], z[zs], z[2 * zs], z[3 * zs], z[4 * zs], z[5 * zs]};
    double ab[6];   /* body accelerations back to body axes */
    from_hub_axes(m, a, ab);
    from_hub_axes(m, a + 3, ab + 3);
    for (int j = 0; j < 6; ++j) xdot[BODY_ACC[j]] = ab[j];
    xdot[HS_OMEGA] = z[Z_OMEGA * zs];
    if (m->opt.components & HS_COMP_ROTOR_DYNAMICS)
        for (int k = 0; k < nb; ++k) {
            const int o = HS_X_BLADE0 + HS_BL_NSTATE * k;
            xdot[o + HS_BL_BETA] = BR(w, 14, k);   /* beta_dot, zeta_dot */
            xdot[o + HS_BL_ZETA] = BR(w, 15, k);
            xdot[o + HS_BL_BETA_DOT] = z[(size_t)Z_BLADE(k) * zs];
            xdot[o + HS_BL_ZETA_DOT] = z[(size_t)(Z_BLADE(k) + 1) * zs];
        }
}

int hs_main_rotor_eval(const hs_model_t *m, const double *x, hs_rotor_work_t *w, int omega_free,
                       double Q_drive, const double F_other[3], const double M_other[3],
                       double *xdot, hs_loads_t *loads, hs_rotor_system_t *defer)
{
    const hs_params_t *p = &m->p;
    const hs_derived_t *d = &m->d;
    const unsigned comp = m->opt.components;
    const int nb = p->N_b;
    const int dyn = (comp & HS_COMP_ROTOR_DYNAMICS) != 0;
    const int aero_on = (comp & HS_COMP_ROTOR_AERO) != 0;
    const int loads_on = (comp & HS_COMP_ROTOR_LOADS) != 0;
    const int body_free = (comp & HS_COMP_RIGID_BODY) != 0;
    const int dyn_inflow = m->opt.inflow == HS_INFLOW_DYNAMIC;
    const hs_rotor_env_t *const env = &w->env;   /* read in place: no copy */
    const hs_blade_aero_t *aero = w->aero;
    const double *Qg = w->Qg;
    const double *Fa = w->Fa, *Ma_hub = w->Ma_hub;
    const double mu = w->mu, mu_z = w->mu_z, ORv = w->ORv;
    const double *rH = env->r_H;                          /* F_HB, as everything below */
    const double G = (double)p->Gamma;
    const double *V = env->V_b, *om = env->omega, *g = env->g_HB;
    /* body data in F_HB (shaft tilt; C_SB = identity without it), the
     * constant ones from hs_main_rotor_init */
    double C[9], Fo[3], Mo[3];
    const double *cB = m->c_body_HB, *IB = m->I_body_HB;
    shaft_rotation(m, C);
    to_hub_axes(m, F_other, Fo);
    to_hub_axes(m, M_other, Mo);

    int st = HS_OK;
    /* dynamic inflow forced by the instantaneous blade loads (Eq. 62): the
     * rates hs_main_rotor_dyn_inflow has computed, or the one-vehicle function
     * of its arguments */
    double k_ge = 1.0;
    if (aero_on && dyn_inflow && ORv > 0.0) {
        k_ge = w->k_ge;
        if (w->dlam_ok) {
            for (int i = 0; i < 3; ++i) xdot[HS_LAMBDA_0 + i] = w->dlam[i];
        } else {
            st = hs_inflow_dynamic_rates(env->lambda, w->dyn_mu_x, w->dyn_mu_y, mu_z, w->dyn_C_T,
                                         w->dyn_Cs, w->dyn_Cc, p->Gamma, k_ge, env->Omega, w->vt,
                                         xdot + HS_LAMBDA_0);
            if (st != HS_OK) return st;
        }
    }

    /* kinematic rates (Eqs. 1, 4) and, for a body that does not feel the rotor
     * (rotor loads off), the accelerations of the Table-1 rigid body */
    st = hs_rigid_body_derivative(p, d, x, &w->att, F_other, M_other, xdot);
    if (st != HS_OK) return st;

    /* The coupled linear system A z = b: Newton-Euler of the whole vehicle (body
     * without blades + blades at their actual positions) about O, the Lagrange
     * equations of each blade (Eqs. 25-35), and the Lagrange equation of the rotor
     * azimuth (its angular momentum about the shaft: sum_k int a . dP/dpsi dm =
     * Q_psi, dP/dpsi = -Gamma z_HB x P), all with the inertial acceleration a of
     * every element.  The matrix is the vehicle's mass matrix, symmetric up to the
     * rows replaced below by known accelerations. */
    const int n = 7 + 2 * nb;
    /* the caller's strided storage when it solves (the vector path: the
     * blades' and the bodies' shares are its lane kernels'), else A_own and z */
    double A_own[HS_NZ_MAX * HS_NZ_MAX], z[HS_NZ_MAX];
    hs_blade_inertia_t bis[HS_MAX_BLADES];   /* kept for the loads */
    if (defer == NULL) {
        /* the blades' shares first (they write every entry of A_own and z;
         * coupled_blades_lanes.inc, one vehicle; the
         * vector path makes them for its whole block), from the blades'
         * flap-lag terms, all of them in one call of the lanes (the generated
         * code: the kinematic pieces once for both the Lagrange terms and the
         * inertial load) on the vehicle's blade lanes (hs_main_rotor_begin) */
        hs_fl_lanes_t FL;
        hs_fl_lanes_bind(&FL, w->rows, HS_FL_LANES_ONE);
        FL.n = nb;
        hs_fl_lanes_eval(m->be_kernel, &FL);
        /* the blades' generalized loads: hs_main_rotor_end's */
        const hs_cb_lanes_t cl = {1, nb, dyn, G, {rH[0], rH[1], rH[2]}, FL.fl, FL.inertia, w->q,
                                  HS_FL_LANES_ONE, A_own, z, 1};
        hs_cb_lanes_eval(m->be_kernel, 1, &cl);
        if (loads != NULL)
            for (int k = 0; k < nb; ++k) {
                hs_flaplag_out_t fo;
                hs_fl_lanes_get(&FL, k, &fo, &bis[k]);
            }
    }
    /* the body's share (coupled_body_lanes.inc, after the blades'): its inputs,
     * this vehicle's column of the block's (defer: the caller evaluates all of
     * them together) or a column of its own */
    double in_own[HS_CBI_N];
    double *const bin = defer != NULL ? defer->in : in_own;
    const size_t si = defer != NULL ? defer->in_stride : 1;
#define BI(r) bin[(size_t)(r) * si]
    for (int i = 0; i < 3; ++i) {
        BI(HS_CBI_OM + i) = om[i];
        BI(HS_CBI_V + i) = V[i];
        BI(HS_CBI_G + i) = g[i];
        BI(HS_CBI_FO + i) = Fo[i];
        BI(HS_CBI_MO + i) = Mo[i];
        BI(HS_CBI_FA + i) = Fa[i];
        BI(HS_CBI_MAH + i) = Ma_hub[i];
    }
    BI(HS_CBI_TORQUE) = w->torque;
    BI(HS_CBI_QDRIVE) = Q_drive;
    BI(HS_CBI_OMEGA) = env->Omega;
    BI(HS_CBI_FREE) = omega_free ? 1.0 : 0.0;
    {   /* a held body, or a body that does not feel the rotor: its accelerations */
        double ab[6] = {0, 0, 0, 0, 0, 0};
        if (body_free && !loads_on) {   /* the Table-1 rigid body's, turned into F_HB */
            const double lin[3] = {xdot[HS_U], xdot[HS_V], xdot[HS_W]};
            const double ang[3] = {xdot[HS_P], xdot[HS_Q], xdot[HS_R]};
            hs_mat3_vec(C, lin, ab);
            hs_mat3_vec(C, ang, ab + 3);
        }
        for (int i = 0; i < 6; ++i) BI(HS_CBI_AB + i) = ab[i];
    }
#undef BI
    if (defer != NULL) {   /* the caller adds the body's shares, solves and calls hs_main_rotor_apply */
        defer->n = n;
        defer->n0 = 7;
        return HS_OK;
    }
    double rot_row[HS_NZ_MAX + 1];   /* the rotor row before it is replaced, for the loads */
    {
        hs_cbody_lanes_t cy;
        hs_main_rotor_cbody(m, rH, &cy);
        cy.na = 1;
        cy.in = in_own;
        cy.ldi = 1;
        cy.kin = w->rows + (size_t)(HS_BL_KIN + KIN_P0) * HS_FL_LANES_ONE;
        cy.ld = HS_FL_LANES_ONE;
        cy.kst = 1;
        cy.A = A_own;
        cy.z = z;
        cy.sA = 1;
        cy.rot_row = loads != NULL ? rot_row : NULL;
        hs_cbody_lanes_eval(m->be_kernel, 1, &cy);
    }
    st = hs_bordered_solve(7, nb, A_own, z);   /* the blades' rows: 2 x 2 blocks */
    if (st != HS_OK) return st;
    hs_main_rotor_apply(m, w, z, 1, xdot);

    if (loads != NULL) {
        memset(loads, 0, sizeof *loads);
        hs_blade_kin_t kin[HS_MAX_BLADES];
        for (int k = 0; k < nb; ++k) blade_kin(w, k, &kin[k]);
        /* blade inertial reaction of the motion relative to the body,
         * -int (P'' + 2 omega x P') dm = -int (a - a_rigid) dm, at the solution */
        double Fin[3] = {0, 0, 0}, Min_hub[3] = {0, 0, 0};
        double wV[3];
        hs_cross(om, V, wV);
        const double aO[3] = {z[0] + wV[0], z[1] + wV[1], z[2] + wV[2]};
        const double omd[3] = {z[3], z[4], z[5]};
        for (int k = 0; k < nb; ++k) {
            const hs_blade_inertia_t *bi = &bis[k];
            double L[6], Lr[6];
            rigid_load(m, rH, &kin[k], aO, om, omd, Lr);
            for (int i = 0; i < 6; ++i) {
                L[i] = bi->L0[i] + bi->Lacc[6][i] * z[Z_OMEGA] + bi->Lb[i] * z[Z_BLADE(k)]
                     + bi->Lz[i] * z[Z_BLADE(k) + 1];
                for (int j = 0; j < 6; ++j) L[i] += bi->Lacc[j][i] * z[j];
            }
            for (int i = 0; i < 3; ++i) {
                Fin[i] -= L[i] - Lr[i];
                Min_hub[i] -= L[3 + i] - Lr[3 + i];
            }
        }
        for (int i = 0; i < 3; ++i) {
            loads->F_MR_aero[i] = Fa[i];
            loads->M_MR_aero_hub[i] = Ma_hub[i];
            loads->F_MR_inertial[i] = Fin[i];
            loads->M_MR_inertial_hub[i] = Min_hub[i];
            loads->F_MR[i] = 0.0;
            loads->M_MR[i] = 0.0;
        }
        if (loads_on) {
            hub_to_cg(m, Fa, Ma_hub, loads->F_MR, loads->M_MR);
            hub_to_cg(m, Fin, Min_hub, loads->F_MR, loads->M_MR);
        }
        for (int i = 0; i < 3; ++i) {
            loads->F_total[i] = F_other[i] + loads->F_MR[i];
            loads->M_total[i] = M_other[i] + loads->M_MR[i];
        }
        vehicle_momentum(m, x, env, cB, IB, kin, loads);
        /* the drive torque: Q_drive when free, what the governor supplies otherwise */
        double q = -rot_row[n];   /* its right-hand side less Q_drive */
        for (int j = 0; j < n; ++j) q += rot_row[j] * z[j];
        loads->torque_shaft = q;
        for (int j = 0; j < 6; ++j) loads->accel_b[j] = xdot[BODY_ACC[j]];
        loads->thrust = -Fa[2];
        loads->torque = w->torque;
        loads->power = w->P_req;
        {
            const double ORr = env->Omega * p->R_rot;
            const double norm = p->rho * PI * p->R_rot * p->R_rot * ORr * ORr;
            loads->C_T = norm > 0.0 ? -Fa[2] / norm : 0.0;   /* of the loads at the solved inflow */
        }
        for (int i = 0; i < 3; ++i) loads->lambda[i] = env->lambda[i];
        loads->mu = mu;
        loads->mu_z = mu_z;
        loads->inflow_iterations = w->iters;
        loads->k_ground = k_ge;
        loads->n_b = nb;
        /* tip-path plane by least squares on beta_k and beta_dot_k / Omega */
        double N[9] = {0}, rhs[3] = {0};
        for (int k = 0; k < nb; ++k) {
            const double s = BR(w, 30, k), c = BR(w, 31, k);   /* sin, cos psi */
            const double rows[2][3] = {{1.0, c, s}, {0.0, -s, c}};
            const double obs[2] = {kin[k].beta, env->Omega > 0.0 ? kin[k].beta_dot / env->Omega : 0.0};
            for (int a = 0; a < 2; ++a)
                for (int i = 0; i < 3; ++i) {
                    rhs[i] += rows[a][i] * obs[a];
                    for (int j = 0; j < 3; ++j) N[3 * i + j] += rows[a][i] * rows[a][j];
                }
        }
        if (hs_dense_solve(3, N, rhs) == HS_OK) {
            loads->beta_0 = rhs[0];
            loads->beta_1c = rhs[1];
            loads->beta_1s = rhs[2];
        }
        for (int k = 0; k < nb; ++k) {
            hs_blade_loads_t *b = &loads->blade[k];
            b->psi = kin[k].psi;
            b->theta = kin[k].theta;
            for (int i = 0; i < 3; ++i) {
                b->F_aero[i] = aero[k].F[i];
                b->M_aero_hub[i] = aero[k].M_hub[i];
            }
            b->Q_beta_aero = aero[k].Q_beta;
            b->Q_zeta_aero = aero[k].Q_zeta;
            b->Q_beta_grav = Qg[k];
            b->Q_zeta_grav = Qg[HS_MAX_BLADES + k];
            b->beta_ddot = dyn ? z[Z_BLADE(k)] : 0.0;
            b->zeta_ddot = dyn ? z[Z_BLADE(k) + 1] : 0.0;
        }
    }
    return HS_OK;
}
