/* dense_solve_lanes.inc - hs_bordered_solve and hs_dense_solve (dense_solve.c)
 * for HS_LANE_VEHICLES systems of one size at once, structure of arrays
 * (hs_lu_lanes_t), included by lanes.c once per instruction set with HS_KATTR
 * and HS_KSUF as for blade_element_lanes.inc.  The same algorithm and the same
 * operations in the same order as the scalar solves (the 2 x 2 blocks
 * eliminated first with their row pivot, then partial pivoting on the first
 * largest |a|, the exact-zero multipliers skipped, back substitution), so each
 * lane's result equals hs_bordered_solve's bit for bit.  The row exchange is done with
 * selects, only for the rows that some lane pivots on; the innermost loops
 * run over the lanes, which the compiler vectorises. */

#define HS_KCAT2(a, b) a##b
#define HS_KCAT(a, b) HS_KCAT2(a, b)
#define HS_KFN(f) HS_KCAT(f, HS_KSUF)
#if defined(__GNUC__) || defined(__clang__)
#define HS_LU_INLINE static inline __attribute__((always_inline)) HS_KATTR
#else
#define HS_LU_INLINE static inline HS_KATTR
#endif

/* hs_dense_solve of size n on lanes [0, nv) of A, b (layout of hs_lu_lanes_t,
 * size n; nv a multiple of 8, at most HS_LANE_VEHICLES); sing[l] is set where
 * a pivot is zero. */
HS_LU_INLINE void HS_KFN(lu_core)(int n, const int nv, double *restrict A, double *restrict b,
                                     int32_t *restrict sing)
{
    enum { NL = HS_LANE_VEHICLES };
    if (nv % 8 != 0 || nv > NL) __builtin_unreachable();   /* whole vectors */
#define AL(i, j) (A + ((size_t)(i) * (size_t)n + (size_t)(j)) * NL)
#define BL(i) (b + (size_t)(i) * NL)
    _Alignas(64) double amax[NL], inv[NL], lf[NL];
    _Alignas(64) double inv_d[HS_DENSE_MAXN][NL];   /* the pivots' reciprocals */
    /* the pivot rows as doubles: a select of the width of the compare, which
     * the compiler vectorises (an int32 index kept it scalar) */
    _Alignas(64) double piv[NL];
    for (int k = 0; k < n; ++k) {
        double *restrict rk = AL(k, 0), *restrict bk = BL(k);
        for (int l = 0; l < nv; ++l) {
            amax[l] = fabs(rk[(size_t)k * NL + l]);
            piv[l] = (double)k;
        }
        for (int i = k + 1; i < n; ++i) {
            const double *restrict ai = AL(i, k);
            for (int l = 0; l < nv; ++l) {
                const double a = fabs(ai[l]);
                const int gt = a > amax[l];
                amax[l] = gt ? a : amax[l];
                piv[l] = gt ? (double)i : piv[l];
            }
        }
        int any_swap = 0;
        for (int l = 0; l < nv; ++l) {
            sing[l] |= amax[l] == 0.0;
            any_swap |= piv[l] != (double)k;
        }
        if (any_swap)
            for (int i = k + 1; i < n; ++i) {
                int used = 0;
                for (int l = 0; l < nv; ++l) used |= piv[l] == (double)i;
                if (!used) continue;
                double *restrict ri = AL(i, 0), *restrict bi = BL(i);
                for (int j = k; j < n; ++j)
                    for (int l = 0; l < nv; ++l) {
                        const int sel = piv[l] == (double)i;
                        const double t = rk[(size_t)j * NL + l], u = ri[(size_t)j * NL + l];
                        rk[(size_t)j * NL + l] = sel ? u : t;
                        ri[(size_t)j * NL + l] = sel ? t : u;
                    }
                for (int l = 0; l < nv; ++l) {
                    const int sel = piv[l] == (double)i;
                    const double t = bk[l], u = bi[l];
                    bk[l] = sel ? u : t;
                    bi[l] = sel ? t : u;
                }
            }
        /* a singular lane divides by zero here: it is flagged, and its numbers unused */
        for (int l = 0; l < nv; ++l) inv_d[k][l] = inv[l] = 1.0 / rk[(size_t)k * NL + l];
        for (int i = k + 1; i < n; ++i) {
            double *restrict ri = AL(i, 0), *restrict bi = BL(i);
            for (int l = 0; l < nv; ++l) lf[l] = ri[(size_t)k * NL + l] * inv[l];
            for (int j = k + 1; j < n; ++j)
                for (int l = 0; l < nv; ++l) {
                    const double v = ri[(size_t)j * NL + l], e = v - lf[l] * rk[(size_t)j * NL + l];
                    ri[(size_t)j * NL + l] = lf[l] == 0.0 ? v : e;   /* the scalar skip */
                }
            for (int l = 0; l < nv; ++l) {
                const double v = bi[l], e = v - lf[l] * bk[l];
                bi[l] = lf[l] == 0.0 ? v : e;
            }
        }
    }
    for (int i = n - 1; i >= 0; --i) {
        double *restrict bi = BL(i);
        const double *restrict ri = AL(i, 0);
        _Alignas(64) double s[NL];
        for (int l = 0; l < nv; ++l) s[l] = bi[l];
        for (int j = i + 1; j < n; ++j) {
            const double *restrict bj = BL(j);
            for (int l = 0; l < nv; ++l) s[l] -= ri[(size_t)j * NL + l] * bj[l];
        }
        for (int l = 0; l < nv; ++l) bi[l] = s[l] * inv_d[i][l];
    }
#undef AL
#undef BL
}

