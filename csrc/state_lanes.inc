/* state_lanes.inc - the integrator's arithmetic on whole state vectors, for
 * one instruction set (included by lanes_variant.inc, with HS_KATTR and
 * HS_KSUF): the finiteness check of a state or derivative (hs_all_finite's,
 * model.h) and the RK4 stage states and result (integrate.c's expressions,
 * element by element: the same bits at every vector width). */

#define HS_KCAT2(a, b) a##b
#define HS_KCAT(a, b) HS_KCAT2(a, b)
#define HS_KFN(f) HS_KCAT(f, HS_KSUF)

/* 1 if v[0..n) are all finite: hs_all_finite (model.h), inlined here and
 * so vectorised at this variant's width */
static HS_KATTR int HS_KFN(finite_lanes)(const double *restrict v, int n)
{
    return hs_all_finite(v, n);
}

/* y = x + h k: an RK4 stage state */
static HS_KATTR void HS_KFN(stage_lanes)(int n, const double *restrict x, double h,
                                         const double *restrict k, double *restrict y)
{
    for (int i = 0; i < n; ++i) y[i] = x[i] + h * k[i];
}

/* y = x + dt6 (k1 + 2 k2 + 2 k3 + k4), dt6 = dt / 6: the RK4 result */
static HS_KATTR void HS_KFN(rk4_sum_lanes)(int n, const double *restrict x, double dt6,
                                           const double *restrict k1, const double *restrict k2,
                                           const double *restrict k3, const double *restrict k4,
                                           double *restrict y)
{
    for (int i = 0; i < n; ++i) y[i] = x[i] + dt6 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
}

#undef HS_KFN
#undef HS_KCAT
#undef HS_KCAT2
