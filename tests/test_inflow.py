"""Tests of the inflow sub-models, csrc/inflow.c (paper Section 3.5, Eqs. 62-65).

Johnson's empirical induced velocity (NASA TP-2005-213477), the Pitt-Peters
helpers and right-hand side (Pitt & Peters 1981, Peters & HaQuang 1988, paper
Eqs. 62-64), the wind-axes to hub-axes rotation and the Cheeseman & Bennett
(1955) ground effect.  The C file is compiled on its own into a shared library
with the project's strict flags (tests/cbuild.py), together with a small
vectorising harness written by this module, and called through ctypes.

Tolerances (each one is justified where it is used):
  * closed-form comparisons: 1e-13 relative.  The quantities are O(1) and
    computed with a handful of operations, or by a root solve that stops at a
    relative step of 1e-15 (a few ulps); 1e-13 leaves a margin of ~100 ulps.
  * steady states found by integrating the RHS: limited by how far the
    transient has decayed (e^-40 and below) and by rounding of the RHS
    (~1e-16 relative); we ask for 1e-9 relative.
  * continuity: see assert_continuous_1d (scale-free zoom test).
"""
from __future__ import annotations

import ctypes
import math
import sys
from pathlib import Path

import numpy as np
import pytest

TESTS = Path(__file__).resolve().parent
if str(TESTS) not in sys.path:
    sys.path.insert(0, str(TESTS))

from cbuild import CSRC, build  # noqa: E402

PI = math.pi
M11 = 8.0 / (3.0 * PI)
M22 = 16.0 / (45.0 * PI)
A15 = 15.0 * PI / 64.0

# Johnson TP-2005-213477 parameters (Table 4 and the VRS model).
VZA, VZB, VXC = -1.5, -2.1, 0.75
VZD, VZN, QN, VZX, QX, VZE, VXM = -0.2, -0.45, 0.85, -1.5, 1.25, -2.0, 0.95

HS_OK, HS_EINVAL, HS_ENONFINITE = 0, 1, 3
PETERS, JOHNSON, JOHNSON_MF = 0, 1, 2
MODELS = (PETERS, JOHNSON, JOHNSON_MF)
V_MIN = 1.0e-3       # HS_INFLOW_V_MIN
GE_CAP = 0.5         # HS_INFLOW_GE_ZR_CAP

HARNESS = r"""
#include "inflow.h"
void t_johnson(long n, const double *vx, const double *vz, double *out)
{ for (long i = 0; i < n; ++i) out[i] = hs_inflow_johnson(vx[i], vz[i]); }
void t_baseline(long n, const double *vx, const double *vz, double *out)
{ for (long i = 0; i < n; ++i) out[i] = hs_inflow_johnson_baseline(vx[i], vz[i]); }
void t_vteff(long n, const double *mu, const double *muz, const double *ct, double *out)
{ for (long i = 0; i < n; ++i) out[i] = hs_inflow_vt_eff(mu[i], muz[i], ct[i]); }
/* p: n x 9 rows (l0, ls, lc, mu, mu_z, C_T, C_L, C_M, k); out: n x 3 */
void t_rhs(long n, const double *p, int model, double *out, int *status)
{
    for (long i = 0; i < n; ++i) {
        const double *q = p + 9 * i;
        status[i] = hs_inflow_pp_rhs(q, q[3], q[4], q[5], q[6], q[7], q[8], model, out + 3 * i);
    }
}
"""


# ------------------------------------------------------------------ library
class Lib:
    """ctypes wrapper: scalar functions of inflow.c plus vectorised harness calls."""

    def __init__(self, path: Path):
        c = ctypes.CDLL(str(path))
        d, i = ctypes.c_double, ctypes.c_int
        dp = ctypes.POINTER(ctypes.c_double)
        self.c = c
        for name, args in [("hs_inflow_johnson", [d, d]), ("hs_inflow_johnson_baseline", [d, d]),
                           ("hs_inflow_wake_skew", [d, d]), ("hs_inflow_wake_angle", [d, d]),
                           ("hs_inflow_vt", [d, d]), ("hs_inflow_vm", [d, d, d, d]),
                           ("hs_inflow_vt_eff", [d, d, d]), ("hs_inflow_lambda_emp", [d, d, d]),
                           ("hs_inflow_ground_effect", [d, d])]:
            f = getattr(c, name)
            f.restype, f.argtypes = d, args
        c.hs_inflow_L1.restype, c.hs_inflow_L1.argtypes = None, [d, dp]
        c.hs_inflow_M.restype, c.hs_inflow_M.argtypes = None, [dp]
        c.hs_inflow_pp_rhs.restype = i
        c.hs_inflow_pp_rhs.argtypes = [dp, d, d, d, d, d, d, i, dp]
        for name in ("hs_inflow_wind_to_hub", "hs_inflow_hub_to_wind"):
            f = getattr(c, name)
            f.restype, f.argtypes = None, [d, d, i, d, d, dp, dp]
        lp = ctypes.c_long
        c.t_johnson.argtypes = [lp, dp, dp, dp]
        c.t_baseline.argtypes = [lp, dp, dp, dp]
        c.t_vteff.argtypes = [lp, dp, dp, dp, dp]
        c.t_rhs.argtypes = [lp, dp, i, dp, ctypes.POINTER(ctypes.c_int)]

    # scalar conveniences
    def J(self, vx, vz):
        return self.c.hs_inflow_johnson(vx, vz)

    def Jb(self, vx, vz):
        return self.c.hs_inflow_johnson_baseline(vx, vz)

    def L1(self, X):
        out = (ctypes.c_double * 9)()
        self.c.hs_inflow_L1(X, out)
        return np.array(out[:]).reshape(3, 3)

    def rhs(self, lam, mu, mu_z, CT, CL=0.0, CM=0.0, k=1.0, model=JOHNSON):
        lamv = (ctypes.c_double * 3)(*lam)
        out = (ctypes.c_double * 3)()
        st = self.c.hs_inflow_pp_rhs(lamv, mu, mu_z, CT, CL, CM, k, model, out)
        return st, np.array(out[:])

    def rot(self, name, mux, muy, gamma, s, c):
        a, b = ctypes.c_double(), ctypes.c_double()
        getattr(self.c, name)(mux, muy, gamma, s, c, ctypes.byref(a), ctypes.byref(b))
        return a.value, b.value

    # vectorised
    @staticmethod
    def _p(a):
        return a.ctypes.data_as(ctypes.POINTER(ctypes.c_double))

    def Jv(self, vx, vz, baseline=False):
        vx, vz = np.broadcast_arrays(np.asarray(vx, float), np.asarray(vz, float))
        vx, vz = np.ascontiguousarray(vx.ravel()), np.ascontiguousarray(vz.ravel())
        out = np.empty_like(vx)
        f = self.c.t_baseline if baseline else self.c.t_johnson
        f(vx.size, self._p(vx), self._p(vz), self._p(out))
        return out

    def vteff_v(self, mu, muz, ct):
        mu, muz, ct = (np.ascontiguousarray(a.ravel()) for a in
                       np.broadcast_arrays(*(np.asarray(x, float) for x in (mu, muz, ct))))
        out = np.empty_like(mu)
        self.c.t_vteff(mu.size, self._p(mu), self._p(muz), self._p(ct), self._p(out))
        return out

    def rhs_v(self, P, model):
        P = np.ascontiguousarray(np.asarray(P, float).reshape(-1, 9))
        out = np.empty((P.shape[0], 3))
        st = np.empty(P.shape[0], dtype=np.intc)
        self.c.t_rhs(P.shape[0], self._p(P), model, self._p(out),
                     st.ctypes.data_as(ctypes.POINTER(ctypes.c_int)))
        return out, st


