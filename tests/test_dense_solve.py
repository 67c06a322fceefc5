"""The derivative's small dense solve and its bordered block-diagonal form
(csrc/dense_solve.c, no LAPACKE) against LAPACKE's dgesv (hs_linalg_solve), both
built straight from csrc/ with tests/cbuild.py and called through ctypes.

Tolerance: both are LU with partial pivoting; on matrices of condition number
below 1e4 of size n <= 24 the two solutions agree to a few ulp times n times the
condition number, far inside 1e-11 relative (the elimination order differs:
LAPACK blocks and scales by the reciprocal pivot through BLAS kernels)."""
from __future__ import annotations

import ctypes

import numpy as np
import pytest

from cbuild import CSRC, build

HS_OK, HS_EINVAL, HS_ESINGULAR = 0, 1, 4
MAXN = 24  # HS_DENSE_MAXN: 7 + 2 HS_MAX_BLADES


@pytest.fixture(scope="module")
def lib(tmp_path_factory):
    d = tmp_path_factory.mktemp("dense_solve")
    path = build(d / "libhs_dense.so", [CSRC / "dense_solve.c", CSRC / "linalg.c"], shared=True)
    c = ctypes.CDLL(str(path))
    dp = ctypes.POINTER(ctypes.c_double)
    c.hs_dense_solve.argtypes = [ctypes.c_int, dp, dp]
    c.hs_dense_solve.restype = ctypes.c_int
    c.hs_bordered_solve.argtypes = [ctypes.c_int, ctypes.c_int, dp, dp]
    c.hs_bordered_solve.restype = ctypes.c_int
    c.hs_linalg_solve.argtypes = [ctypes.c_int, ctypes.c_int, dp, dp]
    c.hs_linalg_solve.restype = ctypes.c_int
    return c


def _ptr(a):
    return a.ctypes.data_as(ctypes.POINTER(ctypes.c_double))


def _solve(lib, A, b, lapacke=False):
    A = np.ascontiguousarray(A, dtype=np.float64).copy()
    x = np.ascontiguousarray(b, dtype=np.float64).copy()
    n = A.shape[0]
    st = lib.hs_linalg_solve(n, 1, _ptr(A), _ptr(x)) if lapacke else lib.hs_dense_solve(n, _ptr(A), _ptr(x))
    return st, x


def _mass_matrix_like(rng, nb, governed):
    """The structure of the coupled solve of main_rotor.c: a symmetric positive
    definite 7 + 2 nb matrix with entries of very different scale (vehicle mass
    ~8 kg, inertias ~0.1 kg m^2, blade moments ~0.06 kg m^2, hub couplings), blade
    blocks not coupled to each other, and the governed rotor's row replaced by
    Omega_dot = 0 (no longer symmetric)."""
    n = 7 + 2 * nb
    scale = np.array([8.0, 8.0, 8.0, 0.2, 0.5, 0.3, 0.01] + [0.06, 0.05] * nb)
    C = rng.normal(size=(n, n)) * 0.3
    for k in range(nb):       # blades couple to the body and rotor, not to each other
        for j in range(nb):
            if j != k:
                C[7 + 2 * k:9 + 2 * k, 7 + 2 * j:9 + 2 * j] = 0.0
    S = np.sqrt(scale)
    A = (C @ C.T + np.eye(n)) * np.outer(S, S)
    for k in range(nb):
        for j in range(nb):
            if j != k:
                A[7 + 2 * k:9 + 2 * k, 7 + 2 * j:9 + 2 * j] = 0.0
    A = 0.5 * (A + A.T) + np.diag(scale)
    if governed:
        A[6, :] = 0.0
        A[6, 6] = 1.0
    return A


