/*
 * lanes.c - the vector kernels of the batch (see lanes.h): the blade-element
 * stations of many blades, the linear solves and fuselages of many vehicles
 * at once (and the other lane kernels of lanes_variant.inc), and the choice
 * of the instruction set at run time.
 *
 * The kernel bodies (blade_element_lanes.inc, dense_solve_lanes.inc) are
 * compiled once for the generic target of the build (on x86-64 the baseline,
 * SSE2; elsewhere whatever the compiler targets: the portable path) and, on
 * x86-64 with GCC or clang, once each for AVX2 and AVX-512 through target()
 * attributes, so one binary runs everywhere and uses the widest vectors the
 * CPU has.
 */
#include "lanes.h"
#include "lane_math.h"
#include "flaplag_gen.h"
#include "inflow.h"
#include "fuselage.h"

/* the generated flap-lag kernels, named per variant */
#define HS_FLCAT2(a, b) a##b
#define HS_FLCAT(a, b) HS_FLCAT2(a, b)

#ifndef HS_LU_LANES_MIN
#define HS_LU_LANES_MIN 8
#endif
/* below this many arguments the inflow lanes call the scalar functions, whose
 * bits they reproduce (one vehicle's main rotor, the last few tail-rotor
 * solves of a block) */
#ifndef HS_INFLOW_LANES_MIN
#define HS_INFLOW_LANES_MIN 4
#endif

#include <math.h>
#include <stdint.h>
#include <string.h>

#if (defined(__x86_64__) || defined(_M_X64)) && (defined(__GNUC__) || defined(__clang__))
#define HS_X86_DISPATCH 1
#else
#define HS_X86_DISPATCH 0
#endif
#if HS_X86_DISPATCH
#include <immintrin.h>   /* the AVX2 and AVX-512 variants' table loads (target attributes) */
#endif

/* HS_KISA: the variant's instruction set, for the few loops written with
 * its intrinsics (blade_element_lanes.inc's table loads): 1 generic, 2 AVX2,
 * 3 AVX-512 */
#define HS_KATTR
#define HS_KSUF _generic
#define HS_KISA 1
#include "lanes_variant.inc"
#undef HS_KATTR
#undef HS_KSUF
#undef HS_KISA

#if HS_X86_DISPATCH
#define HS_KATTR __attribute__((target("avx2")))
#define HS_KSUF _avx2
#define HS_KISA 2
#include "lanes_variant.inc"
#undef HS_KATTR
#undef HS_KSUF
#undef HS_KISA

#define HS_KATTR __attribute__((target("avx512f,avx512dq,avx512vl,avx2")))
#define HS_KSUF _avx512
#define HS_KISA 3
#include "lanes_variant.inc"
#undef HS_KATTR
#undef HS_KSUF
#undef HS_KISA
#endif

int hs_kernel_available(int kernel)
{
    switch (kernel) {
    case HS_KERNEL_AUTO:
    case HS_KERNEL_SCALAR:
    case HS_KERNEL_GENERIC:
        return 1;
#if HS_X86_DISPATCH
    case HS_KERNEL_AVX2:
        return __builtin_cpu_supports("avx2") ? 1 : 0;
    case HS_KERNEL_AVX512:
        return (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq")
                && __builtin_cpu_supports("avx512vl")) ? 1 : 0;
#endif
    default:
        return 0;
    }
}

int hs_kernel_resolve(int kernel)
{
    if (kernel == HS_KERNEL_AUTO) {
        if (hs_kernel_available(HS_KERNEL_AVX512)) return HS_KERNEL_AVX512;
        if (hs_kernel_available(HS_KERNEL_AVX2)) return HS_KERNEL_AVX2;
        return HS_KERNEL_GENERIC;
    }
    return hs_kernel_available(kernel) ? kernel : -2;
}

const char *hs_kernel_name(int kernel)
{
    switch (kernel) {
    case HS_KERNEL_AUTO: return "auto";
    case HS_KERNEL_SCALAR: return "scalar";
    case HS_KERNEL_GENERIC: return HS_X86_DISPATCH ? "baseline" : "portable";
    case HS_KERNEL_AVX2: return "avx2";
    case HS_KERNEL_AVX512: return "avx512";
    default: return NULL;
    }
}