@pytest.fixture(scope="module")
def lib(tmp_path_factory) -> Lib:
    d = tmp_path_factory.mktemp("inflow")
    harness = d / "inflow_harness.c"
    harness.write_text(HARNESS)
    path = build(d / "libhs_inflow.so", [CSRC / "inflow.c", harness], shared=True)
    return Lib(path)


# ------------------------------------------------------------ references
def mt_roots(vx, vz):
    """All positive real roots of v^2 (Vx^2 + (Vz + v)^2) = 1 (NumPy companion matrix)."""
    r = np.roots([1.0, 2.0 * vz, vz * vz + vx * vx, 0.0, -1.0])
    r = r[(np.abs(r.imag) < 1e-9 * np.maximum(1, np.abs(r))) & (r.real > 0)].real
    return np.sort(r)


def mt_polish(vx, vz, v):
    """Newton polish of a root found by np.roots (its accuracy is only ~1e-12)."""
    for _ in range(5):
        u = vz + v
        f = v * v * (vx * vx + u * u) - 1.0
        df = 2.0 * v * (vx * vx + 2 * v * v + 3 * vz * v + vz * vz)
        v -= f / df
    return v


def assert_continuous_1d(f, xs, label, zoom_pts=201, flag_ratio=2.0, keep=0.1):
    """Scale-free continuity test of f (vectorised) along the grid xs.

    A jump J inside a cell keeps its size however finely the cell is divided,
    while for a continuous function the largest difference shrinks with the
    step: by 1/n for a Lipschitz function and by 1/sqrt(n) even for a
    square-root singularity (Johnson's speed factor near VxM).  Cells whose
    difference is more than flag_ratio times both neighbours (a smooth function
    gives ratios ~1, a square-root point ~2.4), and the three largest cells,
    are divided twice into zoom_pts points (a 4e4-fold refinement); the largest
    remaining difference must be below `keep` (0.1) times the cell's
    difference: a continuous function gives 2.5e-5 (Lipschitz) to 5e-3 (square
    root), a jump gives ~1.  Also asserts finiteness everywhere.
    """
    xs = np.asarray(xs, float)
    v = f(xs)
    assert np.all(np.isfinite(v)), f"{label}: non-finite values"
    d = np.abs(np.diff(v))
    nb = np.maximum(np.r_[0.0, d[:-1]], np.r_[d[1:], 0.0])
    cand = set(np.nonzero(d > flag_ratio * nb + 1e-13)[0].tolist())
    cand |= set(np.argsort(d)[-3:].tolist())
    for i in sorted(cand):
        if d[i] <= 1e-12:
            continue
        a, b = xs[i], xs[i + 1]
        for _ in range(2):
            sub = np.linspace(a, b, zoom_pts)
            vs = f(sub)
            assert np.all(np.isfinite(vs)), f"{label}: non-finite values near x = {a}"
            ds = np.abs(np.diff(vs))
            j = int(np.argmax(ds))
            a, b = sub[j], sub[j + 1]
        assert ds[j] <= keep * d[i] + 1e-13, (
            f"{label}: jump of {ds[j]:.3e} at x = {a:.15g} (cell difference {d[i]:.3e})")


# ================================================================== Johnson
def test_hover(lib):
    assert lib.J(0.0, 0.0) == pytest.approx(1.0, rel=1e-14, abs=0)


def test_climb_momentum_theory(lib):
    """Axial climb (Vz > 0): v = -Vz/2 + sqrt(Vz^2/4 + 1), closed form of momentum theory."""
    vz = np.r_[np.linspace(1e-9, 10.0, 501), 1e2, 1e4, 1e8]
    ref = 1.0 / (vz / 2 + np.sqrt(vz * vz / 4 + 1))   # same root, no cancellation
    np.testing.assert_allclose(lib.Jv(0.0, vz), ref, rtol=1e-13, atol=0)


def test_windmill_brake_momentum_theory(lib):
    """Fast axial descent: v = -Vz/2 - sqrt(Vz^2/4 - 1).  Johnson's model returns momentum
    theory below VzB = -2.1 (between -2.1 and -2 it is still on the A-B bridge)."""
    vz = np.r_[np.linspace(-2.1, -12.0, 400), -1e3, -1e6]
    ref = -vz / 2 - np.sqrt(vz * vz / 4 - 1)
    ref_stable = 1.0 / (-vz / 2 + np.sqrt(vz * vz / 4 - 1))   # product of roots = 1
    np.testing.assert_allclose(ref[:400], ref_stable[:400], rtol=1e-12)
    np.testing.assert_allclose(lib.Jv(0.0, vz), ref_stable, rtol=1e-13, atol=0)


def test_forward_flight_momentum_theory(lib):
    """Vx >= VxC: the baseline is momentum theory, whose root is unique there (checked), for
    any Vz; the VRS increment still acts up to VxM, so the full model is momentum theory for
    Vx >= VxM."""
    n = 0
    for vx in (0.75, 0.8, 0.9, 0.95, 1.0, 1.5, 3.0, 10.0):
        for vz in np.linspace(-6.0, 4.0, 41):
            r = mt_roots(vx, vz)
            assert r.size == 1
            ref = mt_polish(vx, vz, r[0])
            assert lib.Jb(vx, vz) == pytest.approx(ref, rel=1e-13)
            if vx >= VXM:
                assert lib.J(vx, vz) == pytest.approx(ref, rel=1e-13)
            assert lib.J(-vx, vz) == lib.J(vx, vz)        # |Vx| is used
            n += 1
    assert n == 328


def test_climb_with_speed_momentum_theory(lib):
    """Vz >= 0 at any speed: momentum theory (unique root)."""
    for vx in (0.0, 0.1, 0.5, 0.7):
        for vz in (0.0, 0.3, 1.0, 5.0):
            r = mt_roots(vx, vz)
            assert r.size == 1
            assert lib.J(vx, vz) == pytest.approx(mt_polish(vx, vz, r[0]), rel=1e-13)


def test_normal_and_windmill_branches_below_VxC(lib):
    """0 < Vx < VxC: normal-state root (largest) for VzA' <= Vz < 0 and windmill root
    (smallest) for Vz <= VzB', away from the VRS increment's range (E', D')."""
    for vx in (0.05, 0.3, 0.6):
        r = vx / VXC
        A = VZA + 0.2 * r * r
        B = VZB + 0.2 * r * r + (0.7 * 0.6 * (2 * r - 1) ** 3 if r > 0.5 else 0.0)
        for vz in np.linspace(A, -1e-6, 15):
            ref = mt_polish(vx, vz, mt_roots(vx, vz)[-1])
            assert lib.Jb(vx, vz) == pytest.approx(ref, rel=1e-13)
        for vz in np.linspace(B, -6.0, 15):
            ref = mt_polish(vx, vz, mt_roots(vx, vz)[0])
            assert lib.Jb(vx, vz) == pytest.approx(ref, rel=1e-13)
            assert lib.J(vx, vz) == lib.Jb(vx, vz)       # below E' there is no increment


