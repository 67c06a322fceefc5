/*
 * tail_rotor.c - Bailey-type tail rotor (paper Section 4, Eqs. 74-80).
 *
 * Sources: F. J. Bailey Jr., NACA Report 716 (1941), as used by the paper;
 * W. Johnson, NASA/TP-2005-213477 (2005) for the induced inflow (inflow.h);
 * the torque coefficient as restated in shared/reference/MODEL_NOTES.md.
 * Conventions, equations and the inflow solve are documented in
 * tail_rotor.h.
 *
 * Pure functions: no allocation, no mutable static or global state.
 */
#include "tail_rotor.h"
#include "inflow.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

#define HS_PI 3.14159265358979323846

static int finite3(const double v[3])
{
    return isfinite(v[0]) && isfinite(v[1]) && isfinite(v[2]);
}

static void zero_out(hs_tail_rotor_out_t *out)
{
    if (out != NULL) memset(out, 0, sizeof *out);
}

/* Constants of one residual evaluation (fixed during the inflow solve). */
typedef struct tr_ctx {
    double c;     /* (a sigma / 2) / D: blade-element factor incl. the Eq. 74 coupling */
    double t1;    /* Eq. 75a */
    double N;     /* theta' t2 + mu_z t1 */
    double mu_xy; /* in-plane advance ratio */
    double mu_z;  /* axial, positive against the thrust (see tail_rotor.h) */
} tr_ctx_t;

/* Induced inflow of thrust coefficient C: Johnson's empirical model (inflow.h),
 * whose "climb" velocity is the hub's motion along the thrust, -mu_z. */
static double tr_induced(const tr_ctx_t *k, double C)
{
    return hs_inflow_lambda_emp(k->mu_xy, -k->mu_z, C);
}

/* Residual of the thrust coefficient: C - C_BE(lambda_i(C)), increasing in C. */
/* r(C) = C - C_BE(lambda_i(C)); lambda_i(C) in *lam */
static double tr_res(const tr_ctx_t *k, double C, double *lam)
{
    *lam = tr_induced(k, C);
    return C - k->c * (k->N - *lam * k->t1);
}