void hs_be_lanes_bind(hs_be_lanes_t *L, double *store, int cap)
{
    double **arr[HS_BE_NARRAYS] = {&L->U0x, &L->U0z, &L->U1x, &L->U1z, &L->Uzx, &L->Uzz,
                                   &L->ORv, &L->lam0, &L->lam1, &L->fx, &L->fz};
    for (int i = 0; i < HS_BE_NARRAYS; ++i) *arr[i] = store + (size_t)i * (size_t)cap;
    L->n = 0;
}

void hs_be_lanes_eval(const hs_model_t *m, int kernel, hs_be_lanes_t *L)
{
    /* whole vectors only (8 doubles: an AVX-512 register): the padding lanes
     * get no air velocity, so the kernel gives them no force, and a short
     * run ends in a vector iteration instead of a scalar remainder loop */
    const int n = L->n, np = (n + 7) / 8 * 8;
    for (int l = n; l < np; ++l)
        L->U0x[l] = L->U0z[l] = L->U1x[l] = L->U1z[l] = L->Uzx[l] = L->Uzz[l] = L->ORv[l] =
            L->lam0[l] = L->lam1[l] = 0.0;
    L->n = np;
    switch (kernel) {
#if HS_X86_DISPATCH
    case HS_KERNEL_AVX512:
        be_lanes_avx512(m, L);
        break;
    case HS_KERNEL_AVX2:
        be_lanes_avx2(m, L);
        break;
#endif
    default:
        be_lanes_generic(m, L);
        break;
    }
    L->n = n;
}

void hs_lu_lanes_solve(int kernel, hs_lu_lanes_t *S)
{
    if (S->nl < HS_LU_LANES_MIN) {
        /* too few systems for the lanes to pay (they solve whole vectors of
         * 8, and every one of their kernels' loops runs): one by one, with
         * the same arithmetic */
        const int n = S->n;
        for (int l = 0; l < S->nl; ++l) {
            double A[HS_DENSE_MAXN * HS_DENSE_MAXN], b[HS_DENSE_MAXN];
            for (int i = 0; i < n * n; ++i) A[i] = S->A[(size_t)i * HS_LANE_VEHICLES + l];
            for (int i = 0; i < n; ++i) b[i] = S->b[(size_t)i * HS_LANE_VEHICLES + l];
            S->status[l] = hs_bordered_solve(S->n0, (n - S->n0) / 2, A, b);
            for (int i = 0; i < n; ++i) S->b[(size_t)i * HS_LANE_VEHICLES + l] = b[i];
        }
        return;
    }
    switch (kernel) {
#if HS_X86_DISPATCH
    case HS_KERNEL_AVX512:
        lu_lanes_avx512(S);
        return;
    case HS_KERNEL_AVX2:
        lu_lanes_avx2(S);
        return;
#endif
    default:
        lu_lanes_generic(S);
        return;
    }
}

void hs_fl_lanes_eval(int kernel, hs_fl_lanes_t *L)
{
    switch (kernel) {
#if HS_X86_DISPATCH
    case HS_KERNEL_AVX512:
        hs_fl_lanes_avx512(L);
        return;
    case HS_KERNEL_AVX2:
        hs_fl_lanes_avx2(L);
        return;
#endif
    default:
        hs_fl_lanes_generic(L);
        return;
    }
}

void hs_vt_eff_lanes(int kernel, int n, const double *mu, const double *mu_z, const double *C,
                     double *vt)
{
    if (n > HS_LANE_VEHICLES) n = HS_LANE_VEHICLES;   /* the kernels' scratch */
    if (n < HS_INFLOW_LANES_MIN) {
        for (int l = 0; l < n; ++l) vt[l] = hs_inflow_vt_eff(mu[l], mu_z[l], C[l]);
        return;
    }
    switch (kernel) {
#if HS_X86_DISPATCH
    case HS_KERNEL_AVX512:
        vt_eff_lanes_avx512(n, mu, mu_z, C, vt);
        return;
    case HS_KERNEL_AVX2:
        vt_eff_lanes_avx2(n, mu, mu_z, C, vt);
        return;
#endif
    default:
        vt_eff_lanes_generic(n, mu, mu_z, C, vt);
        return;
    }
}

void hs_rotor_loads_lanes(int kernel, const hs_rl_lanes_t *c)
{
    switch (kernel) {
#if HS_X86_DISPATCH
    case HS_KERNEL_AVX512:
        rl_lanes_avx512(c);
        return;
    case HS_KERNEL_AVX2:
        rl_lanes_avx2(c);
        return;
#endif
    default:
        rl_lanes_generic(c);
        return;
    }
}

