/*
 * test_capi.c - the C ABI's error paths and contracts, checked from C.
 * Built and run by tests/test_c_api.py; prints one line per failed check and
 * a closing "N passed, N failed" line; exits non-zero on any failure.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "helisim.h"

#include "check.h"

/* Expect hs_params_validate to fail with HS_EPARAM and name `field`. */
static void expect_bad(const hs_params_t *p, const char *field, const char *what)
{
    char msg[512];
    int st = hs_params_validate(p, msg, sizeof msg);
    int ok = st == HS_EPARAM && strstr(msg, field) != NULL;
    if (!ok) printf("  status %d message '%s'\n", st, msg);
    CHECK(ok, what);
    hs_model_t *m = (hs_model_t *)&passed; /* must be reset to NULL on failure */
    st = hs_model_create(p, NULL, &m, msg, sizeof msg);
    CHECK(st == HS_EPARAM && m == NULL, "hs_model_create rejects it and leaves *out NULL");
}

int main(void)
{
    hs_params_t p0, p;
    CHECK(hs_params_trex(&p0) == HS_OK, "hs_params_trex");
    CHECK(hs_params_trex(NULL) == HS_EINVAL, "hs_params_trex(NULL)");
    char msg[512];
    CHECK(hs_params_validate(&p0, msg, sizeof msg) == HS_OK, "T-REX parameters are valid");
    CHECK(hs_params_validate(NULL, msg, sizeof msg) == HS_EINVAL, "validate(NULL)");
    CHECK(hs_params_validate(&p0, NULL, 0) == HS_OK, "validate without a message buffer");

    p = p0; p.mass = 0.0; expect_bad(&p, "mass", "mass = 0 rejected");
    p = p0; p.mass = NAN; expect_bad(&p, "mass", "mass = NaN rejected");
    p = p0; p.I_yy = -0.1; expect_bad(&p, "I_yy", "negative inertia rejected");
    p = p0; p.I_xz = 0.3; expect_bad(&p, "I_xz", "non-positive-definite inertia rejected");
    p = p0; p.R_rot = 0.1; expect_bad(&p, "R_rot", "radius <= hinge offsets rejected");
    p = p0; p.e_F = INFINITY; expect_bad(&p, "e_F", "infinite offset rejected");
    p = p0; p.Gamma = 0; expect_bad(&p, "Gamma", "Gamma = 0 rejected");
    p = p0; p.N_b = 0; expect_bad(&p, "N_b", "zero blades rejected");
    p = p0; p.N_b = HS_MAX_BLADES + 1; expect_bad(&p, "N_b", "too many blades rejected");
    p = p0; p.B_tip = 1.5; expect_bad(&p, "B_tip", "tip-loss factor > 1 rejected");
    p = p0; p.theta_0_max = p.theta_0_min; expect_bad(&p, "theta_0_max", "empty actuator range rejected");
    p = p0; p.y_G_bl = 2.0; expect_bad(&p, "y_G_bl", "blade CG beyond the tip rejected");

    /* truncated message buffer stays NUL-terminated */
    p = p0; p.mass = -1.0;
    char tiny[8];
    memset(tiny, 'x', sizeof tiny);
    CHECK(hs_params_validate(&p, tiny, sizeof tiny) == HS_EPARAM && tiny[7] == '\0',
          "message truncated and terminated");

    /* parameter table */
    int n = hs_param_count();
    CHECK(n > 60, "parameter table has every Table 1 entry");
    CHECK(hs_param_info(-1) == NULL && hs_param_info(n) == NULL, "param_info out of range is NULL");
    int found_mass = 0;
    for (int i = 0; i < n; ++i)
        if (strcmp(hs_param_info(i)->name, "mass") == 0)
            found_mass = hs_param_info(i)->offset == offsetof(hs_params_t, mass);
    CHECK(found_mass, "param_info offset of 'mass'");

    /* model creation */
    hs_model_t *m = NULL;
    CHECK(hs_model_create(&p0, NULL, NULL, msg, sizeof msg) == HS_EINVAL, "create with out = NULL");
    CHECK(hs_model_create(NULL, NULL, &m, msg, sizeof msg) == HS_EINVAL && m == NULL, "create with p = NULL");
    CHECK(hs_model_create(&p0, NULL, &m, NULL, 0) == HS_OK && m != NULL, "create T-REX");
    CHECK(hs_model_nx(m) == HS_NX(2) && hs_model_nx(NULL) == 0, "nx");
    CHECK(hs_model_params(NULL) == NULL && hs_model_derived(NULL) == NULL, "accessors accept NULL");
    hs_model_free(NULL); /* must be a no-op */

    /* a rigid body alone: every rotor component off */
    hs_options_t opt;
    hs_options_default(&opt);
    CHECK(opt.airfoil == NULL && opt.components == HS_COMP_DEFAULT && opt.inflow == HS_INFLOW_DYNAMIC,
          "default options");
    opt.components = HS_COMP_RIGID_BODY;
    hs_model_t *rb = NULL;
    CHECK(hs_model_create(&p0, &opt, &rb, msg, sizeof msg) == HS_OK, "create rigid-body-only model");
    opt.components = 1u << 20;
    hs_model_t *bad = NULL;
    CHECK(hs_model_create(&p0, &opt, &bad, msg, sizeof msg) == HS_EPARAM && bad == NULL
          && strstr(msg, "components") != NULL, "unknown component bits rejected");
    hs_options_default(&opt);
    opt.inflow = 42;
    CHECK(hs_model_create(&p0, &opt, &bad, msg, sizeof msg) == HS_EPARAM && strstr(msg, "inflow") != NULL,
          "unknown inflow model rejected");
    hs_options_default(&opt);
    hs_airfoil_t af = *hs_airfoil_naca0015();
    CHECK(hs_airfoil_check(&af) == HS_OK, "built-in airfoil is consistent");
    af.dalpha *= 1.01;   /* grid no longer ends at +pi */
    opt.airfoil = &af;
    CHECK(hs_model_create(&p0, &opt, &bad, msg, sizeof msg) == HS_EPARAM && strstr(msg, "airfoil") != NULL,
          "inconsistent airfoil rejected");
    hs_model_free(m);
    m = rb;

    double x[HS_NX_MAX] = {0}, xd[HS_NX_MAX];
    x[HS_OMEGA] = p0.Omega_nom;
    hs_input_t in;
    memset(&in, 0, sizeof in);
    CHECK(hs_derivative(m, 0.0, x, &in, xd) == HS_OK, "derivative");
    CHECK(fabs(xd[HS_W] - p0.g) < 1e-12, "free fall: wdot = g");
    CHECK(fabs(xd[HS_PSI_ROTOR] - p0.Omega_nom) < 1e-12, "rotor azimuth rate = Omega");
    CHECK(hs_derivative(NULL, 0.0, x, &in, xd) == HS_EINVAL, "derivative(model NULL)");
    CHECK(hs_derivative(m, 0.0, NULL, &in, xd) == HS_EINVAL, "derivative(x NULL)");
    CHECK(hs_derivative(m, 0.0, x, NULL, xd) == HS_EINVAL, "derivative(input NULL)");
    CHECK(hs_derivative(m, 0.0, x, &in, NULL) == HS_EINVAL, "derivative(xdot NULL)");
    CHECK(hs_derivative(m, NAN, x, &in, xd) == HS_ENONFINITE, "derivative(t NaN)");
    x[HS_V] = NAN;
    CHECK(hs_derivative(m, 0.0, x, &in, xd) == HS_ENONFINITE, "derivative(state NaN)");
    x[HS_V] = 0.0;
    in.moment_b[1] = INFINITY;
    CHECK(hs_derivative(m, 0.0, x, &in, xd) == HS_ENONFINITE, "derivative(input Inf)");
    in.moment_b[1] = 0.0;
    x[HS_THETA] = 3.14159265358979323846 / 2.0;
    CHECK(hs_derivative(m, 0.0, x, &in, xd) == HS_EDOMAIN, "gimbal lock reported as a state outside the domain");
    x[HS_THETA] = 0.0;

    /* stepping */
    double t = 0.0;
    CHECK(hs_step(m, &t, x, &in, 0.0, 24) == HS_OK, "step with the default dt");
    double rev = 2.0 * 3.14159265358979323846 / p0.Omega_nom;
    CHECK(fabs(t - rev) < 1e-12, "24 default steps = one rotor revolution");
    CHECK(hs_step(m, &t, x, &in, 1e-3, -1) == HS_EINVAL, "negative step count");
    CHECK(hs_step(m, NULL, x, &in, 1e-3, 1) == HS_EINVAL, "step(t NULL)");
    CHECK(hs_step(m, &t, x, &in, NAN, 1) == HS_ENONFINITE, "step(dt NaN)");
    double before = x[HS_W];
    in.force_b[2] = 1e308;  /* overflows within the step */
    double t_before = t;
    int st = hs_step(m, &t, x, &in, 1.0, 10);
    /* w grows by ~1.3e307 per 1 s step: a few steps stay finite, then it overflows */
    double done = t - t_before;
    CHECK(st == HS_EDIVERGED && isfinite(x[HS_W]) && x[HS_W] != before && done >= 1.0
          && done < 10.0 && done == floor(done),
          "divergence reported, state and time keep the last good step");
    in.force_b[2] = 0.0;

    /* status strings */
    for (int s = HS_OK; s <= HS_ELAPACK; ++s)
        CHECK(hs_strerror(s) != NULL && strcmp(hs_strerror(s), "unknown status code") != 0,
              "every status has a message");
    for (int s = HS_EINTERRUPTED; s <= HS_EDOMAIN; ++s)
        CHECK(strcmp(hs_strerror(s), "unknown status code") != 0, "every status has a message");
    CHECK(strcmp(hs_strerror(999), "unknown status code") == 0, "unknown status");

    /* loads of the full model in a hover-like state: thrust up, power absorbed */
    hs_model_t *full = NULL;
    CHECK(hs_model_create(&p0, NULL, &full, msg, sizeof msg) == HS_OK, "create full model");
    hs_loads_t L;
    double xf[HS_NX_MAX] = {0};
    xf[HS_OMEGA] = p0.Omega_nom;
    hs_input_t inf;
    memset(&inf, 0, sizeof inf);
    inf.controls[HS_THETA_0] = 0.1;
    xf[HS_ACT_THETA_0] = 0.1;   /* actuator already at the command */
    CHECK(hs_loads(full, 0.0, xf, &inf, &L) == HS_OK && L.thrust > 0.0 && L.power > 0.0
          && L.n_b == 2, "hs_loads: collective up gives thrust and absorbs power");
    CHECK(hs_loads(full, 0.0, xf, &inf, NULL) == HS_EINVAL, "hs_loads(out NULL)");
    hs_model_free(full);

    /* LAPACKE solve */
    double A[4] = {2.0, 1.0, 1.0, 3.0}, b[2] = {3.0, 5.0};
    CHECK(hs_linalg_solve(2, 1, A, b) == HS_OK && fabs(b[0] - 0.8) < 1e-14 && fabs(b[1] - 1.4) < 1e-14,
          "dgesv solves a 2x2 system");
    double S[4] = {1.0, 2.0, 2.0, 4.0}, c[2] = {1.0, 1.0};
    CHECK(hs_linalg_solve(2, 1, S, c) == HS_ESINGULAR, "singular matrix reported");
    CHECK(hs_linalg_solve(0, 1, A, b) == HS_EINVAL, "n = 0 rejected");

    hs_model_free(m);
    printf("%d passed, %d failed\n", passed, failed);
    return failed == 0 ? 0 : 1;
}
