/* blade_element_lanes.inc - the body of the blade-element lane kernel,
 * included by lanes.c once per instruction set with
 *   HS_KATTR  the function attribute (a target() attribute, or empty)
 *   HS_KSUF   the suffix of this variant's function names
 * Every loop runs over the lanes, with no branch in its body: selects
 * between values computed unconditionally (a conditional division or
 * subtraction could trap, and GCC then keeps the branch), so that the
 * compiler vectorises it for the variant's instruction set.
 * The arithmetic is that of section_force() and hs_blade_aero() in
 * main_rotor.c and hs_airfoil_eval() in airfoil.c, with reciprocals where
 * those divide (1/V, 1/dalpha, rho c / mu) and the kernel's own atan2 and
 * log; see lanes.h. */

#define HS_KCAT2(a, b) a##b
#define HS_KCAT(a, b) HS_KCAT2(a, b)
#define HS_KFN(f) HS_KCAT(f, HS_KSUF)

/* log(x) for x > 0 normal (or +inf: about 709.8, which the Re clamp takes as
 * above the table): x = 2^e m with m in [sqrt(1/2), sqrt(2)),
 * log m = 2 atanh(s), s = (m - 1)/(m + 1), |s| <= 0.1716, by its Taylor series
 * to s^23 (the next term is below 1e-19 of the sum). */
static inline HS_KATTR double HS_KFN(v_log)(double x)
{
    uint64_t u;
    memcpy(&u, &x, sizeof u);
    const int32_t hi = (int32_t)(uint32_t)(u >> 32);
    const uint64_t mbits = (u & UINT64_C(0x000FFFFFFFFFFFFF)) | UINT64_C(0x3FF0000000000000);
    double mm;
    memcpy(&mm, &mbits, sizeof mm);
    int32_t e = ((hi >> 20) & 0x7FF) - 1023;
    const int big = mm > 1.4142135623730951;   /* sqrt(2) */
    mm *= big ? 0.5 : 1.0;
    e = big ? e + 1 : e;
    const double s = (mm - 1.0) / (mm + 1.0), s2 = s * s;
    double p = 1.0 / 23.0;
    p = p * s2 + 1.0 / 21.0;
    p = p * s2 + 1.0 / 19.0;
    p = p * s2 + 1.0 / 17.0;
    p = p * s2 + 1.0 / 15.0;
    p = p * s2 + 1.0 / 13.0;
    p = p * s2 + 1.0 / 11.0;
    p = p * s2 + 1.0 / 9.0;
    p = p * s2 + 1.0 / 7.0;
    p = p * s2 + 1.0 / 5.0;
    p = p * s2 + 1.0 / 3.0;
    const double de = (double)e;
    /* ln 2 in two parts: de * LN2_HI is exact for |e| < 2^11 */
    const double LN2_HI = 6.93147180369123816490e-01, LN2_LO = 1.90821492927058770002e-10;
    return de * LN2_HI + (de * LN2_LO + (2.0 * s + 2.0 * s * (s2 * p)));
}

/* atan2(y, x), all four quadrants, signed zeros as C's atan2 (x = y = 0
 * gives +-0 or +-pi; the caller masks that lane).  The ratio of the smaller
 * to the larger magnitude, in [0, 1], is halved in angle twice,
 * tan(t/2) = a / (1 + sqrt(1 + a^2)), to |a| <= tan(pi/16), where the Taylor
 * series of atan to a^25 leaves less than 1e-18 relative. */