void hs_dyn_inflow_lanes(int kernel, int n, double g, const double *in, double *out, int *ok)
{
    if (n > HS_LANE_VEHICLES) n = HS_LANE_VEHICLES;   /* the rows' length */
    switch (kernel) {
#if HS_X86_DISPATCH
    case HS_KERNEL_AVX512:
        dyn_inflow_lanes_avx512(n, g, in, out, ok);
        return;
    case HS_KERNEL_AVX2:
        dyn_inflow_lanes_avx2(n, g, in, out, ok);
        return;
#endif
    default:
        dyn_inflow_lanes_generic(n, g, in, out, ok);
        return;
    }
}

/* hs_inflow_lambda_emp is C / (2 V_T,eff): the same expression on the lanes' V_T */
void hs_lambda_emp_lanes(int kernel, int n, const double *mu, const double *mu_z,
                         const double *C, double *lam)
{
    if (n > HS_LANE_VEHICLES) n = HS_LANE_VEHICLES;
    hs_vt_eff_lanes(kernel, n, mu, mu_z, C, lam);
    for (int l = 0; l < n; ++l) lam[l] = C[l] / (2.0 * lam[l]);
}

void hs_sincos_lanes(int kernel, int n, const double *x, double *s, double *c)
{
    switch (kernel) {
#if HS_X86_DISPATCH
    case HS_KERNEL_AVX512:
        sincos_lanes_avx512(n, x, s, c);
        return;
    case HS_KERNEL_AVX2:
        sincos_lanes_avx2(n, x, s, c);
        return;
#endif
    default:
        sincos_lanes_generic(n, x, s, c);
        return;
    }
}

void hs_cb_lanes_eval(int kernel, int one_vehicle, const hs_cb_lanes_t *c)
{
    switch (kernel) {
#if HS_X86_DISPATCH
    case HS_KERNEL_AVX512:
        if (one_vehicle) cb_one_avx512(c);
        else cb_lanes_avx512(c);
        return;
    case HS_KERNEL_AVX2:
        if (one_vehicle) cb_one_avx2(c);
        else cb_lanes_avx2(c);
        return;
#endif
    default:
        if (one_vehicle) cb_one_generic(c);
        else cb_lanes_generic(c);
        return;
    }
}

void hs_cbody_lanes_eval(int kernel, int one_vehicle, const hs_cbody_lanes_t *c)
{
    switch (kernel) {
#if HS_X86_DISPATCH
    case HS_KERNEL_AVX512:
        if (one_vehicle) cbody_one_avx512(c);
        else cbody_lanes_avx512(c);
        return;
    case HS_KERNEL_AVX2:
        if (one_vehicle) cbody_one_avx2(c);
        else cbody_lanes_avx2(c);
        return;
#endif
    default:
        if (one_vehicle) cbody_one_generic(c);
        else cbody_lanes_generic(c);
        return;
    }
}

void hs_bk_lanes_eval(int kernel, double *rows, size_t ld, int n)
{
    switch (kernel) {
#if HS_X86_DISPATCH
    case HS_KERNEL_AVX512:
        if (ld == HS_FL_LANES_CAP) bk_lanes_block_avx512(rows, n);
        else if (ld == HS_FL_LANES_ONE) bk_lanes_one_avx512(rows, n);
        else bk_lanes_any_avx512(rows, ld, n);
        return;
    case HS_KERNEL_AVX2:
        if (ld == HS_FL_LANES_CAP) bk_lanes_block_avx2(rows, n);
        else if (ld == HS_FL_LANES_ONE) bk_lanes_one_avx2(rows, n);
        else bk_lanes_any_avx2(rows, ld, n);
        return;
#endif
    default:
        if (ld == HS_FL_LANES_CAP) bk_lanes_block_generic(rows, n);
        else if (ld == HS_FL_LANES_ONE) bk_lanes_one_generic(rows, n);
        else bk_lanes_any_generic(rows, ld, n);
        return;
    }
}

