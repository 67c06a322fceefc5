"""Tests of the fuselage model (paper Section 5, Eqs. 81-83): helisim/fuselage.py,
csrc/fuselage.c, the generated csrc/fuselage_table.c, tools/make_fuselage_table.py,
tools/make_fuselage_c.py and helisim/data/fuselage_bo105.csv.

Tolerances used throughout:

- TOL = 1e-12 (absolute, on coefficients of size <= 1.3): C and NumPy do the
  same operations in the same order, and mirrored or wrapped angles differ from
  the originals by a few ulps of pi (~1e-15 rad) times slopes of at most ~10
  per rad (the steepest table segment, blend band of cy: ~0.45 per 5 deg); the
  result differs by < 1e-13.  A wrong index or weight changes a value by
  > 1e-4 (the smallest nonzero cell difference of interest), so TOL catches it.
- ROUND = 5e-6 (relative): the shipped values are rounded to 6 significant
  digits, an error of at most half a unit in the 6th digit, i.e. 5e-6 of the
  value (leading digit 1) or less.
"""
from __future__ import annotations

import ast
import ctypes
import importlib.util
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

TESTS = Path(__file__).resolve().parent
ROOT = TESTS.parent
if str(TESTS) not in sys.path:
    sys.path.insert(0, str(TESTS))

from tablefile_helpers import (assert_load_error, build_clib, header_error_cases,  # noqa: E402
                               load_table_module, replace_row as _rep, write_lines)

# helisim.fuselage, or (package not importable: core not built) the module loaded from its file
fus = load_table_module("fuselage")
FuselageTable = fus.FuselageTable

REFERENCE = ROOT / "helisim" / "data" / "reference"  # shipped copy of ../shared/reference
TOOL_TABLE = ROOT / "tools" / "make_fuselage_table.py"
TOOL_C = ROOT / "tools" / "make_fuselage_c.py"
DATA = ROOT / "helisim" / "data" / "fuselage_bo105.csv"
TOL = 1e-12
ROUND = 5e-6
DEG = math.pi / 180.0

# Bo-105 full-scale reference conditions (HEROES rigidBo105.m / PadBo105Fus.m, SOURCES.md).
RHO, V_REF, SP, SS, LF = 1.225, 30.48, 7.5, 8.3, 8.56
Q_REF = 0.5 * RHO * V_REF ** 2


def _need_reference():
    assert REFERENCE.is_dir(), f"the shipped reference data folder {REFERENCE} is missing"


def _tool():
    spec = importlib.util.spec_from_file_location("_make_fuselage_table", TOOL_TABLE)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


@pytest.fixture(scope="module")
def table():
    return FuselageTable.bo105()


@pytest.fixture(scope="module")
def tool():
    return _tool()


@pytest.fixture(scope="module")
def sources(tool, reference_dir):
    return tool.read_sources(reference_dir)   # the copy shipped in helisim.data


@pytest.fixture(scope="module")
def curves(tool, sources):
    return tool.Curves(*sources)


def _padfield(poly, q, x_rad):
    c0, c1, c2, c3 = poly[q]
    return c0 + c1 * x_rad + c2 * x_rad ** 2 + c3 * x_rad ** 3


# --------------------------------------------------------------------- C
class HsFus(ctypes.Structure):
    _fields_ = [("n_alpha", ctypes.c_int), ("n_beta", ctypes.c_int),
                ("alpha0", ctypes.c_double), ("dalpha", ctypes.c_double),
                ("beta0", ctypes.c_double), ("dbeta", ctypes.c_double),
                ("c", ctypes.POINTER(ctypes.c_double) * 6)]


D3 = ctypes.c_double * 3
PD = ctypes.POINTER(ctypes.c_double)


@pytest.fixture(scope="module")
def clib(tmp_path_factory):
    """csrc/fuselage.c + the generated table, built (strict flags, zero warnings) as a shared library."""
    lib = build_clib(tmp_path_factory, "fuselage", ["fuselage.c", "fuselage_table.c"])
    lib.hs_fuselage_bo105.argtypes = []
    lib.hs_fuselage_bo105.restype = ctypes.POINTER(HsFus)
    lib.hs_fuselage_check.argtypes = [ctypes.POINTER(HsFus)]
    lib.hs_fuselage_check.restype = ctypes.c_int
    lib.hs_fuselage_coeffs.argtypes = [ctypes.POINTER(HsFus), ctypes.c_double, ctypes.c_double, PD]
    lib.hs_fuselage_coeffs.restype = None
    lib.hs_fuselage_loads.argtypes = [ctypes.POINTER(HsFus), ctypes.c_double, ctypes.c_double,
                                      ctypes.c_double, PD, PD, PD, PD, PD]
    lib.hs_fuselage_loads.restype = None
    return lib


class CTable:
    """A C table (the built-in one, or one over NumPy arrays kept alive here) plus the C calls."""

    def __init__(self, lib, ptr=None, *, n_alpha=None, n_beta=None, alpha0=None, dalpha=None,
                 beta0=None, dbeta=None, c=None):
        self.lib = lib
        if ptr is not None:
            self.ptr = ptr
            self.s = ptr.contents
        else:
            self.arrays = [np.ascontiguousarray(x, dtype=np.float64) for x in c]
            ptrs = (PD * 6)(*[a.ctypes.data_as(PD) for a in self.arrays])
            self.s = HsFus(n_alpha, n_beta, alpha0, dalpha, beta0, dbeta, ptrs)
            self.ptr = ctypes.pointer(self.s)

    @classmethod
    def from_grid(cls, lib, g):
        return cls(lib, n_alpha=g.n_alpha, n_beta=g.n_beta, alpha0=g.alpha0, dalpha=g.dalpha,
                   beta0=g.beta0, dbeta=g.dbeta, c=list(g.c))

    def check(self):
        return self.lib.hs_fuselage_check(self.ptr)

    def coeffs(self, alpha, beta):
        out = (ctypes.c_double * 6)()
        self.lib.hs_fuselage_coeffs(self.ptr, float(alpha), float(beta), out)
        return np.array(out[:])

    def loads(self, rho, s_ref, l_ref, r, v, w):
        F, M = D3(), D3()
        self.lib.hs_fuselage_loads(self.ptr, float(rho), float(s_ref), float(l_ref),
                                   D3(*map(float, r)), D3(*map(float, v)), D3(*map(float, w)), F, M)
        return np.array(F[:]), np.array(M[:])