@pytest.mark.parametrize("n", [1, 2, 3, 6, 7, 11, 15, 23, 24])
def test_dense_solve_matches_lapacke_random(lib, n):
    rng = np.random.default_rng(n)
    for _ in range(50):
        A = rng.normal(size=(n, n)) + 0.5 * n * np.eye(n)
        b = rng.normal(size=n)
        assert np.linalg.cond(A) < 1e4
        st, x = _solve(lib, A, b)
        st_l, x_l = _solve(lib, A, b, lapacke=True)
        assert st == st_l == HS_OK
        assert np.allclose(x, x_l, rtol=1e-11, atol=1e-11 * np.abs(x_l).max())
        # and the residual is round-off: |A x - b| <= n eps |A| |x| (times a margin of 10)
        assert np.all(np.abs(A @ x - b) <= 10 * n * 2.2e-16 * (np.abs(A) @ np.abs(x) + np.abs(b)))


@pytest.mark.parametrize("nb", [2, 3, 4, 8])
@pytest.mark.parametrize("governed", [False, True])
def test_dense_solve_matches_lapacke_on_mass_matrices(lib, nb, governed):
    rng = np.random.default_rng(100 + nb)
    for _ in range(30):
        A = _mass_matrix_like(rng, nb, governed)
        b = rng.normal(size=A.shape[0]) * 10.0
        assert np.linalg.cond(A) < 1e4
        st, x = _solve(lib, A, b)
        st_l, x_l = _solve(lib, A, b, lapacke=True)
        assert st == st_l == HS_OK
        assert np.allclose(x, x_l, rtol=1e-11, atol=1e-11 * np.abs(x_l).max())


def test_dense_solve_pivots(lib):
    """A zero on the diagonal needs a row exchange; the answer is exact here."""
    A = np.array([[0.0, 2.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 4.0]])
    st, x = _solve(lib, A, np.array([2.0, 3.0, 8.0]))
    assert st == HS_OK and np.array_equal(x, [3.0, 1.0, 2.0])


def test_dense_solve_singular_and_bad_arguments(lib):
    A = np.array([[1.0, 2.0], [2.0, 4.0]])     # rank 1: the second pivot is exactly zero
    st, _ = _solve(lib, A, np.array([1.0, 2.0]))
    st_l, _ = _solve(lib, A, np.array([1.0, 2.0]), lapacke=True)
    assert st == st_l == HS_ESINGULAR
    assert _solve(lib, np.zeros((3, 3)), np.ones(3))[0] == HS_ESINGULAR
    one = np.ones(1)
    assert lib.hs_dense_solve(0, _ptr(one), _ptr(one)) == HS_EINVAL
    big = np.eye(MAXN + 1)
    assert lib.hs_dense_solve(MAXN + 1, _ptr(big), _ptr(np.ones(MAXN + 1))) == HS_EINVAL
    assert lib.hs_dense_solve(1, None, _ptr(one)) == HS_EINVAL
    assert lib.hs_dense_solve(1, _ptr(one), None) == HS_EINVAL


