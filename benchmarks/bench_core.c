/*
 * bench_core.c - cost of hs_derivative and hs_step for one vehicle, from C,
 * with the share of the components.  Run by benchmarks/bench_core.py, which
 * builds it from the core sources; prints one JSON object.
 */
#define _POSIX_C_SOURCE 199309L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "helisim.h"
#include "flaplag_gen.h"
#include "inflow.h"

#include <math.h>

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static double sink = 0.0;

/* ns per hs_derivative call for a model with the given components and inflow */
static double time_derivative(const hs_params_t *p, unsigned comp, int inflow, long n)
{
    hs_options_t opt;
    hs_options_default(&opt);
    opt.components = comp;
    opt.inflow = inflow;
    hs_model_t *m = NULL;
    if (hs_model_create(p, &opt, &m, NULL, 0) != HS_OK) exit(1);
    double x[HS_NX_MAX] = {0}, xd[HS_NX_MAX];
    x[HS_OMEGA] = p->Omega_nom;
    x[HS_U] = 5.0;
    x[HS_P] = 0.1; x[HS_Q] = -0.05; x[HS_R] = 0.02;
    x[HS_LAMBDA_0] = 0.03;
    x[HS_X_BLADE0 + HS_BL_BETA] = 0.02;
    hs_input_t in;
    memset(&in, 0, sizeof in);
    in.controls[HS_THETA_0] = 0.08;
    /* best of 5 repetitions: the least disturbed by the rest of the machine */
    double best = 1e300;
    for (int rep = 0; rep < 5; ++rep) {
        double t0 = now();
        for (long i = 0; i < n; ++i) {
            x[HS_PSI_ROTOR] = 1e-3 * (double)(i & 1023);   /* defeat hoisting */
            hs_derivative(m, 0.0, x, &in, xd);
            sink += xd[HS_P];
        }
        double dt = now() - t0;
        if (dt < best) best = dt;
    }
    hs_model_free(m);
    return 1e9 * best / (double)n;
}

/* The hover trim of the full model at 30 m (hs_trim's defaults): its periodic
 * state in x, its controls in in.  Exits on failure. */
static void hover_trim(const hs_model_t *m, double *x, hs_input_t *in)
{
    hs_trim_spec_t spec;
    hs_trim_spec_default(&spec);
    hs_trim_result_t res;
    if (hs_trim(m, &spec, &res) != HS_OK) {
        fprintf(stderr, "bench_core: hover trim failed\n");
        exit(1);
    }
    memcpy(x, res.x, sizeof res.x);
    memset(in, 0, sizeof *in);
    for (int i = 0; i < HS_NU; ++i) in->controls[i] = res.controls[i];
}

/* ns per RK4 step of the full model from its hover trim: the representative
 * flight condition (the batch benchmark's) */
static double time_step_hover(const hs_params_t *p, long ns)
{
    hs_model_t *m = NULL;
    if (hs_model_create(p, NULL, &m, NULL, 0) != HS_OK) exit(1);
    double x0[HS_NX_MAX], x[HS_NX_MAX];
    hs_input_t in;
    hover_trim(m, x0, &in);
    double best = 1e300;
    for (int rep = 0; rep < 5; ++rep) {
        memcpy(x, x0, sizeof x);
        double t = 0.0, t0 = now();
        for (long i = 0; i < ns; ++i) hs_step(m, &t, x, &in, 0.0, 1);
        double dt = now() - t0;
        if (dt < best) best = dt;
        sink += x[HS_P];
    }
    hs_model_free(m);
    return 1e9 * best / (double)ns;
}

/* n derivatives (or RK4 steps) of the full model and nothing else: run under
 * valgrind --tool=callgrind by bench_core.py, which takes the difference of two
 * n to count the instructions of one call (robust on a loaded machine). */
