/*
 * test_envelope.c - the state envelope from C: hs_envelope_check, hs_rk4_step,
 * hs_step's statuses, the envelope's own rules and its field table.
 * Built and run by tests/test_envelope.py; prints one line per failed check
 * and a closing "N passed, N failed" line; exits non-zero on any failure.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "helisim.h"

#include "check.h"

static void hover_state(const hs_params_t *p, double *x)
{
    memset(x, 0, HS_NX_MAX * sizeof *x);
    x[HS_X_Z] = -30.0;
    x[HS_OMEGA] = p->Omega_nom;
    x[HS_LAMBDA_0] = 0.05;
}

int main(void)
{
    hs_params_t p;
    hs_params_trex(&p);
    hs_options_t opt;
    hs_options_default(&opt);
    char msg[512];
    hs_model_t *m = NULL;
    CHECK(hs_model_create(&p, &opt, &m, msg, sizeof msg) == HS_OK, "default model");
    const hs_envelope_t *e = hs_model_envelope(m);
    CHECK(e != NULL && e->Omega_max == 1.5 && e->Omega_min == 0.2 && e->crash == 1, "default envelope");
    CHECK(strcmp(hs_strerror(HS_EENVELOPE), "state outside the model's envelope") == 0, "strerror 8");
    CHECK(strstr(hs_strerror(HS_ECRASHED), "crashed on the ground") != NULL, "strerror 9");

    double x[HS_NX_MAX], xn[HS_NX_MAX];
    hs_input_t in;
    memset(&in, 0, sizeof in);
    in.controls[HS_THETA_0] = 0.1;
    hs_violation_t v;
    hover_state(&p, x);
    CHECK(hs_envelope_check(m, x, &in, &v) == HS_OK && v.status == HS_OK && v.which == HS_ENV_NONE,
          "hover is inside");
    CHECK(hs_envelope_check(m, x, NULL, NULL) == HS_OK, "NULL input and violation are fine");
    CHECK(hs_envelope_check(NULL, x, &in, &v) == HS_EINVAL && hs_envelope_check(m, NULL, &in, &v) == HS_EINVAL,
          "NULL model or state");

    x[HS_OMEGA] = 3.4e9;
    CHECK(hs_envelope_check(m, x, &in, &v) == HS_EENVELOPE && v.which == HS_OMEGA && v.value == 3.4e9
          && v.limit == 1.5 * p.Omega_nom, "over-speed named");
    x[HS_OMEGA] = -5.0;
    CHECK(hs_envelope_check(m, x, &in, &v) == HS_EENVELOPE && v.which == HS_OMEGA
          && v.limit == 0.2 * p.Omega_nom, "backwards rotor named");
    hover_state(&p, x);
    x[HS_X_BLADE0 + HS_BL_NSTATE + HS_BL_ZETA] = 1.0;
    CHECK(hs_envelope_check(m, x, &in, &v) == HS_EENVELOPE
          && v.which == HS_X_BLADE0 + HS_BL_NSTATE + HS_BL_ZETA, "lag of blade 1 named");
    hover_state(&p, x);
    x[HS_W] = NAN;
    CHECK(hs_envelope_check(m, x, &in, &v) == HS_ENONFINITE && v.which == HS_W, "NaN entry named");
    hover_state(&p, x);
    in.wind_E[1] = 100.0;
    CHECK(hs_envelope_check(m, x, &in, &v) == HS_EENVELOPE && v.which == HS_ENV_MU
          && fabs(v.value - 100.0 / (p.Omega_nom * p.R_rot)) < 1e-12, "advance ratio in the wind");
    in.wind_E[1] = 0.0;

    /* hs_step: a state outside is refused before any step, x and t untouched */
    double t = 1.0;
    int st;
    x[HS_THETA] = 1.5;
    CHECK(hs_step(m, &t, x, &in, 0.0, 5) == HS_EENVELOPE && t == 1.0 && x[HS_THETA] == 1.5,
          "step refuses a state outside");
    CHECK(hs_step(m, &t, x, &in, 0.0, 0) == HS_OK, "zero steps check nothing");
    hover_state(&p, x);
    CHECK(hs_step(m, &t, x, &in, 0.0, 24) == HS_OK, "a revolution of hover inside");
    CHECK(hs_rk4_step(m, t, x, &in, 0.0, xn, &v) == HS_EINVAL, "rk4 step needs dt > 0");
    CHECK(hs_rk4_step(m, t, x, &in, NAN, xn, &v) == HS_ENONFINITE, "rk4 step dt NaN");
    CHECK(hs_rk4_step(m, t, x, NULL, 1e-3, xn, &v) == HS_EINVAL, "rk4 step input NULL");

    /* an absurd shaft power spins the rotor up: caught at a stage or at the end of the step */
    hover_state(&p, x);
    x[HS_P_SHAFT] = 1e12;
    opt.engine = HS_ENGINE_OFF;
    hs_model_t *mo = NULL;
    CHECK(hs_model_create(&p, &opt, &mo, msg, sizeof msg) == HS_OK, "engine-off model");
    double x0[HS_NX_MAX];
    memcpy(x0, x, sizeof x0);
    t = 0.0;
    CHECK(hs_step(mo, &t, x, &in, 0.0, 10) == HS_EENVELOPE && t == 0.0
          && memcmp(x, x0, sizeof(double) * (size_t)hs_model_nx(mo)) == 0, "over-speed in the first step");
    CHECK(hs_rk4_step(mo, 0.0, x, &in, hs_model_derived(mo)->dt_default, xn, &v) == HS_EENVELOPE
          && v.which == HS_OMEGA && v.stage == 1 && v.value > v.limit, "stage 1 state caught");
    hs_model_free(mo);

    /* switched off: the same absurd state gives no envelope status (the step itself
     * may overflow: that is what the envelope is for) */
    opt.envelope.Omega_max = opt.envelope.beta_max = opt.envelope.zeta_max = INFINITY;
    opt.envelope.mu_max = opt.envelope.theta_max = INFINITY;
    opt.envelope.Omega_min = -INFINITY;   /* the wild step swings Omega negative too */
    CHECK(hs_model_create(&p, &opt, &mo, msg, sizeof msg) == HS_OK, "envelope off");
    st = hs_rk4_step(mo, 0.0, x, &in, hs_model_derived(mo)->dt_default, xn, &v);
    CHECK(st != HS_EENVELOPE && st != HS_ECRASHED,
          "no limit, no check");
    hs_model_free(mo);

    /* the envelope's own rules */
    hs_envelope_t bad;
    hs_options_default(&opt);
    bad = opt.envelope;
    CHECK(hs_envelope_validate(&bad, msg, sizeof msg) == HS_OK, "defaults are valid");
    bad.beta_max = NAN;
    CHECK(hs_envelope_validate(&bad, msg, sizeof msg) == HS_EPARAM && strstr(msg, "beta_max"), "NaN beta_max");
    bad = opt.envelope;
    bad.Omega_min = INFINITY;
    CHECK(hs_envelope_validate(&bad, msg, sizeof msg) == HS_EPARAM && strstr(msg, "Omega_min"), "Omega_min inf");
    bad = opt.envelope;
    bad.crash = 7;
    CHECK(hs_envelope_validate(&bad, msg, sizeof msg) == HS_EPARAM && strstr(msg, "crash"), "crash 7");
    CHECK(hs_envelope_validate(NULL, msg, sizeof msg) == HS_EINVAL, "NULL envelope");
    opt.envelope.mu_max = -1.0;
    CHECK(hs_model_create(&p, &opt, &mo, msg, sizeof msg) == HS_EPARAM && mo == NULL
          && strstr(msg, "envelope 'mu_max'") != NULL, "model creation checks the envelope");

    /* field table: every field, offsets inside the struct, NULL out of range */
    int n = hs_envelope_field_count();
    CHECK(n == 8 && hs_envelope_field_info(-1) == NULL && hs_envelope_field_info(n) == NULL, "field count");
    for (int i = 0; i < n; ++i) {
        const hs_param_info_t *f = hs_envelope_field_info(i);
        CHECK(f != NULL && f->offset < sizeof(hs_envelope_t) && strcmp(f->group, "envelope") == 0, f->name);
    }

    /* trim refuses the CG below the ground */
    hs_trim_spec_t spec;
    hs_trim_result_t res;
    hs_trim_spec_default(&spec);
    spec.altitude = -10.0;
    CHECK(hs_trim(m, &spec, &res) == HS_EINVAL, "trim below the ground");

    hs_model_free(m);
    printf("%d passed, %d failed\n", passed, failed);
    return failed == 0 ? 0 : 1;
}