int hs_tail_rotor_ex(const hs_params_t *p, double Omega_MR, const double V_air_b[3],
                     const double omega_b[3], double theta_TR, int max_iter, double tol,
                     hs_tail_rotor_out_t *out)
{
    if (p == NULL || V_air_b == NULL || omega_b == NULL || out == NULL || max_iter < 1
        || !(tol > 0.0)) {
        zero_out(out);
        return HS_EINVAL;
    }
    if (!isfinite(Omega_MR) || !finite3(V_air_b) || !finite3(omega_b) || !isfinite(theta_TR)) {
        zero_out(out);
        return HS_ENONFINITE;
    }
    if (Omega_MR < 0.0) {
        zero_out(out);
        return HS_EINVAL;
    }
    if (!(p->R_TR > 0.0) || !(p->c_TR > 0.0) || !(p->B_TR > 0.0) || !(p->cl_alpha_TR > 0.0)
        || !(p->Omega_nom > 0.0) || !isfinite(p->Omega_TR_nom) || p->N_b_TR < 1
        || (p->Gamma != 1 && p->Gamma != -1) || !isfinite(p->rho) || !isfinite(p->CD_TR)
        || !isfinite(p->x_TR) || !isfinite(p->y_TR) || !isfinite(p->z_TR)
        || !isfinite(p->theta_bias_TR) || !isfinite(p->dbeta0_dT_TR)
        || !isfinite(p->delta3_TR)) {
        zero_out(out);
        return HS_EPARAM;
    }
    zero_out(out);

    const double G = (double)p->Gamma;
    const double R = p->R_TR;
    const double B = p->B_TR;
    const double a = p->cl_alpha_TR;
    const double sigma = (double)p->N_b_TR * p->c_TR / (HS_PI * R);
    const double Om = Omega_MR * p->Omega_TR_nom / p->Omega_nom;     /* geared */
    const double theta_p = theta_TR + p->theta_bias_TR;             /* Eq. 74 before coupling */
    out->Omega_TR = Om;
    out->theta_eff = theta_p;

    const double tip = Om * R;
    if (!(fabs(tip) >= HS_TR_TIP_SPEED_MIN)) {
        out->converged = 1;       /* stopped rotor: no loads */
        return HS_OK;
    }

    /* Hub velocity relative to the air, V + omega x r_TR. */
    const double r[3] = {p->x_TR, p->y_TR, p->z_TR};
    const double Vh[3] = {
        V_air_b[0] + omega_b[1] * r[2] - omega_b[2] * r[1],
        V_air_b[1] + omega_b[2] * r[0] - omega_b[0] * r[2],
        V_air_b[2] + omega_b[0] * r[1] - omega_b[1] * r[0],
    };
    /* thrust axis t = (0, G cos c, -sin c) for the cant c; in-plane axes x_b and
     * (0, sin c, G cos c) (c = 0: t = G y_b, the paper's Eq. 78) */
    /* (no cant, no delta3: the exact values without the calls, as in the T-REX) */
    const double cc = p->cant_TR == 0.0 ? 1.0 : cos(p->cant_TR);
    const double sc = p->cant_TR == 0.0 ? 0.0 : sin(p->cant_TR);
    const double tax[3] = {0.0, G * cc, -sc};
    const double mu_x = Vh[0] / tip, mu_zz = (sc * Vh[1] + G * cc * Vh[2]) / tip;   /* in-plane */
    const double mu2 = mu_x * mu_x + mu_zz * mu_zz;
    const double mu_xy = sqrt(mu2);
    const double mu_z = -(tax[1] * Vh[1] + tax[2] * Vh[2]) / tip;   /* -(V_hub . t)/(Omega R) */
    out->mu_xy = mu_xy;
    out->mu_z = mu_z;

    /* Bailey coefficients, Eq. 75 (as printed in the paper). */
    const double t1 = 0.5 * B * B + 0.25 * mu2;
    const double t2 = B * B * B / 3.0 + 0.5 * B * mu2;

    /* Eq. 74 coupling: theta~ = theta' - k T, T = C_T A, k = dbeta0/dT tan(delta3).
     * C_T = (a sigma/2)(theta~ t2 - lambda t1) is linear in theta~, so
     * C_T = (a sigma/2)/D (theta' t2 - lambda t1), D = 1 + (a sigma/2) k A t2. */
    const double A = p->rho * HS_PI * Om * Om * R * R * R * R;    /* T = C_T A */
    const double k_cpl = p->delta3_TR == 0.0 ? 0.0
                                             : p->dbeta0_dT_TR * tan(p->delta3_TR);
    const double D = 1.0 + 0.5 * a * sigma * k_cpl * A * t2;
    if (!isfinite(D)) {   /* overflow from a diverging state (mu2 or Omega) */
        zero_out(out);
        return HS_ENONFINITE;
    }
    if (!(D > 0.0)) {
        /* the pitch-flap coupling (negative for delta3 * dbeta0/dT < 0) exceeds the
         * thrust slope at this speed: no thrust solves Eq. 74, outside the model */
        zero_out(out);
        return HS_EDOMAIN;
    }

    tr_ctx_t k;
    k.c = 0.5 * a * sigma / D;
    k.t1 = t1;
    k.N = theta_p * t2 + mu_z * t1;
    k.mu_xy = mu_xy;
    k.mu_z = mu_z;

    const double mu_tot = sqrt(mu2 + mu_z * mu_z);
    /* |r(C)| <= tol c t1 max(1, mu_tot): an error of at most tol in lambda_dw */
    const double tolC = tol * k.c * t1 * (mu_tot > 1.0 ? mu_tot : 1.0);

    /* ---- inflow solve: root of r(C) = C - C_BE(lambda_i(C)) (see tail_rotor.h) */
    double C = 0.0, lam = 0.0;
    int it = 0, conv = 0;
    if (k.N == 0.0) {
        conv = 1;                  /* r(0) = 0: no thrust, no induced flow */
    } else {
        const double cN = k.c * k.N;
        /* bracket r(lo) <= 0 <= r(hi) (r increasing): the end at 0 has r = -c N
         * exactly (lambda_i(0) = 0); the end at c N is evaluated only when a
         * regula-falsi step needs it (NAN until then) */
        double lo = 0.0, hi = cN, r_lo = -cN, r_hi = NAN;
        if (hi < lo) { lo = cN; hi = 0.0; r_lo = NAN; r_hi = -cN; }
        /* start: the exact hover root of 2 lam|lam| = c (N - lam t1), as C */
        {
            double cn = k.c * t1;
            double l0 = (-cn + sqrt(cn * cn + 8.0 * k.c * fabs(k.N))) / 4.0;
            C = (k.N > 0.0) ? 2.0 * l0 * l0 : -2.0 * l0 * l0;
            if (!(C > lo && C < hi)) C = 0.5 * (lo + hi);
        }
        double C_prev = NAN, r_prev = NAN, lam_e;
        int side = 0;                              /* Illinois: end kept twice in a row */
        for (it = 1; it <= max_iter; ++it) {
            double r = tr_res(&k, C, &lam);
            if (fabs(r) <= tolC) { conv = 1; break; }
            if (r < 0.0) {
                lo = C; r_lo = r;
                if (side == -1) r_hi *= 0.5;
                side = -1;
            } else {
                hi = C; r_hi = r;
                if (side == 1) r_lo *= 0.5;
                side = 1;
            }
            if (hi - lo <= 1e-3 * tolC) {
                C = 0.5 * (lo + hi);
                lam = tr_induced(&k, C);
                conv = 1;
                break;
            }
            if (it == max_iter) break;             /* keep the last evaluated iterate */
            /* secant on the last two iterates where it stays in the bracket, else
             * Illinois regula falsi on the bracket, and a bisection every 8th */
            double cand;
            if (isnan(r_prev))      /* first step: Newton with dlambda/dC ~ 0.75 lambda/C
                                     * (0.5 in hover, 1 in fast flow) */
                cand = C - r / (1.0 + k.c * t1 * 0.75 * lam / C);
            else
                cand = (r != r_prev) ? C - r * (C - C_prev) / (r - r_prev) : NAN;
            if (!(cand > lo && cand < hi) || it % 8 == 0) {
                if (isnan(r_lo)) r_lo = tr_res(&k, lo, &lam_e);
                if (isnan(r_hi)) r_hi = tr_res(&k, hi, &lam_e);
                cand = lo - r_lo * (hi - lo) / (r_hi - r_lo);
                if (!(cand > lo && cand < hi) || it % 8 == 0) cand = 0.5 * (lo + hi);
            }
            C_prev = C;
            r_prev = r;
            C = cand;
        }
    }

    /* ---- loads at lam */
    const double lamTR = lam - mu_z;                               /* Eq. 77 */
    const double CT = k.c * (k.N - lam * t1);                      /* blade element */
    const double T = CT * A;
    const double theta_eff = theta_p - k_cpl * T;                 /* Eq. 74 */
    const double CQi = lamTR * 0.5 * a * sigma
                       * (theta_eff * B * B * B / 3.0 - 0.5 * lamTR * B * B);
    const double CQ0 = sigma * p->CD_TR / 8.0 * (1.0 + 4.6 * mu2); /* Eq. 80 */
    const double Q = (CQi + CQ0) * A * R;

    out->F_b[0] = 0.0;
    out->F_b[1] = tax[1] * T;                                      /* Eq. 78: T along t */
    out->F_b[2] = tax[2] * T;
    /* r_TR x F_b + Q G t  (Eq. 80: (0, Q, 0) without cant) */
    out->M_b[0] = r[1] * out->F_b[2] - r[2] * out->F_b[1];
    out->M_b[1] = r[2] * out->F_b[0] - r[0] * out->F_b[2] + Q * cc;
    out->M_b[2] = r[0] * out->F_b[1] - r[1] * out->F_b[0] - G * sc * Q;
    out->thrust = T;
    out->torque = Q;
    out->power = Q * Om;
    out->lambda_dw = lam;
    out->lambda_TR = lamTR;
    out->theta_eff = theta_eff;
    out->iterations = it;
    out->converged = conv;

    if (!(isfinite(T) && isfinite(Q))) {
        zero_out(out);
        return HS_ENONFINITE;
    }
    return conv ? HS_OK : HS_ENOCONV;
}

int hs_tail_rotor(const hs_params_t *p, double Omega_MR, const double V_air_b[3],
                  const double omega_b[3], double theta_TR, hs_tail_rotor_out_t *out)
{
    return hs_tail_rotor_ex(p, Omega_MR, V_air_b, omega_b, theta_TR, HS_TR_MAX_ITER, HS_TR_TOL,
                            out);
}