static int count_only(const hs_params_t *p, long n, int steps)
{
    hs_model_t *m = NULL;
    if (hs_model_create(p, NULL, &m, NULL, 0) != HS_OK) return 1;
    double x[HS_NX_MAX] = {0}, xd[HS_NX_MAX];
    x[HS_OMEGA] = p->Omega_nom;
    x[HS_U] = 5.0;
    x[HS_P] = 0.1; x[HS_Q] = -0.05; x[HS_R] = 0.02;
    x[HS_LAMBDA_0] = 0.03;
    x[HS_X_BLADE0 + HS_BL_BETA] = 0.02;
    x[HS_X_Z] = -30.0;
    hs_input_t in;
    memset(&in, 0, sizeof in);
    in.controls[HS_THETA_0] = 0.08;
    if (steps == 2) hover_trim(m, x, &in);   /* steps from the hover trim */
    double t = 0.0;
    for (long i = 0; i < n; ++i) {
        if (steps) {
            hs_step(m, &t, x, &in, 0.0, 1);
        } else {
            x[HS_PSI_ROTOR] = 1e-3 * (double)(i & 1023);
            hs_derivative(m, 0.0, x, &in, xd);
            sink += xd[HS_P];
        }
    }
    printf("{\"n\": %ld, \"checksum\": %.3e}\n", n, sink + x[HS_P]);
    hs_model_free(m);
    return 0;
}

/* n RK4 steps of a batch of 64 vehicles at the hover trim on one thread with
 * the widest vector kernel this CPU (or valgrind's emulation of it) runs:
 * for callgrind, per vehicle-step the vector path's instructions. */
static int count_batch(const hs_params_t *p, long n)
{
    enum { NV = 64 };
    hs_model_t *m = NULL;
    if (hs_model_create(p, NULL, &m, NULL, 0) != HS_OK) return 1;
    double x[HS_NX_MAX];
    hs_input_t in;
    hover_trim(m, x, &in);
    hs_batch_t *b = NULL;
    if (hs_batch_create(m, NV, 1, &b) != HS_OK) return 1;
    if (hs_batch_set_kernel(b, HS_KERNEL_AUTO) != HS_OK) return 1;
    double U[NV * HS_NU];
    for (int i = 0; i < NV; ++i) {
        hs_batch_reset(b, i, x, 0.0);
        for (int j = 0; j < HS_NU; ++j) U[i * HS_NU + j] = in.controls[j];
    }
    int failed = 0;
    for (long i = 0; i < n; ++i)
        hs_batch_step(b, U, NULL, NULL, NULL, NULL, NULL, 0.0, 1, &failed);
    printf("{\"n\": %ld, \"kernel\": \"%s\", \"failed\": %d}\n", n,
           hs_kernel_name(hs_batch_kernel(b)), failed);
    hs_batch_free(b);
    hs_model_free(m);
    return failed != 0;
}

