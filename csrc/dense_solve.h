/* dense_solve.h - internal: small dense linear solve for the derivative's hot
 * path (dense_solve.c). */
#ifndef HS_DENSE_SOLVE_H
#define HS_DENSE_SOLVE_H

/* Largest system: the coupled body, rotor-speed and blade accelerations,
 * 7 + 2 HS_MAX_BLADES unknowns (main_rotor.c). */
#define HS_DENSE_MAXN 24

/* Solve A x = b in place (A row-major n x n, destroyed; b becomes x) by
 * Gaussian elimination with partial (row) pivoting, the algorithm of
 * LAPACK's dgesv.  No allocation.  Returns HS_OK, HS_EINVAL (NULL, n < 1 or
 * n > HS_DENSE_MAXN) or HS_ESINGULAR (an exactly zero pivot, as dgesv's
 * info > 0).  Checked against LAPACKE in tests/test_dense_solve.py. */
int hs_dense_solve(int n, double *A, double *b);

#endif