void hs_be_loads_eval(const hs_model_t *m, int kernel, double *rows, size_t ld, size_t lane0,
                      size_t lstep, int n, const double *fx, const double *fz)
{
    const int contiguous = lane0 == 0 && lstep == 1;
    switch (kernel) {
#if HS_X86_DISPATCH
    case HS_KERNEL_AVX512:
        if (contiguous && ld == HS_FL_LANES_CAP) be_loads_block_avx512(m, rows, n, fx, fz);
        else if (contiguous && ld == HS_FL_LANES_ONE) be_loads_one_avx512(m, rows, n, fx, fz);
        else be_loads_any_avx512(m, rows, ld, lane0, lstep, n, fx, fz);
        return;
    case HS_KERNEL_AVX2:
        if (contiguous && ld == HS_FL_LANES_CAP) be_loads_block_avx2(m, rows, n, fx, fz);
        else if (contiguous && ld == HS_FL_LANES_ONE) be_loads_one_avx2(m, rows, n, fx, fz);
        else be_loads_any_avx2(m, rows, ld, lane0, lstep, n, fx, fz);
        return;
#endif
    default:
        if (contiguous && ld == HS_FL_LANES_CAP) be_loads_block_generic(m, rows, n, fx, fz);
        else if (contiguous && ld == HS_FL_LANES_ONE) be_loads_one_generic(m, rows, n, fx, fz);
        else be_loads_any_generic(m, rows, ld, lane0, lstep, n, fx, fz);
        return;
    }
}

void hs_be_blades_eval(const hs_model_t *m, int kernel, double *rows, size_t ld, int n)
{
    switch (kernel) {
#if HS_X86_DISPATCH
    case HS_KERNEL_AVX512:
        if (ld == HS_FL_LANES_CAP) be_blades_block_avx512(m, rows, n);
        else be_blades_any_avx512(m, rows, ld, n);
        return;
    case HS_KERNEL_AVX2:
        if (ld == HS_FL_LANES_CAP) be_blades_block_avx2(m, rows, n);
        else be_blades_any_avx2(m, rows, ld, n);
        return;
#endif
    default:
        if (ld == HS_FL_LANES_CAP) be_blades_block_generic(m, rows, n);
        else be_blades_any_generic(m, rows, ld, n);
        return;
    }
}

void hs_fuselage_lanes(int kernel, const hs_fuselage_table_t *t, double kq, double L_ref,
                       const double r[3], int n, const double *V, const double *w, size_t ld,
                       double *out)
{
    switch (kernel) {
#if HS_X86_DISPATCH
    case HS_KERNEL_AVX512:
        fus_lanes_avx512(t, kq, L_ref, r, n, V, w, ld, out);
        return;
    case HS_KERNEL_AVX2:
        fus_lanes_avx2(t, kq, L_ref, r, n, V, w, ld, out);
        return;
#endif
    default:
        fus_lanes_generic(t, kq, L_ref, r, n, V, w, ld, out);
        return;
    }
}

double hs_be_atan2(double y, double x) { return hs_lm_atan2(y, x); }
double hs_be_log(double x) { return hs_lm_log(x); }

int hs_finite_lanes(int kernel, const double *v, int n)
{
    switch (kernel) {
#if HS_X86_DISPATCH
    case HS_KERNEL_AVX512:
        return finite_lanes_avx512(v, n);
    case HS_KERNEL_AVX2:
        return finite_lanes_avx2(v, n);
#endif
    default:
        return finite_lanes_generic(v, n);
    }
}

void hs_stage_lanes(int kernel, int n, const double *x, double h, const double *k, double *y)
{
    switch (kernel) {
#if HS_X86_DISPATCH
    case HS_KERNEL_AVX512:
        stage_lanes_avx512(n, x, h, k, y);
        return;
    case HS_KERNEL_AVX2:
        stage_lanes_avx2(n, x, h, k, y);
        return;
#endif
    default:
        stage_lanes_generic(n, x, h, k, y);
        return;
    }
}

void hs_rk4_sum_lanes(int kernel, int n, const double *x, double dt6, const double *k1,
                      const double *k2, const double *k3, const double *k4, double *y)
{
    switch (kernel) {
#if HS_X86_DISPATCH
    case HS_KERNEL_AVX512:
        rk4_sum_lanes_avx512(n, x, dt6, k1, k2, k3, k4, y);
        return;
    case HS_KERNEL_AVX2:
        rk4_sum_lanes_avx2(n, x, dt6, k1, k2, k3, k4, y);
        return;
#endif
    default:
        rk4_sum_lanes_generic(n, x, dt6, k1, k2, k3, k4, y);
        return;
    }
}
