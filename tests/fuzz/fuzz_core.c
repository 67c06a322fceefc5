/*
 * fuzz_core.c - libFuzzer harness over the C entry points of the helisim core.
 *
 * Built with clang -fsanitize=fuzzer,address,undefined by tools/fuzz.sh (run
 * in CI for a bounded time by tests/test_fuzz_c.py, longer by hand).  Each
 * input is a little program: its first byte picks an entry point, the rest
 * are decoded into its arguments: states and inputs near a hover with some
 * entries replaced by raw doubles, special values (NaN, +-Inf, +-1e308,
 * denormals, -0) or scaled perturbations; parameters of the T-REX with some
 * fields replaced the same way; airfoil and turbulence arguments; small
 * matrices.  Besides the sanitizers (any memory error or undefined behaviour
 * aborts), the harness checks the API's contracts and aborts when one fails:
 *  - every status is one hs_strerror knows;
 *  - HS_OK results are finite (derivative, step, loads, airfoil, Dryden);
 *  - a state hs_step accepts stays inside the model's envelope, and a failed
 *    step leaves the state as it was or at a good step inside the envelope;
 *  - hs_envelope_check, hs_rk4_step and hs_step agree on a state.
 * Calls are bounded (a few steps, one-iteration trims) so an input runs in
 * milliseconds.
 */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "helisim.h"

typedef struct reader {
    const uint8_t *p;
    size_t n;
} reader_t;

static uint8_t rd_u8(reader_t *r)
{
    if (r->n == 0) return 0;
    --r->n;
    return *r->p++;
}

static double rd_raw(reader_t *r)
{
    uint8_t b[8] = {0};
    for (int i = 0; i < 8; ++i) b[i] = rd_u8(r);
    double v;
    memcpy(&v, b, sizeof v);
    return v;
}

/* A value replacing `nominal`: raw bits, a special value or a perturbation. */
static double rd_value(reader_t *r, double nominal)
{
    static const double special[] = {0.0, -0.0, 1.0, -1.0, 1e308, -1e308, 1e-310, -1e-310,
                                     2.2250738585072014e-308, 1e-300, 1e300, 0.5, 3.4e9};
    const uint8_t mode = rd_u8(r);
    switch (mode % 8) {
    case 0: return rd_raw(r);
    case 1: return NAN;
    case 2: return (mode & 8) ? INFINITY : -INFINITY;
    case 3: return special[rd_u8(r) % (sizeof special / sizeof special[0])];
    case 4: {  /* a perturbation of up to +-100 % */
        int16_t s = (int16_t)(rd_u8(r) | rd_u8(r) << 8);
        return nominal * (1.0 + s / 32768.0);
    }
    case 5: {  /* an offset of up to +-32 units */
        int16_t s = (int16_t)(rd_u8(r) | rd_u8(r) << 8);
        return nominal + s / 1024.0;
    }
    case 6: return nominal * pow(10.0, (int)(rd_u8(r) % 41) - 20);
    default: return -nominal;
    }
}

static void require(int cond, const char *what)
{
    if (!cond) {
        fprintf(stderr, "fuzz_core: contract broken: %s\n", what);
        abort();
    }
}

static void known_status(int st, const char *where)
{
    if (strcmp(hs_strerror(st), "unknown status code") == 0) {
        fprintf(stderr, "fuzz_core: %s returned the unknown status %d\n", where, st);
        abort();
    }
}

static int all_finite(const double *v, int n)
{
    for (int i = 0; i < n; ++i)
        if (!isfinite(v[i])) return 0;
    return 1;
}

/* models built once: default, ground contact + actuators, engine off with uniform inflow */
#define NMODELS 3
typedef struct harness {
    hs_model_t *m[NMODELS];
    hs_params_t p;
} harness_t;