int main(int argc, char **argv)
{
    long n = argc > 1 ? atol(argv[1]) : 40000;
    hs_params_t p;
    hs_params_trex(&p);
    if (argc > 2 && strcmp(argv[2], "count-derivative") == 0) return count_only(&p, n, 0);
    if (argc > 2 && strcmp(argv[2], "count-step") == 0) return count_only(&p, n, 1);
    if (argc > 2 && strcmp(argv[2], "count-step-hover") == 0) return count_only(&p, n, 2);
    if (argc > 2 && strcmp(argv[2], "count-batch") == 0) return count_batch(&p, n);

    const unsigned D = HS_COMP_DEFAULT;
    const int DYN = HS_INFLOW_DYNAMIC;
    const double full = time_derivative(&p, D, DYN, n);
    const double uniform = time_derivative(&p, D, HS_INFLOW_UNIFORM, n / 4 + 1);
    const double no_aero = time_derivative(&p, D & ~(unsigned)HS_COMP_ROTOR_AERO, DYN, n);
    const double no_tr = time_derivative(&p, D & ~(unsigned)HS_COMP_TAIL_ROTOR, DYN, n);
    const double no_fus = time_derivative(&p, D & ~(unsigned)HS_COMP_FUSELAGE, DYN, n);
    const double no_dyn = time_derivative(&p, D & ~(unsigned)HS_COMP_ROTOR_DYNAMICS, DYN, n);
    const double with_act = time_derivative(&p, D | HS_COMP_ACTUATORS | HS_COMP_GROUND_CONTACT, DYN, n);
    const double rigid = time_derivative(&p, HS_COMP_RIGID_BODY, DYN, n * 10);

    /* the generated flap-lag code alone, as the derivative calls it per blade:
     * hs_blade_dynamics_terms (the Lagrange terms and the inertial load from one
     * evaluation of the kinematic pieces; sin/cos come from the kinematics) */
    hs_flaplag_in_t fi;
    memset(&fi, 0, sizeof fi);
    fi.e_P = 0.03; fi.e_L = 0.06; fi.e_F = 0.01; fi.M_bl = 0.2875; fi.C0 = 0.115;
    fi.I_beta = 0.0613; fi.Gamma = -1.0; fi.z_H = -0.213; fi.Omega = 141.37;
    fi.theta = 0.08; fi.u = 5.0;
    hs_flaplag_out_t fo;
    hs_blade_inertia_t bi;
    double t0 = now();
    for (long i = 0; i < n; ++i) {
        fi.psi = 1e-3 * (double)(i & 1023);
        hs_fl_trig_t sc;
        hs_flaplag_trig(&fi, &sc);   /* in the derivative these come with the kinematics */
        hs_blade_dynamics_terms(&fi, &sc, &fo, &bi);
        sink += fo.F1 + bi.L0[0] + bi.Lacc[6][5];
    }
    const double gen_per_blade = 1e9 * (now() - t0) / (double)n;

    /* the dynamic-inflow update alone (Pitt-Peters with Johnson's VRS model) */
    double lam[3] = {0.03, 0.001, 0.005}, dl[3];
    t0 = now();
    for (long i = 0; i < n; ++i) {
        const double mu_x = 0.05 + 1e-6 * (double)(i & 1023), mu_y = 0.01;
        const double V_T = hs_inflow_vt_eff(sqrt(mu_x * mu_x + mu_y * mu_y), -0.02, 0.0019);
        hs_inflow_dynamic_rates(lam, mu_x, mu_y, -0.02, 0.0019, 1e-5, 2e-5, -1, 1.0, 141.37, V_T,
                                dl);
        sink += dl[0];
    }
    const double inflow_ns = 1e9 * (now() - t0) / (double)n;

    const double step_hover = time_step_hover(&p, n / 4 > 0 ? n / 4 : 1);

    /* RK4 step of the full model from rest (falling from 30 m) */
    hs_model_t *m = NULL;
    if (hs_model_create(&p, NULL, &m, NULL, 0) != HS_OK) return 1;
    double x[HS_NX_MAX] = {0};
    x[HS_OMEGA] = p.Omega_nom;
    x[HS_X_Z] = -30.0;
    hs_input_t in;
    memset(&in, 0, sizeof in);
    in.controls[HS_THETA_0] = 0.075;
    double t = 0.0;
    long ns = n / 4 > 0 ? n / 4 : 1;
    t0 = now();
    for (long i = 0; i < ns; ++i) hs_step(m, &t, x, &in, 0.0, 1);
    const double step = 1e9 * (now() - t0) / (double)ns;
    hs_model_free(m);

    printf("{\"derivative_ns\": %.1f, \"derivative_uniform_inflow_ns\": %.1f, "
           "\"derivative_no_rotor_aero_ns\": %.1f, \"derivative_no_tail_rotor_ns\": %.1f, "
           "\"derivative_no_fuselage_ns\": %.1f, \"derivative_no_blade_dynamics_ns\": %.1f, "
           "\"derivative_with_actuators_ground_ns\": %.1f, "
           "\"derivative_rigid_body_only_ns\": %.1f, \"flaplag_generated_per_blade_ns\": %.1f, "
           "\"flaplag_generated_share\": %.4f, \"inflow_update_ns\": %.1f, \"step_ns\": %.1f, "
           "\"step_hover_ns\": %.1f, "
           "\"n\": %ld, \"checksum\": %.3e}\n",
           full, uniform, no_aero, no_tr, no_fus, no_dyn, with_act, rigid, gen_per_blade,
           2.0 * gen_per_blade / full, inflow_ns, step, step_hover, n, sink + x[HS_PSI]);
    return 0;
}