def test_consistency_figure(lib):
    """Johnson's consistency figure: at Vx = 0, Vz + v = 1.0, 0.85, 1.25 at Vz = 0, -0.45, -1.5
    (so v = 2.75 at Vz = -1.5, near the peak of the curve), with zero heave damping
    d(Vz + v)/dVz = 0 at N and X and heave instability d(Vz + v)/dVz < 0 between them."""
    for vz, q in ((0.0, 1.0), (-0.45, 0.85), (-1.5, 1.25)):
        assert vz + lib.J(0.0, vz) == pytest.approx(q, abs=1e-13)
    assert lib.J(0.0, -1.5) == pytest.approx(2.75, abs=1e-13)
    zs = np.linspace(-2.2, 0.0, 22001)
    v = lib.Jv(0.0, zs)
    i = int(np.argmax(v))
    assert -1.65 <= zs[i] <= -1.5 and 2.75 <= v[i] <= 2.8
    # Central differences with h = 1e-6: truncation error h^2 v''' / 6 ~ 1e-11 on a
    # smooth piece; at X = A the curvature jumps (value and slope continuous), giving an
    # O(h * jump in v'') ~ 1e-5 error, hence the 2e-5 bound.
    h = 1e-6
    for vz in (VZN, VZX):
        slope = ((vz + h + lib.J(0, vz + h)) - (vz - h + lib.J(0, vz - h))) / (2 * h)
        assert abs(slope) < 2e-5
    mid = np.linspace(-1.45, -0.5, 50)
    q = mid + lib.Jv(0.0, mid)
    assert np.all(np.diff(q) < 0)          # Vz + v decreases as Vz increases: unstable


def test_speed_factor(lib):
    """g = (1 - s^6)^0.5, s = Vx/VxM, read back from the increment at N':
    Delta(N') = g [(Vz+v)_N - (VzN' + v_base(VzN'))].  Both ends are checked: g = 1 in axial
    flight (also covered by the consistency figure) and g -> 0 at Vx -> VxM, where the model
    must meet the baseline.  (1 - s)^0.5 would give g(0.5) = 0.71 instead of 0.992."""
    for s in (0.0, 0.2, 0.5, 0.7, 0.9, 0.99, 0.999999):
        vx = s * VXM
        om = 1 - s * s
        Np = (VZN + VZX) / 2 + (VZN - VZX) / 2 * om ** 0.2
        full = QN - (Np + lib.Jb(vx, Np))
        g = (lib.J(vx, Np) - lib.Jb(vx, Np)) / full
        assert g == pytest.approx(math.sqrt(1 - s ** 6), rel=1e-12, abs=1e-12)
    assert (lib.J(0, VZN) - lib.Jb(0, VZN)) / (QN - VZN - lib.Jb(0, VZN)) == pytest.approx(1.0, rel=1e-14)
    # at and beyond VxM no increment; just below it the increment is ~ sqrt(6 (1 - s))
    zs = np.linspace(-2.5, -0.01, 500)
    np.testing.assert_array_equal(lib.Jv(VXM, zs), lib.Jv(VXM, zs, baseline=True))
    eps = 1e-12
    diff = np.abs(lib.Jv(VXM * (1 - eps), zs) - lib.Jv(VXM * (1 - eps), zs, baseline=True))
    assert diff.max() < 10 * math.sqrt(6 * eps)


def test_vrs_increment_range(lib):
    """The increment acts only for VzE' < Vz < VzD' (and Vz < 0, Vx < VxM)."""
    for vx in (0.0, 0.3, 0.6, 0.9):
        s = vx / VXM
        Xp = (VZN + VZX) / 2 - (VZN - VZX) / 2 * (1 - s * s) ** 1.5
        Ep = VZE + (Xp - VZX)
        outside = np.r_[np.linspace(VZD, 3.0, 50), np.linspace(Ep, -8.0, 50)]
        np.testing.assert_array_equal(lib.Jv(vx, outside), lib.Jv(vx, outside, baseline=True))
        inside = np.linspace(Ep + 1e-3, VZD - 1e-3, 50)
        assert np.all(lib.Jv(vx, inside) != lib.Jv(vx, inside, baseline=True))


def test_heave_damping_at_shifted_points(lib):
    """Design choice documented in inflow.c: the slope conditions at N', X' fade with g, so
    d(Vz + v)/dVz = (1 - g)(1 + dv_base/dVz) there: ~0 at low speed (< 0.01 for s <= 0.56)."""
    h = 1e-7
    for s in (0.1, 0.3, 0.5):
        vx = s * VXM
        om = 1 - s * s
        for P in ((VZN + VZX) / 2 + (VZN - VZX) / 2 * om ** 0.2,
                  (VZN + VZX) / 2 - (VZN - VZX) / 2 * om ** 1.5):
            up = (P + h + lib.J(vx, P + h) - (P + lib.J(vx, P))) / h
            dn = (P + lib.J(vx, P) - (P - h + lib.J(vx, P - h))) / h
            assert abs(up) < 0.01 and abs(dn) < 0.01


def test_vt_eff_far_field(lib):
    """Far from the rotor's own induced speed (|(mu, mu_z)| > 1e4 lambda_h) V_T,eff is
    momentum theory's V_T with one fixed-point step for lambda_emp; on both sides of that
    switch, and for speeds whose squares overflow, it is the momentum-theory V_T."""
    ct = 0.006
    lh = math.sqrt(ct / 2)
    for scale in (0.999e4, 1.001e4, 1e6, 1e150, 1e300):
        for ang in (0.0, 0.4, 1.2, math.pi / 2, 2.0, math.pi):
            mu, muz = scale * lh * math.cos(ang), scale * lh * math.sin(ang)
            v = lib.c.hs_inflow_vt_eff(mu, muz, ct)
            S = math.hypot(mu, muz)
            # lambda_emp ~ lambda_h^2 / S, so V_T = S (1 + O(1e-8)); 1e-7 relative covers it
            assert math.isfinite(v) and v == pytest.approx(S, rel=1e-7), (scale, ang)
            if scale < 1e100:
                vx, vz = abs(mu) / lh, muz / lh
                le = lh * mt_polish(vx, vz, mt_roots(vx, vz)[-1]) if vz >= 0 else None
                if le is not None:
                    # the momentum-theory root itself: equal to rounding (2e-16 x a few)
                    assert v == pytest.approx(math.hypot(mu, muz + le), rel=1e-13), (scale, ang)


def test_positive_finite_extremes(lib):
    big = [0.0, 1e-300, 1e-12, 1e-6, 0.1, 0.5, 0.62, 0.75, 0.95, 1.0, 3.0, 1e4, 1e8, 1e150, 1e300]
    vxs = np.array(big + [-x for x in big[1:]])
    vzs = np.array(sorted(set(big + [-x for x in big] + [-2.1, -2.0, -1.5, -0.45, -0.2])))
    VX, VZ = np.meshgrid(vxs, vzs)
    v = lib.Jv(VX, VZ)
    assert np.all(np.isfinite(v)) and np.all(v > 0)
    # infinite speeds: the limit v = 0 (no NaN)
    for vx, vz in ((math.inf, 0.0), (0.0, math.inf), (0.0, -math.inf), (math.inf, -math.inf),
                   (0.3, -math.inf), (math.inf, 1.0)):
        r = lib.J(vx, vz)
        assert r == 0.0 or (math.isfinite(r) and r >= 0)
    assert math.isnan(lib.J(math.nan, 0.0)) and math.isnan(lib.J(0.0, math.nan))