static harness_t *harness(void)
{
    static harness_t h;
    static int ready = 0;
    if (!ready) {
        hs_params_trex(&h.p);
        hs_options_t o;
        char msg[256];
        for (int i = 0; i < NMODELS; ++i) {
            hs_options_default(&o);
            if (i == 1) o.components = HS_COMP_ALL;
            if (i == 2) {
                o.engine = HS_ENGINE_OFF;
                o.inflow = HS_INFLOW_UNIFORM;
            }
            if (hs_model_create(&h.p, &o, &h.m[i], msg, sizeof msg) != HS_OK) {
                fprintf(stderr, "fuzz_core: model %d: %s\n", i, msg);
                abort();
            }
        }
        ready = 1;
    }
    return &h;
}

static void hover(const hs_params_t *p, double *x, double altitude)
{
    memset(x, 0, HS_NX_MAX * sizeof *x);
    x[HS_X_Z] = -altitude;
    x[HS_OMEGA] = p->Omega_nom;
    x[HS_LAMBDA_0] = 0.05;
    x[HS_ACT_THETA_0] = 0.1;
    for (int k = 0; k < p->N_b; ++k) x[HS_X_BLADE0 + HS_BL_NSTATE * k] = 0.02;
}

static void read_state_input(reader_t *r, const hs_model_t *m, double *x, hs_input_t *in)
{
    const hs_params_t *p = hs_model_params(m);
    const int nx = hs_model_nx(m);
    hover(p, x, (rd_u8(r) & 1) ? 0.3 : 30.0);
    memset(in, 0, sizeof *in);
    in->controls[HS_THETA_0] = 0.1;
    in->engine_failed = rd_u8(r) & 1;
    int k = rd_u8(r) % 6;
    for (int i = 0; i < k; ++i) {
        int idx = rd_u8(r) % (nx + 13);
        if (idx < nx) {
            double nom = x[idx] != 0.0 ? x[idx] : 1.0;
            x[idx] = rd_value(r, nom);
        } else {
            idx -= nx;   /* 13 input entries */
            double *f = idx < 4 ? &in->controls[idx] : idx < 7 ? &in->wind_E[idx - 4]
                      : idx < 10 ? &in->force_b[idx - 7] : &in->moment_b[idx - 10];
            *f = rd_value(r, idx < 4 ? 0.1 : 10.0);
        }
    }
}

static void fuzz_derivative_loads(reader_t *r, const hs_model_t *m)
{
    double x[HS_NX_MAX], xd[HS_NX_MAX];
    hs_input_t in;
    read_state_input(r, m, x, &in);
    const int nx = hs_model_nx(m);
    int st = hs_derivative(m, 0.0, x, &in, xd);
    known_status(st, "hs_derivative");
    if (st == HS_OK) require(all_finite(xd, nx), "hs_derivative HS_OK with a non-finite derivative");
    hs_loads_t L;
    int sl = hs_loads(m, 0.0, x, &in, &L);
    known_status(sl, "hs_loads");
    /* the same status, except where only an energy diagnostic overflowed: the
     * spring and kinetic energies are quadratic in the state (K beta^2 / 2 is
     * Inf at beta = 1e224 rad, where the derivative's K beta is finite) */
    if (!(st == HS_OK && sl == HS_EDIVERGED
          && !(isfinite(L.spring_energy) && isfinite(L.kinetic_energy))))
        require(sl == st, "hs_loads and hs_derivative disagree on the status");
    hs_blade_kin_t K;
    int sk = hs_blade_kinematics(m, x, &in, rd_u8(r) % 10 - 1, &K);
    known_status(sk, "hs_blade_kinematics");
    hs_violation_t v;
    int se = hs_envelope_check(m, x, &in, &v);
    known_status(se, "hs_envelope_check");
    require(se == v.status, "hs_envelope_check: status and v.status differ");
    require(se == HS_OK || se == HS_EENVELOPE || se == HS_ECRASHED || se == HS_ENONFINITE,
            "hs_envelope_check returned a status it does not document");
}

