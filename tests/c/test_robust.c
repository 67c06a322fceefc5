/*
 * test_robust.c - C API edges of issue 14: statuses that mean one thing,
 * interruptible long calls, overflow-safe counts and table sizes, NULL-safe
 * void functions, a never-initialised Dryden generator.  Built and run by
 * tests/test_robustness.py (also under -fsanitize=address,undefined, where
 * the old 24 * settle_revs and 3 * settle_revs overflows were UBSan reports);
 * prints one line per failed check and "N passed, N failed".
 */
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "helisim.h"

#include "check.h"

/* Interrupt callback: asks to stop at its n-th poll (ctx: {polls, stop_at}). */
static int stop_after(void *ctx)
{
    int *c = ctx;
    return ++c[0] >= c[1];
}

int main(void)
{
    hs_params_t p;
    hs_params_trex(&p);
    char msg[512];
    hs_model_t *m = NULL, *rb = NULL;
    CHECK(hs_model_create(&p, NULL, &m, msg, sizeof msg) == HS_OK, "create T-REX");
    hs_options_t opt;
    hs_options_default(&opt);
    opt.components = HS_COMP_RIGID_BODY;
    CHECK(hs_model_create(&p, &opt, &rb, msg, sizeof msg) == HS_OK, "create rigid body alone");
    const int nx = hs_model_nx(m);
    hs_input_t in;
    memset(&in, 0, sizeof in);
    double x[HS_NX_MAX] = {0}, xd[HS_NX_MAX];

    /* ---- statuses: a state outside the domain, a divergence, an input */
    x[HS_OMEGA] = -1.0;
    CHECK(hs_derivative(m, 0.0, x, &in, xd) == HS_EDOMAIN, "Omega < 0: HS_EDOMAIN, not HS_EINVAL");
    hs_loads_t L;
    CHECK(hs_loads(m, 0.0, x, &in, &L) == HS_EDOMAIN, "loads at Omega < 0: HS_EDOMAIN");
    x[HS_OMEGA] = p.Omega_nom;
    x[HS_THETA] = 3.14159265358979323846 / 2.0;
    CHECK(hs_derivative(m, 0.0, x, &in, xd) == HS_EDOMAIN, "|theta| = 90 deg: HS_EDOMAIN");
    x[HS_THETA] = 0.0;
    /* the rigid body alone: omega x I omega overflows for rates of 1e200 rad/s */
    x[HS_P] = 1e200;
    x[HS_Q] = 1e200;
    int st = hs_derivative(rb, 0.0, x, &in, xd);
    CHECK(st == HS_EDIVERGED, "rigid-body-only derivative with an overflowing result: HS_EDIVERGED, not HS_OK");
    CHECK(hs_derivative(m, 0.0, x, &in, xd) == HS_EDIVERGED, "full model: overflow is HS_EDIVERGED");
    x[HS_P] = x[HS_Q] = 0.0;
    x[HS_U] = NAN;
    CHECK(hs_derivative(m, 0.0, x, &in, xd) == HS_ENONFINITE, "NaN passed in: HS_ENONFINITE");
    x[HS_U] = 0.0;
    /* engine off from Omega = 10 rad/s with 0.1 rad collective: the rotor stops
     * after 2-3 s; the step through zero is HS_EDOMAIN (was HS_EINVAL from the
     * tail rotor's argument check) */
    {
        hs_model_t *off = NULL;
        hs_options_default(&opt);
        opt.engine = HS_ENGINE_OFF;
        opt.envelope.Omega_min = -INFINITY;   /* the domain check behind the envelope: */
        opt.envelope.mu_max = INFINITY;       /* (mu grows as the rotor stops) */
        CHECK(hs_model_create(&p, &opt, &off, msg, sizeof msg) == HS_OK, "create engine-off model");
        double xs[HS_NX_MAX] = {0}, t = 0.0;
        xs[HS_X_Z] = -100.0;
        xs[HS_OMEGA] = 10.0;
        hs_input_t ino;
        memset(&ino, 0, sizeof ino);
        ino.controls[HS_THETA_0] = 0.1;
        xs[HS_ACT_THETA_0] = 0.1;
        st = hs_step(off, &t, xs, &ino, 0.0, 3000);
        CHECK(st == HS_EDOMAIN && xs[HS_OMEGA] >= 0.0 && t > 1.0 && t < 5.0,
              "rotor spinning down through zero: HS_EDOMAIN, last good state kept");
        if (st != HS_EDOMAIN) printf("  status %d at t = %g, Omega = %g\n", st, t, xs[HS_OMEGA]);
        hs_model_free(off);
    }
    /* blade kinematics check their inputs */
    hs_blade_kin_t K;
    x[HS_X_BLADE0] = INFINITY;
    CHECK(hs_blade_kinematics(m, x, &in, 0, &K) == HS_ENONFINITE, "blade kinematics: Inf flap angle");
    x[HS_X_BLADE0] = 0.0;
    CHECK(hs_blade_kinematics(m, x, &in, 0, &K) == HS_OK, "blade kinematics: finite state");

    /* ---- linear algebra: NaN is not an "illegal argument", Inf is not a result */
    double A[4] = {NAN, 0.0, 0.0, 1.0}, b[2] = {1.0, 1.0};
    CHECK(hs_linalg_solve(2, 1, A, b) == HS_ENONFINITE, "dgesv with NaN: HS_ENONFINITE, not HS_ELAPACK");
    double A1[1] = {1e-300}, b1[1] = {1e300};
    CHECK(hs_linalg_solve(1, 1, A1, b1) == HS_ESINGULAR, "solution overflows: HS_ESINGULAR, not HS_OK with Inf");
    double E[4] = {1.0, INFINITY, 0.0, 1.0}, wr[2], wi[2];
    CHECK(hs_linalg_eig(2, E, wr, wi, NULL) == HS_ENONFINITE, "dgeev with Inf: HS_ENONFINITE");

    /* ---- trim: tol = +Inf is not a converged trim; the interrupt; settle_revs near INT_MAX */
    hs_trim_spec_t spec;
    hs_trim_spec_default(&spec);
    hs_trim_result_t res;
    spec.tol = INFINITY;
    CHECK(hs_trim(m, &spec, &res) == HS_EINVAL, "trim with tol = +Inf: HS_EINVAL, not HS_OK without iterating");
    spec.tol = NAN;
    CHECK(hs_trim(m, &spec, &res) == HS_EINVAL, "trim with tol = NaN: HS_EINVAL");
    spec.tol = 1e-4;
    spec.guess[0] = NAN;
    spec.use_guess = 1;
    CHECK(hs_trim(m, &spec, &res) == HS_ENONFINITE, "trim with a NaN guess: HS_ENONFINITE");
    spec.use_guess = 0;
    int ctx[2] = {0, 3};
    spec.settle_revs = INT_MAX;   /* 3 * settle_revs overflowed an int (UBSan) */
    spec.interrupt = stop_after;
    spec.interrupt_ctx = ctx;
    CHECK(hs_trim(m, &spec, &res) == HS_EINTERRUPTED && ctx[0] == 3,
          "trim with settle_revs = INT_MAX runs and stops at the third poll");
    double xa[HS_NX_MAX] = {0};
    xa[HS_OMEGA] = p.Omega_nom;
    hs_average_t avg;
    ctx[0] = 0;
    ctx[1] = 5;
    CHECK(hs_periodic_average(m, xa, &in, INT_MAX, 1, stop_after, ctx, &avg) == HS_EINTERRUPTED
              && ctx[0] == 5,
          "periodic average with settle_revs = INT_MAX (24 * settle_revs overflowed) stops at the fifth poll");
    CHECK(isfinite(xa[HS_X_BLADE0]), "the interrupted average leaves a finite state");
    xa[HS_OMEGA] = p.Omega_nom;
    CHECK(hs_periodic_average(m, xa, &in, 1, 1, NULL, NULL, &avg) == HS_OK, "periodic average without callback");
    CHECK(hs_periodic_average(m, xa, &in, -1, 1, NULL, NULL, &avg) == HS_EINVAL, "settle_revs < 0 rejected");
    xa[HS_OMEGA] = 0.0;
    CHECK(hs_periodic_average(m, xa, &in, 1, 1, NULL, NULL, &avg) == HS_EINVAL, "Omega = 0 rejected");

    /* ---- fuselage table whose size 6 * n_alpha * n_beta wraps: rejected before any read */
    {
        static double c[32];
        hs_fuselage_table_t ft;
        /* n_alpha * n_beta * 6 = 2^64 + 32 */
        ft.n_alpha = 1684887088;
        ft.n_beta = 1824726041;
        ft.alpha0 = -3.14159265358979323846;
        ft.dalpha = 2.0 * 3.14159265358979323846 / (ft.n_alpha - 1);
        ft.beta0 = -3.14159265358979323846 / 2.0;
        ft.dbeta = 3.14159265358979323846 / (ft.n_beta - 1);
        for (int i = 0; i < 6; ++i) ft.c[i] = c;
        hs_options_default(&opt);
        opt.fuselage = &ft;
        hs_model_t *bad = NULL;
        CHECK(hs_model_create(&p, &opt, &bad, msg, sizeof msg) == HS_EPARAM && bad == NULL
                  && strstr(msg, "fuselage") != NULL,
              "fuselage table too large to address: rejected without reading past the buffer");
    }

    /* ---- turbulence: a zeroed, never-initialised generator; NULLs; overflow */
    hs_dryden_t z;
    memset(&z, 0, sizeof z);
    double g[3] = {7.0, 7.0, 7.0};
    CHECK(hs_dryden_step(&z, 10.0, 0.01, g) == HS_EINVAL && g[0] == 7.0,
          "zeroed generator: HS_EINVAL (was an endless rejection loop)");
    uint64_t s0[4] = {0, 0, 0, 0};
    double n0 = 0.0, n1 = 0.0;
    CHECK(hs_rng_normal2(s0, &n0, &n1) == HS_EINVAL && isnan(n0) && isnan(n1), "all-zero RNG state: HS_EINVAL");
    uint64_t s1[4];
    hs_rng_seed(s1, 0);
    CHECK(hs_rng_normal2(s1, &n0, &n1) == HS_OK && isfinite(n0) && isfinite(n1), "seeded RNG: HS_OK");
    hs_dryden_t d;
    CHECK(hs_dryden_init(&d, 42) == HS_OK, "init");
    double sg[3], Lg[3];
    /* the largest W20: sigma_uv = 0.1 W20 / den^0.4 with den >= 0.177 stays below DBL_MAX */
    CHECK(hs_dryden_set(&d, 0.0, 1.7976931348623157e308) == HS_OK, "largest finite W20 accepted");
    hs_dryden_get_params(&d, sg, Lg);
    CHECK(isfinite(sg[0]) && isfinite(sg[1]) && isfinite(sg[2]), "and its intensities are finite");
    CHECK(hs_dryden_set(&d, 0.0, -1.0) == HS_EINVAL, "W20 < 0 rejected");
    const double big[3] = {1e308, 1e308, 1e308}, Ls[3] = {10.0, 10.0, 10.0};
    CHECK(hs_dryden_set_params(&d, big, Ls) == HS_OK, "large finite intensities accepted");
    /* independent draws (dt = 1e9 s): sigma s overflows whenever |s| > 1.8, about
     * one draw in 14 per component, so 200 draws see many of both outcomes */
    int n_div = 0, n_ok = 0, contract = 1;
    for (int i = 0; i < 200; ++i) {
        hs_dryden_t before = d;
        st = hs_dryden_step(&d, 10.0, 1e9, g);
        if (st == HS_EDIVERGED) {
            ++n_div;
            if (memcmp(&d, &before, sizeof d) != 0) contract = 0;
            d.rng[0] ^= (uint64_t)i + 1;   /* move on to another draw */
        } else if (st == HS_OK) {
            ++n_ok;
            if (!(isfinite(g[0]) && isfinite(g[1]) && isfinite(g[2]))) contract = 0;
        } else {
            contract = 0;
        }
    }
    CHECK(contract && n_div > 0 && n_ok > 0,
          "an overflowing gust is HS_EDIVERGED with the state unchanged; HS_OK means a finite gust");
    /* void functions: NULL pointers are no-ops (each line crashed or looped before) */
    hs_dryden_get_params(NULL, sg, Lg);
    hs_dryden_gust(NULL, g);
    hs_dryden_gust(&d, NULL);
    hs_dryden_to_earth(NULL, 0.0, g);
    hs_dryden_to_earth(g, 0.0, NULL);
    hs_T_ob(0.0, 0.0, 0.0, NULL);
    hs_rng_seed(NULL, 1);
    CHECK(hs_rng_next(NULL) == 0, "hs_rng_next(NULL) is 0");
    CHECK(hs_rng_normal2(NULL, &n0, &n1) == HS_EINVAL, "hs_rng_normal2(NULL)");
    double cl = 0.0;
    hs_airfoil_eval(NULL, 0.1, 1e5, &cl, NULL, NULL);
    CHECK(isnan(cl), "hs_airfoil_eval(NULL) gives NaN");
    CHECK(hs_airfoil_check(NULL) != HS_OK, "hs_airfoil_check(NULL)");
    hs_trim_spec_default(NULL);
    hs_options_default(NULL);
    hs_model_free(NULL);
    passed += 1;   /* reached: none of the NULL calls crashed */

    /* ---- every status has its own message */
    const int codes[] = {HS_OK, HS_EINVAL, HS_EPARAM, HS_ENONFINITE, HS_ESINGULAR, HS_ENOCONV,
                         HS_ENOMEM, HS_ELAPACK, HS_EINTERRUPTED, HS_EDIVERGED, HS_EDOMAIN};
    const int nc = (int)(sizeof codes / sizeof codes[0]);
    int distinct = 1;
    for (int i = 0; i < nc; ++i)
        for (int j = i + 1; j < nc; ++j)
            if (strcmp(hs_strerror(codes[i]), hs_strerror(codes[j])) == 0) distinct = 0;
    CHECK(distinct, "status messages are distinct");

    (void)nx;
    hs_model_free(m);
    hs_model_free(rb);
    printf("%d passed, %d failed\n", passed, failed);
    return failed == 0 ? 0 : 1;
}