def test_johnson_continuity_dense_grid(lib):
    """No jumps: sweeps in Vz at fixed Vx and in Vx at fixed Vz (steps 1e-4 to 2.5e-4), through
    every switching line of the model (Vz = 0, A', B', D', N', X', E'; Vx = 0.9 VxC, VxC, VxM)."""
    vx_lines = [0.0, 0.05, 0.2, 0.4, 0.5, 0.6, 0.675, 0.7, 0.74, 0.749999, 0.75, 0.8,
                0.9, 0.94, 0.949, 0.9499999, 0.95, 1.2]
    zs = np.linspace(-4.0, 1.0, 20001)
    for vx in vx_lines:
        assert_continuous_1d(lambda z, vx=vx: lib.Jv(vx, z), zs, f"Vz sweep at Vx={vx}")
    xs = np.linspace(0.0, 1.3, 13001)
    for vz in np.r_[np.linspace(-3.0, 0.5, 36), -1.45, -1.4, -1.35, -1.975, -1.0, -0.46]:
        assert_continuous_1d(lambda x, vz=vz: lib.Jv(x, vz), xs, f"Vx sweep at Vz={vz}")


def test_johnson_continuity_at_switch_lines(lib):
    """Both sides of every switching line, 1e-10 apart: differences must be < 1e-4 (the local
    slopes are at most ~10, and the square root of g gives ~sqrt(6e-10/0.95) ~ 2.5e-5 at VxM).
    The published model would jump by 3.5e-3 at VxC and ~0.1 at VxM."""
    e = 1e-10
    zs = np.linspace(-3.0, 0.5, 351)
    for x0 in (0.9 * VXC, VXC, VXM):
        d = np.abs(lib.Jv(x0 - e, zs) - lib.Jv(x0 + e, zs))
        assert d.max() < 1e-4, (x0, zs[np.argmax(d)], d.max())
    for vx in np.linspace(0.0, 1.0, 41):
        r, s = vx / VXC, min(vx / VXM, 1.0)
        A = VZA + 0.2 * r * r
        B = VZB + 0.2 * r * r + (0.7 * (A - VZB - 0.2 * r * r) * (2 * r - 1) ** 3 if r > 0.5 else 0)
        Np = (VZN + VZX) / 2 + (VZN - VZX) / 2 * (1 - s * s) ** 0.2
        Xp = (VZN + VZX) / 2 - (VZN - VZX) / 2 * (1 - s * s) ** 1.5
        for z0 in (0.0, A, B, VZD, Np, Xp, VZE + Xp - VZX):
            assert abs(lib.J(vx, z0 - e) - lib.J(vx, z0 + e)) < 1e-4, (vx, z0)


# ============================================================ Pitt-Peters
def test_wake_skew_and_angle(lib):
    """X = tan(chi/2), chi = atan(mu/|lambda|), = sqrt((1 - sin a)/(1 + sin a)) with the paper's
    wake angle a = pi/2 - chi; axial flow X = 0 (a = 90 deg), edgewise X = 1 (a = 0)."""
    for mu in (0.0, 0.01, 0.05, 0.1, 0.3, 1.0):
        for lam in (0.0, 0.01, 0.05, 0.2, -0.03):
            if math.hypot(mu, lam) < V_MIN:
                continue
            X = lib.c.hs_inflow_wake_skew(mu, lam)
            a = lib.c.hs_inflow_wake_angle(mu, lam)
            chi = math.atan2(mu, abs(lam))
            assert X == pytest.approx(math.tan(chi / 2), rel=1e-13, abs=1e-15)
            assert a == pytest.approx(PI / 2 - chi, rel=1e-13, abs=1e-15)
            assert X == pytest.approx(math.sqrt((1 - math.sin(a)) / (1 + math.sin(a))),
                                      rel=1e-12, abs=1e-12)
            assert lib.c.hs_inflow_wake_skew(mu, -lam) == X   # reverse flow: mirror image
    assert lib.c.hs_inflow_wake_skew(0.0, 0.05) == 0.0
    assert lib.c.hs_inflow_wake_angle(0.0, 0.05) == pytest.approx(PI / 2, rel=1e-15)
    assert lib.c.hs_inflow_wake_skew(0.2, 0.0) == pytest.approx(1.0, rel=1e-15)
    assert lib.c.hs_inflow_wake_angle(0.2, 0.0) == pytest.approx(0.0, abs=1e-15)
    # increasing speed at fixed inflow skews the wake monotonically
    Xs = [lib.c.hs_inflow_wake_skew(m, 0.04) for m in np.linspace(0, 1, 101)]
    assert np.all(np.diff(Xs) > 0) and max(Xs) < 1
    # no NaN at the origin, X in [0, 1], continuous (0 at the origin)
    assert lib.c.hs_inflow_wake_skew(0.0, 0.0) == 0.0
    assert lib.c.hs_inflow_wake_skew(1e-9, 0.0) < 1e-5


def test_L1_and_M_match_paper_eq63(lib):
    for a in np.radians([90, 75, 45, 20, 10, 5, 0.5, 0]):
        sa = math.sin(a)
        Xp = math.sqrt((1 - sa) / (1 + sa))
        ref = np.array([[0.5, 0, -A15 * Xp], [0, 4 / (1 + sa), 0], [A15 * Xp, 0, 4 * sa / (1 + sa)]])
        np.testing.assert_allclose(lib.L1(Xp), ref, rtol=1e-13, atol=1e-15)
        assert np.linalg.det(ref) > 0.5           # never singular for 0 <= X <= 1
    # the all-positive symmetric variant would be singular in ordinary forward flight
    Xs = 1 / math.sqrt(1 + A15 ** 2)
    sym = np.array([[0.5, 0, A15 * Xs], [0, 2 * (1 + Xs ** 2), 0], [A15 * Xs, 0, 2 * (1 - Xs ** 2)]])
    assert Xs == pytest.approx(0.805, abs=1e-3) and abs(np.linalg.det(sym)) < 1e-14
    M = (ctypes.c_double * 3)()
    lib.c.hs_inflow_M(M)
    np.testing.assert_allclose(M[:], [M11, M22, M22], rtol=1e-15)


def test_vt_vm_helpers(lib):
    assert lib.c.hs_inflow_vt(0.3, -0.4) == pytest.approx(0.5, rel=1e-15)
    assert lib.c.hs_inflow_vt(0.0, 0.0) == V_MIN
    mu, lam, l0 = 0.1, 0.05, 0.03
    vt = math.hypot(mu, lam)
    assert lib.c.hs_inflow_vm(mu, lam, l0, vt) == pytest.approx((mu ** 2 + lam * (lam + l0)) / vt, rel=1e-14)
    assert lib.c.hs_inflow_vm(0.0, 0.05, 0.05, 0.05) == pytest.approx(0.1, rel=1e-14)  # hover 2 lambda_0
    # where the formula goes negative (lambda < 0 < lambda + lambda_0) it is floored at V_T
    assert lib.c.hs_inflow_vm(0.0, -0.01, 0.03, 0.01) == pytest.approx(0.01, rel=1e-15)
    assert lib.c.hs_inflow_vm(0.0, 0.0, 0.0, 0.0) == V_MIN


