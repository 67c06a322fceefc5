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

#include <float.h>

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

/* What the pending inflow evaluation of the solve is for (hs_tr_solve_t.pending). */
enum { TR_DONE = 0, TR_ITER, TR_LO, TR_HI, TR_MID };

/* The next evaluation: lambda_i at C, for `what`. */
static void tr_request(hs_tr_solve_t *s, int what, double C)
{
    s->pending = what;
    s->C_req = C;
}

/* The iterate after s->C: cand, for the next iteration. */
static void tr_next(hs_tr_solve_t *s, double cand)
{
    s->C_prev = s->C;
    s->r_prev = s->r;
    s->C = cand;
    ++s->it;
    tr_request(s, TR_ITER, cand);
}

/* Illinois regula falsi on the bracket, and a bisection every 8th iteration. */
static void tr_falsi(hs_tr_solve_t *s)
{
    double cand = s->lo - s->r_lo * (s->hi - s->lo) / (s->r_hi - s->r_lo);
    if (!(cand > s->lo && cand < s->hi) || s->it % 8 == 0) cand = 0.5 * (s->lo + s->hi);
    tr_next(s, cand);
}

void hs_tail_rotor_advance(hs_tr_solve_t *s, double lam)
{
    /* residual of the thrust coefficient at C_req: C - C_BE(lambda_i(C)), increasing in C */
    const double r = s->C_req - s->c * (s->N - lam * s->t1);
    switch (s->pending) {
    case TR_MID:          /* the bracket has collapsed: its midpoint, with its inflow */
        s->lam = lam;
        s->conv = 1;
        s->pending = TR_DONE;
        return;
    case TR_LO:           /* the bracket ends, for a regula-falsi step */
        s->r_lo = r;
        if (isnan(s->r_hi)) tr_request(s, TR_HI, s->hi);
        else tr_falsi(s);
        return;
    case TR_HI:
        s->r_hi = r;
        tr_falsi(s);
        return;
    case TR_ITER:
        break;
    default:
        return;
    }
    /* iteration s->it at the iterate C */
    const double C = s->C;
    s->lam = lam;
    if (fabs(r) <= s->tolC) {
        s->conv = 1;
        s->pending = TR_DONE;
        return;
    }
    if (r < 0.0) {
        s->lo = C; s->r_lo = r;
        if (s->side == -1) s->r_hi *= 0.5;
        s->side = -1;
    } else {
        s->hi = C; s->r_hi = r;
        if (s->side == 1) s->r_lo *= 0.5;
        s->side = 1;
    }
    if (s->hi - s->lo <= 1e-3 * s->tolC) {
        s->C = 0.5 * (s->lo + s->hi);
        tr_request(s, TR_MID, s->C);
        return;
    }
    if (s->it == s->max_iter) {      /* keep the last evaluated iterate */
        s->pending = TR_DONE;
        return;
    }
    /* secant on the last two iterates where it stays in the bracket, else
     * Illinois regula falsi on the bracket, and a bisection every 8th */
    double cand;
    if (isnan(s->r_prev)) {
        /* first step: Newton with momentum theory's slope at lam, from
         * 2 lam V = C, V = |(mu, lam + mu_climb)| (mu_climb = -mu_z):
         * dlam/dC = 1 / (2 V + 2 lam (lam + mu_climb) / V) (lam / 2C in hover) */
        const double u = lam - s->mu_z, V = hypot(s->mu_xy, u);
        const double den = 2.0 * V + 2.0 * lam * u / V;
        const double dlam = V > 0.0 && den > 0.0 ? 1.0 / den : 0.75 * lam / C;
        cand = C - r / (1.0 + s->c * s->t1 * dlam);
    } else
        cand = (r != s->r_prev) ? C - r * (C - s->C_prev) / (r - s->r_prev) : NAN;
    s->r = r;
    if (!(cand > s->lo && cand < s->hi) || s->it % 8 == 0) {
        if (isnan(s->r_lo)) tr_request(s, TR_LO, s->lo);
        else if (isnan(s->r_hi)) tr_request(s, TR_HI, s->hi);
        else tr_falsi(s);
        return;
    }
    tr_next(s, cand);
}

