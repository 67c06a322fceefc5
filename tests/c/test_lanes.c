/*
 * test_lanes.c - the vector kernels' pieces (csrc/lanes.c) from C:
 * - the blade-element lanes (blade_element_lanes.inc), every kernel, against
 *   the sections evaluated one at a time with libm and hs_airfoil_eval;
 * - their own atan2 and log (lane_math.h)
 *   against libm's, which are within an ulp of the exact values: every
 *   quadrant, signed zeros, both magnitude orders, near the octant and
 *   half-angle boundaries, and the Reynolds-number range the kernel takes the
 *   log of (and beyond);
 * - the generated flap-lag kernels in lanes (flaplag_gen.inc), every kernel,
 *   against the one-blade hs_blade_dynamics_terms bit for bit;
 * - the lanes' linear solve (dense_solve_lanes.inc), every kernel this CPU
 *   runs, against hs_bordered_solve (dense systems: hs_dense_solve) bit for
 *   bit on random systems that need pivoting, with a singular lane flagged
 *   among regular ones;
 * - the lanes' induced inflow (inflow_lanes.inc), every kernel, against
 *   hs_inflow_lambda_emp bit for bit: hover, climb, forward flight (the
 *   lanes' own arithmetic), the vortex-ring state, windmill brake, zero
 *   in-plane speed, zero and negative thrust and the far field (handed to
 *   hs_inflow_lambda_emp), mixed in one call;
 * - the lanes' dynamic-inflow rates (inflow_lanes.inc), every kernel, against
 *   hs_inflow_dynamic_rates bit for bit, and that against its composition
 *   from the public rotations and hs_inflow_pp_rhs;
 * - the lanes' sine and cosine (trig_lanes.inc), every kernel, within 2 ulp
 *   of libm's over |x| <= 1.6e6 (random, tiny, near multiples of pi/2,
 *   signed zero) and as libm's beyond it and for inf and NaN;
 * - the rotor loads lanes (rotor_loads_lanes.inc), every kernel: a block
 *   against each vehicle alone and against the expressions written out;
 * - the fuselage lanes (fuselage_lanes.inc), every kernel, against
 *   hs_fuselage_loads bit for bit, and both against the loads from libm's
 *   angles and hs_fuselage_coeffs.
 * - the state arithmetic (state_lanes.inc), every kernel: the finiteness
 *   check against hs_all_finite (an inf or NaN at every place, every length
 *   to 40), the RK4 stage state and result against integrate.c's expressions
 *   written out, bit for bit;
 * - one block work area shared by two models of different hub geometry and
 *   hinge offsets, in turns: each model's block derivatives bit for bit its
 *   hs_derivative's (the blade lanes' model rows are kept between calls only
 *   while the model's values are the same).
 * Built and run by tests/test_batch.py; prints the worst errors in ulp of the
 * libm value and "N passed, N failed"; exits non-zero on any failure.
 */
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "lanes.h"
#include "flaplag_gen.h"
#include "model.h"
#include "dense_solve.h"
#include "inflow.h"
#include "fuselage.h"

#include "check.h"

/* |a - b| in units of the last place of b (b finite, nonzero). */
static double ulps(double a, double b)
{
    return fabs(a - b) / (nextafter(fabs(b), INFINITY) - fabs(b));
}

/* a tiny deterministic generator (xorshift64*) */
static uint64_t rng = 0x9E3779B97F4A7C15u;
static double uniform(void)
{
    rng ^= rng >> 12;
    rng ^= rng << 25;
    rng ^= rng >> 27;
    return (double)((rng * 2685821657736338717u) >> 11) * 0x1.0p-53;
}