static inline HS_KATTR double HS_KFN(v_atan2)(double y, double x)
{
    const double ax = fabs(x), ay = fabs(y);
    const int swap = ay > ax;
    const double num = swap ? ax : ay, den = swap ? ay : ax;
    double a = num / (den > 0.0 ? den : 1.0);   /* den = 0: num = 0 */
    a = a / (1.0 + sqrt(1.0 + a * a));
    a = a / (1.0 + sqrt(1.0 + a * a));
    const double a2 = a * a;
    double p = 1.0 / 25.0;
    p = p * -a2 + 1.0 / 23.0;
    p = p * -a2 + 1.0 / 21.0;
    p = p * -a2 + 1.0 / 19.0;
    p = p * -a2 + 1.0 / 17.0;
    p = p * -a2 + 1.0 / 15.0;
    p = p * -a2 + 1.0 / 13.0;
    p = p * -a2 + 1.0 / 11.0;
    p = p * -a2 + 1.0 / 9.0;
    p = p * -a2 + 1.0 / 7.0;
    p = p * -a2 + 1.0 / 5.0;
    p = p * -a2 + 1.0 / 3.0;
    double r = 4.0 * (a - a * (a2 * p));
    const double PIO2 = 1.57079632679489661923, PI_ = 3.14159265358979323846;
    const double r_swapped = PIO2 - r;
    r = swap ? r_swapped : r;
    const double r_left = PI_ - r;
    r = copysign(1.0, x) < 0.0 ? r_left : r;   /* signbit(x), in a vectorisable form */
    return copysign(r, y);
}