int hs_tail_rotor_params_check(const hs_params_t *p)
{
    if (p == NULL) return HS_EINVAL;
    if (!(p->R_TR > 0.0) || !(p->c_TR > 0.0) || !(p->B_TR > 0.0) || !(p->cl_alpha_TR > 0.0)
        || !(p->Omega_nom > 0.0) || !isfinite(p->Omega_TR_nom) || p->N_b_TR < 1
        || (p->Gamma != 1 && p->Gamma != -1) || !isfinite(p->rho) || !isfinite(p->CD_TR)
        || !isfinite(p->x_TR) || !isfinite(p->y_TR) || !isfinite(p->z_TR)
        || !isfinite(p->theta_bias_TR) || !isfinite(p->dbeta0_dT_TR)
        || !isfinite(p->delta3_TR))
        return HS_EPARAM;
    return HS_OK;
}

int hs_tail_rotor_begin(const hs_params_t *p, int p_checked, double Omega_MR,
                        const double V_air_b[3], const double omega_b[3], double theta_TR,
                        int max_iter, double tol, hs_tr_solve_t *s, hs_tail_rotor_out_t *out)
{
    s->pending = TR_DONE;
    s->wants_start = 0;
    s->final = 1;   /* until the solve is set up: out is the result */
    if (p == NULL || V_air_b == NULL || omega_b == NULL || out == NULL || max_iter < 1
        || !(tol > 0.0)) {
        zero_out(out);
        return s->status = HS_EINVAL;
    }
    if (!isfinite(Omega_MR) || !finite3(V_air_b) || !finite3(omega_b) || !isfinite(theta_TR)) {
        zero_out(out);
        return s->status = HS_ENONFINITE;
    }
    if (Omega_MR < 0.0) {
        zero_out(out);
        return s->status = HS_EINVAL;
    }
    if (!p_checked) {
        const int pst = hs_tail_rotor_params_check(p);
        if (pst != HS_OK) {
            zero_out(out);
            return s->status = pst;
        }
    }
    /* out: Omega_TR, theta_eff, mu_xy and mu_z here, the rest by
     * hs_tail_rotor_end (or zeroed where the result is final) */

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
        zero_out(out);
        out->Omega_TR = Om;
        out->theta_eff = theta_p;
        out->converged = 1;       /* stopped rotor: no loads */
        return s->status = HS_OK;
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
        return s->status = HS_ENONFINITE;
    }
    if (!(D > 0.0)) {
        /* the pitch-flap coupling (negative for delta3 * dbeta0/dT < 0) exceeds the
         * thrust slope at this speed: no thrust solves Eq. 74, outside the model */
        zero_out(out);
        return s->status = HS_EDOMAIN;
    }

    s->c = 0.5 * a * sigma / D;
    s->t1 = t1;
    s->N = theta_p * t2 + mu_z * t1;
    s->mu_xy = mu_xy;
    s->mu_z = mu_z;
    s->a = a;
    s->sigma = sigma;
    s->B = B;
    s->R = R;
    s->A = A;
    s->k_cpl = k_cpl;
    s->theta_p = theta_p;
    s->mu2 = mu2;
    s->cc = cc;
    s->sc = sc;
    s->G = G;
    s->Om = Om;
    s->max_iter = max_iter;
    s->final = 0;

    const double mu_tot = sqrt(mu2 + mu_z * mu_z);
    /* |r(C)| <= tol c t1 max(1, mu_tot): an error of at most tol in lambda_dw */
    s->tolC = tol * s->c * t1 * (mu_tot > 1.0 ? mu_tot : 1.0);

    /* ---- inflow solve: root of r(C) = C - C_BE(lambda_i(C)) (see tail_rotor.h),
     * one lambda_i evaluation per hs_tail_rotor_advance */
    s->C = 0.0;
    s->lam = 0.0;
    s->it = 0;
    s->conv = 0;
    s->side = 0;                                  /* Illinois: end kept twice in a row */
    s->C_prev = s->r_prev = s->r = NAN;
    if (s->N == 0.0) {
        s->conv = 1;               /* r(0) = 0: no thrust, no induced flow */
        return s->status = HS_OK;
    }
    const double cN = s->c * s->N;
    /* bracket r(lo) <= 0 <= r(hi) (r increasing): the end at 0 has r = -c N
     * exactly (lambda_i(0) = 0); the end at c N is evaluated only when a
     * regula-falsi step needs it (NAN until then) */
    s->lo = 0.0; s->hi = cN; s->r_lo = -cN; s->r_hi = NAN;
    if (s->hi < s->lo) { s->lo = cN; s->hi = 0.0; s->r_lo = NAN; s->r_hi = -cN; }
    /* the start: hs_tail_rotor_starts, for many tail rotors at once (the caller) */
    s->wants_start = 1;
    return s->status = HS_OK;
}