def test_vt_eff(lib):
    """V_T,eff = lambda_h / J: hover lambda_h; momentum-theory regimes: the momentum V_T
    sqrt(mu^2 + (mu_z + lambda_emp)^2); VRS: lambda_h / J; C_T < 0 mirror image; C_T = 0:
    free stream (floored)."""
    ct = 0.006
    lh = math.sqrt(ct / 2)
    assert lib.c.hs_inflow_vt_eff(0.0, 0.0, ct) == pytest.approx(lh, rel=1e-14)
    # momentum-theory regimes: climb / Vx >= VxM (unique root) and fast axial descent below
    # VzB = -2.1 (windmill root = the smallest root)
    for mu, muz in ((0.1, 0.0), (0.2, -0.05), (0.0, 0.03), (0.05, 0.2), (0.0, -0.2), (0.3, -0.3)):
        vx, vz = mu / lh, muz / lh
        assert vz >= 0 or vx >= VXM or (vx == 0 and vz < VZB)
        le = lh * mt_polish(vx, vz, mt_roots(vx, vz)[0])
        # le from np.roots + Newton: ~1e-15; 1e-12 covers the hypot and the root solver
        assert lib.c.hs_inflow_vt_eff(mu, muz, ct) == pytest.approx(math.hypot(mu, muz + le), rel=1e-12)
    for mu, muz in ((0.0, -0.45 * lh), (0.0, -1.5 * lh), (0.3 * lh, -lh)):
        J = lib.J(mu / lh, muz / lh)
        assert lib.c.hs_inflow_vt_eff(mu, muz, ct) == pytest.approx(lh / J, rel=1e-14)
        assert lib.c.hs_inflow_lambda_emp(mu, muz, ct) == pytest.approx(lh * J, rel=1e-14)
    for mu, muz in ((0.0, 0.0), (0.1, 0.02), (0.02, -0.05)):
        assert lib.c.hs_inflow_vt_eff(mu, muz, -ct) == lib.c.hs_inflow_vt_eff(mu, -muz, ct)
        assert lib.c.hs_inflow_lambda_emp(mu, muz, -ct) == -lib.c.hs_inflow_lambda_emp(mu, -muz, ct)
    assert lib.c.hs_inflow_vt_eff(0.1, 0.05, 0.0) == pytest.approx(math.hypot(0.1, 0.05), rel=1e-15)
    assert lib.c.hs_inflow_vt_eff(0.0, 0.0, 0.0) == V_MIN
    assert lib.c.hs_inflow_vt_eff(0.0, 0.0, 1e-12) == V_MIN


def test_vt_eff_continuity_and_finiteness(lib):
    """Dense sweeps in mu, mu_z and C_T (through 0, negative thrust, reverse flow)."""
    cts = np.linspace(-0.02, 0.02, 20001)
    for mu in (0.0, 0.005, 0.05, 0.3):
        for muz in (-0.1, -0.05, -0.02, 0.0, 0.03):
            assert_continuous_1d(lambda c, mu=mu, muz=muz: lib.vteff_v(mu, muz, c), cts,
                                 f"V_T,eff(C_T) at mu={mu}, mu_z={muz}")
    mus = np.linspace(0.0, 0.5, 10001)
    muzs = np.linspace(-0.3, 0.3, 12001)
    for ct in (-0.006, 0.0, 1e-7, 0.002, 0.006, 0.02):
        for muz in (-0.15, -0.08, -0.05, 0.0, 0.05):
            assert_continuous_1d(lambda m, ct=ct, muz=muz: lib.vteff_v(m, muz, ct), mus,
                                 f"V_T,eff(mu) at C_T={ct}, mu_z={muz}")
        for mu in (0.0, 0.01, 0.04, 0.2):
            assert_continuous_1d(lambda z, ct=ct, mu=mu: lib.vteff_v(mu, z, ct), muzs,
                                 f"V_T,eff(mu_z) at C_T={ct}, mu={mu}")
    # extremes: positive and finite
    vals = np.array([-1e3, -1.0, -1e-9, 0.0, 1e-9, 1.0, 1e3])
    M, Z, C = np.meshgrid(np.abs(vals), vals, vals)
    out = lib.vteff_v(M, Z, C)
    assert np.all(np.isfinite(out)) and np.all(out >= V_MIN)


def _grid_params():
    """Rows (l0, ls, lc, mu, mu_z, C_T, C_L, C_M, k) on a grid with zeros, negative C_T,
    reverse flow (mu_z + l0 < 0) and large values."""
    l0s = [-0.3, -0.05, 0.0, 0.02, 0.06, 0.3]
    lss = [-0.02, 0.0, 0.03]
    mus = [0.0, 1e-4, 0.05, 0.3, 2.0]
    muzs = [-0.5, -0.08, 0.0, 0.04, 0.5]
    cts = [-0.01, -1e-6, 0.0, 1e-6, 0.006, 0.05]
    cms = [-0.001, 0.0, 0.0005]
    ks = [0.75, 1.0]
    g = np.array(np.meshgrid(l0s, lss, lss, mus, muzs, cts, cms, cms, ks)).reshape(9, -1).T
    return g


@pytest.mark.parametrize("model", MODELS)
def test_rhs_finite_on_grid(lib, model):
    P = _grid_params()
    out, st = lib.rhs_v(P, model)
    assert np.all(st == HS_OK)
    assert np.all(np.isfinite(out))


@pytest.mark.parametrize("model", MODELS)
def test_rhs_continuity(lib, model):
    """Sweeps of each argument through zero, reverse flow and negative thrust."""
    base = np.array([0.03, 0.004, -0.006, 0.08, -0.02, 0.005, 0.0002, -0.0003, 1.0])
    sweeps = {0: np.linspace(-0.2, 0.2, 8001), 3: np.linspace(0.0, 0.4, 8001),
              4: np.linspace(-0.25, 0.25, 10001), 5: np.linspace(-0.02, 0.02, 8001),
              7: np.linspace(-0.01, 0.01, 2001), 8: np.linspace(0.75, 1.0, 1001)}
    variants = [base.copy(), base.copy(), base.copy()]
    variants[1][3] = 0.0                   # hover / axial flight
    variants[2][[0, 4]] = [0.02, -0.05]    # VRS: mu_z ~ -1.3 lambda_h
    for var in variants:
        for idx, xs in sweeps.items():
            for comp in range(3):
                def f(x, idx=idx, comp=comp, var=var):
                    P = np.repeat(var[None, :], x.size, axis=0)
                    P[:, idx] = x
                    out, st = lib.rhs_v(P, model)
                    assert np.all(st == HS_OK)
                    return out[:, comp]
                assert_continuous_1d(f, xs, f"model {model}: d lambda[{comp}] vs arg {idx} at {var}")


def test_rhs_status_codes(lib):
    lam = (ctypes.c_double * 3)(0.05, 0.0, 0.0)
    out = (ctypes.c_double * 3)(7.0, 7.0, 7.0)
    c = lib.c
    assert c.hs_inflow_pp_rhs(None, 0.1, 0.0, 0.005, 0, 0, 1.0, JOHNSON, out) == HS_EINVAL
    assert list(out) == [0.0, 0.0, 0.0]
    assert c.hs_inflow_pp_rhs(lam, 0.1, 0.0, 0.005, 0, 0, 1.0, JOHNSON, None) == HS_EINVAL
    assert c.hs_inflow_pp_rhs(lam, 0.1, 0.0, 0.005, 0, 0, 1.0, 7, out) == HS_EINVAL
    assert c.hs_inflow_pp_rhs(lam, 0.1, 0.0, 0.005, 0, 0, 0.0, JOHNSON, out) == HS_EINVAL
    assert c.hs_inflow_pp_rhs(lam, 0.1, 0.0, 0.005, 0, 0, -1.0, JOHNSON, out) == HS_EINVAL
    assert c.hs_inflow_pp_rhs(lam, math.nan, 0.0, 0.005, 0, 0, 1.0, JOHNSON, out) == HS_ENONFINITE
    assert c.hs_inflow_pp_rhs(lam, 0.1, 0.0, math.inf, 0, 0, 1.0, JOHNSON, out) == HS_ENONFINITE
    bad = (ctypes.c_double * 3)(0.05, math.nan, 0.0)
    assert c.hs_inflow_pp_rhs(bad, 0.1, 0.0, 0.005, 0, 0, 1.0, PETERS, out) == HS_ENONFINITE
    assert c.hs_inflow_pp_rhs(lam, 0.1, 0.0, 0.005, 0, 0, 1.0, PETERS, out) == HS_OK