/* hs_bordered_solve(S->n0, (S->n - S->n0) / 2, ...) on lanes [0, S->nl),
 * solving lanes [0, nv): nl rounded up to whole vectors (lu_lanes: a
 * constant for a full block, whose loops then have no remainder) */
HS_LU_INLINE void HS_KFN(lu_lanes_nv)(hs_lu_lanes_t *S, const int nv)
{
    enum { NL = HS_LANE_VEHICLES };
    const int n = S->n, n0 = S->n0, nblk = (S->n - S->n0) / 2;
    if (nv % 8 != 0 || nv > NL) __builtin_unreachable();
    double *restrict A = S->A, *restrict b = S->b;
#define AL(i, j) (A + ((size_t)(i) * (size_t)n + (size_t)(j)) * NL)
#define BL(i) (b + (size_t)(i) * NL)
    /* lanes [nl, nv): the identity, so that they stay finite and regular */
    for (int l = S->nl; l < nv; ++l)
        for (int i = 0; i < n; ++i) {
            for (int j = 0; j < n; ++j) AL(i, j)[l] = i == j ? 1.0 : 0.0;
            BL(i)[l] = 0.0;
        }
    _Alignas(64) int32_t sing[NL];
    for (int l = 0; l < NL; ++l) sing[l] = 0;   /* lanes beyond nv: HS_OK, unused */
    /* the blocks, as hs_bordered_solve eliminates them; the pivot row
     * chosen per lane with selects */
    for (int k = 0; k < nblk; ++k) {
        const int r = n0 + 2 * k;
        double *restrict q0 = AL(r, 0), *restrict q1 = AL(r + 1, 0);
        double *restrict bq0 = BL(r), *restrict bq1 = BL(r + 1);
        _Alignas(64) double sw[NL], ab[NL], lf[NL], ia[NL], id[NL];
        for (int l = 0; l < nv; ++l) {
            const double u0 = q0[(size_t)r * NL + l], u1 = q1[(size_t)r * NL + l];
            const double v0 = q0[(size_t)(r + 1) * NL + l], v1 = q1[(size_t)(r + 1) * NL + l];
            const int s = fabs(u1) > fabs(u0);
            const double a = s ? u1 : u0, c = s ? u0 : u1;
            const double bb = s ? v1 : v0, dd = s ? v0 : v1;
            const double lq = c / (a != 0.0 ? a : 1.0);   /* a = 0: flagged */
            const double d = dd - lq * bb;
            sing[l] |= (a == 0.0) | (d == 0.0);
            sw[l] = s ? 1.0 : 0.0;
            ab[l] = bb;
            lf[l] = lq;
            ia[l] = 1.0 / (a != 0.0 ? a : 1.0);
            id[l] = 1.0 / (d != 0.0 ? d : 1.0);
        }
        for (int j = 0; j < n0; ++j)
            for (int l = 0; l < nv; ++l) {
                const int s = sw[l] != 0.0;
                const double t0 = q0[(size_t)j * NL + l], t1 = q1[(size_t)j * NL + l];
                const double p0 = s ? t1 : t0, p1 = s ? t0 : t1;
                const double y1 = (p1 - lf[l] * p0) * id[l];
                const double y0 = (p0 - ab[l] * y1) * ia[l];
                q0[(size_t)j * NL + l] = y0;
                q1[(size_t)j * NL + l] = y1;
            }
        for (int l = 0; l < nv; ++l) {
            const int s = sw[l] != 0.0;
            const double p0 = s ? bq1[l] : bq0[l], p1 = s ? bq0[l] : bq1[l];
            const double y1 = (p1 - lf[l] * p0) * id[l];
            const double y0 = (p0 - ab[l] * y1) * ia[l];
            bq0[l] = y0;
            bq1[l] = y1;
        }
        for (int i = 0; i < n0; ++i) {
            double *restrict ri = AL(i, 0), *restrict bi = BL(i);
            const double *restrict c0 = AL(i, r), *restrict c1 = AL(i, r + 1);
            for (int j = 0; j < n0; ++j)
                for (int l = 0; l < nv; ++l)
                    ri[(size_t)j * NL + l] = ri[(size_t)j * NL + l] - c0[l] * q0[(size_t)j * NL + l]
                                           - c1[l] * q1[(size_t)j * NL + l];
            for (int l = 0; l < nv; ++l) bi[l] = bi[l] - c0[l] * bq0[l] - c1[l] * bq1[l];
        }
    }
    if (nblk > 0)   /* S to the front, n0 x n0 (in place: no entry read is overwritten first) */
        for (int i = 0; i < n0; ++i)
            for (int j = 0; j < n0; ++j)
                for (int l = 0; l < nv; ++l)
                    A[((size_t)i * n0 + j) * NL + l] = AL(i, j)[l];
    HS_KFN(lu_core)(n0, nv, A, b, sing);
    for (int k = 0; k < nblk; ++k) {
        const int r = n0 + 2 * k;
        const double *restrict q0 = AL(r, 0), *restrict q1 = AL(r + 1, 0);
        double *restrict bq0 = BL(r), *restrict bq1 = BL(r + 1);
        for (int j = 0; j < n0; ++j) {
            const double *restrict bj = BL(j);
            for (int l = 0; l < nv; ++l) {
                bq0[l] -= q0[(size_t)j * NL + l] * bj[l];
                bq1[l] -= q1[(size_t)j * NL + l] * bj[l];
            }
        }
    }
    for (int l = 0; l < NL; ++l) S->status[l] = sing[l] ? HS_ESINGULAR : HS_OK;
#undef AL
#undef BL
}

static HS_KATTR void HS_KFN(lu_lanes)(hs_lu_lanes_t *S)
{
    const int nv = (S->nl + 7) / 8 * 8;
    if (nv >= HS_LANE_VEHICLES) HS_KFN(lu_lanes_nv)(S, HS_LANE_VEHICLES);
    else HS_KFN(lu_lanes_nv)(S, nv);
}

#undef HS_LU_INLINE
#undef HS_KFN
#undef HS_KCAT
#undef HS_KCAT2