static HS_KATTR void HS_KFN(be_lanes)(const hs_model_t *m, hs_be_lanes_t *L)
{
    const hs_params_t *p = &m->p;
    const hs_airfoil_t *af = &m->af;
    const int n = L->n;
    if (n % 8 != 0) __builtin_unreachable();   /* padded by hs_be_lanes_eval: no remainder loop */
    const double *restrict U0x = L->U0x, *restrict U0z = L->U0z;
    const double *restrict U1x = L->U1x, *restrict U1z = L->U1z;
    const double *restrict Uzx = L->Uzx, *restrict Uzz = L->Uzz;
    const double *restrict ORv = L->ORv, *restrict lam0 = L->lam0, *restrict lam1 = L->lam1;
    const double *restrict re_tab = af->re, *restrict lre_tab = af->log_re;
    const int n_alpha = af->n_alpha, n_re = af->n_re;
    const double tmax = (double)(n_alpha - 1), alpha0 = af->alpha0, dalpha = af->dalpha;
    const double re_lo = re_tab[0], re_hi = re_tab[n_re - 1];
    const int32_t jn = n_re > 1 ? 1 : 0;   /* offset of the second Re row */
    const double idalpha = 1.0 / dalpha, re_per_V = p->rho * p->c_bl / p->mu_air;
    const double PI_ = 3.14159265358979323846, TWO_PI = 6.28318530717958647693;
    /* per-station scratch, one entry a lane */
    _Alignas(64) double V2s[HS_LANES_MAX], cas[HS_LANES_MAX], sas[HS_LANES_MAX];
    _Alignas(64) double fs[HS_LANES_MAX], res[HS_LANES_MAX], lres[HS_LANES_MAX];
    _Alignas(64) int32_t ia[HS_LANES_MAX], jr[HS_LANES_MAX];
    /* the sums, local until the end: stores the compiler can prove do not
     * touch the tables it gathers from */
    _Alignas(64) double B0x[HS_LANES_MAX], B0z[HS_LANES_MAX], B1x[HS_LANES_MAX];
    _Alignas(64) double B1z[HS_LANES_MAX], Bxx[HS_LANES_MAX], Bxz[HS_LANES_MAX];

    for (int l = 0; l < n; ++l) B0x[l] = B0z[l] = B1x[l] = B1z[l] = Bxx[l] = Bxz[l] = 0.0;
    const hs_quadrature_t *qs[2] = {&m->q_lift, &m->q_drag};
    for (int i = 0; i < 5; ++i)
        for (int jq = 0; jq < 2; ++jq) {
            const hs_quadrature_t *q = qs[jq];
            const int lift = jq == 0;
            const double *restrict tab = lift ? af->cl : af->cd;
            const double r = q->r[i], xr = q->xr[i], c_t = q->cos_tw[i], s_t = q->sin_tw[i];
            /* velocities, angle of attack, Reynolds number, the alpha index */
            for (int l = 0; l < n; ++l) {
                const double vi = ORv[l] * (lam0[l] + xr * lam1[l]);
                const double Vx = U0x[l] + r * U1x[l] - vi * Uzx[l];
                const double Vz = U0z[l] + r * U1z[l] - vi * Uzz[l];
                const double vx = c_t * Vx - s_t * Vz, vz = s_t * Vx + c_t * Vz;
                const double V2 = vx * vx + vz * vz;
                const double V = sqrt(V2 > 0.0 ? V2 : 1.0), iV = 1.0 / V;
                cas[l] = vx * iV;
                sas[l] = vz * iV;
                V2s[l] = V2;
                double alpha = HS_KFN(v_atan2)(vz, vx);
                const double alpha_wrapped = alpha - TWO_PI;
                alpha = alpha >= PI_ ? alpha_wrapped : alpha;   /* wrap_pi of atan2's range */
                double t = (alpha - alpha0) * idalpha;
                t = t > 0.0 ? t : 0.0;   /* NaN too */
                t = t > tmax ? tmax : t;
                int32_t ii = (int32_t)t;
                ii = ii > n_alpha - 2 ? n_alpha - 2 : ii;
                ia[l] = ii;
                fs[l] = t - (double)ii;
                const double re = V * re_per_V;
                res[l] = re;
                lres[l] = HS_KFN(v_log)(re > 0.0 ? re : 1.0);
                jr[l] = 0;
            }
            /* Re row: j = #{k in 1..n_re-2 : re[k] < Re} (the scalar linear search) */
            for (int k = 1; k < n_re - 1; ++k) {
                const double rk = re_tab[k];
                for (int l = 0; l < n; ++l) jr[l] += rk < res[l] ? 1 : 0;
            }
            const double w = q->w[i], wr = w * r, wx = w * xr;
            for (int l = 0; l < n; ++l) {
                /* one Re row (jn = 0): j = 0 and the weight 0, as in the scalar code */
                const int32_t j = jr[l];
                const double l0 = lre_tab[j], l1 = lre_tab[j + jn];
                double wre = (lres[l] - l0) / (jn ? l1 - l0 : 1.0);
                wre = res[l] <= re_lo ? 0.0 : wre;
                wre = res[l] >= re_hi ? 1.0 : wre;
                wre = jn ? wre : 0.0;
                const int32_t o0 = j * n_alpha + ia[l];
                const int32_t o1 = o0 + jn * n_alpha;
                const double f = fs[l];
                const double c = (1.0 - wre) * ((1.0 - f) * tab[o0] + f * tab[o0 + 1])
                               + wre * ((1.0 - f) * tab[o1] + f * tab[o1 + 1]);
                const double V2 = V2s[l];
                const double qc = 0.5 * p->rho * V2 * p->c_bl * c;
                const double ca = cas[l], sa = sas[l];
                const double qsa = qc * sa, qca = -qc * ca, mqsa = -qc * sa;
                const double fs_x = lift ? qsa : qca;
                const double fs_z = lift ? qca : mqsa;
                const int ok = V2 > 0.0;
                const double g0 = c_t * fs_x + s_t * fs_z, g1 = -s_t * fs_x + c_t * fs_z;
                const double f0 = ok ? g0 : 0.0;
                const double f1 = ok ? g1 : 0.0;
                B0x[l] += w * f0;
                B0z[l] += w * f1;
                B1x[l] += wr * f0;
                B1z[l] += wr * f1;
                Bxx[l] += wx * f0;
                Bxz[l] += wx * f1;
            }
        }
    memcpy(L->B0x, B0x, (size_t)n * sizeof *B0x);
    memcpy(L->B0z, B0z, (size_t)n * sizeof *B0z);
    memcpy(L->B1x, B1x, (size_t)n * sizeof *B1x);
    memcpy(L->B1z, B1z, (size_t)n * sizeof *B1z);
    memcpy(L->Bxx, Bxx, (size_t)n * sizeof *Bxx);
    memcpy(L->Bxz, Bxz, (size_t)n * sizeof *Bxz);
}

#undef HS_KFN
#undef HS_KCAT
#undef HS_KCAT2
