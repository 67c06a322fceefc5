/*
 * linalg.c - dense linear algebra through LAPACKE.
 *
 * Built against the LAPACKE of the scipy-openblas32 wheel, whose header
 * declares every symbol with a "scipy_" prefix (HS_SCIPY_OPENBLAS defined by
 * the build), or against a system LAPACKE with the plain names.
 */
#include "helisim.h"

#include <lapacke.h>

#ifdef HS_SCIPY_OPENBLAS
#define HS_LAPACKE(name) scipy_LAPACKE_##name
#else
#define HS_LAPACKE(name) LAPACKE_##name
#endif

#include <math.h>

#define HS_LINALG_MAXN 64

static int all_finite(const double *v, long n)
{
    for (long i = 0; i < n; ++i)
        if (!isfinite(v[i])) return 0;
    return 1;
}

/* Row-major in and out, as the header says, but through LAPACKE's
 * column-major work routine on stack copies: the row-major LAPACKE driver
 * transposes into heap buffers on every call, and this solve runs inside
 * loops (the trim's Newton and Levenberg-Marquardt steps, the parameters'
 * inertia inverse; the derivative's coupled solve is csrc/dense_solve.c,
 * checked against this one).  The transposes are the ones that driver makes,
 * so the results are the same bit for bit. */
int hs_linalg_solve(int n, int nrhs, double *A, double *B)
{
    if (A == NULL || B == NULL || n < 1 || nrhs < 1 || n > HS_LINALG_MAXN || nrhs > HS_LINALG_MAXN)
        return HS_EINVAL;
    /* a NaN in would be a NaN out reported as success (or, by LAPACKE's own
     * NaN check in its high-level drivers, an "illegal argument") */
    if (!all_finite(A, (long)n * n) || !all_finite(B, (long)n * nrhs)) return HS_ENONFINITE;
    lapack_int ipiv[HS_LINALG_MAXN];
    double Ac[HS_LINALG_MAXN * HS_LINALG_MAXN], Bc[HS_LINALG_MAXN * HS_LINALG_MAXN];
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) Ac[j * n + i] = A[i * n + j];
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < nrhs; ++j) Bc[j * n + i] = B[i * nrhs + j];
    lapack_int info = HS_LAPACKE(dgesv_work)(LAPACK_COL_MAJOR, n, nrhs, Ac, n, ipiv, Bc, n);
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) A[i * n + j] = Ac[j * n + i];
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < nrhs; ++j) B[i * nrhs + j] = Bc[j * n + i];
    if (info > 0) return HS_ESINGULAR;
    if (info < 0) return HS_ELAPACK;
    if (!all_finite(B, (long)n * nrhs)) return HS_ESINGULAR;   /* numerically singular */
    return HS_OK;
}

int hs_linalg_eig(int n, double *A, double *wr, double *wi, double *vr)
{
    if (A == NULL || wr == NULL || wi == NULL || n < 1 || n > HS_LINALG_MAXN) return HS_EINVAL;
    if (!all_finite(A, (long)n * n)) return HS_ENONFINITE;
    double vl_dummy[1];
    double vr_local[1];
    lapack_int info = HS_LAPACKE(dgeev)(LAPACK_ROW_MAJOR, 'N', vr != NULL ? 'V' : 'N', n, A, n, wr, wi,
                                        vl_dummy, 1, vr != NULL ? vr : vr_local, vr != NULL ? n : 1);
    if (info > 0) return HS_ENOCONV;
    if (info < 0) return HS_ELAPACK;
    if (!all_finite(wr, n) || !all_finite(wi, n) || (vr != NULL && !all_finite(vr, (long)n * n)))
        return HS_EDIVERGED;
    return HS_OK;
}
