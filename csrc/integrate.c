/*
 * integrate.c - fixed-step classical Runge-Kutta (RK4) integration of the
 * model.  The default step is 1/24 of a main-rotor revolution at the nominal
 * rotor speed, the paper's setting (Section 7.2).  Every step is checked
 * against the model's envelope (envelope.c): the RK4 stage states on their
 * state limits, so that no derivative is evaluated at an absurd stage state,
 * and the step's result on every limit.  Stack buffers only: no allocation,
 * safe to call concurrently on one shared model.
 */
#include "helisim.h"
#include "model.h"
#include "envelope.h"

#include <math.h>
#include <string.h>

/* A stage state or result failed the envelope: record the stage.  A
 * non-finite stage state or result (finite x and input) is a divergence,
 * HS_EDIVERGED, with the entry in v->which. */
static int at_stage(hs_violation_t *v, int st, int stage)
{
    if (st == HS_ENONFINITE) st = HS_EDIVERGED;
    if (v != NULL) {
        v->stage = stage;
        v->status = st;
    }
    return st;
}

/* A non-finite derivative at a stage state is a divergence too. */
static int diverged(int st)
{
    return st == HS_ENONFINITE ? HS_EDIVERGED : st;
}

int hs_rk4_step(const hs_model_t *m, double t, const double *x, const hs_input_t *in,
                double dt, double *xnew, hs_violation_t *v)
{
    if (v != NULL) {
        v->status = HS_OK;
        v->which = HS_ENV_NONE;
        v->value = v->limit = 0.0;
        v->stage = 0;
    }
    if (m == NULL || x == NULL || in == NULL || xnew == NULL) return HS_EINVAL;
    if (!isfinite(t) || !isfinite(dt)) return HS_ENONFINITE;
    if (!(dt > 0.0)) return HS_EINVAL;
    const int nx = m->d.nx;
    double k1[HS_NX_MAX], k2[HS_NX_MAX], k3[HS_NX_MAX], k4[HS_NX_MAX], xt[HS_NX_MAX];
    int st = hs_derivative(m, t, x, in, k1);
    if (st != HS_OK) return st;
    for (int i = 0; i < nx; ++i) xt[i] = x[i] + 0.5 * dt * k1[i];
    if ((st = hs_envelope_check_states(m, xt, v)) != HS_OK) return at_stage(v, st, 1);
    if ((st = hs_derivative(m, t + 0.5 * dt, xt, in, k2)) != HS_OK) return diverged(st);
    for (int i = 0; i < nx; ++i) xt[i] = x[i] + 0.5 * dt * k2[i];
    if ((st = hs_envelope_check_states(m, xt, v)) != HS_OK) return at_stage(v, st, 2);
    if ((st = hs_derivative(m, t + 0.5 * dt, xt, in, k3)) != HS_OK) return diverged(st);
    for (int i = 0; i < nx; ++i) xt[i] = x[i] + dt * k3[i];
    if ((st = hs_envelope_check_states(m, xt, v)) != HS_OK) return at_stage(v, st, 3);
    if ((st = hs_derivative(m, t + dt, xt, in, k4)) != HS_OK) return diverged(st);
    for (int i = 0; i < nx; ++i)
        xnew[i] = x[i] + dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    if ((st = hs_envelope_check(m, xnew, in, v)) != HS_OK) return at_stage(v, st, 4);
    return HS_OK;
}

int hs_step(const hs_model_t *m, double *t, double *x, const hs_input_t *in,
            double dt, int nsteps)
{
    if (m == NULL || t == NULL || x == NULL || in == NULL || nsteps < 0) return HS_EINVAL;
    if (!isfinite(dt) || !isfinite(*t)) return HS_ENONFINITE;
    if (dt <= 0.0) dt = m->d.dt_default;
    const int nx = m->d.nx;
    double xn[HS_NX_MAX];
    if (nsteps == 0) return HS_OK;
    int st = hs_envelope_check(m, x, in, NULL);
    if (st != HS_OK) return st;
    for (int s = 0; s < nsteps; ++s) {
        const double t0 = *t;
        if ((st = hs_rk4_step(m, t0, x, in, dt, xn, NULL)) != HS_OK) return st;
        memcpy(x, xn, (size_t)nx * sizeof *x);
        *t = t0 + dt;
    }
    return HS_OK;
}