def integrate(lib, lam, tau_end, dtau, model, mu, mu_z, CT, CL=0.0, CM=0.0, k=1.0, record=False):
    """Classical RK4 in tau on the RHS."""
    lam = np.array(lam, float)
    n = int(round(tau_end / dtau))
    hist = [lam.copy()]

    def f(y):
        st, d = lib.rhs(y, mu, mu_z, CT, CL, CM, k, model)
        assert st == HS_OK
        return d
    for _ in range(n):
        k1 = f(lam)
        k2 = f(lam + 0.5 * dtau * k1)
        k3 = f(lam + 0.5 * dtau * k2)
        k4 = f(lam + dtau * k3)
        lam = lam + dtau / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
        if record:
            hist.append(lam.copy())
    return (lam, np.array(hist)) if record else lam


@pytest.mark.parametrize("model", MODELS)
def test_hover_steady_state_is_momentum_theory(lib, model):
    ct = 0.006
    lh = math.sqrt(ct / 2)
    st, d = lib.rhs([lh, 0, 0], 0.0, 0.0, ct, model=model)
    assert st == HS_OK and np.max(np.abs(d)) < 1e-15
    # Slowest decay: Johnson mode, rate 2 lambda_h / M11 = 0.13 per unit tau; tau = 400
    # leaves e^-52 of the initial error, far below the 1e-9 asked.
    lam = integrate(lib, [0.5 * lh, 0.01, -0.01], 400.0, 0.2, model, 0.0, 0.0, ct)
    np.testing.assert_allclose(lam, [lh, 0, 0], rtol=0, atol=1e-9 * lh)


@pytest.mark.parametrize("model", (JOHNSON, JOHNSON_MF))
@pytest.mark.parametrize("vx,vz", [(0.0, -0.45), (0.0, -1.0), (0.0, -1.5), (0.0, -1.9),
                                   (0.3, -1.2), (0.6, -0.8), (0.5, -2.5), (0.2, 0.5)])
def test_steady_state_reproduces_johnson(lib, model, vx, vz):
    """Steady state with V_T,eff: lambda_0 = lambda_h J(Vx, Vz), lambda_c = (15 pi/32) X lambda_0,
    lambda_s = 0, in and out of the VRS."""
    ct = 0.006
    lh = math.sqrt(ct / 2)
    mu, muz = vx * lh, vz * lh
    l0 = lh * lib.J(vx, vz)
    X = lib.c.hs_inflow_wake_skew(mu, muz + l0)
    star = np.array([l0, 0.0, 15 * PI / 32 * X * l0])
    st, d = lib.rhs(star, mu, muz, ct, model=model)
    assert st == HS_OK and np.max(np.abs(d)) < 1e-14
    # Slowest case: JOHNSON at Vz = -1.5, uniform rate 2 V_T,eff / M11 = 2 lambda_h / (J M11)
    # = 0.047 per unit tau; tau = 1000 leaves e^-47 of the initial error.
    lam = integrate(lib, [lh, 0, 0], 1000.0, 0.1, model, mu, muz, ct)
    np.testing.assert_allclose(lam, star, rtol=0, atol=1e-9 * lh)


def test_peters_mode_is_momentum_theory_not_johnson_in_vrs(lib):
    """Contrast: without the embedding the steady state is a momentum-theory root, far from
    Johnson's value in the VRS (here Vz = -1: J = 2.09 while the normal root is 1.62)."""
    ct = 0.006
    lh = math.sqrt(ct / 2)
    lam = integrate(lib, [lh, 0, 0], 600.0, 0.1, PETERS, 0.0, -lh, ct)
    assert lam[0] / lh == pytest.approx(0.5 + math.sqrt(1.25), rel=1e-9)
    assert abs(lam[0] / lh - lib.J(0.0, -1.0)) > 0.4


@pytest.mark.parametrize("model", MODELS)
@pytest.mark.parametrize("mu", [0.05, 0.1, 0.2, 0.35])
def test_forward_flight_longitudinal_gradient(lib, model, mu):
    """Steady level flight with no moments: lambda_c / lambda_0 = (15 pi / 32) tan(chi/2) > 0
    and lambda_s = 0: the inflow is larger over the rear of the disk (psi = 0, downwind)."""
    ct, muz = 0.006, -0.01
    lam = integrate(lib, [0.03, 0, 0], 300.0, 0.05, model, mu, muz, ct)
    st, d = lib.rhs(lam, mu, muz, ct, model=model)
    assert np.max(np.abs(d)) < 1e-12
    X = lib.c.hs_inflow_wake_skew(mu, muz + lam[0])
    assert lam[2] / lam[0] == pytest.approx(15 * PI / 32 * X, rel=1e-9)
    assert lam[2] > 0 and abs(lam[1]) < 1e-14
    rear, front = lam[0] + lam[2], lam[0] - lam[2]       # r = 1, psi = 0 and pi
    assert rear > front
    # wake angle: flatter wake at higher speed, tan(a) = |lambda| / mu
    a = lib.c.hs_inflow_wake_angle(mu, muz + lam[0])
    assert math.tan(a) == pytest.approx(abs(muz + lam[0]) / mu, rel=1e-12)


def test_wake_flattens_with_speed(lib):
    ct, muz = 0.006, 0.0
    alphas = []
    for mu in (0.02, 0.05, 0.1, 0.2, 0.3):
        lam = integrate(lib, [0.03, 0, 0], 300.0, 0.1, JOHNSON, mu, muz, ct)
        alphas.append(lib.c.hs_inflow_wake_angle(mu, muz + lam[0]))
    assert np.all(np.diff(alphas) < 0) and alphas[0] < PI / 2 and alphas[-1] < math.radians(10)


