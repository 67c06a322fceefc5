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

static void zero_out(hs_tail_rotor_out_t *out)
{
    if (out != NULL) memset(out, 0, sizeof *out);
}

/* What the pending inflow evaluation of a lane is for (hs_tr_lanes_t.pending). */
enum { TR_DONE = 0, TR_ITER, TR_LO, TR_HI, TR_MID };

/* The next evaluation of lane l: lambda_i at C, for `what`. */
static void tr_request(hs_tr_lanes_t *T, int l, int what, double C)
{
    T->pending[l] = what;
    T->C_req[l] = C;
}

/* The iterate after T->C[l]: cand, for the next iteration. */
static void tr_next(hs_tr_lanes_t *T, int l, double cand)
{
    T->C_prev[l] = T->C[l];
    T->r_prev[l] = T->r[l];
    T->C[l] = cand;
    ++T->it[l];
    tr_request(T, l, TR_ITER, cand);
}

/* Illinois regula falsi on the bracket, and a bisection every 8th iteration. */
static void tr_falsi(hs_tr_lanes_t *T, int l)
{
    const double lo = T->lo[l], hi = T->hi[l];
    double cand = lo - T->r_lo[l] * (hi - lo) / (T->r_hi[l] - T->r_lo[l]);
    if (!(cand > lo && cand < hi) || T->it[l] % 8 == 0) cand = 0.5 * (lo + hi);
    tr_next(T, l, cand);
}

