/*
 * dense_solve.c - small dense linear solve without LAPACKE, for the
 * derivative's hot path (the coupled solve of size 7 + 2 N_b in main_rotor.c,
 * the tip-path-plane fit).  At these sizes the LAPACKE driver's overhead
 * (argument checks, transposes, the BLAS level-2 kernels and their dispatch)
 * costs more than the elimination itself.  Same algorithm as dgesv: LU with
 * partial pivoting (the row of largest |a| in the column), applied to the
 * right-hand side as the elimination proceeds, then back substitution.
 * hs_bordered_solve eliminates the coupled solve's blade blocks first and
 * solves the remaining body block with hs_dense_solve (dense_solve.h).
 * dense_solve_lanes.inc repeats both, operation for operation, for many
 * systems at once: keep them in step (tests/c/test_lanes.c compares them
 * bit for bit).
 */
#include "helisim.h"
#include "dense_solve.h"

#include <math.h>
#include <stddef.h>

#if defined(__GNUC__) || defined(__clang__)
#define HS_INLINE static inline __attribute__((always_inline))
#else
#define HS_INLINE static inline
#endif

/* The elimination of hs_dense_solve, inlined where n is a constant (the
 * coupled solve's border of 7) so that the compiler unrolls it. */
HS_INLINE int dense_core(int n, double *A, double *b)
{
    double inv_d[HS_DENSE_MAXN];   /* the pivots' reciprocals, for the back substitution */
    for (int k = 0; k < n; ++k) {
        int piv = k;
        double amax = fabs(A[k * n + k]);
        for (int i = k + 1; i < n; ++i) {
            const double a = fabs(A[i * n + k]);
            if (a > amax) {
                amax = a;
                piv = i;
            }
        }
        if (amax == 0.0) return HS_ESINGULAR;
        if (piv != k) {
            for (int j = k; j < n; ++j) {
                const double t = A[k * n + j];
                A[k * n + j] = A[piv * n + j];
                A[piv * n + j] = t;
            }
            const double t = b[k];
            b[k] = b[piv];
            b[piv] = t;
        }
        const double inv = 1.0 / A[k * n + k];
        inv_d[k] = inv;
        const double *rk = A + k * n;
        for (int i = k + 1; i < n; ++i) {
            double *ri = A + i * n;
            const double l = ri[k] * inv;
            if (l == 0.0) continue;   /* the coupled matrix is sparse: skip exact zeros */
            for (int j = k + 1; j < n; ++j) ri[j] -= l * rk[j];
            b[i] -= l * b[k];
        }
    }
    /* back substitution, multiplying by the reciprocals (no division on the
     * chain from one unknown to the next) */
    for (int i = n - 1; i >= 0; --i) {
        double s = b[i];
        for (int j = i + 1; j < n; ++j) s -= A[i * n + j] * b[j];
        b[i] = s * inv_d[i];
    }
    return HS_OK;
}

int hs_dense_solve(int n, double *A, double *b)
{
    if (A == NULL || b == NULL || n < 1 || n > HS_DENSE_MAXN) return HS_EINVAL;
    return dense_core(n, A, b);
}

HS_INLINE int bordered_core(int n0, int nblk, double *A, double *b)
{
    const int n = n0 + 2 * nblk;
    for (int k = 0; k < nblk; ++k) {
        const int r = n0 + 2 * k;
        double *r0 = A + (size_t)r * n, *r1 = r0 + n;
        /* the block's pivot: the row of larger |a| in its first column */
        if (fabs(r1[r]) > fabs(r0[r])) {
            double *t = r0;
            r0 = r1;
            r1 = t;
            const double tb = b[r];
            b[r] = b[r + 1];
            b[r + 1] = tb;
        }
        const double a = r0[r], ab = r0[r + 1];
        if (a == 0.0) return HS_ESINGULAR;
        const double l = r1[r] / a;
        const double d = r1[r + 1] - l * ab;
        if (d == 0.0) return HS_ESINGULAR;
        const double ia = 1.0 / a, id = 1.0 / d;
        /* W_k = D_k^-1 A10_k and w_k = D_k^-1 b_k, into the block's rows */
        double *W0 = A + (size_t)r * n, *W1 = W0 + n;
        for (int j = 0; j < n0; ++j) {
            const double y1 = (r1[j] - l * r0[j]) * id;
            const double y0 = (r0[j] - ab * y1) * ia;
            W0[j] = y0;
            W1[j] = y1;
        }
        {
            const double y1 = (b[r + 1] - l * b[r]) * id;
            const double y0 = (b[r] - ab * y1) * ia;
            b[r] = y0;
            b[r + 1] = y1;
        }
        /* the Schur complement: A00 -= A01_k W_k, b0 -= A01_k w_k */
        for (int i = 0; i < n0; ++i) {
            double *ri = A + (size_t)i * n;
            const double c0 = ri[r], c1 = ri[r + 1];
            for (int j = 0; j < n0; ++j) ri[j] = ri[j] - c0 * W0[j] - c1 * W1[j];
            b[i] = b[i] - c0 * b[r] - c1 * b[r + 1];
        }
    }
    double S[HS_DENSE_MAXN * HS_DENSE_MAXN];
    for (int i = 0; i < n0; ++i)
        for (int j = 0; j < n0; ++j) S[i * n0 + j] = A[(size_t)i * n + j];
    const int st = dense_core(n0, S, b);
    if (st != HS_OK) return st;
    for (int k = 0; k < nblk; ++k) {
        const int r = n0 + 2 * k;
        const double *W0 = A + (size_t)r * n, *W1 = W0 + n;
        double s0 = b[r], s1 = b[r + 1];
        for (int j = 0; j < n0; ++j) {
            s0 -= W0[j] * b[j];
            s1 -= W1[j] * b[j];
        }
        b[r] = s0;
        b[r + 1] = s1;
    }
    return HS_OK;
}

int hs_bordered_solve(int n0, int nblk, double *A, double *b)
{
    if (A == NULL || b == NULL || n0 < 1 || nblk < 0 || n0 + 2 * nblk > HS_DENSE_MAXN)
        return HS_EINVAL;
    if (nblk == 0) return dense_core(n0, A, b);
    /* the coupled solve's border (main_rotor.c) and the usual blade counts,
     * constants for the compiler (it unrolls the loops: the same operations) */
    if (n0 == 7) {
        switch (nblk) {
        case 2: return bordered_core(7, 2, A, b);
        case 3: return bordered_core(7, 3, A, b);
        case 4: return bordered_core(7, 4, A, b);
        default: return bordered_core(7, nblk, A, b);
        }
    }
    return bordered_core(n0, nblk, A, b);
}