def test_moment_forcing_signs(lib):
    """Hover, Peters mode (V_M = 2 lambda_0, X = 0): more lift at the rear, -C_M > 0 (C_M < 0,
    nose-down for wind from the nose), gives lambda_c = 2 (-C_M) / V_M > 0; more lift at
    psi = 90 deg, -C_L > 0, gives lambda_s = 2 (-C_L) / V_M > 0.  Inflow follows the load.
    The harmonic rows use V_M,h = sqrt(V_M^2 + (K |lambda_1|)^2), K = 32/(15 pi)
    (annulus momentum, inflow.c), so the steady |lambda_1| = 2 |F| / V_M,h solves
    K^2 q^2 + V_M^2 q - 4 |F|^2 = 0, q = |lambda_1|^2 (a 0.01 % correction here)."""
    ct = 0.006
    lh = math.sqrt(ct / 2)
    CL, CM = -2e-5, -3e-5
    lam = integrate(lib, [lh, 0, 0], 200.0, 0.05, PETERS, 0.0, 0.0, ct, CL, CM)
    # lambda_0 moves too (X = 0 decouples it): it stays lambda_h
    assert lam[0] == pytest.approx(lh, rel=1e-9)
    K, VM, F2 = 32 / (15 * math.pi), 2 * lh, CL ** 2 + CM ** 2
    q = (-VM ** 2 + math.sqrt(VM ** 4 + 16 * K ** 2 * F2)) / (2 * K ** 2)
    VMh = math.hypot(VM, K * math.sqrt(q))
    assert VMh / VM - 1 < 1e-3
    assert lam[1] == pytest.approx(2 * (-CL) / VMh, rel=1e-9)
    assert lam[2] == pytest.approx(2 * (-CM) / VMh, rel=1e-9)
    assert lam[1] > 0 and lam[2] > 0


@pytest.mark.parametrize("CM", [-1e-3, -3e-4, 2e-4])
def test_zero_thrust_cyclic_inflow_is_annulus_momentum(lib, CM):
    """Low-thrust remedy (inflow.c, hs_inflow_vm_harmonic).  Hover, zero thrust,
    a pure first-harmonic load -C_M: Pitt-Peters' V_M is zero and the cyclic gain
    was bounded only by the 1e-3 floor (lambda_c = 2 (-C_M) / 1e-3, i.e. 0.4-2
    here).  Now the steady lambda_c must be that of annulus momentum theory,
    dC_T = 2 lambda |lambda| dA / A per disk element with lambda = r lambda_c cos psi:
    int r cos psi dC_T = -C_M, evaluated here by quadrature (Gauss-Legendre in r,
    the midpoint rule in psi, both converged to 1e-12) and solved by bisection --
    independent of the closed form 16 / (15 pi) lambda_c |lambda_c| in the C code.
    Tolerance 3e-3 relative: the guard HS_INFLOW_V_MIN = 1e-3 on V_M still adds in
    quadrature, (V_MIN / (K lambda_c))^2 / 2 = 0.3e-3 .. 1.8e-3 for these loads
    (lambda_c = 0.024 .. 0.054); the integration (2000 time units, ~100 time
    constants M22 / V_M,h) and the quadrature add < 1e-9."""
    lam = integrate(lib, [0.0, 0.0, 0.0], 2000.0, 0.5, PETERS, 0.0, 0.0, 0.0, 0.0, CM)
    xr, wr = np.polynomial.legendre.leggauss(40)
    r, wr = 0.5 * (xr + 1), 0.5 * wr
    psi = (np.arange(4000) + 0.5) * 2 * math.pi / 4000

    def moment(lc):
        lamd = r[:, None] * lc * np.cos(psi)[None, :]
        dct = 2 * lamd * np.abs(lamd) / math.pi          # per (r dr dpsi)
        return np.sum(wr[:, None] * r[:, None] * r[:, None] * np.cos(psi)[None, :] * dct) \
            * 2 * math.pi / 4000

    lo, hi = -1.0, 1.0
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if moment(mid) < -CM:
            lo = mid
        else:
            hi = mid
    assert lam[2] == pytest.approx(0.5 * (lo + hi), rel=3e-3)
    assert lam[1] == pytest.approx(0.0, abs=1e-15)
    assert abs(lam[2]) < 0.06            # finite and physical (it was 2 |C_M| / 1e-3, up to 2)


def test_time_constants(lib):
    """Uniform-inflow dynamics in hover (X = 0, so row 0 decouples):
        M11 dlambda_0/dtau = C_T - 2 G V_T lambda_0          (paper Eq. 62, G = 1).
    PETERS: V_T = lambda_0, so the row is M11 l' = C_T - 2 l^2 and its linearisation is
    M11 dl' = dC_T - 2 (V_T + lambda_0 dV_T/dlambda_0) dl = dC_T - 2 V_M dl (V_M = 2 lambda_0):
    tau = M11 / (2 V_M) = M11 / (4 lambda_0), not M11 / (2 lambda_0) (which ignores the
    dependence of V_T on lambda_0).  JOHNSON: V_T,eff = lambda_h does not depend on the state:
    tau = M11 / (2 lambda_h).  JOHNSON_MF: the row is scaled by V_M / V_T,eff, giving Peters'
    linearisation again: tau = M11 / (4 lambda_0).  Times are in tau = Omega t (divide by
    Omega for seconds).  Checked against the Jacobian of the RHS and by integration after a
    step in C_T."""
    ct1, ct2 = 0.004, 0.006
    l1, l2 = math.sqrt(ct1 / 2), math.sqrt(ct2 / 2)
    expected = {PETERS: M11 / (4 * l2), JOHNSON: M11 / (2 * l2), JOHNSON_MF: M11 / (4 * l2)}
    h = 1e-7 * l2
    for model, tau in expected.items():
        # Jacobian by central differences: error ~ h^2 f''' / f' ~ 1e-14 relative here
        jac = (lib.rhs([l2 + h, 0, 0], 0, 0, ct2, model=model)[1][0]
               - lib.rhs([l2 - h, 0, 0], 0, 0, ct2, model=model)[1][0]) / (2 * h)
        assert -1.0 / jac == pytest.approx(tau, rel=1e-7)
    # Axial climb (mu = 0, mu_z = 0.02, at each mode's steady state): PETERS and JOHNSON_MF have
    # the same uniform-row Jacobian -2 V_M / M11; JOHNSON has -2 V_T,eff / M11.
    muz = 0.02
    jacs = {}
    for model in MODELS:
        ls = lib.c.hs_inflow_lambda_emp(0.0, muz, ct2)
        jacs[model] = (lib.rhs([ls + h, 0, 0], 0, muz, ct2, model=model)[1][0]
                       - lib.rhs([ls - h, 0, 0], 0, muz, ct2, model=model)[1][0]) / (2 * h)
        assert np.max(np.abs(lib.rhs([ls, 0, 0], 0, muz, ct2, model=model)[1])) < 1e-14
    lam = muz + ls
    vm = lam * (lam + ls) / lam
    assert jacs[PETERS] == pytest.approx(-2 * vm / M11, rel=1e-7)
    assert jacs[JOHNSON_MF] == pytest.approx(jacs[PETERS], rel=1e-7)
    assert jacs[JOHNSON] == pytest.approx(-2 * lam / M11, rel=1e-7)
    # PETERS: exact Riccati solution l(t) = l* tanh(2 l* t / M11 + atanh(l1 / l*)).
    dt = 0.01
    _, hist = integrate(lib, [l1, 0, 0], 60.0, dt, PETERS, 0.0, 0.0, ct2, record=True)
    t = np.arange(hist.shape[0]) * dt
    exact = l2 * np.tanh(2 * l2 * t / M11 + np.arctanh(l1 / l2))
    # RK4 global error ~ (dt/tau)^4 ~ 1e-13 relative; 1e-10 leaves margin for rounding
    np.testing.assert_allclose(hist[:, 0], exact, rtol=1e-10)
    # JOHNSON: exact exponential with tau = M11 / (2 lambda_h).
    _, hist = integrate(lib, [l1, 0, 0], 60.0, dt, JOHNSON, 0.0, 0.0, ct2, record=True)
    exact = l2 + (l1 - l2) * np.exp(-t / expected[JOHNSON])
    np.testing.assert_allclose(hist[:, 0], exact, rtol=1e-10)
    # small step (0.1 %) for the linear time constant of the nonlinear modes: time to 63.2 %
    # of the step, located by linear interpolation; nonlinearity moves it by O(step) = 1e-3.
    for model in (PETERS, JOHNSON_MF):
        cta = ct2 * (1 - 2e-3)
        la = lib.c.hs_inflow_lambda_emp(0, 0, cta)
        _, hist = integrate(lib, [la, 0, 0], 40.0, 0.005, model, 0.0, 0.0, ct2, record=True)
        frac = (hist[:, 0] - la) / (l2 - la)
        i = int(np.argmax(frac >= 1 - math.exp(-1)))
        ti = 0.005 * (i - 1 + (1 - math.exp(-1) - frac[i - 1]) / (frac[i] - frac[i - 1]))
        assert ti == pytest.approx(expected[model], rel=3e-3)