def _bordered(lib, A, b, n0=7):
    A = np.ascontiguousarray(A, dtype=np.float64).copy()
    x = np.ascontiguousarray(b, dtype=np.float64).copy()
    n = A.shape[0]
    return lib.hs_bordered_solve(n0, (n - n0) // 2, _ptr(A), _ptr(x)), x


@pytest.mark.parametrize("nb", [1, 2, 3, 4, 8])
@pytest.mark.parametrize("case", ["free", "governed", "held body", "frozen blades"])
def test_bordered_solve_matches_lapacke_on_mass_matrices(lib, nb, case):
    """The coupled solve's shapes (main_rotor.c): the mass matrix, the governed
    rotor's row replaced, the held body's six rows replaced by the identity, the
    blades' rows replaced by the identity (blade dynamics off).  Tolerance as for the
    dense solve: both eliminate stably (the blade blocks are positive definite), so
    the two agree to a few ulp times n times cond(A) < 1e4, inside 1e-11."""
    rng = np.random.default_rng(200 + nb)
    for _ in range(30):
        A = _mass_matrix_like(rng, nb, case == "governed")
        if case == "held body":
            A[:6, :] = 0.0
            A[:6, :6] = np.eye(6)
        if case == "frozen blades":
            A[7:, :] = 0.0
            A[7:, 7:] = np.eye(2 * nb)
        b = rng.normal(size=A.shape[0]) * 10.0
        st, x = _bordered(lib, A, b)
        st_l, x_l = _solve(lib, A, b, lapacke=True)
        assert st == st_l == HS_OK
        assert np.allclose(x, x_l, rtol=1e-11, atol=1e-11 * np.abs(x_l).max())


def test_bordered_solve_pivots_in_a_block_and_ignores_other_blades_entries(lib):
    """A blade block [[0, 1], [2, 0]] needs its row exchange; the rows of one blade
    are read only in the body's columns and its own block (the rest, garbage here,
    is taken as zero), and the answer equals the dense solve of the matrix with
    those entries zero."""
    rng = np.random.default_rng(7)
    n0, nb = 7, 2
    n = n0 + 2 * nb
    A = _mass_matrix_like(rng, nb, False)
    A[n0:n0 + 2, n0:n0 + 2] = [[0.0, 1.0], [2.0, 0.0]]
    b = rng.normal(size=n)
    st_ref, x_ref = _solve(lib, A, b, lapacke=True)
    G = A.copy()
    G[n0:n0 + 2, n0 + 2:] = 1e300      # blade 0's row, blade 1's columns: not read
    G[n0 + 2:, n0:n0 + 2] = np.nan
    st, x = _bordered(lib, G, b)
    assert st == st_ref == HS_OK
    # cond(A) < 1e4 (checked in _mass_matrix_like's callers): 1e-11 as above
    assert np.linalg.cond(A) < 1e4
    assert np.allclose(x, x_ref, rtol=1e-11, atol=1e-11 * np.abs(x_ref).max())


def test_bordered_solve_without_blocks_is_the_dense_solve(lib):
    rng = np.random.default_rng(3)
    A = rng.uniform(-1, 1, size=(9, 9))
    b = rng.uniform(-1, 1, size=9)
    st, x = _bordered(lib, A, b, n0=9)
    st_d, x_d = _solve(lib, A, b)
    assert st == st_d == HS_OK and np.array_equal(x, x_d)


def test_bordered_solve_singular_and_bad_arguments(lib):
    rng = np.random.default_rng(5)
    A = _mass_matrix_like(rng, 2, False)
    S = A.copy()
    S[9:11, 9:11] = [[1.0, 2.0], [2.0, 4.0]]   # blade 1's block of rank 1
    assert _bordered(lib, S, np.ones(11))[0] == HS_ESINGULAR
    S = A.copy()
    S[9:11, 9:11] = 0.0
    assert _bordered(lib, S, np.ones(11))[0] == HS_ESINGULAR
    S = A.copy()
    S[:7, :] = 0.0                              # the body's rows zero: S singular
    S[:7, 7:] = 1.0
    assert _bordered(lib, S, np.ones(11))[0] == HS_ESINGULAR
    one = np.ones(MAXN + 2)
    big = np.eye(MAXN + 2)
    assert lib.hs_bordered_solve(0, 1, _ptr(big), _ptr(one)) == HS_EINVAL
    assert lib.hs_bordered_solve(7, -1, _ptr(big), _ptr(one)) == HS_EINVAL
    assert lib.hs_bordered_solve(MAXN + 1, 0, _ptr(big), _ptr(one)) == HS_EINVAL
    assert lib.hs_bordered_solve(7, (MAXN - 7) // 2 + 1, _ptr(big), _ptr(one)) == HS_EINVAL
    assert lib.hs_bordered_solve(7, 2, None, _ptr(one)) == HS_EINVAL
    assert lib.hs_bordered_solve(7, 2, _ptr(big), None) == HS_EINVAL
