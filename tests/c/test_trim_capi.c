/*
 * test_trim_capi.c - trim, periodic averaging and blade kinematics used from C
 * alone.  Built and run by tests/test_c_trim.py; prints the hover trim as
 * "key=value" lines for the Python side to compare with helisim.trim, one
 * line per failed check, and a closing "N passed, N failed" line; exits
 * non-zero on any failure.
 */
#include <math.h>
#include <stdio.h>

#include "helisim.h"

#include "check.h"

#define PI 3.14159265358979323846

int main(void)
{
    hs_params_t p;
    hs_model_t *m = NULL;
    char msg[256];
    CHECK(hs_params_trex(&p) == HS_OK, "T-REX parameters");
    CHECK(hs_model_create(&p, NULL, &m, msg, sizeof msg) == HS_OK && m != NULL, "model");
    if (m == NULL) {
        printf("%d passed, %d failed\n", passed, failed);
        return 1;
    }

    /* hover trim at 30 m with the defaults */
    hs_trim_spec_t spec;
    hs_trim_spec_default(&spec);
    hs_trim_result_t res;
    int st = hs_trim(m, &spec, &res);
    CHECK(st == HS_OK, "hover trim converges");
    CHECK(res.residual_norm < spec.tol, "residual below the tolerance");
    /* thrust balances the weight within 2 % (fuselage download and tail rotor small) */
    CHECK(fabs(res.thrust - p.mass * p.g) < 0.02 * p.mass * p.g, "thrust ~ weight");
    CHECK(res.power > 0.0 && res.iterations > 0 && res.n_unknowns == 6, "power, iterations");
    printf("theta_0=%.12e\ntheta_1c=%.12e\ntheta_1s=%.12e\ntheta_TR=%.12e\nphi=%.12e\n"
           "theta=%.12e\npower=%.12e\n",
           res.controls[0], res.controls[1], res.controls[2], res.controls[3], res.phi,
           res.theta, res.power);

    /* periodic average at the trimmed state: the averaged accelerations vanish */
    hs_input_t in = {{0}, {0}, {0}, {0}, 0};
    for (int i = 0; i < HS_NU; ++i) in.controls[i] = res.controls[i];
    double x[HS_NX_MAX];
    const int nx = hs_model_nx(m);
    for (int i = 0; i < nx; ++i) x[i] = res.x[i];
    hs_average_t avg;
    st = hs_periodic_average(m, x, &in, 2, 1, NULL, NULL, &avg);
    CHECK(st == HS_OK, "periodic average");
    double amax = 0.0;
    for (int i = HS_P; i <= HS_R; ++i) amax = fmax(amax, fabs(avg.xdot[i]));
    CHECK(amax < 10.0 * spec.tol, "averaged angular accelerations vanish at the trim");
    CHECK(fabs(avg.thrust - res.thrust) < 1e-3 * res.thrust, "average thrust = trim thrust");
    /* rotor speed 0 is rejected */
    x[HS_OMEGA] = 0.0;
    CHECK(hs_periodic_average(m, x, &in, 2, 1, NULL, NULL, &avg) == HS_EINVAL, "Omega = 0 rejected");

    /* blade kinematics: the two blades are pi apart; the blade frame is orthonormal */
    hs_blade_kin_t k0, k1;
    CHECK(hs_blade_kinematics(m, res.x, &in, 0, &k0) == HS_OK, "blade 0");
    CHECK(hs_blade_kinematics(m, res.x, &in, 1, &k1) == HS_OK, "blade 1");
    CHECK(fabs(remainder(k1.psi - k0.psi - PI, 2.0 * PI)) < 1e-12, "blades pi apart");
    double err = 0.0;
    for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) {
            double dot = 0.0;
            for (int i = 0; i < 3; ++i) dot += k0.T_bl[3 * i + a] * k0.T_bl[3 * i + b];
            err = fmax(err, fabs(dot - (a == b ? 1.0 : 0.0)));
        }
    CHECK(err < 1e-12, "blade frame orthonormal");
    /* the span direction P1 is the blade frame's second column (span along y) */
    double e1 = 0.0;
    for (int i = 0; i < 3; ++i) e1 = fmax(e1, fabs(k0.P1[i] - k0.T_bl[3 * i + 1]));
    CHECK(e1 < 1e-12, "P1 = span axis");
    CHECK(hs_blade_kinematics(m, res.x, &in, p.N_b, &k0) == HS_EINVAL, "blade index out of range");

    hs_model_free(m);
    printf("%d passed, %d failed\n", passed, failed);
    return failed ? 1 : 0;
}