void hs_tail_rotor_lanes_advance(hs_tr_lanes_t *T, int l, double lam)
{
    /* residual of the thrust coefficient at C_req: C - C_BE(lambda_i(C)), increasing in C */
    const double r = T->C_req[l] - T->c[l] * (T->N[l] - lam * T->t1[l]);
    switch (T->pending[l]) {
    case TR_MID:          /* the bracket has collapsed: its midpoint, with its inflow */
        T->lam[l] = lam;
        T->conv[l] = 1;
        T->pending[l] = TR_DONE;
        return;
    case TR_LO:           /* the bracket ends, for a regula-falsi step */
        T->r_lo[l] = r;
        if (isnan(T->r_hi[l])) tr_request(T, l, TR_HI, T->hi[l]);
        else tr_falsi(T, l);
        return;
    case TR_HI:
        T->r_hi[l] = r;
        tr_falsi(T, l);
        return;
    case TR_ITER:
        break;
    default:
        return;
    }
    /* iteration it at the iterate C */
    const double C = T->C[l];
    T->lam[l] = lam;
    if (fabs(r) <= T->tolC[l]) {
        T->conv[l] = 1;
        T->pending[l] = TR_DONE;
        return;
    }
    if (r < 0.0) {
        T->lo[l] = C; T->r_lo[l] = r;
        if (T->side[l] == -1) T->r_hi[l] *= 0.5;
        T->side[l] = -1;
    } else {
        T->hi[l] = C; T->r_hi[l] = r;
        if (T->side[l] == 1) T->r_lo[l] *= 0.5;
        T->side[l] = 1;
    }
    if (T->hi[l] - T->lo[l] <= 1e-3 * T->tolC[l]) {
        T->C[l] = 0.5 * (T->lo[l] + T->hi[l]);
        tr_request(T, l, TR_MID, T->C[l]);
        return;
    }
    if (T->it[l] == T->max_iter) {      /* keep the last evaluated iterate */
        T->pending[l] = TR_DONE;
        return;
    }
    /* secant on the last two iterates where it stays in the bracket, else
     * Illinois regula falsi on the bracket, and a bisection every 8th */
    double cand;
    if (isnan(T->r_prev[l])) {
        /* first step: Newton with momentum theory's slope at lam, from
         * 2 lam V = C, V = |(mu, lam + mu_climb)| (mu_climb = -mu_z):
         * dlam/dC = 1 / (2 V + 2 lam (lam + mu_climb) / V) (lam / 2C in hover) */
        const double u = lam - T->mu_z[l], V = hypot(T->mu_xy[l], u);
        const double den = 2.0 * V + 2.0 * lam * u / V;
        const double dlam = V > 0.0 && den > 0.0 ? 1.0 / den : 0.75 * lam / C;
        cand = C - r / (1.0 + T->c[l] * T->t1[l] * dlam);
    } else
        cand = (r != T->r_prev[l]) ? C - r * (C - T->C_prev[l]) / (r - T->r_prev[l]) : NAN;
    T->r[l] = r;
    if (!(cand > T->lo[l] && cand < T->hi[l]) || T->it[l] % 8 == 0) {
        if (isnan(T->r_lo[l])) tr_request(T, l, TR_LO, T->lo[l]);
        else if (isnan(T->r_hi[l])) tr_request(T, l, TR_HI, T->hi[l]);
        else tr_falsi(T, l);
        return;
    }
    tr_next(T, l, cand);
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

/* lane l ends before its solve with status st, out[l] zeroed (final) */
static void tr_final(hs_tr_lanes_t *T, int l, int st, hs_tail_rotor_out_t *out)
{
    zero_out(out + l);
    T->final[l] = 1;
    T->status[l] = st;
}

void hs_tail_rotor_lanes_begin(const hs_params_t *p, int p_checked, int n, const double *Omega_MR,
                               const double *V_air_b, const double *omega_b, size_t ld,
                               const double *theta_TR, int max_iter, double tol,
                               hs_tr_lanes_t *T, hs_tail_rotor_out_t *out)
{
    T->n = n;
    T->max_iter = max_iter;
    for (int l = 0; l < n; ++l) {
        T->pending[l] = TR_DONE;
        T->wants_start[l] = 0;
        T->final[l] = 1;   /* until the solve is set up: out is the result */
    }
    const int args_ok = p != NULL && max_iter >= 1 && tol > 0.0;
    const int pst = !args_ok ? HS_EINVAL : p_checked ? HS_OK : hs_tail_rotor_params_check(p);
    /* the inputs' checks, lane by lane, in hs_tail_rotor's order */
    int any = 0;
    for (int l = 0; l < n; ++l) {
        const double *V = V_air_b + l, *w = omega_b + l;
        int st = HS_OK;
        if (!args_ok) st = HS_EINVAL;
        else if (!isfinite(Omega_MR[l]) || !isfinite(V[0]) || !isfinite(V[ld]) || !isfinite(V[2 * ld])
                 || !isfinite(w[0]) || !isfinite(w[ld]) || !isfinite(w[2 * ld]) || !isfinite(theta_TR[l]))
            st = HS_ENONFINITE;
        else if (Omega_MR[l] < 0.0) st = HS_EINVAL;
        else st = pst;
        if (st != HS_OK) tr_final(T, l, st, out);
        else {
            T->final[l] = 0;   /* for now: the arithmetic's checks below */
            any = 1;
        }
    }
    if (!any) return;

    /* the parameters' constants */
    const double G = (double)p->Gamma;
    const double R = p->R_TR;
    const double B = p->B_TR;
    const double a = p->cl_alpha_TR;
    const double sigma = (double)p->N_b_TR * p->c_TR / (HS_PI * R);
    /* thrust axis t = (0, G cos c, -sin c) for the cant c; in-plane axes x_b and
     * (0, sin c, G cos c) (c = 0: t = G y_b, the paper's Eq. 78) */
    /* (no cant, no delta3: the exact values without the calls, as in the T-REX) */
    const double cc = p->cant_TR == 0.0 ? 1.0 : cos(p->cant_TR);
    const double sc = p->cant_TR == 0.0 ? 0.0 : sin(p->cant_TR);
    const double tax1 = G * cc, tax2 = -sc;
    /* Eq. 74 coupling: theta~ = theta' - k T, T = C_T A, k = dbeta0/dT tan(delta3).
     * C_T = (a sigma/2)(theta~ t2 - lambda t1) is linear in theta~, so
     * C_T = (a sigma/2)/D (theta' t2 - lambda t1), D = 1 + (a sigma/2) k A t2. */
    const double k_cpl = p->delta3_TR == 0.0 ? 0.0 : p->dbeta0_dT_TR * tan(p->delta3_TR);
    const double rx = p->x_TR, ry = p->y_TR, rz = p->z_TR;
    const double Om_ratio_num = p->Omega_TR_nom, Om_ratio_den = p->Omega_nom;
    const double bias = p->theta_bias_TR, rho = p->rho;
    T->G = G; T->R = R; T->B = B; T->a = a; T->sigma = sigma; T->cc = cc; T->sc = sc;
    T->k_cpl = k_cpl; T->CD = p->CD_TR;
    T->r3[0] = rx; T->r3[1] = ry; T->r3[2] = rz;

    /* every lane's arithmetic, branch-free (lanes that stop get values
     * computed from finite inputs, unused) */
    double tip_[HS_TR_LANES], D_[HS_TR_LANES];
    for (int l = 0; l < n; ++l) {
        const double *V = V_air_b + l, *w = omega_b + l;
        const double Om = Omega_MR[l] * Om_ratio_num / Om_ratio_den;   /* geared */
        const double theta_p = theta_TR[l] + bias;                      /* Eq. 74 before coupling */
        const double tip = Om * R;
        /* Hub velocity relative to the air, V + omega x r_TR. */
        const double Vh0 = V[0] + w[ld] * rz - w[2 * ld] * ry;
        const double Vh1 = V[ld] + w[2 * ld] * rx - w[0] * rz;
        const double Vh2 = V[2 * ld] + w[0] * ry - w[ld] * rx;
        const double mu_x = Vh0 / tip, mu_zz = (sc * Vh1 + G * cc * Vh2) / tip;   /* in-plane */
        const double mu2 = mu_x * mu_x + mu_zz * mu_zz;
        const double mu_xy = sqrt(mu2);
        const double mu_z = -(tax1 * Vh1 + tax2 * Vh2) / tip;   /* -(V_hub . t)/(Omega R) */
        /* Bailey coefficients, Eq. 75 (as printed in the paper). */
        const double t1 = 0.5 * B * B + 0.25 * mu2;
        const double t2 = B * B * B / 3.0 + 0.5 * B * mu2;
        const double A = rho * HS_PI * Om * Om * R * R * R * R;    /* T = C_T A */
        const double D = 1.0 + 0.5 * a * sigma * k_cpl * A * t2;
        const double c = 0.5 * a * sigma / D;
        const double N = theta_p * t2 + mu_z * t1;
        const double mu_tot = sqrt(mu2 + mu_z * mu_z);
        /* |r(C)| <= tol c t1 max(1, mu_tot): an error of at most tol in lambda_dw */
        const double tolC = tol * c * t1 * (mu_tot > 1.0 ? mu_tot : 1.0);
        T->Om[l] = Om;
        T->theta_p[l] = theta_p;
        T->mu_xy[l] = mu_xy;
        T->mu_z[l] = mu_z;
        T->mu2[l] = mu2;
        T->t1[l] = t1;
        T->A[l] = A;
        T->c[l] = c;
        T->N[l] = N;
        T->tolC[l] = tolC;
        tip_[l] = tip;
        D_[l] = D;
        /* ---- inflow solve: root of r(C) = C - C_BE(lambda_i(C)) (see tail_rotor.h),
         * one lambda_i evaluation per hs_tail_rotor_lanes_advance; the bracket
         * r(lo) <= 0 <= r(hi) (r increasing): the end at 0 has r = -c N
         * exactly (lambda_i(0) = 0); the end at c N is evaluated only when a
         * regula-falsi step needs it (NAN until then) */
        const double cN = c * N;
        const int rev = cN < 0.0;
        T->lo[l] = rev ? cN : 0.0;
        T->hi[l] = rev ? 0.0 : cN;
        T->r_lo[l] = rev ? NAN : -cN;
        T->r_hi[l] = rev ? -cN : NAN;
        T->C[l] = 0.0;
        T->lam[l] = 0.0;
        T->it[l] = 0;
        T->conv[l] = 0;
        T->side[l] = 0;                                  /* Illinois: end kept twice in a row */
        T->C_prev[l] = T->r_prev[l] = T->r[l] = NAN;
    }
    /* out: Omega_TR, theta_eff, mu_xy and mu_z here, the rest by
     * hs_tail_rotor_lanes_end (or zeroed where the result is final) */
    for (int l = 0; l < n; ++l) {
        if (T->final[l]) continue;
        hs_tail_rotor_out_t *o = out + l;
        if (!(fabs(tip_[l]) >= HS_TR_TIP_SPEED_MIN)) {
            tr_final(T, l, HS_OK, out);
            o->Omega_TR = T->Om[l];
            o->theta_eff = T->theta_p[l];
            o->converged = 1;       /* stopped rotor: no loads */
            continue;
        }
        if (!isfinite(D_[l])) {   /* overflow from a diverging state (mu2 or Omega) */
            tr_final(T, l, HS_ENONFINITE, out);
            continue;
        }
        if (!(D_[l] > 0.0)) {
            /* the pitch-flap coupling (negative for delta3 * dbeta0/dT < 0) exceeds the
             * thrust slope at this speed: no thrust solves Eq. 74, outside the model */
            tr_final(T, l, HS_EDOMAIN, out);
            continue;
        }
        o->Omega_TR = T->Om[l];
        o->theta_eff = T->theta_p[l];
        o->mu_xy = T->mu_xy[l];
        o->mu_z = T->mu_z[l];
        T->status[l] = HS_OK;
        if (T->N[l] == 0.0) T->conv[l] = 1;   /* r(0) = 0: no thrust, no induced flow */
        else T->wants_start[l] = 1;           /* the start: hs_tail_rotor_lanes_starts */
    }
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

void hs_tail_rotor_lanes_starts(hs_tr_lanes_t *T)
{
    for (int i0 = 0; i0 < T->n; i0 += HS_TR_START_LANES) {
        const int nq = T->n - i0 < HS_TR_START_LANES ? T->n - i0 : HS_TR_START_LANES;
        /* the lanes that want no start: a solve that stops at once (N = 0) */
        double c[HS_TR_START_LANES], t1[HS_TR_START_LANES], N[HS_TR_START_LANES];
        double mu2[HS_TR_START_LANES], mu_z[HS_TR_START_LANES], C0[HS_TR_START_LANES];
        for (int j = 0; j < nq; ++j) {
            const int l = i0 + j, w = T->wants_start[l] != 0;
            c[j] = w ? T->c[l] : 1.0;
            t1[j] = w ? T->t1[l] : 1.0;
            N[j] = w ? T->N[l] : 0.0;
            mu2[j] = w ? T->mu2[l] : 0.0;
            mu_z[j] = w ? T->mu_z[l] : 0.0;
        }
        tr_start_lanes(nq, c, t1, N, mu2, mu_z, C0);
        for (int j = 0; j < nq; ++j) {
            const int l = i0 + j;
            if (!T->wants_start[l]) continue;
            T->wants_start[l] = 0;
            double C = C0[j];
            if (!(C > T->lo[l] && C < T->hi[l])) C = 0.5 * (T->lo[l] + T->hi[l]);
            T->C[l] = C;
            T->it[l] = 1;
            tr_request(T, l, TR_ITER, C);
        }
    }
}

void hs_tail_rotor_lanes_end(hs_tr_lanes_t *T, hs_tail_rotor_out_t *out)
{
    const int n = T->n;
    const double a = T->a, sigma = T->sigma, B = T->B, R = T->R, G = T->G, k_cpl = T->k_cpl;
    const double cc = T->cc, sc = T->sc, CD = T->CD;
    const double r0 = T->r3[0], r1 = T->r3[1], r2 = T->r3[2];
    const double tax1 = G * cc, tax2 = -sc;
    double Tt[HS_TR_LANES], Q_[HS_TR_LANES], lamTR_[HS_TR_LANES], th_[HS_TR_LANES];
    int any = 0;
    for (int l = 0; l < n; ++l) any |= !T->final[l];
    if (!any) return;
    /* ---- loads at lam, every lane (those that stop: unused) */
    for (int l = 0; l < n; ++l) {
        const double lam = T->lam[l];
        const double lamTR = lam - T->mu_z[l];                          /* Eq. 77 */
        const double CT = T->c[l] * (T->N[l] - lam * T->t1[l]);          /* blade element */
        const double Th = CT * T->A[l];
        const double theta_eff = T->theta_p[l] - k_cpl * Th;             /* Eq. 74 */
        const double CQi = lamTR * 0.5 * a * sigma
                           * (theta_eff * B * B * B / 3.0 - 0.5 * lamTR * B * B);
        const double CQ0 = sigma * CD / 8.0 * (1.0 + 4.6 * T->mu2[l]); /* Eq. 80 */
        Q_[l] = (CQi + CQ0) * T->A[l] * R;
        Tt[l] = Th;
        lamTR_[l] = lamTR;
        th_[l] = theta_eff;
    }
    for (int l = 0; l < n; ++l) {
        if (T->final[l]) continue;   /* out was filled by hs_tail_rotor_lanes_begin */
        hs_tail_rotor_out_t *o = out + l;
        if (T->wants_start[l]) {      /* never started: hs_tail_rotor_lanes_starts not called */
            zero_out(o);
            T->status[l] = HS_EINVAL;
            continue;
        }
        const double Th = Tt[l], Q = Q_[l];
        o->F_b[0] = 0.0;
        o->F_b[1] = tax1 * Th;                                        /* Eq. 78: T along t */
        o->F_b[2] = tax2 * Th;
        /* r_TR x F_b + Q G t  (Eq. 80: (0, Q, 0) without cant) */
        o->M_b[0] = r1 * o->F_b[2] - r2 * o->F_b[1];
        o->M_b[1] = r2 * o->F_b[0] - r0 * o->F_b[2] + Q * cc;
        o->M_b[2] = r0 * o->F_b[1] - r1 * o->F_b[0] - G * sc * Q;
        o->thrust = Th;
        o->torque = Q;
        o->power = Q * T->Om[l];
        o->lambda_dw = T->lam[l];
        o->lambda_TR = lamTR_[l];
        o->theta_eff = th_[l];
        o->iterations = T->it[l];
        o->converged = T->conv[l];
        if (!(isfinite(Th) && isfinite(Q))) {
            zero_out(o);
            T->status[l] = HS_ENONFINITE;
            continue;
        }
        T->status[l] = T->conv[l] ? HS_OK : HS_ENOCONV;
    }
}

int hs_tail_rotor_ex(const hs_params_t *p, double Omega_MR, const double V_air_b[3],
                     const double omega_b[3], double theta_TR, int max_iter, double tol,
                     hs_tail_rotor_out_t *out)
{
    if (out == NULL) return HS_EINVAL;
    if (V_air_b == NULL || omega_b == NULL) {
        zero_out(out);
        return HS_EINVAL;
    }
    /* the lanes' solve with one lane (the batch's path, tail_rotor.h) */
    hs_tr_lanes_t T;
    hs_tail_rotor_lanes_begin(p, 0, 1, &Omega_MR, V_air_b, omega_b, 1, &theta_TR, max_iter, tol,
                              &T, out);
    if (T.final[0]) return T.status[0];
    hs_tail_rotor_lanes_starts(&T);
    /* induced inflow of thrust coefficient C: Johnson's empirical model (inflow.h),
     * whose "climb" velocity is the hub's motion along the thrust, -mu_z */
    while (T.pending[0] != TR_DONE)
        hs_tail_rotor_lanes_advance(&T, 0, hs_inflow_lambda_emp(T.mu_xy[0], -T.mu_z[0], T.C_req[0]));
    hs_tail_rotor_lanes_end(&T, out);
    return T.status[0];
}

int hs_tail_rotor(const hs_params_t *p, double Omega_MR, const double V_air_b[3],
                  const double omega_b[3], double theta_TR, hs_tail_rotor_out_t *out)
{
    return hs_tail_rotor_ex(p, Omega_MR, V_air_b, omega_b, theta_TR, HS_TR_MAX_ITER, HS_TR_TOL,
                            out);
}