static void fuzz_step(reader_t *r, const hs_model_t *m)
{
    double x[HS_NX_MAX], x0[HS_NX_MAX];
    hs_input_t in;
    read_state_input(r, m, x, &in);
    const int nx = hs_model_nx(m);
    const size_t sz = (size_t)nx * sizeof(double);
    memcpy(x0, x, sizeof x0);
    const uint8_t b = rd_u8(r);
    double dt = (b & 0x80) ? rd_value(r, 1e-3) : 0.0;
    int n = b % 5;
    double t = (b & 0x40) ? rd_value(r, 1.0) : 0.0, t0 = t;
    int st = hs_step(m, &t, x, &in, dt, n);
    known_status(st, "hs_step");
    hs_violation_t v;
    if (st == HS_OK && n > 0) {   /* (zero steps are a no-op that checks nothing) */
        require(all_finite(x, nx), "hs_step HS_OK with a non-finite state");
        require(hs_envelope_check(m, x, &in, &v) == HS_OK, "hs_step HS_OK outside the envelope");
    } else if (memcmp(x, x0, sz) != 0) {
        /* it took good steps before the failure: each inside the envelope */
        require(all_finite(x, nx) && hs_envelope_check(m, x, &in, &v) == HS_OK,
                "hs_step left a state outside the envelope");
        require(t != t0, "hs_step changed the state but not the time");
    }
    if ((st == HS_EENVELOPE || st == HS_ECRASHED) && isfinite(t) && isfinite(dt)) {
        /* the same failure, reproduced from the last good state */
        double xn[HS_NX_MAX];
        const double h = dt > 0.0 ? dt : hs_model_derived(m)->dt_default;
        int s0 = hs_envelope_check(m, x, &in, &v);
        if (s0 == HS_OK) s0 = hs_rk4_step(m, t, x, &in, h, xn, &v);
        require(s0 == st && v.status == st, "hs_rk4_step does not reproduce hs_step's envelope status");
    }
}

static void fuzz_params(reader_t *r)
{
    hs_params_t p;
    hs_params_trex(&p);
    int k = 1 + rd_u8(r) % 4;
    for (int i = 0; i < k; ++i) {
        const hs_param_info_t *f = hs_param_info(rd_u8(r) % hs_param_count());
        char *dst = (char *)&p + f->offset;
        if (f->kind == HS_PARAM_INT) {
            int v = (int)(int8_t)rd_u8(r);
            memcpy(dst, &v, sizeof v);
        } else {
            double nom;
            memcpy(&nom, dst, sizeof nom);
            double v = rd_value(r, nom != 0.0 ? nom : 0.1);
            memcpy(dst, &v, sizeof v);
        }
    }
    char msg[512];
    int sv = hs_params_validate(&p, msg, sizeof msg);
    known_status(sv, "hs_params_validate");
    require(sv == HS_OK || (sv == HS_EPARAM && msg[0] != '\0'), "a parameter rejected without a message");
    hs_options_t o;
    hs_options_default(&o);
    const uint8_t sel = rd_u8(r);
    if (sel & 1) o.components = (unsigned)rd_u8(r) | (unsigned)(rd_u8(r) & 3) << 8;
    if (sel & 2) {
        double *lim = (sel & 4) ? &o.envelope.mu_max : &o.envelope.Omega_min;
        *lim = rd_value(r, *lim);
    }
    hs_model_t *m = NULL;
    int sc = hs_model_create(&p, &o, &m, msg, sizeof msg);
    known_status(sc, "hs_model_create");
    require((sc == HS_OK) == (m != NULL), "hs_model_create: status and model disagree");
    if (sv != HS_OK) require(sc != HS_OK, "hs_model_create accepted parameters validate rejects");
    if (m == NULL) return;
    /* a created model can be evaluated and stepped without harm */
    double x[HS_NX_MAX], xd[HS_NX_MAX];
    hs_input_t in;
    memset(&in, 0, sizeof in);
    hover(&p, x, 30.0);
    int sd = hs_derivative(m, 0.0, x, &in, xd);
    known_status(sd, "hs_derivative (fuzzed parameters)");
    if (sd == HS_OK) require(all_finite(xd, hs_model_nx(m)), "non-finite derivative for valid parameters");
    double t = 0.0;
    known_status(hs_step(m, &t, x, &in, 0.0, 2), "hs_step (fuzzed parameters)");
    hs_model_free(m);
}