int main(void)
{
    /* atan2: 1e6 random directions with magnitudes over 1e-150..1e150, plus the
     * angles of the octant boundaries (y/x = +-1) and the axes */
    double worst_atan2 = 0.0;
    int exact_specials = 1;
    for (int i = 0; i < 1000000; ++i) {
        const double ang = (2.0 * uniform() - 1.0) * 3.14159265358979323846;
        const double mag = pow(10.0, 300.0 * uniform() - 150.0);
        const double y = mag * sin(ang), x = mag * cos(ang);
        const double ref = atan2(y, x), got = hs_be_atan2(y, x);
        if (ref != 0.0) {
            const double e = ulps(got, ref);
            worst_atan2 = e > worst_atan2 ? e : worst_atan2;
        }
    }
    const double sp[][2] = {{0.0, 1.0}, {-0.0, 1.0}, {0.0, -1.0}, {-0.0, -1.0}, {1.0, 0.0},
                            {-1.0, 0.0}, {1.0, 1.0}, {-1.0, 1.0}, {1.0, -1.0}, {-1.0, -1.0},
                            {0.0, 0.0}, {-0.0, 0.0}, {0.0, -0.0}, {-0.0, -0.0}, {3.0, 3.0}};
    for (size_t i = 0; i < sizeof sp / sizeof sp[0]; ++i) {
        const double ref = atan2(sp[i][0], sp[i][1]), got = hs_be_atan2(sp[i][0], sp[i][1]);
        /* the same value and the same sign (signed zeros, +-pi) */
        exact_specials &= (ref == 0.0 ? got == 0.0 : ulps(got, ref) <= 1.0)
                          && signbit(got) == signbit(ref);
    }
    /* either side of the reduction at y/x = tan(pi/8), both magnitude orders */
    for (int i = -40; i <= 40; ++i) {
        double t = 0.41421356237309503;
        for (int j = 0; j < (i < 0 ? -i : i); ++j) t = nextafter(t, i < 0 ? 0.0 : 1.0);
        const double pts[4][2] = {{t, 1.0}, {1.0, t}, {-t, -1.0}, {1.0, -t}};
        for (int j = 0; j < 4; ++j) {
            const double e = ulps(hs_be_atan2(pts[j][0], pts[j][1]), atan2(pts[j][0], pts[j][1]));
            worst_atan2 = e > worst_atan2 ? e : worst_atan2;
        }
    }
    printf("atan2: worst %.2f ulp\n", worst_atan2);
    /* 4 ulp: the one division (1 ulp), the shift by pi/4 beyond tan(pi/8), the
     * reflections about pi/2 and pi (half an ulp each) and a polynomial summed in
     * double; measured 2.0 at worst over these samples */
    CHECK(worst_atan2 <= 4.0, "atan2 within 4 ulp of libm");
    CHECK(exact_specials, "atan2: axes, diagonals and signed zeros as libm");

    /* log: 1e6 random values over 1e-300..1e300, the kernel's range (Re 1e-159..1e9
     * and beyond), and powers of two and their neighbours */
    double worst_log = 0.0;
    for (int i = 0; i < 1000000; ++i) {
        const double x = pow(10.0, 600.0 * uniform() - 300.0);
        const double ref = log(x);
        if (ref != 0.0) {
            const double e = ulps(hs_be_log(x), ref);
            worst_log = e > worst_log ? e : worst_log;
        }
    }
    int pow2_ok = 1;
    for (int k = -1000; k <= 1000; ++k) {
        const double x = ldexp(1.0, k);
        const double xs[3] = {nextafter(x, 0.0), x, nextafter(x, INFINITY)};
        for (int j = 0; j < 3; ++j) {
            const double ref = log(xs[j]), got = hs_be_log(xs[j]);
            pow2_ok &= ref == 0.0 ? fabs(got) <= 4.5e-16 : ulps(got, ref) <= 4.0;
        }
    }
    printf("log: worst %.2f ulp\n", worst_log);
    /* 4 ulp: the division (m - 1)/(m + 1), the polynomial and the exponent term; measured
     * 2.0 at worst over these samples */
    CHECK(worst_log <= 4.0, "log within 4 ulp of libm");
    CHECK(pow2_ok, "log at powers of two and their neighbours");
    CHECK(hs_be_log(INFINITY) > 700.0, "log(inf): above every table Reynolds number");
    /* the lanes' solve: dense systems of sizes 1, 11 (two blades) and
     * HS_DENSE_MAXN, and bordered ones of two, four and eight blades (border 7),
     * random entries in [-1, 1] (pivoting needed in the blocks and in the
     * border), nl = all lanes and fewer (whole and partial vectors) */
    static hs_lu_lanes_t S;
    const int kernels[3] = {HS_KERNEL_GENERIC, HS_KERNEL_AVX2, HS_KERNEL_AVX512};
    const int sizes[6] = {1, 11, HS_DENSE_MAXN, 11, 15, 23};
    const int borders[6] = {1, 11, HS_DENSE_MAXN, 7, 7, 7};
    int same = 1, swaps = 0, block_swaps = 0, singular_ok = 1;
    for (int kk = 0; kk < 3; ++kk) {
        if (!hs_kernel_available(kernels[kk])) continue;
        for (int si = 0; si < 6; ++si)
            for (int rep = 0; rep < 20; ++rep) {
                const int n = sizes[si], n0 = borders[si];
                /* every lane, a partial last vector, one vector, partial second
                 * and third vectors, and too few for the lanes */
                const int nls[6] = {HS_LANE_VEHICLES, HS_LANE_VEHICLES - 3, 8, 13, 17, 5};
                const int nl = nls[rep % 6];
                static double A[HS_LANE_VEHICLES][HS_DENSE_MAXN * HS_DENSE_MAXN];
                static double bb[HS_LANE_VEHICLES][HS_DENSE_MAXN];
                S.n = n;
                S.n0 = n0;
                S.nl = nl;
                for (int l = 0; l < nl; ++l)
                    for (int i = 0; i < n; ++i) {
                        for (int j = 0; j < n; ++j)
                            A[l][i * n + j] = S.A[((size_t)i * n + j) * HS_LANE_VEHICLES + l] =
                                2.0 * uniform() - 1.0;
                        bb[l][i] = S.b[(size_t)i * HS_LANE_VEHICLES + l] = 2.0 * uniform() - 1.0;
                    }
                /* lane 2 singular: column 0 all zero, or (bordered) its last block's
                 * first column */
                const int sing = rep == 4 ? 2 : -1, cs = n0 == n ? 0 : n - 2;
                if (sing >= 0)
                    for (int i = 0; i < n; ++i)
                        A[sing][i * n + cs] = S.A[((size_t)i * n + cs) * HS_LANE_VEHICLES + sing] = 0.0;
                for (int l = 0; l < nl; ++l) {   /* would the scalar solve swap rows? */
                    swaps += n0 > 1 && fabs(A[l][n0]) > fabs(A[l][0]);
                    block_swaps += n > n0 && fabs(A[l][(n0 + 1) * n + n0]) > fabs(A[l][n0 * n + n0]);
                }
                hs_lu_lanes_solve(kernels[kk], &S);
                for (int l = 0; l < nl; ++l) {
                    const int st = hs_bordered_solve(n0, (n - n0) / 2, A[l], bb[l]);
                    if (l == sing) {
                        singular_ok &= st == HS_ESINGULAR && S.status[l] == HS_ESINGULAR;
                        continue;
                    }
                    same &= st == HS_OK && S.status[l] == HS_OK;
                    for (int i = 0; i < n; ++i)
                        same &= memcmp(&bb[l][i], &S.b[(size_t)i * HS_LANE_VEHICLES + l],
                                       sizeof(double)) == 0;
                }
            }
    }
    /* the lanes' induced inflow: mu, mu_z, C drawn so that Johnson's normalised
     * speeds Vx = mu / lambda_h, Vz = mu_z / lambda_h cover every regime */
    int inflow_same = 1, vt_same = 1, n_fast = 0, n_other = 0;
    for (int kk = 0; kk < 3; ++kk) {
        if (!hs_kernel_available(kernels[kk])) continue;
        for (int rep = 0; rep < 4000; ++rep) {
            double mu[HS_LANE_VEHICLES], mz[HS_LANE_VEHICLES], C[HS_LANE_VEHICLES];
            double lam[HS_LANE_VEHICLES];
            const int n = 1 + rep % HS_LANE_VEHICLES;
            for (int l = 0; l < n; ++l) {
                const double ct = 1e-4 + 0.02 * uniform();
                const double lh = sqrt(0.5 * ct);
                const int kind = (int)(uniform() * 8.0);
                double vx = 3.0 * uniform(), vz = 6.0 * uniform() - 4.0;
                if (kind == 0) vx = 0.0;                       /* axial flow */
                if (kind == 1) vx *= 1e-4;                      /* hover */
                if (kind == 2) { vx *= 3e4; vz *= 3e4; }        /* far field */
                if (kind == 3) vz = -0.2 + 0.4 * uniform();     /* around VzD */
                mu[l] = (uniform() < 0.5 ? -1.0 : 1.0) * vx * lh;
                mz[l] = vz * lh;
                C[l] = kind == 4 ? 0.0 : (kind == 5 ? -ct : ct);
                const double Vz = (C[l] < 0.0 ? -mz[l] : mz[l]) / lh;
                if (C[l] != 0.0 && vx != 0.0 && vx < 1e4 && (Vz >= 0.0 || vx >= 0.95 || Vz >= -0.2))
                    ++n_fast;
                else
                    ++n_other;
            }
            hs_lambda_emp_lanes(kernels[kk], n, mu, mz, C, lam);
            for (int l = 0; l < n; ++l) {
                const double ref = hs_inflow_lambda_emp(mu[l], mz[l], C[l]);
                inflow_same &= memcmp(&ref, &lam[l], sizeof ref) == 0;
            }
            hs_vt_eff_lanes(kernels[kk], n, mu, mz, C, lam);
            for (int l = 0; l < n; ++l) {
                const double ref = hs_inflow_vt_eff(mu[l], mz[l], C[l]);
                vt_same &= memcmp(&ref, &lam[l], sizeof ref) == 0;
            }
        }
    }
    CHECK(n_fast > 10000 && n_other > 10000, "the inflow cases cover the lanes' and the other regimes");
    CHECK(inflow_same, "lanes' inflow == hs_inflow_lambda_emp bit for bit, every kernel");
    CHECK(vt_same, "lanes' V_T,eff == hs_inflow_vt_eff bit for bit, every kernel");
    /* the dynamic inflow's rates (hs_dyn_inflow_lanes), every kernel, against
     * hs_inflow_dynamic_rates bit for bit, and that against its composition
     * from the public pieces (hs_inflow_hub_to_wind, hs_inflow_pp_rhs,
     * hs_inflow_wind_to_hub: the rotations' own code): hover (no in-plane
     * flow), forward flight, descent, reverse thrust, and lanes the kernel
     * hands back (ok = 0): a tiny advance ratio (hypot's range), a huge one
     * (non-finite), k_ge = 0 (invalid) */
    int dyn_same = 1, dyn_composed = 1, n_dyn_ok = 0, n_dyn_other = 0;
    for (int kk = 0; kk < 3; ++kk) {
        if (!hs_kernel_available(kernels[kk])) continue;
        for (int rep = 0; rep < 2000; ++rep) {
            enum { L = HS_LANE_VEHICLES };
            double in[HS_DYN_N * L], out[3 * L];
            int ok[L];
            const int n = 1 + rep % L, Gamma = rep % 2 ? 1 : -1;
            for (int l = 0; l < n; ++l) {
                const int kind = (int)(uniform() * 16.0);
                double mux = 0.3 * (2.0 * uniform() - 1.0), muy = 0.3 * (2.0 * uniform() - 1.0);
                if (kind == 0) mux = muy = 0.0;
                if (kind == 1) { mux *= 1e-160; muy *= 1e-160; }
                if (kind == 2) mux *= 1e200;
                const double muz = 0.1 * (2.0 * uniform() - 1.0);
                const double CT = 0.008 * (2.0 * uniform() - 0.3);
                const double v[HS_DYN_N] = {
                    0.01 + 0.05 * uniform(), 0.01 * (2.0 * uniform() - 1.0),
                    0.01 * (2.0 * uniform() - 1.0), mux, muy, muz, CT,
                    1e-3 * (2.0 * uniform() - 1.0), 1e-3 * (2.0 * uniform() - 1.0),
                    kind == 3 ? 0.0 : 0.7 + 0.3 * uniform(), 100.0 + 100.0 * uniform(),
                    hs_inflow_vt_eff(sqrt(mux * mux + muy * muy), muz, CT)};
                for (int r = 0; r < HS_DYN_N; ++r) in[r * L + l] = v[r];
            }
            hs_dyn_inflow_lanes(kernels[kk], n, (double)Gamma, in, out, ok);
            for (int l = 0; l < n; ++l) {
#define IN(r) in[(r) * L + l]
                const double lam[3] = {IN(HS_DYN_L0), IN(HS_DYN_LS), IN(HS_DYN_LC)};
                double ref[3];
                const int st = hs_inflow_dynamic_rates(lam, IN(HS_DYN_MUX), IN(HS_DYN_MUY),
                                                       IN(HS_DYN_MUZ), IN(HS_DYN_CT),
                                                       IN(HS_DYN_CS), IN(HS_DYN_CC), Gamma,
                                                       IN(HS_DYN_KGE), IN(HS_DYN_OMEGA),
                                                       IN(HS_DYN_VT), ref);
                if (ok[l]) {
                    ++n_dyn_ok;
                    for (int i = 0; i < 3; ++i)
                        dyn_same &= st == HS_OK && memcmp(&ref[i], &out[i * L + l], sizeof ref[i]) == 0;
                } else {
                    ++n_dyn_other;
                }
                if (st != HS_OK) continue;
                const double mux = IN(HS_DYN_MUX), muy = IN(HS_DYN_MUY);
                double lw[3] = {lam[0], 0.0, 0.0}, Csw, Ccw, d[3], sh, ch;
                hs_inflow_hub_to_wind(mux, muy, Gamma, lam[1], lam[2], &lw[1], &lw[2]);
                hs_inflow_hub_to_wind(mux, muy, Gamma, IN(HS_DYN_CS), IN(HS_DYN_CC), &Csw, &Ccw);
                const int sp = hs_inflow_pp_rhs(lw, sqrt(mux * mux + muy * muy), IN(HS_DYN_MUZ),
                                                IN(HS_DYN_CT), -Csw, -Ccw, IN(HS_DYN_KGE),
                                                HS_INFLOW_VT_JOHNSON_MF, d);
                hs_inflow_wind_to_hub(mux, muy, Gamma, d[1], d[2], &sh, &ch);
                const double comp[3] = {IN(HS_DYN_OMEGA) * d[0], IN(HS_DYN_OMEGA) * sh,
                                        IN(HS_DYN_OMEGA) * ch};
                dyn_composed &= sp == HS_OK && memcmp(comp, ref, sizeof comp) == 0;
#undef IN
            }
        }
    }
    CHECK(n_dyn_ok > 10000 && n_dyn_other > 1000,
          "the dynamic-inflow cases cover the lanes' and the handed-back ones");
    CHECK(dyn_same, "lanes' dynamic-inflow rates == hs_inflow_dynamic_rates bit for bit, every kernel");
    CHECK(dyn_composed, "hs_inflow_dynamic_rates == its composition from the rotations and hs_inflow_pp_rhs");
    /* the lanes' sine and cosine */
    double worst_sc = 0.0;
    int sc_same_kernels = 1, sc_specials = 1;
    {
        enum { NT = 4096 };
        static double xs[NT], s0[NT], c0[NT], s1[NT], c1[NT];
        for (int i = 0; i < NT; ++i) {
            const int kind = i % 6;
            double xv = (2.0 * uniform() - 1.0) * 1.6e6;
            if (kind == 1) xv = (2.0 * uniform() - 1.0) * 10.0;
            if (kind == 2) xv = (2.0 * uniform() - 1.0) * 1e-8;
            if (kind == 3) xv = floor((2.0 * uniform() - 1.0) * 1e5) * 1.5707963267948966
                                + (2.0 * uniform() - 1.0) * 1e-6;   /* near k pi/2 */
            if (kind == 4) xv = (2.0 * uniform() - 1.0) * 800.0;    /* rotor azimuths */
            xs[i] = xv;
        }
        hs_sincos_lanes(HS_KERNEL_GENERIC, NT, xs, s0, c0);
        for (int i = 0; i < NT; ++i) {
            const double rs = sin(xs[i]), rc = cos(xs[i]);
            /* ulps of the larger of |sin|, |cos| near a zero of the other: an
             * absolute error of an ulp of 1 there is what the reduction leaves */
            const double us = fabs(rs) > 1e-3 ? ulps(s0[i], rs) : fabs(s0[i] - rs) / 0x1p-52;
            const double uc = fabs(rc) > 1e-3 ? ulps(c0[i], rc) : fabs(c0[i] - rc) / 0x1p-52;
            if (us > worst_sc) worst_sc = us;
            if (uc > worst_sc) worst_sc = uc;
        }
        for (int kk = 1; kk < 3; ++kk) {
            if (!hs_kernel_available(kernels[kk])) continue;
            hs_sincos_lanes(kernels[kk], NT, xs, s1, c1);
            sc_same_kernels &= memcmp(s0, s1, sizeof s0) == 0 && memcmp(c0, c1, sizeof c0) == 0;
        }
        const double sp[6] = {0.0, -0.0, 2e6, -3e9, INFINITY, NAN};
        double ss[6], cc[6];
        hs_sincos_lanes(HS_KERNEL_GENERIC, 6, sp, ss, cc);
        sc_specials &= ss[0] == 0.0 && !signbit(ss[0]) && ss[1] == 0.0 && signbit(ss[1]);
        sc_specials &= cc[0] == 1.0 && cc[1] == 1.0;
        for (int i = 2; i < 4; ++i) sc_specials &= ss[i] == sin(sp[i]) && cc[i] == cos(sp[i]);
        sc_specials &= isnan(ss[4]) && isnan(cc[4]) && isnan(ss[5]) && isnan(cc[5]);
    }
    printf("sincos: worst %.2f ulp\n", worst_sc);
    /* measured 2.0 ulp here and over 4 million samples (|x| up to 1.6e6); 3 ulp is
     * the bound that a coefficient, quadrant or reduction slip cannot meet */
    CHECK(worst_sc <= 3.0, "lanes' sin and cos within 3 ulp of libm");
    CHECK(sc_same_kernels, "lanes' sin and cos: the same bits with every kernel");
    CHECK(sc_specials, "lanes' sin and cos: signed zero, beyond the range, inf and NaN");
    /* the blade-element lanes against the sections evaluated one by one with
     * libm's atan2 and log and hs_airfoil_eval (Eqs. 51-55): 8 blades of random
     * air velocity (every angle-of-attack quadrant, Reynolds numbers below,
     * inside and above the table's rows), every kernel */
    hs_params_t prm;
    hs_params_trex(&prm);
    hs_model_t *mod = NULL;
    char msg[256];
    CHECK(hs_model_create(&prm, NULL, &mod, msg, sizeof msg) == HS_OK, "model for the blade elements");
    double worst_be = 0.0;
    int be_same_kernels = 1, be_quadrants = 0;
    enum { NBL = 8, NBE = NBL * HS_BE_STATIONS };
    static _Alignas(64) double store[3][HS_BE_NARRAYS * NBE];
    for (int rep = 0; rep < 200 && mod != NULL; ++rep) {
        hs_be_lanes_t Lk[3];
        for (int kk = 0; kk < 3; ++kk) hs_be_lanes_bind(&Lk[kk], store[kk], NBE);
        hs_be_lanes_t *L0 = &Lk[0];
        for (int b = 0; b < NBL; ++b) {
            /* speeds from a few cm/s (Re below the table) to 300 m/s (above it) */
            const double sc = pow(10.0, 4.0 * uniform() - 1.5);
            const double in[9] = {sc * (2 * uniform() - 1), sc * (2 * uniform() - 1),
                                  sc * (2 * uniform() - 1) / 0.7, sc * (2 * uniform() - 1) / 0.7,
                                  2 * uniform() - 1, 2 * uniform() - 1,
                                  sc * uniform(), 0.1 * (2 * uniform() - 1), 0.1 * (2 * uniform() - 1)};
            for (int kk = 0; kk < 3; ++kk) {
                double *a[9] = {Lk[kk].U0x, Lk[kk].U0z, Lk[kk].U1x, Lk[kk].U1z, Lk[kk].Uzx,
                                Lk[kk].Uzz, Lk[kk].ORv, Lk[kk].lam0, Lk[kk].lam1};
                for (int st = 0; st < HS_BE_STATIONS; ++st)
                    for (int i = 0; i < 9; ++i) a[i][b * HS_BE_STATIONS + st] = in[i];
            }
        }
        for (int kk = 0; kk < 3; ++kk) {
            Lk[kk].n = rep % 2 ? NBE : NBE - 2 * HS_BE_STATIONS;   /* and a padded run */
            if (hs_kernel_available(kernels[kk])) hs_be_lanes_eval(mod, kernels[kk], &Lk[kk]);
        }
        const hs_params_t *pp = hs_model_params(mod);
        for (int l = 0; l < L0->n; ++l) {
            const double r = mod->be_r[l], ct = mod->be_ct[l], stw = mod->be_st[l];
            const double vi = L0->ORv[l] * (L0->lam0[l] + mod->be_xr[l] * L0->lam1[l]);
            const double Vx = L0->U0x[l] + r * L0->U1x[l] - vi * L0->Uzx[l];
            const double Vz = L0->U0z[l] + r * L0->U1z[l] - vi * L0->Uzz[l];
            const double vx = ct * Vx - stw * Vz, vz = stw * Vx + ct * Vz;
            const double V2 = vx * vx + vz * vz, V = sqrt(V2);
            const double alpha = atan2(vz, vx), re = pp->rho * V * pp->c_bl / pp->mu_air;
            be_quadrants |= 1 << ((vx < 0) + 2 * (vz < 0));
            double cl, cd;
            hs_airfoil_eval(&mod->af, alpha, re, &cl, &cd, NULL);
            const int lift = mod->be_lift[l] != 0.0;
            const double q = 0.5 * pp->rho * V2 * pp->c_bl, c = lift ? cl : cd;
            const double fsx = lift ? q * c * vz / V : -q * c * vx / V;
            const double fsz = lift ? -q * c * vx / V : -q * c * vz / V;
            const double rx = ct * fsx + stw * fsz, rz = -stw * fsx + ct * fsz;
            /* relative to the dynamic pressure times the chord (a coefficient of 1) */
            const double e = (fabs(L0->fx[l] - rx) + fabs(L0->fz[l] - rz)) / (q > 0.0 ? q : 1.0);
            worst_be = e > worst_be ? e : worst_be;
            for (int kk = 1; kk < 3; ++kk)
                if (hs_kernel_available(kernels[kk]))
                    be_same_kernels &= memcmp(&Lk[kk].fx[l], &L0->fx[l], sizeof(double)) == 0
                                       && memcmp(&Lk[kk].fz[l], &L0->fz[l], sizeof(double)) == 0;
        }
    }
    hs_model_free(mod);
    printf("blade elements: worst %.3g of q c\n", worst_be);
    /* 1e-13 of q c: the kernel's atan2 (2 ulp of an angle up to pi, 1e-15 rad,
     * 6e-14 of the table's 1-degree step) moves a coefficient by up to ~1e-14,
     * its log and reciprocals (1-2 ulp) by less; measured 8e-15.  A wrong station,
     * table, quadrant or interpolation weight is off by 1e-3 or more */
    CHECK(worst_be <= 1e-13, "blade-element lanes == the sections by libm and hs_airfoil_eval");
    CHECK(be_quadrants == 15, "blade elements: all four angle-of-attack quadrants sampled");
    CHECK(be_same_kernels, "blade-element lanes: the same bits with every kernel");
    /* the generated flap-lag kernels in lanes against the one-blade function, bit
     * for bit, every kernel: random inputs (angles over a revolution, rates and
     * accelerations of both signs), fewer lanes than the capacity */
    static double fl_store[HS_FL_LANES_NROWS * HS_FL_LANES_CAP];
    int fl_same = 1, fl_cases = 0;
    /* the row strides of the batch's blocks and of one vehicle (constants in
     * the kernels' loops), and another one (the loop with a run-time stride) */
    const size_t lds[3] = {HS_FL_LANES_CAP, HS_FL_LANES_ONE, 48};
    const int nls[3] = {40, HS_FL_LANES_ONE, 40};
    for (int kk = 0; kk < 3; ++kk)
        for (int s = 0; s < 3; ++s) {
            if (!hs_kernel_available(kernels[kk])) continue;
            hs_fl_lanes_t F;
            hs_fl_lanes_bind(&F, fl_store, lds[s]);
            hs_flaplag_in_t fin[40];
            hs_fl_trig_t fsc[40];
            F.n = nls[s];
            for (int l = 0; l < F.n; ++l) {
                double rv[sizeof(hs_flaplag_in_t) / sizeof(double)];   /* all doubles, no padding */
                for (size_t i = 0; i < sizeof rv / sizeof rv[0]; ++i) rv[i] = 2.0 * uniform() - 1.0;
                memcpy(&fin[l], rv, sizeof fin[l]);
                fin[l].Gamma = l % 2 ? 1.0 : -1.0;
                fin[l].psi = 6.283185307179586 * uniform();
                hs_flaplag_trig(&fin[l], &fsc[l]);
                hs_fl_lanes_put(&F, l, &fin[l], &fsc[l]);
            }
            hs_fl_lanes_eval(kernels[kk], &F);
            for (int l = 0; l < F.n; ++l) {
                hs_flaplag_out_t fo, fo2;
                hs_blade_inertia_t bi, bi2;
                hs_blade_dynamics_terms(&fin[l], &fsc[l], &fo, &bi);
                hs_fl_lanes_get(&F, l, &fo2, &bi2);
                fl_same &= memcmp(&fo, &fo2, sizeof fo) == 0 && memcmp(&bi, &bi2, sizeof bi) == 0;
                ++fl_cases;
            }
        }
    CHECK(fl_cases >= 88 && fl_same, "flap-lag lanes == hs_blade_dynamics_terms bit for bit, every kernel");
    /* the blade kinematics lanes: random blades (angles over a revolution,
     * rates, body motion, wind), the same bits at the three strides and with
     * every kernel; T_bl orthonormal and its span column P1 (the frames'
     * structure, DESIGN.md Section 4) */
    {
        enum { NB = 40 };
        static double bk_store[3][3][HS_BL_NROWS * HS_FL_LANES_CAP];
        static double bk_in[NB][HS_BL_WIND + 3], bk_ref[NB][40];
        for (int l = 0; l < NB; ++l) {
            for (int r = 0; r < HS_BL_WIND + 3; ++r) bk_in[l][r] = 2.0 * uniform() - 1.0;
            bk_in[l][6] = l % 2 ? 1.0 : -1.0;   /* Gamma */
            for (int a = 0; a < 4; ++a) {       /* psi, theta, beta, zeta: sin, cos */
                const double ang = 6.283185307179586 * uniform();
                bk_in[l][10 + a] = ang;
                bk_in[l][30 + 2 * a] = sin(ang);
                bk_in[l][31 + 2 * a] = cos(ang);
            }
        }
        int bk_same = 1, bk_runs = 0;
        double bk_orth = 0.0, bk_span = 0.0;
        for (int kk = 0; kk < 3; ++kk)
            for (int s = 0; s < 3; ++s) {
                if (!hs_kernel_available(kernels[kk])) continue;
                double *rows = bk_store[kk][s];
                const size_t ld = lds[s];
                const int chunk = nls[s];   /* one vehicle's stride: 8 lanes at a time */
                for (int l0 = 0; l0 < NB; l0 += chunk) {
                    for (int l = l0; l < l0 + chunk && l < NB; ++l)
                        for (int r = 0; r < HS_BL_WIND + 3; ++r) rows[(size_t)r * ld + (size_t)(l - l0)] = bk_in[l][r];
                    hs_bk_lanes_eval(kernels[kk], rows, ld, chunk < NB - l0 ? chunk : NB - l0);
                    for (int l = l0; l < l0 + chunk && l < NB; ++l) {
                        const size_t j = (size_t)(l - l0);
                        double out[40];
                        for (int r = 0; r < 40; ++r) out[r] = rows[(size_t)(HS_BL_KIN + r) * ld + j];
                        if (bk_runs == 0) memcpy(bk_ref[l], out, sizeof out);
                        else bk_same &= memcmp(bk_ref[l], out, sizeof out) == 0;
                        const double *T = out;
                        for (int a = 0; a < 3; ++a) {
                            for (int b = 0; b < 3; ++b) {
                                const double d = T[3 * a] * T[3 * b] + T[3 * a + 1] * T[3 * b + 1]
                                               + T[3 * a + 2] * T[3 * b + 2] - (a == b);
                                bk_orth = fabs(d) > bk_orth ? fabs(d) : bk_orth;
                            }
                            const double e = fabs(out[12 + a] - T[3 * a + 1]);   /* P1 */
                            bk_span = e > bk_span ? e : bk_span;
                        }
                    }
                }
                ++bk_runs;
            }
        /* the blades' loads from random station forces on those kinematics
         * (hs_be_loads_eval): the same bits at every stride, for contiguous
         * lanes and for one vehicle's blades spread lstep apart in a block, and
         * with every kernel; the force normal to the span (the section force
         * lies in the blade's chord-normal plane: F = T_bl (B0x, 0, B0z)) */
        hs_model_t *lm = NULL;
        CHECK(hs_model_create(&prm, NULL, &lm, msg, sizeof msg) == HS_OK, "model for the blade loads");
        static double lf[2][NB * HS_BE_STATIONS], lref[NB][10];
        for (int i = 0; i < NB * HS_BE_STATIONS; ++i) {
            lf[0][i] = 200.0 * uniform() - 100.0;
            lf[1][i] = 200.0 * uniform() - 100.0;
        }
        int bl_same = 1, bl_runs = 0;
        double bl_span = 0.0;
        for (int kk = 0; kk < 3 && lm != NULL; ++kk)
            for (int s = 0; s < 4; ++s) {
                if (!hs_kernel_available(kernels[kk])) continue;
                /* s = 3: the block's stride, 8 lanes at lane0 = 1, lstep = 5 */
                double *rows = bk_store[kk][s < 3 ? s : 0];
                const size_t ld = lds[s < 3 ? s : 0];
                const int chunk = s == 3 ? 8 : nls[s];
                const size_t lane0 = s == 3 ? 1 : 0, lstep = s == 3 ? 5 : 1;
                for (int l0 = 0; l0 < NB; l0 += chunk) {
                    const int nn = chunk < NB - l0 ? chunk : NB - l0;
                    for (int l = l0; l < l0 + nn; ++l) {
                        const size_t j = lane0 + (size_t)(l - l0) * lstep;
                        for (int r = 0; r < HS_BL_WIND + 3; ++r) rows[(size_t)r * ld + j] = bk_in[l][r];
                        for (int r = 0; r < 40; ++r) rows[(size_t)(HS_BL_KIN + r) * ld + j] = bk_ref[l][r];
                    }
                    hs_be_loads_eval(lm, kernels[kk], rows, ld, lane0, lstep, nn,
                                     lf[0] + l0 * HS_BE_STATIONS, lf[1] + l0 * HS_BE_STATIONS);
                    for (int l = l0; l < l0 + nn; ++l) {
                        const size_t j = lane0 + (size_t)(l - l0) * lstep;
                        double out[10];
                        for (int r = 0; r < 10; ++r) out[r] = rows[(size_t)(HS_BL_AERO + r) * ld + j];
                        if (bl_runs == 0) memcpy(lref[l], out, sizeof out);
                        else bl_same &= memcmp(lref[l], out, sizeof out) == 0;
                        const double *T = bk_ref[l];
                        const double Fs = out[0] * T[1] + out[1] * T[4] + out[2] * T[7];
                        const double Fn = fabs(out[0]) + fabs(out[1]) + fabs(out[2]);
                        bl_span = fabs(Fs) / Fn > bl_span ? fabs(Fs) / Fn : bl_span;
                    }
                }
                ++bl_runs;
            }
        /* the blades station by station across them (hs_be_blades_eval, the
         * batch's layout) against the blades one by one (hs_be_lanes_eval with
         * each blade's inputs replicated over its stations, then
         * hs_be_loads_eval): the same bits, every kernel, 40 blades and 37
         * (padding lanes), air speeds from 3 cm/s to 300 m/s (Reynolds numbers
         * below, inside and above the table), every angle-of-attack quadrant */
        static _Alignas(64) double bb_store[HS_BE_NARRAYS * HS_BE_LANES_MAX];
        static double bb_air[NB][4], bb_inf[NB][3];
        for (int l = 0; l < NB; ++l) {
            const double sc = pow(10.0, 4.0 * uniform() - 1.5);
            for (int a = 0; a < 4; ++a) bb_air[l][a] = sc * (2.0 * uniform() - 1.0) / (a < 2 ? 1.0 : 0.7);
            bb_inf[l][0] = 60.0 + 70.0 * uniform();
            bb_inf[l][1] = 0.1 * (2.0 * uniform() - 1.0);
            bb_inf[l][2] = 0.05 * (2.0 * uniform() - 1.0);
        }
        int bb_same = 1, bb_runs = 0;
        for (int kk = 0; kk < 3 && lm != NULL; ++kk)
            for (int nn = NB - 3; nn <= NB; nn += 3) {
                if (!hs_kernel_available(kernels[kk])) continue;
                double *rows = bk_store[kk][0];
                const size_t ld = lds[0];
                for (int l = 0; l < nn; ++l) {
                    for (int r = 0; r < HS_BL_WIND + 3; ++r) rows[(size_t)r * ld + (size_t)l] = bk_in[l][r];
                    for (int r = 0; r < 36; ++r) rows[(size_t)(HS_BL_KIN + r) * ld + (size_t)l] = bk_ref[l][r];
                    for (int a = 0; a < 4; ++a) rows[(size_t)(HS_BL_AIR + a) * ld + (size_t)l] = bb_air[l][a];
                    for (int a = 0; a < 3; ++a) rows[(size_t)(HS_BL_INFLOW + a) * ld + (size_t)l] = bb_inf[l][a];
                }
                /* the reference: HS_MAX_BLADES blades at a time (one vehicle's at most) */
                for (int g0 = 0; g0 < nn; g0 += HS_MAX_BLADES) {
                    const int ng = nn - g0 < HS_MAX_BLADES ? nn - g0 : HS_MAX_BLADES;
                    hs_be_lanes_t L;
                    hs_be_lanes_bind(&L, bb_store, HS_BE_LANES_MAX);
                    for (int b = 0; b < ng; ++b) {
                        const int l = g0 + b;
                        const double in[9] = {bb_air[l][0], bb_air[l][1], bb_air[l][2],
                                              bb_air[l][3], bk_ref[l][6], bk_ref[l][8],
                                              bb_inf[l][0], bb_inf[l][1], bb_inf[l][2]};
                        double *a[9] = {L.U0x, L.U0z, L.U1x, L.U1z, L.Uzx, L.Uzz, L.ORv, L.lam0,
                                        L.lam1};
                        for (int st = 0; st < HS_BE_STATIONS; ++st)
                            for (int i = 0; i < 9; ++i) a[i][b * HS_BE_STATIONS + st] = in[i];
                    }
                    L.n = ng * HS_BE_STATIONS;
                    hs_be_lanes_eval(lm, kernels[kk], &L);
                    hs_be_loads_eval(lm, kernels[kk], rows, ld, (size_t)g0, 1, ng, L.fx, L.fz);
                }
                static double bb_ref[NB][10];
                for (int l = 0; l < nn; ++l)
                    for (int r = 0; r < 10; ++r) bb_ref[l][r] = rows[(size_t)(HS_BL_AERO + r) * ld + (size_t)l];
                for (int r = 0; r < 10; ++r)
                    for (int l = 0; l < nn; ++l) rows[(size_t)(HS_BL_AERO + r) * ld + (size_t)l] = NAN;
                hs_be_blades_eval(lm, kernels[kk], rows, ld, nn);
                for (int l = 0; l < nn; ++l)
                    for (int r = 0; r < 10; ++r) {
                        const double got = rows[(size_t)(HS_BL_AERO + r) * ld + (size_t)l];
                        bb_same &= memcmp(&got, &bb_ref[l][r], sizeof got) == 0;
                    }
                ++bb_runs;
            }
        CHECK(bb_runs >= 2 && bb_same,
              "blade elements station by station == blade by blade, bit for bit, every kernel");
        hs_model_free(lm);
        /* a force of ~100 N/m turned by an orthonormal T_bl: rounding, 1e-15 of it */
        CHECK(bl_runs >= 4 && bl_same && bl_span < 1e-14,
              "blade loads lanes: the same bits at every stride and kernel, the force normal to the span");
        /* orthonormality: products of unit rotations, a few ulp (measured 4e-16) */
        CHECK(bk_orth < 2e-15 && bk_span < 1e-15, "blade kinematics lanes: T_bl orthonormal, P1 its span axis");
        CHECK(bk_runs >= 3 && bk_same, "blade kinematics lanes: the same bits at every stride, every kernel");
    }
    CHECK(swaps > 100, "the random systems pivot");
    CHECK(block_swaps > 100, "the random blade blocks pivot");
    CHECK(same, "lanes' solve == hs_bordered_solve (and hs_dense_solve) bit for bit, every kernel");
    CHECK(singular_ok, "a singular lane flagged, its neighbours solved");
    /* the fuselage lanes (fuselage_lanes.inc) against hs_fuselage_loads bit for
     * bit, every kernel, 1 to 40 vehicles a call (chunks of 32); both against
     * the loads from libm's angles and hs_fuselage_coeffs (Eqs. 81-83 written
     * out here): random flight in every direction, reversed flow, pure
     * sideslip, zero local airspeed, a NaN velocity */
    {
        const hs_fuselage_table_t *ft = hs_fuselage_bo105();
        const double rho = 1.225, S = 0.252, Lf = 1.569, r[3] = {0.05, -0.01, 0.08};
        const double kq = 0.5 * rho * S;
        int fus_same = 1, fus_zero = 1, fus_nan = 1, fus_runs = 0;
        double fus_worst = 0.0;
        enum { NF = 40 };
        for (int rep = 0; rep < 300; ++rep) {
            const int n = 1 + rep % NF;
            double V[3 * NF], w[3 * NF], out[6 * NF];
            for (int l = 0; l < n; ++l) {
                const int kind = (rep + l) % 7;
                for (int i = 0; i < 3; ++i) {
                    V[i * NF + l] = 30.0 * (2.0 * uniform() - 1.0);
                    w[i * NF + l] = 2.0 * (2.0 * uniform() - 1.0);
                }
                if (kind == 1) { V[l] = -fabs(V[l]); }                       /* reversed flow */
                if (kind == 2) { V[l] = 0.0; V[2 * NF + l] = 0.0; }          /* pure sideslip */
                if (kind == 2) for (int i = 0; i < 3; ++i) w[i * NF + l] = 0.0;
                if (kind == 3) {   /* V + omega x r = 0 exactly: no local airspeed */
                    for (int i = 0; i < 3; ++i) { V[i * NF + l] = 0.0; w[i * NF + l] = 0.0; }
                    V[NF + l] = -0.0;
                }
                if (kind == 4 && rep % 5 == 0) V[NF + l] = NAN;
            }
            for (int kk = 0; kk < 3; ++kk) {
                if (!hs_kernel_available(kernels[kk])) continue;
                ++fus_runs;
                hs_fuselage_lanes(kernels[kk], ft, kq, Lf, r, n, V, w, NF, out);
                for (int l = 0; l < n; ++l) {
                    const double Vl[3] = {V[l], V[NF + l], V[2 * NF + l]};
                    const double wl[3] = {w[l], w[NF + l], w[2 * NF + l]};
                    double F[3], M[3];
                    hs_fuselage_loads(ft, rho, S, Lf, r, Vl, wl, F, M);
                    for (int i = 0; i < 3; ++i)
                        fus_same &= memcmp(&F[i], &out[i * NF + l], sizeof F[i]) == 0
                                    && memcmp(&M[i], &out[(3 + i) * NF + l], sizeof M[i]) == 0;
                    if (isnan(Vl[1])) {
                        for (int i = 0; i < 3; ++i) fus_nan &= isnan(F[i]) && isnan(M[i]);
                        continue;
                    }
                    const double va[3] = {Vl[0] + (wl[1] * r[2] - wl[2] * r[1]),
                                          Vl[1] + (wl[2] * r[0] - wl[0] * r[2]),
                                          Vl[2] + (wl[0] * r[1] - wl[1] * r[0])};
                    const double v2 = va[0] * va[0] + va[1] * va[1] + va[2] * va[2];
                    if (v2 == 0.0) {
                        for (int i = 0; i < 3; ++i)
                            fus_zero &= F[i] == 0.0 && !signbit(F[i]) && M[i] == 0.0 && !signbit(M[i]);
                        continue;
                    }
                    double c[6];
                    hs_fuselage_coeffs(ft, atan2(va[2], va[0]),
                                       atan2(va[1], sqrt(va[0] * va[0] + va[2] * va[2])), c);
                    const double q = kq * v2, Fr[3] = {q * c[0], q * c[1], q * c[2]};
                    const double Mr[3] = {q * Lf * c[3] + (r[1] * Fr[2] - r[2] * Fr[1]),
                                          q * Lf * c[4] + (r[2] * Fr[0] - r[0] * Fr[2]),
                                          q * Lf * c[5] + (r[0] * Fr[1] - r[1] * Fr[0])};
                    for (int i = 0; i < 3; ++i) {
                        const double e = fmax(fabs(F[i] - Fr[i]), fabs(M[i] - Mr[i])) / (q * (1.0 + Lf));
                        if (e > fus_worst) fus_worst = e;
                    }
                }
            }
        }
        printf("fuselage lanes: worst %.3g of q S (1 + L) against libm's angles\n", fus_worst);
        /* the angles differ from libm's by a few ulp (about 1e-15 rad); the
         * coefficients' slopes are O(1) a radian: 1e-13 leaves room for the
         * rounding of the products and no room for a wrong cell or angle */
        CHECK(fus_runs >= 600 && fus_same, "fuselage lanes == hs_fuselage_loads bit for bit, every kernel");
        CHECK(fus_worst <= 1e-13 && fus_zero && fus_nan,
              "fuselage loads == libm's angles and hs_fuselage_coeffs; +0 without airspeed, NaN in NaN out");
    }
    /* the rotor's loads from its blades' lanes (rotor_loads_lanes.inc), every
     * kernel: a block of na vehicles (blade k of vehicle j in lane k na + j)
     * against each vehicle alone (na = 1, its blades in lanes 0..nb-1) bit
     * for bit, and both against the expressions written out here (within
     * rounding: the same operations, so also bit for bit) */
    {
        enum { NA = 13, NB = 4, LD = HS_FL_LANES_CAP, L = HS_LANE_VEHICLES };
        static double rows[HS_BL_NROWS * LD], one[HS_BL_NROWS * HS_FL_LANES_ONE];
        double g[3 * L], q[4 * LD], qg[2 * LD], sums[8 * L];
        int rl_one = 1, rl_formula = 1, rl_runs = 0;
        const double M = 0.21, C0 = 0.063, KDb = 0.02, KSb = 3.1, bP = 0.02, KDz = 0.5, KSz = 7.0;
        for (int kk = 0; kk < 3; ++kk) {
            if (!hs_kernel_available(kernels[kk])) continue;
            for (int nb = 2; nb <= NB; ++nb) {
                for (size_t i = 0; i < sizeof rows / sizeof rows[0]; ++i) rows[i] = 2.0 * uniform() - 1.0;
                for (int i = 0; i < 3 * L; ++i) g[i] = 9.81 * (2.0 * uniform() - 1.0);
                const hs_rl_lanes_t c = {NA, nb, rows, LD, g, L, M, C0, KDb, KSb, bP, KDz, KSz,
                                         q, qg, LD, sums};
                hs_rotor_loads_lanes(kernels[kk], &c);
                for (int j = 0; j < NA; ++j) {
                    /* vehicle j alone */
                    for (int r = 0; r < HS_BL_NROWS; ++r)
                        for (int k = 0; k < nb; ++k)
                            one[r * HS_FL_LANES_ONE + k] = rows[r * LD + k * NA + j];
                    double g1[3] = {g[j], g[L + j], g[2 * L + j]}, q1[4 * HS_FL_LANES_ONE];
                    double qg1[2 * HS_FL_LANES_ONE], s1[8];
                    const hs_rl_lanes_t c1 = {1, nb, one, HS_FL_LANES_ONE, g1, 1, M, C0, KDb, KSb,
                                              bP, KDz, KSz, q1, qg1, HS_FL_LANES_ONE, s1};
                    hs_rotor_loads_lanes(kernels[kk], &c1);
                    for (int r = 0; r < 8; ++r) {
                        rl_one &= memcmp(&s1[r], &sums[r * L + j], sizeof s1[r]) == 0;
                        double sr = 0.0;   /* F, M_hub, then T_s, T_c (rows 8, 9) */
                        for (int k = 0; k < nb; ++k)
                            sr += rows[(HS_BL_AERO + (r < 6 ? r : r + 2)) * LD + k * NA + j];
                        rl_formula &= sr == sums[r * L + j];
                    }
                    for (int k = 0; k < nb; ++k) {
                        const int l = k * NA + j;
#define RW(r) rows[(r) * LD + l]
                        for (int r = 0; r < 4; ++r)
                            rl_one &= memcmp(&q1[r * HS_FL_LANES_ONE + k], &q[r * LD + l], sizeof q[0]) == 0;
                        for (int r = 0; r < 2; ++r)
                            rl_one &= memcmp(&qg1[r * HS_FL_LANES_ONE + k], &qg[r * LD + l], sizeof q[0]) == 0;
                        const double *gv = g1;
                        const double Qgb = C0 * (gv[0] * RW(HS_BL_KIN + 27) + gv[1] * RW(HS_BL_KIN + 28)
                                                 + gv[2] * RW(HS_BL_KIN + 29));
                        const double Qgz = M * (gv[0] * RW(HS_BL_KIN + 30) + gv[1] * RW(HS_BL_KIN + 31)
                                                + gv[2] * RW(HS_BL_KIN + 32))
                                         + C0 * (gv[0] * RW(HS_BL_KIN + 33) + gv[1] * RW(HS_BL_KIN + 34)
                                                 + gv[2] * RW(HS_BL_KIN + 35));
                        rl_formula &= Qgb == qg[l] && Qgz == qg[LD + l];
                        rl_formula &= q[l] == RW(HS_BL_AERO + 6) + Qgb - KDb * RW(14) - KSb * (RW(12) - bP);
                        rl_formula &= q[LD + l] == RW(HS_BL_AERO + 7) + Qgz - KDz * RW(15) - KSz * RW(13);
                        rl_formula &= q[2 * LD + l] == RW(14) && q[3 * LD + l] == RW(15);
#undef RW
                    }
                    ++rl_runs;
                }
            }
        }
        CHECK(rl_runs >= 3 * NA && rl_one, "rotor loads lanes: a block == each vehicle alone bit for bit, every kernel");
        CHECK(rl_formula, "rotor loads lanes == the gravity, hinge and sum expressions written out");
    }
    {   /* the state arithmetic (state_lanes.inc) */
        int fin_same = 1, ar_same = 1, fin_cases = 0;
        double v[48], k1[48], k2[48], k3[48], k4[48], y[48];
        for (int kk = 0; kk < 3; ++kk) {
            if (!hs_kernel_available(kernels[kk])) continue;
            for (int n = 0; n <= 40; ++n) {
                for (int i = 0; i < 48; ++i) {
                    v[i] = 2.0 * uniform() - 1.0;
                    k1[i] = 1e3 * (2.0 * uniform() - 1.0);
                    k2[i] = 1e3 * (2.0 * uniform() - 1.0);
                    k3[i] = 1e3 * (2.0 * uniform() - 1.0);
                    k4[i] = 1e3 * (2.0 * uniform() - 1.0);
                }
                v[n] = v[n + 1] = NAN;   /* beyond n: never read */
                fin_same &= hs_finite_lanes(kernels[kk], v, n) == 1 && hs_all_finite(v, n) == 1;
                const double bad[4] = {INFINITY, -INFINITY, NAN, DBL_MAX};
                for (int pos = 0; pos < n; ++pos)
                    for (int b = 0; b < 4; ++b) {
                        const double keep = v[pos];
                        v[pos] = bad[b];
                        fin_same &= hs_finite_lanes(kernels[kk], v, n) == hs_all_finite(v, n);
                        fin_same &= hs_all_finite(v, n) == (b == 3);
                        v[pos] = keep;
                        ++fin_cases;
                    }
                const double h = 0.5 * 0.00163;
                hs_stage_lanes(kernels[kk], n, v, h, k1, y);
                for (int i = 0; i < n; ++i) ar_same &= y[i] == v[i] + h * k1[i];
                const double dt = 0.00163;
                hs_rk4_sum_lanes(kernels[kk], n, v, dt / 6.0, k1, k2, k3, k4, y);
                for (int i = 0; i < n; ++i)
                    ar_same &= y[i] == v[i] + dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
        }
        CHECK(fin_cases > 5000 && fin_same, "state lanes: finiteness == hs_all_finite, every place, length and kernel");
        CHECK(ar_same, "state lanes: RK4 stage states and result == integrate.c's expressions bit for bit, every kernel");
    }
    {   /* one block work area, two models in turns */
        hs_params_t pa, pb;
        hs_params_trex(&pa);
        hs_params_trex(&pb);
        pb.e_F *= 1.5;
        pb.x_H += 0.01;
        pb.z_H -= 0.02;
        hs_model_t *ma = NULL, *mb = NULL;
        char msg[256];
        const int ok_a = hs_model_create(&pa, NULL, &ma, msg, sizeof msg) == HS_OK;
        const int ok_b = hs_model_create(&pb, NULL, &mb, msg, sizeof msg) == HS_OK;
        CHECK(ok_a && ok_b, "two models for one work area");
        static _Alignas(64) unsigned char wbuf[1 << 21];
        hs_block_work_t *bw = (hs_block_work_t *)(void *)wbuf;
        const int fits = hs_block_work_size() <= sizeof wbuf;
        CHECK(fits, "block work area fits the test's buffer");
        int turns_same = 1, turns = 0;
        if (ok_a && ok_b && fits) {
            hs_block_work_init(bw);
            const int nx = ma->d.nx;
            enum { NV = 5 };
            double xs[NV][HS_NX_MAX], xd[NV][HS_NX_MAX], ref[HS_NX_MAX];
            hs_input_t in[NV];
            const double *xp[NV];
            const hs_input_t *ip[NV];
            double *dp[NV];
            int st[NV];
            for (int v = 0; v < NV; ++v) {
                memset(&in[v], 0, sizeof in[v]);
                for (int i = 0; i < nx; ++i) xs[v][i] = 0.0;
                xs[v][HS_OMEGA] = pa.Omega_nom * (1.0 + 0.01 * v);
                xs[v][HS_U] = 2.0 * v;
                xs[v][HS_PSI_ROTOR] = 0.3 * v;
                in[v].controls[0] = 0.08;
                in[v].controls[3] = 0.05;
                xp[v] = xs[v];
                ip[v] = &in[v];
                dp[v] = xd[v];
            }
            const hs_model_t *seq[5] = {ma, mb, mb, ma, mb};
            for (int t = 0; t < 5; ++t) {
                const hs_model_t *m = seq[t];
                hs_derivative_block(m, m->be_kernel, bw, NV, xp, ip, dp, 0, st);
                for (int v = 0; v < NV; ++v) {
                    const int sr = hs_derivative(m, 0.0, xs[v], &in[v], ref);
                    turns_same &= st[v] == HS_OK && sr == HS_OK
                                  && memcmp(ref, xd[v], (size_t)nx * sizeof ref[0]) == 0;
                }
                ++turns;
            }
        }
        CHECK(turns == 5 && turns_same, "one work area, two models in turns: each model's block == its hs_derivative bit for bit");
        hs_model_free(ma);
        hs_model_free(mb);
    }
    printf("%d passed, %d failed\n", passed, failed);
    return failed != 0;
}
