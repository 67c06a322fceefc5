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
#include "integrate.h"
#include "lanes.h"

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
    /* the stage states and the result by the lanes' arithmetic (the
     * vector path's, hs_step_block; the same bits with every kernel) */
    const int kern = m->be_kernel;
    hs_stage_lanes(kern, nx, x, 0.5 * dt, k1, xt);
    if ((st = hs_envelope_check_states(m, xt, v)) != HS_OK) return at_stage(v, st, 1);
    if ((st = hs_derivative(m, t + 0.5 * dt, xt, in, k2)) != HS_OK) return diverged(st);
    hs_stage_lanes(kern, nx, x, 0.5 * dt, k2, xt);
    if ((st = hs_envelope_check_states(m, xt, v)) != HS_OK) return at_stage(v, st, 2);
    if ((st = hs_derivative(m, t + 0.5 * dt, xt, in, k3)) != HS_OK) return diverged(st);
    hs_stage_lanes(kern, nx, x, dt, k3, xt);
    if ((st = hs_envelope_check_states(m, xt, v)) != HS_OK) return at_stage(v, st, 3);
    if ((st = hs_derivative(m, t + dt, xt, in, k4)) != HS_OK) return diverged(st);
    hs_rk4_sum_lanes(kern, nx, x, dt / 6.0, k1, k2, k3, k4, xnew);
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

/* The vector path: RK4 stage by stage for a block of vehicles, each stage's
 * derivatives in one hs_derivative_block call over the vehicles still
 * running.  Statuses as in hs_rk4_step: a derivative failure at the first
 * stage as it is, at a later stage through diverged(); an envelope failure
 * of a stage state or of the result through at_stage(). */
void hs_step_block(const hs_model_t *m, int kernel, hs_block_work_t *work, int nv,
                   double *const *x, double *const *t,
                   const hs_input_t *const *in, double dt, int nsteps, int *status,
                   hs_violation_t *viol)
{
    const int nx = m->d.nx;
    double k[4][HS_LANE_VEHICLES][HS_NX_MAX], xt[HS_LANE_VEHICLES][HS_NX_MAX];
    const double *xs[HS_LANE_VEHICLES];
    const hs_input_t *ins[HS_LANE_VEHICLES];
    double *ks[HS_LANE_VEHICLES];
    int idx[HS_LANE_VEHICLES], st[HS_LANE_VEHICLES];
    hs_violation_t vdummy[HS_LANE_VEHICLES];
    hs_violation_t *vv = viol != NULL ? viol : vdummy;
    static const double c_stage[3] = {0.5, 0.5, 1.0};   /* x + c dt k for stages 2..4 */
    for (int v = 0; v < nv; ++v) {
        vv[v].status = HS_OK;
        vv[v].which = HS_ENV_NONE;
        vv[v].value = vv[v].limit = 0.0;
        vv[v].stage = 0;
        status[v] = nsteps > 0 ? hs_envelope_check(m, x[v], in[v], &vv[v]) : HS_OK;
        /* the inputs once (the states: the envelope's checks, at every stage),
         * so that the derivatives need not check either */
        if (status[v] == HS_OK && nsteps > 0 && !hs_input_finite(in[v])) status[v] = HS_ENONFINITE;
    }
    for (int s = 0; s < nsteps; ++s) {
        int na = 0;
        for (int v = 0; v < nv; ++v)
            if (status[v] == HS_OK) idx[na++] = v;
        if (na == 0) return;
        for (int stage = 0; stage < 4; ++stage) {
            /* the stage states of the running vehicles: x, then x + c dt k_stage */
            int nb = 0;
            for (int a = 0; a < na; ++a) {
                const int v = idx[a];
                if (status[v] != HS_OK) continue;
                if (stage == 0) {
                    xs[nb] = x[v];
                } else {
                    const double h = c_stage[stage - 1] * dt;
                    hs_stage_lanes(kernel, nx, x[v], h, k[stage - 1][a], xt[a]);
                    const int e = hs_envelope_check_states(m, xt[a], &vv[v]);
                    if (e != HS_OK) {
                        status[v] = at_stage(&vv[v], e, stage);
                        continue;
                    }
                    xs[nb] = xt[a];
                }
                ins[nb] = in[v];
                ks[nb] = k[stage][a];
                st[nb] = a;   /* block slot -> running index */
                ++nb;
            }
            int ds[HS_LANE_VEHICLES];
            if (nb > 0) hs_derivative_block(m, kernel, work, nb, xs, ins, ks, 1, ds);
            for (int b = 0; b < nb; ++b)
                if (ds[b] != HS_OK) {
                    const int v = idx[st[b]];
                    status[v] = stage == 0 ? ds[b] : diverged(ds[b]);
                }
        }
        /* the result, checked on every limit */
        for (int a = 0; a < na; ++a) {
            const int v = idx[a];
            if (status[v] != HS_OK) continue;
            hs_rk4_sum_lanes(kernel, nx, x[v], dt / 6.0, k[0][a], k[1][a], k[2][a], k[3][a],
                             xt[a]);
            const int e = hs_envelope_check(m, xt[a], in[v], &vv[v]);
            if (e != HS_OK) {
                status[v] = at_stage(&vv[v], e, 4);
                continue;
            }
            memcpy(x[v], xt[a], (size_t)nx * sizeof *xt[a]);
            *t[v] = *t[v] + dt;
        }
    }
}
