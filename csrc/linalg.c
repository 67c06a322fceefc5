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
#define HS_LINALG_MAXRHS 4096

static int all_finite(const double *v, long n)
{
    for (long i = 0; i < n; ++i)
        if (!isfinite(v[i])) return 0;
    return 1;
}

int hs_linalg_solve(int n, int nrhs, double *A, double *B)
{
    if (A == NULL || B == NULL || n < 1 || nrhs < 1 || n > HS_LINALG_MAXN
        || nrhs > HS_LINALG_MAXRHS)
        return HS_EINVAL;
    /* LAPACKE's own NaN check would call a NaN an "illegal argument" */
    if (!all_finite(A, (long)n * n) || !all_finite(B, (long)n * nrhs)) return HS_ENONFINITE;
    lapack_int ipiv[HS_LINALG_MAXN];
    lapack_int info = HS_LAPACKE(dgesv)(LAPACK_ROW_MAJOR, n, nrhs, A, n, ipiv, B, nrhs);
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
