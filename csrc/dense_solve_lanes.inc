/* dense_solve_lanes.inc - hs_dense_solve (dense_solve.c) for HS_LANE_VEHICLES
 * systems of one size at once, structure of arrays (hs_lu_lanes_t), included
 * by lanes.c once per instruction set with HS_KATTR and HS_KSUF as for
 * blade_element_lanes.inc.  The same algorithm and the same operations in the
 * same order as the scalar solve (partial pivoting on the first largest |a|,
 * the exact-zero multipliers skipped, back substitution), so each lane's
 * result equals hs_dense_solve's bit for bit.  The row exchange is done with
 * selects, only for the rows that some lane pivots on; the innermost loops
 * run over the lanes, which the compiler vectorises. */

#define HS_KCAT2(a, b) a##b
#define HS_KCAT(a, b) HS_KCAT2(a, b)
#define HS_KFN(f) HS_KCAT(f, HS_KSUF)

static HS_KATTR void HS_KFN(lu_lanes)(hs_lu_lanes_t *S)
{
    enum { NL = HS_LANE_VEHICLES };
    const int n = S->n;
    double *restrict A = S->A, *restrict b = S->b;
#define AL(i, j) (A + ((size_t)(i) * (size_t)n + (size_t)(j)) * NL)
#define BL(i) (b + (size_t)(i) * NL)
    /* lanes beyond nl: the identity, so that they stay finite and regular */
    for (int l = S->nl; l < NL; ++l)
        for (int i = 0; i < n; ++i) {
            for (int j = 0; j < n; ++j) AL(i, j)[l] = i == j ? 1.0 : 0.0;
            BL(i)[l] = 0.0;
        }
    _Alignas(64) double amax[NL], inv[NL], lf[NL];
    _Alignas(64) int32_t piv[NL], sing[NL];
    for (int l = 0; l < NL; ++l) sing[l] = 0;
    for (int k = 0; k < n; ++k) {
        double *restrict rk = AL(k, 0), *restrict bk = BL(k);
        for (int l = 0; l < NL; ++l) {
            amax[l] = fabs(rk[(size_t)k * NL + l]);
            piv[l] = k;
        }
        for (int i = k + 1; i < n; ++i) {
            const double *restrict ai = AL(i, k);
            for (int l = 0; l < NL; ++l) {
                const double a = fabs(ai[l]);
                const int gt = a > amax[l];
                amax[l] = gt ? a : amax[l];
                piv[l] = gt ? i : piv[l];
            }
        }
        int any_swap = 0;
        for (int l = 0; l < NL; ++l) {
            sing[l] |= amax[l] == 0.0;
            any_swap |= piv[l] != k;
        }
        if (any_swap)
            for (int i = k + 1; i < n; ++i) {
                int used = 0;
                for (int l = 0; l < NL; ++l) used |= piv[l] == i;
                if (!used) continue;
                double *restrict ri = AL(i, 0), *restrict bi = BL(i);
                for (int j = k; j < n; ++j)
                    for (int l = 0; l < NL; ++l) {
                        const int sel = piv[l] == i;
                        const double t = rk[(size_t)j * NL + l], u = ri[(size_t)j * NL + l];
                        rk[(size_t)j * NL + l] = sel ? u : t;
                        ri[(size_t)j * NL + l] = sel ? t : u;
                    }
                for (int l = 0; l < NL; ++l) {
                    const int sel = piv[l] == i;
                    const double t = bk[l], u = bi[l];
                    bk[l] = sel ? u : t;
                    bi[l] = sel ? t : u;
                }
            }
        /* a singular lane divides by zero here: it is flagged, and its numbers unused */
        for (int l = 0; l < NL; ++l) inv[l] = 1.0 / rk[(size_t)k * NL + l];
        for (int i = k + 1; i < n; ++i) {
            double *restrict ri = AL(i, 0), *restrict bi = BL(i);
            for (int l = 0; l < NL; ++l) lf[l] = ri[(size_t)k * NL + l] * inv[l];
            for (int j = k + 1; j < n; ++j)
                for (int l = 0; l < NL; ++l) {
                    const double v = ri[(size_t)j * NL + l], e = v - lf[l] * rk[(size_t)j * NL + l];
                    ri[(size_t)j * NL + l] = lf[l] == 0.0 ? v : e;   /* the scalar skip */
                }
            for (int l = 0; l < NL; ++l) {
                const double v = bi[l], e = v - lf[l] * bk[l];
                bi[l] = lf[l] == 0.0 ? v : e;
            }
        }
    }
    for (int i = n - 1; i >= 0; --i) {
        double *restrict bi = BL(i);
        const double *restrict ri = AL(i, 0);
        _Alignas(64) double s[NL];
        for (int l = 0; l < NL; ++l) s[l] = bi[l];
        for (int j = i + 1; j < n; ++j) {
            const double *restrict bj = BL(j);
            for (int l = 0; l < NL; ++l) s[l] -= ri[(size_t)j * NL + l] * bj[l];
        }
        for (int l = 0; l < NL; ++l) bi[l] = s[l] / ri[(size_t)i * NL + l];
    }
    for (int l = 0; l < NL; ++l) S->status[l] = sing[l] ? HS_ESINGULAR : HS_OK;
#undef AL
#undef BL
}

#undef HS_KFN
#undef HS_KCAT
#undef HS_KCAT2
