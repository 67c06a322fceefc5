/*
 * bench_envelope.c - cost of the envelope checks against the RK4 step they guard
 * (built and run by benchmarks/bench_envelope.py).  Prints one JSON object:
 * best-of-repeats ns per call of hs_envelope_check (still air and in wind),
 * hs_step (one RK4 step with its envelope checks) and hs_rk4_step.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "helisim.h"

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static volatile double sink;

int main(int argc, char **argv)
{
    long n = argc > 1 ? atol(argv[1]) : 20000;
    int reps = argc > 2 ? atoi(argv[2]) : 7;
    hs_params_t p;
    hs_params_trex(&p);
    hs_model_t *m = NULL;
    if (hs_model_create(&p, NULL, &m, NULL, 0) != HS_OK) return 1;
    double x0[HS_NX_MAX] = {0}, x[HS_NX_MAX], xn[HS_NX_MAX];
    x0[HS_OMEGA] = p.Omega_nom;
    x0[HS_X_Z] = -30.0;
    x0[HS_LAMBDA_0] = 0.05;
    x0[HS_U] = 10.0;
    hs_input_t in, wind;
    memset(&in, 0, sizeof in);
    in.controls[HS_THETA_0] = 0.075;
    wind = in;
    wind.wind_E[0] = 3.0;
    double best[4] = {1e30, 1e30, 1e30, 1e30};
    int bad = 0;
    for (int r = 0; r < reps; ++r) {
        double t0 = now();
        for (long i = 0; i < 50 * n; ++i) {
            x0[HS_U] = 10.0 + 1e-9 * (double)(i & 7);
            bad |= hs_envelope_check(m, x0, &in, NULL);
        }
        double c = 1e9 * (now() - t0) / (50.0 * (double)n);
        if (c < best[0]) best[0] = c;
        t0 = now();
        for (long i = 0; i < 50 * n; ++i) {
            x0[HS_U] = 10.0 + 1e-9 * (double)(i & 7);
            bad |= hs_envelope_check(m, x0, &wind, NULL);
        }
        c = 1e9 * (now() - t0) / (50.0 * (double)n);
        if (c < best[1]) best[1] = c;
        x0[HS_U] = 10.0;
        t0 = now();
        for (long i = 0; i < n; ++i) {
            memcpy(x, x0, sizeof x);
            double t = 0.0;
            bad |= hs_step(m, &t, x, &in, 0.0, 1);
            sink += x[HS_U];
        }
        c = 1e9 * (now() - t0) / (double)n;
        if (c < best[2]) best[2] = c;
        t0 = now();
        for (long i = 0; i < n; ++i) {
            bad |= hs_rk4_step(m, 0.0, x0, &in, hs_model_derived(m)->dt_default, xn, NULL);
            sink += xn[HS_U];
        }
        c = 1e9 * (now() - t0) / (double)n;
        if (c < best[3]) best[3] = c;
    }
    hs_model_free(m);
    printf("{\"envelope_check_ns\": %.1f, \"envelope_check_wind_ns\": %.1f, \"step_ns\": %.1f, "
           "\"rk4_step_ns\": %.1f, \"n\": %ld, \"repeats\": %d, \"status\": %d}\n",
           best[0], best[1], best[2], best[3], n, reps, bad);
    return bad != 0;
}