/* The starts C0[l] of n <= HS_TR_START_LANES solves from their c, t1, N,
 * mu2, mu_z: branch-free loops over the lanes (flags as doubles, values chosen
 * with selects) that the compiler vectorises, their divisions and square roots
 * overlapping; each lane does the operations of a one-lane loop and stops
 * where that loop would, so every n gives the same bits. */
static void tr_start_lanes(int n, const double *restrict c, const double *restrict t1,
                           const double *restrict N, const double *restrict mu2,
                           const double *restrict mu_z, double *restrict C0)
{
    _Alignas(64) double lam[HS_TR_START_LANES], act[HS_TR_START_LANES], ok[HS_TR_START_LANES];
    /* the exact hover root of 2 lam |lam| = c (N - lam t1), as C */
    for (int l = 0; l < n; ++l) {
        const double cn = c[l] * t1[l];
        const double l0 = (-cn + sqrt(cn * cn + 8.0 * c[l] * fabs(N[l]))) / 4.0;
        C0[l] = N[l] > 0.0 ? 2.0 * l0 * l0 : -2.0 * l0 * l0;
        lam[l] = N[l] > 0.0 ? l0 : -l0;
        act[l] = 1.0;
        ok[l] = 1.0;
    }
    /* then momentum theory at the rotor's own flow, 2 lam V = c (N - lam t1),
     * V = |(mu, lam + mu_climb)| (mu_climb = -mu_z), by Newton steps from the
     * hover root: Johnson's inflow is momentum theory outside the vortex-ring
     * state, where this start leaves little to do; kept only while the slope
     * stays positive (a fold in descent: the hover start) */
    for (int i = 0; i < 5; ++i) {
        double any = 0.0;
        for (int l = 0; l < n; ++l) {
            const double lv = lam[l], u = lv - mu_z[l], V = sqrt(mu2[l] + u * u);
            const double g = 2.0 * lv * V - c[l] * (N[l] - lv * t1[l]);
            const double Vs = V > 0.0 ? V : 1.0, dv = 2.0 * lv * u / Vs;
            const double dg = 2.0 * V + (V > 0.0 ? dv : 0.0) + c[l] * t1[l];
            const int okn = dg > 0.0 && fabs(g) <= DBL_MAX;
            const double step = g / (okn ? dg : 1.0), lnew = lv - step;
            /* quadratic convergence: a step below 1e-6 leaves an error of order
             * its square, 1e-12 of lambda, far below the solve's tolerance */
            const int conv = fabs(step) <= 1e-6 * fabs(lnew);
            const int a = act[l] != 0.0;
            ok[l] = (a && !okn) ? 0.0 : ok[l];
            lam[l] = (a && okn) ? lnew : lv;
            act[l] = (a && okn && !conv) ? 1.0 : 0.0;
            any = act[l] != 0.0 ? 1.0 : any;
        }
        if (any == 0.0) break;
    }
    for (int l = 0; l < n; ++l) {
        const double Cm = c[l] * (N[l] - lam[l] * t1[l]);
        C0[l] = (ok[l] != 0.0 && fabs(lam[l]) <= DBL_MAX) ? Cm : C0[l];
    }
}

void hs_tail_rotor_starts(int n, hs_tr_solve_t *const *s)
{
    for (int i0 = 0; i0 < n;) {
        double c[HS_TR_START_LANES], t1[HS_TR_START_LANES], N[HS_TR_START_LANES];
        double mu2[HS_TR_START_LANES], mu_z[HS_TR_START_LANES], C0[HS_TR_START_LANES];
        hs_tr_solve_t *who[HS_TR_START_LANES];
        int nq = 0;
        for (; i0 < n && nq < HS_TR_START_LANES; ++i0) {
            hs_tr_solve_t *si = s[i0];
            if (!si->wants_start) continue;
            c[nq] = si->c;
            t1[nq] = si->t1;
            N[nq] = si->N;
            mu2[nq] = si->mu2;
            mu_z[nq] = si->mu_z;
            who[nq++] = si;
        }
        if (nq > 0) tr_start_lanes(nq, c, t1, N, mu2, mu_z, C0);
        for (int j = 0; j < nq; ++j) {
            hs_tr_solve_t *sj = who[j];
            sj->wants_start = 0;
            sj->C = C0[j];
            if (!(sj->C > sj->lo && sj->C < sj->hi)) sj->C = 0.5 * (sj->lo + sj->hi);
            sj->it = 1;
            tr_request(sj, TR_ITER, sj->C);
        }
    }
}