@pytest.fixture(scope="module")
def cbo105(clib):
    return CTable(clib, clib.hs_fuselage_bo105())


# ------------------------------------------------------ generated files are current
def test_shipped_file_is_current():
    _need_reference()
    proc = subprocess.run([sys.executable, str(TOOL_TABLE), "--check"], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stdout + proc.stderr


def test_table_check_detects_a_stale_file(tmp_path):
    _need_reference()
    stale = tmp_path / "fuselage_bo105.csv"
    text = DATA.read_text(encoding="utf-8")
    assert "\n0,0,-0.136044," in text
    stale.write_text(text.replace("\n0,0,-0.136044,", "\n0,0,-0.136045,", 1), encoding="utf-8")
    proc = subprocess.run([sys.executable, str(TOOL_TABLE), "--check", "--output", str(stale)],
                          capture_output=True, text=True)
    assert proc.returncode == 1 and "differs" in proc.stderr, proc.stdout + proc.stderr


def test_c_table_is_current():
    proc = subprocess.run([sys.executable, str(TOOL_C), "--check"], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stdout + proc.stderr


def test_c_check_detects_a_stale_file(tmp_path):
    stale = tmp_path / "fuselage_table.c"
    text = (ROOT / "csrc" / "fuselage_table.c").read_text(encoding="utf-8")
    stale.write_text(text.replace("-0.136044", "-0.136045", 1), encoding="utf-8")
    proc = subprocess.run([sys.executable, str(TOOL_C), "--check", "--output", str(stale)],
                          capture_output=True, text=True)
    assert proc.returncode == 1 and "stale" in proc.stderr, proc.stdout + proc.stderr


def test_c_table_header():
    text = (ROOT / "csrc" / "fuselage_table.c").read_text(encoding="utf-8")
    assert text.startswith("/* Generated by tools/make_fuselage_c.py -- do not edit.\n"
                           " * Regenerate with: python tools/make_fuselage_c.py\n")


# ------------------------------------------------------------------ the data file
def test_shipped_header_and_trex_scaling(table):
    assert "Bo-105" in table.name
    for s in ("Padfield", "PadBo105Fus.m", "10dddfea8777252e00fd551db9567ab7edfe7b5c", "rigidBo105.m"):
        assert s in table.meta["source"], s
    assert "generalFus" in table.meta["construction"]
    # T-REX defaults: geometric scaling by the rotor-radius ratio 0.9 / 4.91 of the
    # Bo-105 S_ref = Sp = 7.5 m^2 and L_ref = lf = 8.56 m, written to 6 significant digits.
    k = 0.9 / 4.91
    assert abs(table.suggested_s_ref - 7.5 * k ** 2) <= ROUND * 7.5 * k ** 2
    assert abs(table.suggested_l_ref - 8.56 * k) <= ROUND * 8.56 * k


def test_round_trip_is_byte_identical(table, tmp_path):
    p = tmp_path / "t.csv"
    table.to_file(p)
    back = FuselageTable.from_file(p)
    assert back.to_text() == table.to_text() == DATA.read_text(encoding="utf-8")
    assert back.meta == table.meta and back.name == table.name
    np.testing.assert_array_equal(back.coeffs, table.coeffs)


def test_grid_layout(table):
    g = table.grid()
    assert (g.n_alpha, g.n_beta) == (145, 37)  # 2.5 deg in alpha, 5 deg in beta
    assert g.alpha0 == -math.pi and g.beta0 == -math.pi / 2
    assert abs(g.alpha0 + (g.n_alpha - 1) * g.dalpha - math.pi) < 1e-12
    assert abs(g.beta0 + (g.n_beta - 1) * g.dbeta - math.pi / 2) < 1e-12
    assert g.c.shape == (6, g.n_beta, g.n_alpha)
    for k in range(6):
        assert g.c[k].flags.c_contiguous
    # x0 + i dx against deg2rad of the decimal text: both within a few ulps of pi (1e-15)
    np.testing.assert_allclose(g.alpha, np.deg2rad(table.alpha_deg), rtol=0, atol=1e-14)
    np.testing.assert_allclose(g.beta, np.deg2rad(table.beta_deg), rtol=0, atol=1e-14)


def test_grid_points_are_reproduced(table, cbo105):
    # At a grid point the bilinear weights are 0/1 (up to rounding of the angle,
    # ~1e-16 rad times slopes < 10/rad): NumPy and C give the tabulated value.
    g = table.grid()
    A, B = np.meshgrid(g.alpha[:-1], g.beta, indexing="xy")
    vals = table.evaluate(A, B)
    for k in range(6):
        np.testing.assert_allclose(vals[k], g.c[k][:, :-1], rtol=0, atol=TOL)
    for j in (0, 5, 18, 30, 36):
        for i in (0, 17, 72, 100, 143):
            np.testing.assert_allclose(cbo105.coeffs(g.alpha[i], g.beta[j]), g.c[:, j, i], rtol=0, atol=TOL)


# -------------------------------------------------------------- against the sources
def test_drag_at_zero_incidence(table, cbo105, sources):
    poly, _ = sources
    g = table.grid()
    i0, j0 = 72, 18  # alpha = 0, beta = 0
    assert table.alpha_deg[i0] == 0.0 and table.beta_deg[j0] == 0.0
    c_tab = g.c[0, j0, i0]
    # evaluation at (0, 0) returns the table value exactly (weights 0 and 1; the
    # grid coordinate of 0 is an exact 72.0 / 18.0)
    assert table.evaluate(0.0, 0.0)[0] == c_tab
    assert cbo105.coeffs(0.0, 0.0)[0] == c_tab
    # ... which is the Padfield X_f(0) = -580.6 N at 30.48 m/s converted with
    # q Sp (HEROES), to the 6-digit rounding of the file
    expect = poly["X_f"][0] / (Q_REF * SP)
    assert abs(c_tab - expect) <= ROUND * abs(expect)
    assert abs(c_tab - (-0.136044)) < 1e-6  # -580.6 / (0.5 * 1.225 * 30.48^2 * 7.5)
    # and as a load: the full-scale drag at 30.48 m/s is 580.6 N
    F, M = cbo105.loads(RHO, SP, LF, (0, 0, 0), (V_REF, 0, 0), (0, 0, 0))
    assert abs(F[0] - poly["X_f"][0]) <= ROUND * abs(poly["X_f"][0])


def test_small_angles_are_padfield(table, sources, curves):
    # Inside the pure-polynomial range |angle| <= 15 deg the generator's curve is
    # the converted Padfield polynomial itself (odd part for the beta functions).
    poly, _ = sources
    a = np.linspace(-15.0, 15.0, 301)
    gX, gZ, gM = curves.longitudinal(a)
    r = np.deg2rad(a)
    np.testing.assert_allclose(gX, _padfield(poly, "X_f", r) / (Q_REF * SP), rtol=1e-13, atol=1e-15)
    np.testing.assert_allclose(gZ, _padfield(poly, "Z_f", r) / (Q_REF * SP), rtol=1e-13, atol=1e-15)
    np.testing.assert_allclose(gM, _padfield(poly, "M_f", r) / (Q_REF * SP * LF), rtol=1e-13, atol=1e-15)
    hY, hN, hL = curves.lateral(a)
    c0, c1, c2, c3 = poly["Y_f"]
    np.testing.assert_allclose(hY, (c1 * r + c3 * r ** 3) / (Q_REF * SP), rtol=1e-13, atol=1e-15)
    np.testing.assert_allclose(hN, _padfield(poly, "N_f", r) / (Q_REF * SP * LF), rtol=1e-13, atol=1e-15)
    assert np.all(hL == 0.0)


def test_large_angles_are_heroes(table, sources):
    # Outside the blend band the shipped grid holds the HEROES breakpoint tables
    # (linear interpolation), longitudinal ones scaled by cos(beta), lateral ones
    # rescaled from q Ss to q Sp (Ss/Sp) and taken odd; to the 6-digit rounding.
    _, tabs = sources
    a_deg, b_deg = table.alpha_deg, table.beta_deg
    far_a = np.abs(a_deg) >= 25.0
    cosb = np.where(np.abs(b_deg) == 90.0, 0.0, np.cos(np.deg2rad(b_deg)))
    for k, name in ((0, "CX"), (2, "CZ"), (4, "MY")):
        key = "CM" if name == "MY" else name
        ref = np.interp(a_deg, *tabs[key])
        expect = cosb[:, None] * ref[None, :]
        got = table.coeffs[k][:, far_a]
        np.testing.assert_allclose(got, expect[:, far_a], rtol=ROUND, atol=1e-15)
    far_b = np.abs(b_deg) >= 25.0
    for k, key in ((1, "CY"), (5, "CN")):
        a, v = tabs[key]
        odd = 0.5 * (np.interp(np.abs(b_deg), a, v) - np.interp(-np.abs(b_deg), a, v)) * np.sign(b_deg)
        expect = odd * SS / SP
        for i in (0, 40, 72, 100, 144):  # independent of alpha
            np.testing.assert_allclose(table.coeffs[k][far_b, i], expect[far_b], rtol=ROUND, atol=1e-15)
    assert np.all(table.mx == 0.0)  # Padfield L_f = 0, HEROES K(4) = 0


def test_dimensional_loads_reproduce_padfield(cbo105, sources, table):
    # Full-scale Bo-105 at 30.48 m/s, rho = 1.225, S_ref = Sp, L_ref = lf, CG at the
    # aerodynamic centre: the C loads along alpha (beta = 0) and along beta
    # (alpha = 0), |angle| <= 14 deg, against Padfield's dimensional polynomials.
    #
    # Tolerance per quantity (justified, not tuned):
    #  * linear interpolation of f on a grid of step h errs by at most
    #    h^2/8 max|f''| (f as a function of the angle in rad; max over 15 deg,
    #    the cells the sweep touches);
    #  * the 6-digit rounding of the grid values: ROUND * max|f| (max over the
    #    cells touched, +-17.5 deg);
    #  * for Y_f only: the even part -6.9 - 1.7 beta^2 N that the table drops
    #    (lateral symmetry), |c0| + |c2| beta^2;
    #  * plus 1e-9 of the scale for floating-point rounding.
    poly, _ = sources
    x = np.deg2rad(np.linspace(-14.0, 14.0, 113) + 0.3)  # off the grid points too
    x = x[np.abs(x) <= 14.0 * DEG]
    wide = np.deg2rad(np.linspace(-17.5, 17.5, 701))
    mid = np.deg2rad(np.linspace(-15.0, 15.0, 601))
    ha, hb = table.grid().dalpha, table.grid().dbeta

    def f2(q, t):
        _, _, c2, c3 = poly[q]
        return np.abs(2 * c2 + 6 * c3 * t)

    tols, worst = {}, {}
    for q, axis, k in (("X_f", "a", 0), ("Z_f", "a", 2), ("M_f", "a", 4), ("Y_f", "b", 1), ("N_f", "b", 5)):
        h = ha if axis == "a" else hb
        scale = np.abs(_padfield(poly, q, wide)).max()
        tol = h ** 2 / 8 * f2(q, mid).max() + ROUND * scale + 1e-9 * scale
        tols[q] = tol
        worst[q] = 0.0
        for xi in x:
            if axis == "a":
                v = (V_REF * math.cos(xi), 0.0, V_REF * math.sin(xi))
            else:
                v = (V_REF * math.cos(xi), V_REF * math.sin(xi), 0.0)
            F, M = cbo105.loads(RHO, SP, LF, (0, 0, 0), v, (0, 0, 0))
            got = (F[0], F[1], F[2], M[0], M[1], M[2])[k]
            ref = _padfield(poly, q, xi)
            t = tol
            if q == "Y_f":
                t += abs(poly["Y_f"][0]) + abs(poly["Y_f"][2]) * xi ** 2
            assert abs(got - ref) <= t, (q, xi / DEG, got, ref, t)
            worst[q] = max(worst[q], abs(got - ref))
    # the other components vanish where the source has none: Y, L, N at beta = 0
    F, M = cbo105.loads(RHO, SP, LF, (0, 0, 0), (V_REF * math.cos(0.1), 0.0, V_REF * math.sin(0.1)), (0, 0, 0))
    assert F[1] == 0.0 and M[0] == 0.0 and M[2] == 0.0
    # the tolerances are meaningful: normalising X with q Ss instead of q Sp
    # would be off by |X_f(0)| (1 - Sp/Ss) = 56 N, many times the X tolerance
    assert abs(poly["X_f"][0]) * (1 - SP / SS) > 5 * tols["X_f"], tols
    assert tols["X_f"] < 0.01 * abs(poly["X_f"][0]) and tols["M_f"] < 0.01 * 12752 * 0.25, tols


# ---------------------------------------------------------------------- symmetry
def test_symmetry_in_beta(table):
    # Laterally symmetric fuselage: cy, mx, mz odd in beta; cx, cz, my even.
    # On the grid (symmetric about beta = 0) this holds exactly; between grid
    # points to rounding of the mirrored angle (TOL).
    g = table.grid()
    for k, sign in ((0, 1), (1, -1), (2, 1), (3, -1), (4, 1), (5, -1)):
        np.testing.assert_array_equal(g.c[k][::-1, :], sign * g.c[k])
    rng = np.random.default_rng(11)
    a = rng.uniform(-math.pi, math.pi, 3000)
    b = rng.uniform(-math.pi / 2, math.pi / 2, 3000)
    p, m = table.evaluate(a, b), table.evaluate(a, -b)
    for k, sign in ((0, 1), (1, -1), (2, 1), (3, -1), (4, 1), (5, -1)):
        np.testing.assert_allclose(m[k], sign * p[k], rtol=0, atol=TOL)
    # the check can fail: the longitudinal data are not symmetric in alpha
    assert np.abs(g.c[2][:, ::-1] - g.c[2]).max() > 0.1


def test_lateral_is_alpha_independent_and_longitudinal_scales_with_cos_beta(table):
    g = table.grid()
    for k in (1, 3, 5):
        assert np.all(g.c[k] == g.c[k][:, :1])
    j0 = 18
    cosb = np.where(np.abs(table.beta_deg) == 90.0, 0.0, np.cos(np.deg2rad(table.beta_deg)))
    # both sides carry the 6-digit rounding once (the row beta = 0 and each grid value): 2 ROUND
    for k in (0, 2, 4):
        np.testing.assert_allclose(g.c[k], cosb[:, None] * g.c[k][j0][None, :], rtol=2 * ROUND, atol=1e-15)


# -------------------------------------------------------------------- continuity
def test_continuity_at_180(table, cbo105):
    # From the two sides of alpha = +-180 deg the values differ by at most
    # (|slope left| + |slope right|) * eps; the bound takes the table's largest
    # end-cell slope in alpha (per rad), plus TOL for rounding.
    g = table.grid()
    slope = max(np.abs(np.diff(g.c[k][:, [0, 1, -2, -1]], axis=1)).max() for k in range(6)) / g.dalpha
    for eps in (1e-6, 1e-9):
        for b in np.linspace(-math.pi / 2, math.pi / 2, 23):
            lo = np.array(table.evaluate(-math.pi + eps, b))
            hi = np.array(table.evaluate(math.pi - eps, b))
            assert np.all(np.abs(lo - hi) <= 2 * slope * eps + TOL)
            assert np.all(np.abs(cbo105.coeffs(-math.pi + eps, b) - cbo105.coeffs(math.pi - eps, b))
                          <= 2 * slope * eps + TOL)
    for k in range(6):
        np.testing.assert_array_equal(g.c[k][:, 0], g.c[k][:, -1])


def test_continuity_at_the_poles(table):
    # Flow almost straight sideways, V = (e cos phi, +-1, e sin phi): whatever
    # phi (= alpha), beta is within atan(e) <= e of +-90 deg and the coefficients are
    # within (largest slope of the pole cell in beta) * e of the pole row's value
    # (1 % margin on the slope, TOL for the rounding of atan2 near pi/2).
    g = table.grid()
    slope = max(np.abs(g.c[k][[0, -1]] - g.c[k][[1, -2]]).max() for k in range(6)) / g.dbeta
    phi = np.linspace(-math.pi, math.pi, 37)
    for s, j in ((1.0, -1), (-1.0, 0)):
        for e in (1e-4, 1e-7):
            v = np.stack([e * np.cos(phi), s * np.ones_like(phi), e * np.sin(phi)], axis=-1)
            a, b = fus.flow_angles(v)
            vals = table.evaluate(a, b)
            for k in range(6):
                assert np.all(np.abs(vals[k] - g.c[k][j, 0]) <= slope * 1.01 * e + TOL), k


def _lipschitz_bound(curves, tool, p_func, t_key, odd, lo=10.0, hi=30.0):
    """Upper bound on |d curve / d angle| [per deg] over lo <= |x| <= hi:
    |P'| + |T'| + |w'| |T - P|, each bounded from its definition: P' from the
    polynomial's derivative, T' the steepest source-table segment touched,
    max|w'| = 1.5 / band width (smoothstep)."""
    x = np.linspace(lo, hi, 20001)
    xs = np.concatenate([-x, x])
    dx = 1e-6
    dp = np.abs((p_func(xs + dx) - p_func(xs - dx)) / (2 * dx)).max()  # smooth polynomial: exact to ~1e-9
    a, v = curves.tables[t_key]
    seg = np.abs(np.diff(v) / np.diff(a)) * tool.TABLE_COEFFS[t_key][1]
    touch = (a[1:] >= -hi) & (a[:-1] <= hi)
    dt = seg[touch].max() * (2.0 if odd else 1.0)
    band = (np.abs(xs) >= tool.BLEND_LO) & (np.abs(xs) <= tool.BLEND_HI)
    if odd:
        t = 0.5 * (curves.table_value(t_key, np.abs(xs)) - curves.table_value(t_key, -np.abs(xs)))
    else:
        t = curves.table_value(t_key, xs)
    gap = np.abs(t[band] - p_func(xs[band])).max()
    return dp + dt + 1.5 / (tool.BLEND_HI - tool.BLEND_LO) * gap


def test_blend_band_is_continuous(tool, curves, table):
    # The sources do not join at 20 deg (the HEROES switch).  The blended curve,
    # sampled densely (0.001 deg) through and around the band, never changes by
    # more than (Lipschitz bound) * step: no jump.  The raw switch at 20 deg
    # would violate that bound by orders of magnitude (checked, so the test can fail).
    step = 0.001
    x = np.arange(-30.0, 30.0 + step / 2, step)
    cases = [
        (lambda a: curves.longitudinal(a)[0], lambda a: curves.poly_value("X_f", a), "CX", False),
        (lambda a: curves.longitudinal(a)[1], lambda a: curves.poly_value("Z_f", a), "CZ", False),
        (lambda a: curves.longitudinal(a)[2], lambda a: curves.poly_value("M_f", a), "CM", False),
        (lambda a: curves.lateral(a)[0], lambda a: curves.poly_odd("Y_f", a), "CY", True),
        (lambda a: curves.lateral(a)[1], lambda a: curves.poly_odd("N_f", a), "CN", True),
    ]
    for f, p, key, odd in cases:
        L = _lipschitz_bound(curves, tool, p, key, odd, lo=0.0, hi=30.0)
        y = f(x)
        assert np.abs(np.diff(y)).max() <= L * step * (1 + 1e-9), key
        # endpoints of the band: pure polynomial below, pure table above
        assert np.array_equal(f(np.array([15.0, -15.0])), p(np.array([15.0, -15.0])))
        t25 = curves.table_value(key, np.array([25.0, -25.0]))
        if odd:
            t25 = 0.5 * (t25 - t25[::-1])
        np.testing.assert_allclose(f(np.array([25.0, -25.0])), t25, rtol=0, atol=1e-15)
        # the unblended switch at 20 deg (HEROES) jumps by far more than L * step
        # (0.057 .. 0.38 against L * step < 2e-4)
        t20 = curves.table_value(key, np.array([20.0, -20.0]))
        if odd:
            t20 = 0.5 * (t20 - t20[::-1])
        raw_jump = abs(t20[0] - p(np.array(20.0)))
        assert raw_jump > 100 * L * step, key
    # On the shipped grid: adjacent grid values across the band differ by no
    # more than L * (grid step) + the rounding of two values.
    g = table.grid()
    i = np.nonzero(np.abs(table.alpha_deg) <= 30.0)[0]
    for k, p, key in ((0, "X_f", "CX"), (2, "Z_f", "CZ"), (4, "M_f", "CM")):
        L = _lipschitz_bound(curves, tool, lambda a, q=p: curves.poly_value(q, a), key, False, 0.0, 30.0)
        row = g.c[k][18, i]
        assert np.abs(np.diff(row)).max() <= L * 2.5 + 2 * ROUND * np.abs(row).max(), key
    j = np.nonzero(np.abs(table.beta_deg) <= 30.0)[0]
    for k, p, key in ((1, "Y_f", "CY"), (5, "N_f", "CN")):
        L = _lipschitz_bound(curves, tool, lambda a, q=p: curves.poly_odd(q, a), key, True, 0.0, 30.0)
        col = g.c[k][j, 72]
        assert np.abs(np.diff(col)).max() <= L * 5.0 + 2 * ROUND * np.abs(col).max(), key


# ------------------------------------------------------------------ evaluation
def test_bilinear_by_hand():
    # 5 x 3 grid: alpha -180, -90, 0, 90, 180; beta -90, 0, 90.
    mid = [1.0, 2.0, 3.0, 4.0, 1.0]
    c = np.zeros((6, 3, 5))
    c[0] = [[5.0] * 5, mid, [7.0] * 5]
    t = FuselageTable("demo", [-180, -90, 0, 90, 180], [-90, 0, 90], c)
    # alpha 45 deg: halfway between 3 and 4 on the middle row; beta 45 deg: halfway to 7
    assert abs(t.evaluate(45 * DEG, 45 * DEG)[0] - 0.5 * (3.5 + 7.0)) < 1e-15
    assert abs(t.evaluate(-135 * DEG, -22.5 * DEG)[0] - (0.75 * 1.5 + 0.25 * 5.0)) < 1e-15
    assert t.evaluate(0.0, 0.0)[0] == 3.0
    assert all(v == 0.0 for v in t.evaluate(0.3, 0.2)[1:])


def test_angle_mapping(table, cbo105):
    rng = np.random.default_rng(5)
    a = rng.uniform(-math.pi, math.pi, 500)
    b = rng.uniform(-math.pi / 2, math.pi / 2, 500)
    ref = table.evaluate(a, b)
    # beta beyond +-90 deg: (alpha + pi, pi - beta) is the same direction;
    # alpha and beta + 2 pi n: the same angles.  Rounding of the shifted angles
    # (~|n| 1e-15 rad) times slopes < 10 / rad stays far below 1e-10.
    for a2, b2 in ((a + math.pi, math.pi - b), (a - math.pi, -math.pi - b),
                   (a + 6 * math.pi, b - 4 * math.pi), (a - 200 * math.pi, b + 2 * math.pi)):
        got = table.evaluate(a2, b2)
        for k in range(6):
            np.testing.assert_allclose(got[k], ref[k], rtol=0, atol=1e-10)
    # flow_angles: the definition, and consistency with the direction formula
    v = np.stack([np.cos(b) * np.cos(a), np.sin(b), np.cos(b) * np.sin(a)], axis=-1) * 7.0
    aa, bb = fus.flow_angles(v)
    # atan2 / asin of a vector built from cos and sin: a few ulps (1e-15 rad); 1e-13 allowed
    np.testing.assert_allclose(aa, a, rtol=0, atol=1e-13)
    np.testing.assert_allclose(bb, np.arcsin(v[:, 1] / np.linalg.norm(v, axis=1)), rtol=0, atol=1e-13)
    # non-finite angles give NaN (NumPy and C)
    for x, y in ((math.nan, 0.0), (0.0, math.nan), (math.inf, 0.1), (0.1, -math.inf)):
        assert all(math.isnan(float(c)) for c in table.evaluate(x, y))
        assert np.all(np.isnan(cbo105.coeffs(x, y)))


def test_c_equals_numpy(table, cbo105):
    rng = np.random.default_rng(3)
    a = rng.uniform(-4 * math.pi, 4 * math.pi, 4000)
    b = rng.uniform(-3 * math.pi, 3 * math.pi, 4000)
    a[:6] = (math.pi, -math.pi, np.nextafter(math.pi, 0), 0.0, 1e6, -1e3)
    b[:6] = (math.pi / 2, -math.pi / 2, np.nextafter(math.pi / 2, 0), math.pi, -1e4, 0.0)
    py = np.array(table.evaluate(a, b))
    for n in range(a.size):
        c = cbo105.coeffs(a[n], b[n])
        assert np.all(np.abs(c - py[:, n]) <= TOL), (a[n], b[n], c, py[:, n])
    # loads: C == NumPy to rounding (relative 1e-12 of the load scale)
    for n in range(300):
        r = rng.normal(0, 0.3, 3)
        v = rng.normal(0, 15, 3)
        w = rng.normal(0, 2, 3)
        rho, s, l = 1.1 + 0.2 * rng.random(), 0.252, 1.569
        Fc, Mc = cbo105.loads(rho, s, l, r, v, w)
        Fp, Mp = table.loads(rho, s, l, r, v, w)
        scale = 0.5 * rho * s * np.sum((v + np.cross(w, r)) ** 2) * (1 + l + np.abs(r).sum())
        np.testing.assert_allclose(Fc, Fp, rtol=0, atol=1e-12 * scale + 1e-300)
        np.testing.assert_allclose(Mc, Mp, rtol=0, atol=1e-12 * scale + 1e-300)


# ------------------------------------------------------------------------ loads
def test_zero_airspeed_gives_zero_loads(cbo105, table):
    for r, v, w in (((0, 0, 0), (0, 0, 0), (0, 0, 0)),
                    ((0.2, -0.1, 0.3), (0, 0, 0), (0, 0, 0)),
                    ((1.0, 0, 0), (0, -2.0, 0), (0, 0, 2.0))):  # V + omega x r = 0 exactly
        F, M = cbo105.loads(1.225, 0.252, 1.569, r, v, w)
        assert np.all(F == 0.0) and np.all(M == 0.0), (r, v, w, F, M)
        Fp, Mp = table.loads(1.225, 0.252, 1.569, r, v, w)
        assert np.all(Fp == 0.0) and np.all(Mp == 0.0)
    # speeds whose square underflows, or tiny speeds: finite loads, no NaN
    for v in ((1e-200, 0, 0), (0, 1e-170, 0), (1e-30, -1e-30, 2e-30), (5e-324, 0, 0)):
        F, M = cbo105.loads(1.225, 0.252, 1.569, (0.1, 0, 0), v, (0, 0, 0))
        assert np.all(np.isfinite(F)) and np.all(np.isfinite(M))
        assert np.all(np.abs(F) < 1e-50)
    # NaN inputs propagate (they are not silently zero)
    F, M = cbo105.loads(1.225, 0.252, 1.569, (0, 0, 0), (math.nan, 0, 0), (0, 0, 0))
    assert np.all(np.isnan(F))


def test_loads_are_q_times_coefficients(cbo105, table):
    # Eqs. 82-83 at the CG (r = 0, omega = 0): F = q S c, M = q S L m, exactly
    # up to the rounding of the products (1e-15 relative; 1e-13 allowed).
    rng = np.random.default_rng(8)
    for _ in range(100):
        v = rng.normal(0, 20, 3)
        rho, s, l = 1.225, 0.252, 1.569
        F, M = cbo105.loads(rho, s, l, (0, 0, 0), v, (0, 0, 0))
        a, b = fus.flow_angles(v)
        c = np.array(table.evaluate(a, b))
        q = 0.5 * rho * np.dot(v, v)
        np.testing.assert_allclose(F, q * s * c[:3], rtol=1e-13, atol=1e-13 * q * s)
        np.testing.assert_allclose(M, q * s * l * c[3:], rtol=1e-13, atol=1e-13 * q * s * l)
        # loads scale with rho and V^2 (the coefficients depend on the direction only)
        F2, M2 = cbo105.loads(2 * rho, s, l, (0, 0, 0), 3 * v, (0, 0, 0))
        np.testing.assert_allclose(F2, 18 * F, rtol=1e-13, atol=1e-13 * 18 * q * s)


def test_moment_includes_r_cross_f(cbo105):
    # Moment about the CG = moment about the aerodynamic centre + r_fus x F.
    # With omega = 0 the local velocity does not depend on r_fus, so F is the
    # same and M differs by exactly r x F (to rounding: 1e-13 of |r||F|).
    rng = np.random.default_rng(9)
    for _ in range(50):
        v = rng.normal(0, 15, 3)
        r = rng.normal(0, 0.5, 3)
        F0, M0 = cbo105.loads(1.225, 0.252, 1.569, (0, 0, 0), v, (0, 0, 0))
        F1, M1 = cbo105.loads(1.225, 0.252, 1.569, r, v, (0, 0, 0))
        np.testing.assert_array_equal(F1, F0)
        np.testing.assert_allclose(M1 - M0, np.cross(r, F0), rtol=0,
                                   atol=1e-13 * (np.linalg.norm(r) * np.linalg.norm(F0) + np.linalg.norm(M0)))
        assert np.linalg.norm(np.cross(r, F0)) > 1e-6 * np.linalg.norm(F0)  # the term is not negligible


def test_rotation_enters_through_the_local_velocity(cbo105):
    # Eq. 81: V_local = V_air + omega x r.  Loads with (v, omega, r) equal the
    # loads at the CG with V_local, plus r x F for the moment (rounding 1e-13).
    rng = np.random.default_rng(10)
    for _ in range(50):
        v = rng.normal(0, 10, 3)
        w = rng.normal(0, 3, 3)
        r = rng.normal(0, 0.5, 3)
        F, M = cbo105.loads(1.225, 0.252, 1.569, r, v, w)
        vl = v + np.cross(w, r)
        F0, M0 = cbo105.loads(1.225, 0.252, 1.569, (0, 0, 0), vl, (0, 0, 0))
        scale = np.linalg.norm(F0) * (1 + np.linalg.norm(r)) + np.linalg.norm(M0)
        np.testing.assert_allclose(F, F0, rtol=0, atol=1e-13 * scale)
        np.testing.assert_allclose(M, M0 + np.cross(r, F0), rtol=0, atol=1e-13 * scale)
    # sign check by hand: yaw rate r > 0 with the aerodynamic centre behind the
    # CG (x < 0) moves it to the left (v_local < 0), so the side force is to the
    # right (cy odd with negative slope): F_y > 0
    F, M = cbo105.loads(1.225, 0.252, 1.569, (-0.5, 0, 0), (10.0, 0, 0), (0, 0, 2.0))
    assert F[1] > 0.0


# ------------------------------------------------------------------------ C check
def test_c_check_accepts_shipped(cbo105, clib, table):
    assert cbo105.check() == 0
    assert CTable.from_grid(clib, table.grid()).check() == 0
    s = cbo105.s
    g = table.grid()
    assert (s.n_alpha, s.n_beta, s.alpha0, s.dalpha, s.beta0, s.dbeta) == \
        (g.n_alpha, g.n_beta, g.alpha0, g.dalpha, g.beta0, g.dbeta)
    for k in range(6):
        got = np.ctypeslib.as_array(s.c[k], shape=(g.n_beta * g.n_alpha,))
        np.testing.assert_array_equal(got, g.c[k].ravel())


def _demo_c():
    c = np.zeros((6, 3, 5))
    c[0] = [[0.5] * 5, [0.1, 0.0, -0.1, 0.0, 0.1], [0.5] * 5]
    c[1] = [[1.0] * 5, [0.0] * 5, [-1.0] * 5]
    return dict(n_alpha=5, n_beta=3, alpha0=-math.pi, dalpha=math.pi / 2, beta0=-math.pi / 2,
                dbeta=math.pi / 2, c=c)


BAD_C = [
    ("n_alpha < 2", dict(n_alpha=1)),
    ("n_beta < 2", dict(n_beta=1)),
    ("dalpha <= 0", dict(dalpha=0.0)),
    ("dbeta NaN", dict(dbeta=math.nan)),
    ("alpha grid starts at 0", dict(alpha0=0.0)),
    ("alpha grid short of pi", dict(dalpha=math.pi / 3)),
    ("beta grid starts at -pi", dict(beta0=-math.pi)),
    ("beta grid beyond pi/2", dict(dbeta=math.pi / 1.5)),
    ("value NaN", dict(at=(2, 1, 2, math.nan))),
    ("value inf", dict(at=(4, 1, 1, math.inf))),
    ("discontinuous at pi", dict(at=(0, 1, 4, 0.2))),
    ("pole row depends on alpha", dict(at=(1, 2, 3, -0.9))),
    ("south pole row depends on alpha", dict(at=(5, 0, 2, 0.01))),
    ("NULL table", dict(null=True)),
    ("NULL coefficient", dict(null_c=3)),
]


def test_c_check_demo_is_valid(clib):
    d = _demo_c()
    assert CTable(clib, **d).check() == 0
    py = FuselageTable("demo", [-180, -90, 0, 90, 180], [-90, 0, 90], d["c"])
    t = CTable(clib, **d)
    for a, b in ((0.3, 0.2), (-2.0, -1.0), (3.0, 1.5), (10.0, -7.0)):
        np.testing.assert_allclose(t.coeffs(a, b), py.evaluate(a, b), rtol=0, atol=TOL)


@pytest.mark.parametrize("what,change", BAD_C, ids=[b[0] for b in BAD_C])
def test_c_check_rejects(clib, what, change):
    d = _demo_c()
    d["c"] = d["c"].copy()
    if "at" in change:
        k, j, i, v = change["at"]
        d["c"][k, j, i] = v
    for key in ("n_alpha", "n_beta", "alpha0", "dalpha", "beta0", "dbeta"):
        if key in change:
            d[key] = change[key]
    t = CTable(clib, **d)
    if change.get("null"):
        assert clib.hs_fuselage_check(ctypes.POINTER(HsFus)()) == 1
        return
    if "null_c" in change:
        t.s.c[change["null_c"]] = PD()
    assert t.check() == 1, what


def test_c_index_guard_at_grid_ends(clib):
    # A grid that hs_fuselage_check accepts but that ends 5e-10 rad short of +pi
    # (and of +pi/2): angles just below the ends lie beyond the last grid point;
    # the index must be clamped to the last cell.  Each buffer carries a NaN
    # sentinel past the table, so a read beyond the end would give NaN.
    d = _demo_c()
    bufs = [np.append(d["c"][k].ravel(), np.nan) for k in range(6)]
    t = CTable(clib, n_alpha=5, n_beta=3, alpha0=-math.pi, dalpha=(2 * math.pi - 5e-10) / 4,
               beta0=-math.pi / 2, dbeta=(math.pi - 5e-10) / 2, c=bufs)
    assert t.check() == 0
    for a in (math.pi - 1e-10, np.nextafter(math.pi, 0.0), -np.nextafter(math.pi, 0.0)):
        for b in (math.pi / 2, np.nextafter(math.pi / 2, 0.0), -math.pi / 2, 0.0):
            c = t.coeffs(a, b)
            assert np.all(np.isfinite(c)), (a, b, c)


# ------------------------------------------------------------------ loader errors
GOOD_ROWS = [
    "-180,-90,0,1,0,0,0,-1", "0,-90,0,1,0,0,0,-1", "180,-90,0,1,0,0,0,-1",
    "-180,0,0.1,0,0,0,0,0", "0,0,-0.1,0,-0.01,0,-0.03,0", "180,0,0.1,0,0,0,0,0",
    "-180,90,0,-1,0,0,0,1", "0,90,0,-1,0,0,0,1", "180,90,0,-1,0,0,0,1",
]
COLS = "alpha_deg,beta_deg,cx,cy,cz,mx,my,mz"
HEADER = ["# helisim-fuselage 1", "# name: test body", COLS]


def _write(tmp_path, lines):
    return write_lines(tmp_path / "fus.csv", lines)


def test_loader_accepts_minimal_file(tmp_path):
    t = FuselageTable.from_file(_write(tmp_path, HEADER + GOOD_ROWS))
    assert t.name == "test body" and not t.meta
    assert t.suggested_s_ref is None and t.suggested_l_ref is None
    assert t.evaluate(0.0, 0.0)[0] == -0.1
    t2 = FuselageTable.from_file(_write(tmp_path, HEADER[:2] + ["# suggested_s_ref_m2: 0.25",
                                                                "# suggested_l_ref_m: 1.5", COLS] + GOOD_ROWS))
    assert (t2.suggested_s_ref, t2.suggested_l_ref) == (0.25, 1.5)


LOADER_ERRORS = header_error_cases(HEADER, GOOD_ROWS, "alpha,beta,cx,cy,cz,mx,my,mz") + [
    # (id, file lines, substrings the message must contain); data rows are lines 4..12
    ("field-count", HEADER + _rep(GOOD_ROWS, 4, "0,0,-0.1,0,-0.01,0,-0.03"), ["line 8", "7 fields"]),
    ("not-number", HEADER + _rep(GOOD_ROWS, 4, "0,0,-0.1,0,x,0,-0.03,0"),
     ["line 8", "column 'cz'", "not a number"]),
    ("nan", HEADER + _rep(GOOD_ROWS, 4, "0,0,-0.1,0,-0.01,0,nan,0"), ["line 8", "column 'my'", "not finite"]),
    ("inf-angle", HEADER + _rep(GOOD_ROWS, 4, "inf,0,-0.1,0,-0.01,0,-0.03,0"),
     ["line 8", "column 'alpha_deg'", "not finite"]),
    ("alpha-order", HEADER + _rep(GOOD_ROWS, 1, "-180,-90,0,1,0,0,0,-1"),
     ["line 5", "column 'alpha_deg'", "strictly increasing"]),
    ("alpha-start", HEADER + [r.replace("-180,", "-170,", 1) if r.startswith("-180,") else r for r in GOOD_ROWS],
     ["line 4", "column 'alpha_deg'", "runs from -180 to 180"]),
    ("alpha-end", HEADER + [r.replace("180,", "170,", 1) if r.startswith("180,") else r for r in GOOD_ROWS],
     ["line 6", "column 'alpha_deg'", "runs from -180 to 180"]),
    ("alpha-uniform", HEADER + [r.replace("0,", "10,", 1) if r.startswith("0,") else r for r in GOOD_ROWS],
     ["line 5", "column 'alpha_deg'", "uniform alpha_deg step"]),
    ("alpha-blocks-differ", HEADER + _rep(GOOD_ROWS, 4, "10,0,-0.1,0,-0.01,0,-0.03,0"),
     ["line 8", "column 'alpha_deg'", "same alpha_deg values"]),
    ("block-short", HEADER + GOOD_ROWS[:4] + GOOD_ROWS[5:], ["line 8", "has 2 rows", "rectangular"]),
    ("beta-order", HEADER + GOOD_ROWS[:3] + GOOD_ROWS[6:] + GOOD_ROWS[3:6],
     ["line 10", "column 'beta_deg'", "strictly increasing"]),
    ("beta-not-contiguous", HEADER + GOOD_ROWS[:4] + GOOD_ROWS[1:2] + GOOD_ROWS[4:],
     ["line 8", "column 'beta_deg'", "one contiguous block per beta_deg"]),
    ("beta-start", HEADER + [r.replace(",-90,", ",-80,") for r in GOOD_ROWS],
     ["line 4", "column 'beta_deg'", "runs from -90 to 90"]),
    ("beta-uniform", HEADER + [r.replace(",0,", ",10,", 1) if r.split(",")[1] == "0" else r for r in GOOD_ROWS],
     ["line 7", "column 'beta_deg'", "uniform beta_deg step"]),
    ("one-beta", HEADER + GOOD_ROWS[:3], ["line 4", "column 'beta_deg'", "at least 2 values"]),
    ("wrap", HEADER + _rep(GOOD_ROWS, 5, "180,0,0.2,0,0,0,0,0"),
     ["line 9", "column 'cx'", "continuity across the wrap"]),
    ("pole", HEADER + _rep(GOOD_ROWS, 1, "0,-90,0,0.9,0,0,0,-1"),
     ["line 5", "column 'cy'", "continuity at the poles"]),
    ("pole-north", HEADER + _rep(GOOD_ROWS, 7, "0,90,0,-1,0,0,0.01,1"),
     ["line 11", "column 'my'", "continuity at the poles"]),
    ("s-ref-negative", HEADER[:2] + ["# suggested_s_ref_m2: -1", COLS] + GOOD_ROWS,
     ["line 3", "suggested_s_ref_m2", "> 0"]),
    ("l-ref-text", HEADER[:2] + ["# suggested_l_ref_m: long", COLS] + GOOD_ROWS,
     ["line 3", "suggested_l_ref_m", "not a number"]),
]


@pytest.mark.parametrize("lines,expect", [c[1:] for c in LOADER_ERRORS], ids=[c[0] for c in LOADER_ERRORS])
def test_loader_errors(tmp_path, lines, expect):
    assert_load_error(FuselageTable.from_file, _write(tmp_path, lines), expect)


def test_constructor_validates():
    good = np.zeros((6, 3, 5))
    axes = ([-180, -90, 0, 90, 180], [-90, 0, 90])
    FuselageTable("x", *axes, good)
    with pytest.raises(ValueError, match="shape"):
        FuselageTable("x", *axes, np.zeros((6, 5, 3)))
    with pytest.raises(ValueError, match="continuity at the poles") as exc:
        bad = good.copy()
        bad[3, 2, 1] = 0.1
        FuselageTable("x", *axes, bad)
    assert "grid point (alpha_deg = -90, beta_deg = 90), column 'mx'" in str(exc.value)
    with pytest.raises(ValueError, match="exactly"):
        FuselageTable("x", *axes, {"cx": good[0]})
    with pytest.raises(ValueError, match="metadata key"):
        FuselageTable("x", *axes, good, meta={"layout": "no"})
    with pytest.raises(ValueError, match="number > 0"):
        FuselageTable("x", *axes, good, suggested_l_ref=0.0)
    t = FuselageTable("x", *axes, {c: good[k] for k, c in enumerate(fus.COEFFS)}, meta={"source": "a\nb"})
    back = FuselageTable.from_text(t.to_text())
    assert back.meta == {"source": "a\nb"}
    t.validate()  # public re-check passes on a valid table


def test_module_is_standalone():
    # helisim/fuselage.py must not import the compiled core or anything from helisim.
    tree = ast.parse((ROOT / "helisim" / "fuselage.py").read_text(encoding="utf-8"))
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            assert all(a.name.split(".")[0] in ("math", "re", "numpy", "pathlib", "typing",
                                                "importlib", "__future__") for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            assert node.level == 0 and node.module.split(".")[0] in (
                "math", "re", "numpy", "pathlib", "typing", "importlib", "__future__"), node.module