# ========================================================= rotation to hub
@pytest.mark.parametrize("gamma", [1, -1])
@pytest.mark.parametrize("beta_deg", [0, 30, 90, 135, 180, -60, -90])
def test_wind_to_hub_rotation(lib, gamma, beta_deg):
    """A wind-axes first harmonic is a physical field on the disk: evaluate it at the same
    physical point in both frames.  The blade at hub azimuth psi points along
    (-cos psi, Gamma sin psi) (psi = 0 over the tail, increasing with rotation); the
    wind-axes azimuth psi_w is measured the same way from the downwind direction
    -(mu_x, mu_y) / mu."""
    beta = math.radians(beta_deg)
    mux, muy = 0.1 * math.cos(beta), 0.1 * math.sin(beta)
    s_w, c_w = 0.013, 0.021
    s_h, c_h = lib.rot("hs_inflow_wind_to_hub", mux, muy, gamma, s_w, c_w)
    down = -np.array([mux, muy]) / math.hypot(mux, muy)
    for psi in np.linspace(0, 2 * PI, 37):
        p = np.array([-math.cos(psi), gamma * math.sin(psi)])     # blade direction, hub axes
        # wind azimuth of p: angle from `down`, positive in the rotation sense.  With x
        # forward and y right seen from above, turning from x to y is clockwise, so the
        # 2-D cross product down x p is negative for a counter-clockwise turn.
        cross = down[0] * p[1] - down[1] * p[0]
        psi_w = math.atan2(-gamma * cross, float(down @ p))
        hub = s_h * math.sin(psi) + c_h * math.cos(psi)
        wind = s_w * math.sin(psi_w) + c_w * math.cos(psi_w)
        assert hub == pytest.approx(wind, abs=1e-15)
    back = lib.rot("hs_inflow_hub_to_wind", mux, muy, gamma, s_h, c_h)
    np.testing.assert_allclose(back, [s_w, c_w], rtol=1e-14)


def test_wind_to_hub_special_cases(lib):
    # forward flight: wind axes = hub axes; hover: identity
    assert lib.rot("hs_inflow_wind_to_hub", 0.2, 0.0, -1, 0.3, 0.4) == pytest.approx((0.3, 0.4), abs=1e-16)
    assert lib.rot("hs_inflow_wind_to_hub", 0.0, 0.0, 1, 0.3, 0.4) == (0.3, 0.4)
    # flight to the right, CCW: the downwind side is the left = psi 270 deg: lambda_s = -lambda_c,w
    s, c = lib.rot("hs_inflow_wind_to_hub", 0.0, 0.1, 1, 0.0, 1.0)
    assert s == pytest.approx(-1.0, abs=1e-15) and c == pytest.approx(0.0, abs=1e-15)
    # ... and CW: the left is psi = 90 deg
    s, c = lib.rot("hs_inflow_wind_to_hub", 0.0, 0.1, -1, 0.0, 1.0)
    assert s == pytest.approx(1.0, abs=1e-15) and c == pytest.approx(0.0, abs=1e-15)


# ============================================================ ground effect
def test_ground_effect_formula(lib):
    """k = 1 - (R/4z)^2 / (1 + (V/v_i)^2) for z/R >= the cap; Cheeseman & Bennett (1955)."""
    for zr in (0.5, 0.6, 0.75, 1.0, 1.5, 2.0, 4.0):
        for r in (0.0, 0.5, 1.0, 2.0, 5.0):
            ref = 1 - (1 / (4 * zr)) ** 2 / (1 + r * r)
            assert lib.c.hs_inflow_ground_effect(zr, r) == pytest.approx(ref, rel=1e-15)
            assert lib.c.hs_inflow_ground_effect(zr, -r) == lib.c.hs_inflow_ground_effect(zr, r)
    # hover at z/R = 1: T_IGE / T_OGE = 1 / k = 16/15
    assert 1 / lib.c.hs_inflow_ground_effect(1.0, 0.0) == pytest.approx(16 / 15, rel=1e-15)


def test_ground_effect_cap_and_limits(lib):
    ge = lib.c.hs_inflow_ground_effect
    kcap = 1 - (1 / (4 * GE_CAP)) ** 2
    assert kcap == pytest.approx(0.75)
    for zr in (GE_CAP, 0.4, 0.26, 0.25, 0.1, 0.0, -0.3, -1e9, -math.inf):
        assert ge(zr, 0.0) == pytest.approx(kcap, rel=1e-15)
    e = 1e-12
    assert abs(ge(GE_CAP + e, 0.3) - ge(GE_CAP - e, 0.3)) < 1e-10
    zs = np.linspace(-1.0, 5.0, 60001)
    for r in (0.0, 1.0, 3.0):
        k = np.array([ge(z, r) for z in zs])
        assert np.all(np.diff(k) >= 0)                    # monotone in height
        # continuous: dk/d(z/R) = 2 (R/4z)^2 / (z/R) / (1 + (V/v)^2) <= 1, reached at the cap,
        # so steps of 1e-4 change k by at most 1e-4 (plus rounding)
        assert np.max(np.abs(np.diff(k))) < 1.0001e-4
        assert np.all((k >= kcap) & (k <= 1))
    assert 1 - ge(100.0, 0.0) < 1e-5
    assert ge(math.inf, 0.0) == 1.0 and ge(1.0, math.inf) == 1.0
    assert math.isnan(ge(math.nan, 0.0))


@pytest.mark.parametrize("k", [0.75, 0.9, 1.0])
def test_ground_effect_in_rhs(lib, k):
    """G_eff = 1/k multiplies V_T (L2_11 = k / V_T): with V_T,eff the steady uniform inflow is
    exactly k lambda_emp; with the state-dependent Peters V_T it is sqrt(k) lambda_h in hover
    (because V_T = lambda_0 there) -- one reason to use the Johnson embedding."""
    ct = 0.006
    lh = math.sqrt(ct / 2)
    for mu, muz in ((0.0, 0.0), (0.0, -0.8 * lh), (0.1, -0.01)):
        le = lib.c.hs_inflow_lambda_emp(mu, muz, ct)
        for model in (JOHNSON, JOHNSON_MF):
            lam = integrate(lib, [lh, 0, 0], 400.0, 0.05, model, mu, muz, ct, k=k)
            assert lam[0] == pytest.approx(k * le, rel=1e-9)
    lam = integrate(lib, [lh, 0, 0], 400.0, 0.1, PETERS, 0.0, 0.0, ct, k=k)
    assert lam[0] == pytest.approx(math.sqrt(k) * lh, rel=1e-9)
