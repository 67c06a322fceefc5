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

/* Solve A x = b in place for a bordered block-diagonal matrix of size
 * n = n0 + 2 nblk (row-major n x n, destroyed; b becomes x):
 *     [ A00  A01 ]   A00: n0 x n0 (the body and rotor-speed rows)
 *     [ A10  D   ]   D = diag(D_0, ..., D_{nblk-1}), each D_k 2 x 2 (a blade)
 * the shape of the coupled solve of main_rotor.c (each blade couples to the
 * body and the rotor, not to another blade).  In the rows below n0 only
 * columns [0, n0) and the row's own block are read: the rest is taken as
 * zero.  Each D_k is eliminated first (2 x 2 elimination with partial
 * pivoting), W_k = D_k^-1 [A10_k | b_k], which leaves the Schur complement
 *     S = A00 - sum_k A01_k W_k,   S x0 = b0 - sum_k A01_k w_k,
 * solved by hs_dense_solve; then x_k = w_k - W_k x0.  About a third of the
 * operations of hs_dense_solve at n = 11, a tenth at n = 15.  Block-wise
 * elimination of the blades is stable where the blade blocks are the
 * blades' positive definite inertia (a mass matrix).  Returns HS_OK,
 * HS_EINVAL (NULL, n0 < 1, nblk < 0 or n > HS_DENSE_MAXN) or HS_ESINGULAR (a
 * zero pivot of a block or of S).  nblk = 0 is hs_dense_solve itself.
 * Checked against LAPACKE in tests/test_dense_solve.py. */
int hs_bordered_solve(int n0, int nblk, double *A, double *b);

#endif