int hs_tail_rotor_end(const hs_params_t *p, const hs_tr_solve_t *s, hs_tail_rotor_out_t *out)
{
    if (s->final) return s->status;   /* out was filled by hs_tail_rotor_begin */
    if (s->wants_start) {             /* never started: hs_tail_rotor_start not called */
        zero_out(out);
        return HS_EINVAL;
    }
    const double a = s->a, sigma = s->sigma, B = s->B, A = s->A, R = s->R, G = s->G;
    const double lam = s->lam;
    const double r[3] = {p->x_TR, p->y_TR, p->z_TR};
    const double tax[3] = {0.0, G * s->cc, -s->sc};

    /* ---- loads at lam */
    const double lamTR = lam - s->mu_z;                            /* Eq. 77 */
    const double CT = s->c * (s->N - lam * s->t1);                 /* blade element */
    const double T = CT * A;
    const double theta_eff = s->theta_p - s->k_cpl * T;            /* Eq. 74 */
    const double CQi = lamTR * 0.5 * a * sigma
                       * (theta_eff * B * B * B / 3.0 - 0.5 * lamTR * B * B);
    const double CQ0 = sigma * p->CD_TR / 8.0 * (1.0 + 4.6 * s->mu2); /* Eq. 80 */
    const double Q = (CQi + CQ0) * A * R;

    out->F_b[0] = 0.0;
    out->F_b[1] = tax[1] * T;                                      /* Eq. 78: T along t */
    out->F_b[2] = tax[2] * T;
    /* r_TR x F_b + Q G t  (Eq. 80: (0, Q, 0) without cant) */
    out->M_b[0] = r[1] * out->F_b[2] - r[2] * out->F_b[1];
    out->M_b[1] = r[2] * out->F_b[0] - r[0] * out->F_b[2] + Q * s->cc;
    out->M_b[2] = r[0] * out->F_b[1] - r[1] * out->F_b[0] - G * s->sc * Q;
    out->thrust = T;
    out->torque = Q;
    out->power = Q * s->Om;
    out->lambda_dw = lam;
    out->lambda_TR = lamTR;
    out->theta_eff = theta_eff;
    out->iterations = s->it;
    out->converged = s->conv;

    if (!(isfinite(T) && isfinite(Q))) {
        zero_out(out);
        return HS_ENONFINITE;
    }
    return s->conv ? HS_OK : HS_ENOCONV;
}

int hs_tail_rotor_ex(const hs_params_t *p, double Omega_MR, const double V_air_b[3],
                     const double omega_b[3], double theta_TR, int max_iter, double tol,
                     hs_tail_rotor_out_t *out)
{
    hs_tr_solve_t s;
    const int st = hs_tail_rotor_begin(p, 0, Omega_MR, V_air_b, omega_b, theta_TR, max_iter,
                                       tol, &s, out);
    if (s.final) return st;
    hs_tr_solve_t *sp = &s;
    hs_tail_rotor_starts(1, &sp);
    /* induced inflow of thrust coefficient C: Johnson's empirical model (inflow.h),
     * whose "climb" velocity is the hub's motion along the thrust, -mu_z */
    while (s.pending != TR_DONE)
        hs_tail_rotor_advance(&s, hs_inflow_lambda_emp(s.mu_xy, -s.mu_z, s.C_req));
    return hs_tail_rotor_end(p, &s, out);
}

int hs_tail_rotor(const hs_params_t *p, double Omega_MR, const double V_air_b[3],
                  const double omega_b[3], double theta_TR, hs_tail_rotor_out_t *out)
{
    return hs_tail_rotor_ex(p, Omega_MR, V_air_b, omega_b, theta_TR, HS_TR_MAX_ITER, HS_TR_TOL,
                            out);
}
