/*
 * dense_solve.c - small dense linear solve without LAPACKE, for the
 * derivative's hot path (the coupled solve of size 7 + 2 N_b in main_rotor.c,
 * the tip-path-plane fit).  At these sizes the LAPACKE driver's overhead
 * (argument checks, transposes, the BLAS level-2 kernels and their dispatch)
 * costs more than the elimination itself.  Same algorithm as dgesv: LU with
 * partial pivoting (the row of largest |a| in the column), applied to the
 * right-hand side as the elimination proceeds, then back substitution.
 */
#include "helisim.h"
#include "dense_solve.h"

#include <math.h>
#include <stddef.h>

int hs_dense_solve(int n, double *A, double *b)
{
    if (A == NULL || b == NULL || n < 1 || n > HS_DENSE_MAXN) return HS_EINVAL;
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
        const double *rk = A + k * n;
        for (int i = k + 1; i < n; ++i) {
            double *ri = A + i * n;
            const double l = ri[k] * inv;
            if (l == 0.0) continue;   /* the coupled matrix is sparse: skip exact zeros */
            for (int j = k + 1; j < n; ++j) ri[j] -= l * rk[j];
            b[i] -= l * b[k];
        }
    }
    for (int i = n - 1; i >= 0; --i) {
        double s = b[i];
        for (int j = i + 1; j < n; ++j) s -= A[i * n + j] * b[j];
        b[i] = s / A[i * n + i];
    }
    return HS_OK;
}