static void fuzz_trim(reader_t *r, const hs_model_t *m)
{
    hs_trim_spec_t s;
    hs_trim_spec_default(&s);
    s.settle_revs = 1;
    s.max_iter = 1;
    const uint8_t sel = rd_u8(r);
    if (sel & 1) s.V_ned[0] = rd_value(r, 10.0);
    if (sel & 2) s.V_ned[2] = rd_value(r, 2.0);
    if (sel & 4) s.altitude = rd_value(r, 30.0);
    if (sel & 8) s.pqr[2] = rd_value(r, 0.5);
    if (sel & 16) s.tol = rd_value(r, 1e-4);
    s.autorotation = (sel & 32) != 0;
    hs_trim_result_t res;
    int st = hs_trim(m, &s, &res);
    known_status(st, "hs_trim");
    if (st == HS_OK || st == HS_ENOCONV)
        require(all_finite(res.controls, HS_NU) && isfinite(res.residual_norm), "trim result not finite");
}

static void fuzz_airfoil_dryden_frames(reader_t *r)
{
    const hs_airfoil_t *af = hs_airfoil_naca0015();
    double a = rd_value(r, 0.1), re = rd_value(r, 3e5), cl, cd, cm;
    hs_airfoil_eval(af, a, re, &cl, &cd, &cm);
    if (isfinite(a) && isfinite(re) && re > 0.0)
        require(isfinite(cl) && isfinite(cd) && isfinite(cm) && cd >= 0.0, "airfoil: non-finite coefficients");

    hs_dryden_t d;
    uint64_t seed = 0;
    for (int i = 0; i < 8; ++i) seed = seed << 8 | rd_u8(r);
    require(hs_dryden_init(&d, seed) == HS_OK, "hs_dryden_init");
    double h = rd_value(r, 30.0), w20 = rd_value(r, 7.7), g[3];
    int st = hs_dryden_set(&d, h, w20);
    known_status(st, "hs_dryden_set");
    double sg[3] = {rd_value(r, 1.0), 1.0, 1.0}, L[3] = {rd_value(r, 100.0), 100.0, 30.0};
    known_status(hs_dryden_set_params(&d, sg, L), "hs_dryden_set_params");
    for (int i = 0; i < 3; ++i) {
        double V = rd_value(r, 10.0), dt = rd_value(r, 0.01);
        st = hs_dryden_step(&d, V, dt, g);
        known_status(st, "hs_dryden_step");
        if (st == HS_OK) require(all_finite(g, 3), "hs_dryden_step HS_OK with a non-finite gust");
    }
    double T[9];
    hs_T_ob(rd_value(r, 0.1), rd_value(r, 0.1), rd_value(r, 0.1), T);

    int n = 1 + rd_u8(r) % 6;
    double A[36], B[6];
    for (int i = 0; i < n * n; ++i) A[i] = (rd_u8(r) & 1) ? rd_value(r, 1.0) : (i % (n + 1) == 0);
    for (int i = 0; i < n; ++i) B[i] = rd_value(r, 1.0);
    double A2[36];
    memcpy(A2, A, sizeof A);
    known_status(hs_linalg_solve(n, 1, A, B), "hs_linalg_solve");
    double wr[6], wi[6], vr[36];
    known_status(hs_linalg_eig(n, A2, wr, wi, vr), "hs_linalg_eig");
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    reader_t r = {data, size};
    harness_t *h = harness();
    const uint8_t op = rd_u8(&r);
    const hs_model_t *m = h->m[(op >> 4) % NMODELS];
    switch (op % 6) {
    case 0: case 1: fuzz_derivative_loads(&r, m); break;
    case 2: case 3: fuzz_step(&r, m); break;
    case 4: if (op & 8) fuzz_trim(&r, m); else fuzz_params(&r); break;
    default: fuzz_airfoil_dryden_frames(&r); break;
    }
    return 0;
}
