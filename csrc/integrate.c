/*
 * integrate.c - fixed-step classical Runge-Kutta (RK4) integration of the
 * model.  The default step is 1/24 of a main-rotor revolution at the nominal
 * rotor speed, the paper's setting (Section 7.2).  Stack buffers only: no
 * allocation, safe to call concurrently on one shared model.
 */
#include "helisim.h"
#include "model.h"

#include <math.h>
#include <string.h>

/* A non-finite stage state (finite x, finite input) is a divergence. */
static int diverged(int st)
{
    return st == HS_ENONFINITE ? HS_EDIVERGED : st;
}

int hs_step(const hs_model_t *m, double *t, double *x, const hs_input_t *in,
            double dt, int nsteps)
{
    if (m == NULL || t == NULL || x == NULL || in == NULL || nsteps < 0) return HS_EINVAL;
    if (!isfinite(dt) || !isfinite(*t)) return HS_ENONFINITE;
    if (dt <= 0.0) dt = m->d.dt_default;
    const int nx = m->d.nx;
    double k1[HS_NX_MAX], k2[HS_NX_MAX], k3[HS_NX_MAX], k4[HS_NX_MAX], xt[HS_NX_MAX];
    double xn[HS_NX_MAX];

    for (int s = 0; s < nsteps; ++s) {
        const double t0 = *t;
        int st = hs_derivative(m, t0, x, in, k1);
        /* only the caller's x, input and t can be non-finite at the first
         * evaluation; later a non-finite stage state or time is a divergence */
        if (st == HS_ENONFINITE && s > 0) st = HS_EDIVERGED;
        if (st != HS_OK) return st;
        for (int i = 0; i < nx; ++i) xt[i] = x[i] + 0.5 * dt * k1[i];
        if ((st = hs_derivative(m, t0 + 0.5 * dt, xt, in, k2)) != HS_OK) return diverged(st);
        for (int i = 0; i < nx; ++i) xt[i] = x[i] + 0.5 * dt * k2[i];
        if ((st = hs_derivative(m, t0 + 0.5 * dt, xt, in, k3)) != HS_OK) return diverged(st);
        for (int i = 0; i < nx; ++i) xt[i] = x[i] + dt * k3[i];
        if ((st = hs_derivative(m, t0 + dt, xt, in, k4)) != HS_OK) return diverged(st);
        for (int i = 0; i < nx; ++i) {
            xn[i] = x[i] + dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            if (!isfinite(xn[i])) return HS_EDIVERGED;
        }
        memcpy(x, xn, (size_t)nx * sizeof *x);
        *t = t0 + dt;
    }
    return HS_OK;
}
