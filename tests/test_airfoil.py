"""Tests of the NACA 0015 360-degree airfoil tables (helisim/airfoil.py,
csrc/airfoil.c, tools/make_airfoil_table.py, helisim/data/naca0015.csv).

Tolerances.  The table values are O(1) (|cl| <= 1.5, cd <= 2); the three
evaluations compared here (C, NumPy, np.interp on the raw data) differ only in
floating-point rounding: a few ulps of the operands, plus the rounding of
alpha itself (deg -> rad, times slopes of at most ~5 per rad).  That is below
1e-14; TOL = 1e-12 leaves a margin of 100 yet would catch any wrong index or
weight (one grid step changes values by ~1e-4 or more).
"""
from __future__ import annotations

import ctypes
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
                               load_table_module, replace_row as _replace, write_lines)

# helisim.airfoil, or (package not built or not importable yet) the module loaded from its file
AirfoilTable = load_table_module("airfoil").AirfoilTable

REFERENCE = ROOT / "helisim" / "data" / "reference"  # shipped copy of ../shared/reference
RAW_CSV = REFERENCE / "naca0015_sheldahl_klimas_allRe.csv"
TOOL = ROOT / "tools" / "make_airfoil_table.py"
TOL = 1e-12
DEG = math.pi / 180.0


# ----------------------------------------------------------------- fixtures
@pytest.fixture(scope="module")
def table():
    return AirfoilTable.naca0015()


@pytest.fixture(scope="module")
def raw():
    """{Re: (alpha_deg, cl, cd)} straight from the reference CSV (shipped in helisim.data)."""
    from helisim import data

    d = np.loadtxt(data.reference_path(RAW_CSV.name), delimiter=",", comments="#", skiprows=2)
    out = {}
    for re in np.unique(d[:, 0]):
        b = d[d[:, 0] == re]
        out[float(re)] = (b[:, 1], b[:, 2], b[:, 3])
    return out


class HsAirfoil(ctypes.Structure):
    _fields_ = [("n_alpha", ctypes.c_int), ("alpha0", ctypes.c_double),
                ("dalpha", ctypes.c_double), ("n_re", ctypes.c_int),
                ("re", ctypes.POINTER(ctypes.c_double)),
                ("cl", ctypes.POINTER(ctypes.c_double)),
                ("cd", ctypes.POINTER(ctypes.c_double)),
                ("cm", ctypes.POINTER(ctypes.c_double)),
                ("log_re", ctypes.POINTER(ctypes.c_double))]


def _ptr(a):
    return a.ctypes.data_as(ctypes.POINTER(ctypes.c_double))


class CTable:
    """An hs_airfoil_t over NumPy arrays (kept alive here) plus the C calls."""

    def __init__(self, lib, n_alpha, alpha0, dalpha, re, cl, cd, cm):
        self.lib = lib
        self.arrays = [np.ascontiguousarray(x, dtype=np.float64) for x in (re, cl, cd, cm)]
        re_, cl_, cd_, cm_ = self.arrays
        self.s = HsAirfoil(n_alpha, alpha0, dalpha, len(re_), _ptr(re_), _ptr(cl_), _ptr(cd_), _ptr(cm_))

    @classmethod
    def from_grid(cls, lib, g):
        return cls(lib, g.n_alpha, g.alpha0, g.dalpha, g.re, g.cl, g.cd, g.cm)

    def check(self):
        return self.lib.hs_airfoil_check(ctypes.byref(self.s))

    def eval(self, alpha, re):
        out = [ctypes.c_double() for _ in range(3)]
        self.lib.hs_airfoil_eval(ctypes.byref(self.s), float(alpha), float(re),
                                 *(ctypes.byref(o) for o in out))
        return tuple(o.value for o in out)


@pytest.fixture(scope="module")
def clib(tmp_path_factory):
    """csrc/airfoil.c built (strict flags, zero warnings) as a shared library."""
    lib = build_clib(tmp_path_factory, "airfoil", ["airfoil.c"])
    lib.hs_airfoil_check.argtypes = [ctypes.POINTER(HsAirfoil)]
    lib.hs_airfoil_check.restype = ctypes.c_int
    lib.hs_airfoil_eval.argtypes = [ctypes.POINTER(HsAirfoil), ctypes.c_double, ctypes.c_double,
                                    *([ctypes.POINTER(ctypes.c_double)] * 3)]
    lib.hs_airfoil_eval.restype = None
    return lib


@pytest.fixture(scope="module")
def ctable(clib, table):
    return CTable.from_grid(clib, table.grid())


# ------------------------------------------------------------ the table file
def test_shipped_file_is_current():
    proc = subprocess.run([sys.executable, str(TOOL), "--check"], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stdout + proc.stderr


def test_check_detects_a_stale_file(tmp_path):
    stale = tmp_path / "naca0015.csv"
    text = (ROOT / "helisim" / "data" / "naca0015.csv").read_text(encoding="utf-8")
    stale.write_text(text.replace("\n10000,0,0,", "\n10000,0,0.001,", 1), encoding="utf-8")
    proc = subprocess.run([sys.executable, str(TOOL), "--check", "--output", str(stale)],
                          capture_output=True, text=True)
    assert proc.returncode == 1, proc.stdout + proc.stderr
    assert "differs" in proc.stderr


def test_shipped_table_contents(table, raw):
    assert table.name == "NACA 0015"
    assert "SAND80-2114" in table.meta["source"]
    assert "NOT MEASURED" in table.meta["cm"]
    np.testing.assert_array_equal(table.re, sorted(raw))
    for r, re in enumerate(table.re):
        a, cl, cd = raw[re]
        np.testing.assert_array_equal(table.alpha_deg, a)
        np.testing.assert_array_equal(table.cl[r], cl)
        np.testing.assert_array_equal(table.cd[r], cd)
    assert np.all(table.cm == 0.0)


def test_round_trip_is_byte_identical(table, tmp_path):
    p = tmp_path / "t.csv"
    table.to_file(p)
    back = AirfoilTable.from_file(p)
    assert back.to_text() == table.to_text()
    assert back.meta == table.meta and back.name == table.name
    for col in ("re", "alpha", "cl", "cd", "cm"):
        np.testing.assert_array_equal(getattr(back, col), getattr(table, col))


# ------------------------------------------------------------- uniform grid
def test_grid_layout(table):
    g = table.grid()
    assert g.n_alpha == 361 and g.n_re == table.re.size
    assert g.alpha0 == -math.pi
    assert abs(g.dalpha - DEG) < 1e-15
    assert abs(g.alpha0 + (g.n_alpha - 1) * g.dalpha - math.pi) < 1e-12
    for arr in (g.cl, g.cd, g.cm):
        assert arr.shape == (g.n_re, g.n_alpha) and arr.flags.c_contiguous


def test_resampling_to_1deg_is_exact(table, raw):
    # Every breakpoint is a whole degree, so the 1-deg grid loses nothing:
    # at each source breakpoint the grid holds exactly the source value, and
    # between breakpoints the grid points lie on the source segments.
    assert table.grid_exact
    g = table.grid()
    grid_deg = np.arange(-180, 181)
    for r, re in enumerate(g.re):
        a, cl, cd = raw[re]
        k = (a + 180).astype(int)
        np.testing.assert_array_equal(g.cl[r, k], cl)
        np.testing.assert_array_equal(g.cd[r, k], cd)
        np.testing.assert_allclose(g.cl[r], np.interp(grid_deg, a, cl), rtol=0, atol=TOL)
        np.testing.assert_allclose(g.cd[r], np.interp(grid_deg, a, cd), rtol=0, atol=TOL)


def test_inexact_grid_is_reported(tmp_path):
    # A breakpoint off the 1-deg grid: grid_exact must say so.
    a = np.array([-180.0, -0.5, 0.5, 180.0])
    t = AirfoilTable("x", [1e5], a, [0.0, -0.05, 0.05, 0.0], [0.1, 0.01, 0.01, 0.1])
    assert not t.grid_exact
    assert AirfoilTable("x", [1e5], a, t.cl, t.cd, step_deg=0.5).grid_exact


# ------------------------------------------------------------------ physics
def test_continuity_at_180(table):
    # From the two sides of the wrap the values differ by at most
    # (|slope left| + |slope right|) * eps; the bound uses the table's own
    # largest end-segment slope (per rad), plus TOL for rounding.  A jump at
    # 180 deg of any size above ~1e-8 would fail.
    g = table.grid()
    slope = max(np.abs(np.diff(x[:, [0, 1, -2, -1]], axis=1)).max() for x in (g.cl, g.cd)) / g.dalpha
    for eps in (1e-6, 1e-9):
        for re in (*table.re, 2.5e5):
            lo = table.evaluate(-math.pi + eps, re)
            hi = table.evaluate(math.pi - eps, re)
            at = table.evaluate(math.pi, re)
            for a, b, c in zip(lo, hi, at):
                assert abs(a - b) <= 2 * slope * eps + TOL
                assert abs(a - c) <= slope * eps + TOL
    # the tabulated end values themselves are equal
    np.testing.assert_array_equal(g.cl[:, 0], g.cl[:, -1])
    np.testing.assert_array_equal(g.cd[:, 0], g.cd[:, -1])


def test_symmetric_section(table):
    # cl odd and cd even in alpha, at every tabulated and in-between Re.
    # The grid is symmetric about 0 and the data are mirrored exactly, so the
    # only error is rounding of alpha (TOL).
    rng = np.random.default_rng(1)
    a = rng.uniform(-math.pi, math.pi, 4000)
    re = np.exp(rng.uniform(np.log(5e3), np.log(2e7), a.size))
    cl_p, cd_p, cm_p = table.evaluate(a, re)
    cl_m, cd_m, cm_m = table.evaluate(-a, re)
    np.testing.assert_allclose(cl_m, -cl_p, rtol=0, atol=TOL)
    np.testing.assert_allclose(cd_m, cd_p, rtol=0, atol=TOL)
    np.testing.assert_allclose(cm_m, -cm_p, rtol=0, atol=TOL)
    g = table.grid()
    # grid values: breakpoints are mirrored exactly, resampled points to rounding
    np.testing.assert_allclose(g.cl[:, ::-1], -g.cl, rtol=0, atol=TOL)
    np.testing.assert_allclose(g.cd[:, ::-1], g.cd, rtol=0, atol=TOL)


def test_lift_slope_near_zero(table, raw):
    for re in table.re:
        a, cl, _ = raw[re]
        i0 = int(np.nonzero(a == 0)[0][0])
        ref_slope = (cl[i0 + 1] - cl[i0 - 1]) / (a[i0 + 1] - a[i0 - 1])  # per deg
        c1, _, _ = table.evaluate(1.0 * DEG, re)
        cm1, _, _ = table.evaluate(-1.0 * DEG, re)
        slope = (c1 - cm1) / 2.0
        assert abs(slope - ref_slope) < 1e-10
        # inside the first segment the slope is that segment's
        h1, _, _ = table.evaluate(0.5 * DEG, re)
        assert abs(h1 / 0.5 - (cl[i0 + 1] - cl[i0])) < 1e-10
        if re >= 8e4:
            # Physical range in the T-REX regime (paper: Re 1e5 .. 7e5):
            # thin-airfoil theory gives 2 pi / rad = 0.1097 / deg; real sections
            # are somewhat lower; the Eppler data reach 0.1100 / deg (+0.3 %),
            # hence the upper bound 0.112 (2 pi + 2 %).
            assert 0.08 < slope < 0.112, (re, slope)


def _first_peak(a_deg, cl):
    """Angle and value of the first local maximum of cl for alpha > 0 (stall)."""
    for k in range(1, a_deg.size - 1):
        if a_deg[k] > 0 and cl[k] >= cl[k - 1] and cl[k] > cl[k + 1]:
            return a_deg[k], cl[k]
    raise AssertionError("no peak")


def test_stall_angle_matches_reference(table, raw):
    # The table is sampled at 0.01 deg, so the peak location is found to
    # 0.01 deg (the reference peaks are at whole degrees, hit exactly).
    fine = np.round(np.arange(0.0, 27.0 + 1e-9, 0.01), 2)
    for re in table.re:
        a, cl_ref, _ = raw[re]
        a_ref, c_ref = _first_peak(a, cl_ref)
        cl, _, _ = table.evaluate(fine * DEG, re)
        a_tab, c_tab = _first_peak(fine, cl)
        assert abs(a_tab - a_ref) < 0.005 and abs(c_tab - c_ref) < TOL, (re, a_tab, a_ref)
        # Largest cl over the 1-deg (Eppler) range |alpha| <= 27 deg: same angle
        # and value in table and reference.  (Over |alpha| < 30 the continuous
        # interpolant approaches cl(30 deg) on the 27-30 segment, and for
        # Re <= 1.6e5 the maximum is on the rising post-stall branch, not at
        # stall; hence the first local maximum above is the stall angle.)
        m = np.abs(a) <= 27
        k = int(np.argmax(cl_ref[m]))
        both = np.round(np.arange(-27.0, 27.0 + 1e-9, 0.01), 2)
        cl2, _, _ = table.evaluate(both * DEG, re)
        assert abs(cl2.max() - cl_ref[m][k]) < TOL
        assert abs(both[np.argmax(cl2)] - a[m][k]) < 0.005
        if 1e5 <= re <= 1e6:
            assert 8.0 <= a_ref <= 14.0  # NACA 0015 stalls at ~10-12 deg in this regime


# --------------------------------------------------------- Re dependence
def test_re_between_blocks(table):
    rng = np.random.default_rng(2)
    a = rng.uniform(-math.pi, math.pi, 500)
    for r in range(table.re.size - 1):
        re_mid = math.sqrt(table.re[r] * table.re[r + 1])
        lo = table.evaluate(a, table.re[r])
        hi = table.evaluate(a, table.re[r + 1])
        mid = table.evaluate(a, re_mid)
        for x0, x1, xm in zip(lo, hi, mid):
            # a convex combination, up to rounding (1e-14 on O(1) values)
            assert np.all(xm >= np.minimum(x0, x1) - 1e-14)
            assert np.all(xm <= np.maximum(x0, x1) + 1e-14)
            # at the geometric mean of the two Re the log-Re weight is 1/2
            np.testing.assert_allclose(xm, 0.5 * (x0 + x1), rtol=0, atol=TOL)


def test_re_clamped_outside_range(table):
    a = np.linspace(-3 * math.pi, 3 * math.pi, 777)
    first = table.evaluate(a, table.re[0])
    last = table.evaluate(a, table.re[-1])
    for re in (0.0, -5.0, 1.0, table.re[0] / 2):
        for x, y in zip(table.evaluate(a, re), first):
            np.testing.assert_array_equal(x, y)
    for re in (table.re[-1] * 3, 1e12, math.inf):
        for x, y in zip(table.evaluate(a, re), last):
            np.testing.assert_array_equal(x, y)
    # at a tabulated Re the block itself (exactly) is used
    g = table.grid()
    k = np.arange(g.n_alpha - 1)
    for r, re in enumerate(g.re):
        cl, cd, _ = table.evaluate(g.alpha[k], re)
        np.testing.assert_allclose(cl, g.cl[r, k], rtol=0, atol=TOL)
        np.testing.assert_allclose(cd, g.cd[r, k], rtol=0, atol=TOL)


def test_alpha_wrapping(table):
    re = 3e5
    base = np.array([-math.pi, -2.0, -0.3, 0.0, 0.1, 1.0, 3.0])
    for n in (-1000, -7, -1, 1, 3, 7, 1000):
        wrapped = table.evaluate(base + 2 * math.pi * n, re)
        ref = table.evaluate(base, re)
        # rounding of alpha + 2 pi n grows with |n| (~|n| 1e-15 rad) times slope <= 5/rad
        for x, y in zip(wrapped, ref):
            np.testing.assert_allclose(x, y, rtol=0, atol=1e-10)
    cl, cd, cm = table.evaluate([math.nan, math.inf, -math.inf, 0.0], [1e5, 1e5, 1e5, math.nan])
    assert np.all(np.isnan(cl)) and np.all(np.isnan(cd)) and np.all(np.isnan(cm))


# -------------------------------------------------------------------- C code
def test_c_equals_numpy_equals_raw(ctable, table, raw):
    rng = np.random.default_rng(3)
    n = 3000
    a_deg = rng.uniform(-180.0, 180.0, n)
    a_deg[:50] = rng.integers(-180, 181, 50)  # grid points and source breakpoints too
    res = np.array(sorted(raw))
    re_idx = rng.integers(0, res.size, n)
    re = res[re_idx]
    alpha = a_deg * DEG
    py = table.evaluate(alpha, re)
    for k in range(n):
        c = ctable.eval(alpha[k], re[k])
        a_src, cl_src, cd_src = raw[re[k]]
        assert abs(c[0] - py[0][k]) <= TOL and abs(c[1] - py[1][k]) <= TOL and c[2] == py[2][k] == 0.0
        assert abs(c[0] - np.interp(a_deg[k], a_src, cl_src)) <= TOL, (a_deg[k], re[k])
        assert abs(c[1] - np.interp(a_deg[k], a_src, cd_src)) <= TOL, (a_deg[k], re[k])
    # off the tabulated Re and far outside [-pi, pi): C == NumPy
    alpha = rng.uniform(-50.0, 50.0, 1000)
    alpha[:4] = (7 * math.pi, -7 * math.pi, -1e3, 1e6)
    re = np.exp(rng.uniform(np.log(1e3), np.log(1e8), alpha.size))
    py = table.evaluate(alpha, re)
    for k in range(alpha.size):
        c = ctable.eval(alpha[k], re[k])
        for m in range(3):
            assert abs(c[m] - py[m][k]) <= TOL, (alpha[k], re[k], m)


def test_c_nonfinite_and_clamping(ctable, table):
    for a, re in ((math.nan, 1e5), (math.inf, 1e5), (-math.inf, 1e5), (0.1, math.nan)):
        assert all(math.isnan(v) for v in ctable.eval(a, re))
    assert ctable.eval(0.2, 0.0) == ctable.eval(0.2, table.re[0])
    assert ctable.eval(0.2, 1e12) == ctable.eval(0.2, table.re[-1])
    assert ctable.eval(0.2, math.inf) == ctable.eval(0.2, table.re[-1])
    c0 = ctable.eval(math.pi, 3e5)  # +pi wraps to -pi
    c1 = ctable.eval(-math.pi, 3e5)
    assert c0 == c1


def test_c_check_accepts_shipped(ctable):
    assert ctable.check() == 0


def _bad_tables():
    """(description, modifier) pairs; each makes the 2-row demo table invalid."""
    def mod(**kw):
        return kw
    return [
        ("n_alpha < 2", mod(n_alpha=1)),
        ("n_re < 1", mod(n_re=0)),
        ("dalpha <= 0", mod(dalpha=0.0)),
        ("dalpha NaN", mod(dalpha=math.nan)),
        ("grid starts at 0", mod(alpha0=0.0)),
        ("grid does not reach +pi", mod(dalpha=math.pi / 3)),
        ("grid beyond +pi", mod(n_alpha_extra=True)),
        ("Re descending", mod(re=[2e5, 1e5])),
        ("Re equal", mod(re=[1e5, 1e5])),
        ("Re <= 0", mod(re=[0.0, 1e5])),
        ("Re NaN", mod(re=[math.nan, 1e5])),
        ("cd < 0", mod(cd_at=(1, 2, -0.01))),
        ("cl NaN", mod(cl_at=(0, 2, math.nan))),
        ("cm inf", mod(cm_at=(1, 1, math.inf))),
        ("cl discontinuous at pi", mod(cl_at=(1, 4, 0.3))),
        ("cd discontinuous at pi", mod(cd_at=(0, 0, 0.5))),
        ("NULL pointer", mod(null_cd=True)),
    ]


def _demo():
    n = 5  # -pi, -pi/2, 0, pi/2, pi
    cl = np.array([[0.0, -0.5, 0.0, 0.5, 0.0], [0.0, -0.6, 0.0, 0.6, 0.0]])
    cd = np.array([[1.0, 1.5, 0.01, 1.5, 1.0], [1.0, 1.4, 0.009, 1.4, 1.0]])
    return dict(n_alpha=n, alpha0=-math.pi, dalpha=math.pi / 2, re=[1e5, 2e5],
                cl=cl, cd=cd, cm=np.zeros_like(cl))


def test_c_check_demo_table_is_valid(clib):
    d = _demo()
    assert CTable(clib, d["n_alpha"], d["alpha0"], d["dalpha"], d["re"], d["cl"], d["cd"],
                  d["cm"]).check() == 0


@pytest.mark.parametrize("what,change", _bad_tables(), ids=[b[0] for b in _bad_tables()])
def test_c_check_rejects(clib, what, change):
    d = _demo()
    for key in ("cl", "cd", "cm"):
        d[key] = d[key].copy()
        if f"{key}_at" in change:
            r, k, v = change[f"{key}_at"]
            d[key][r, k] = v
    for key in ("n_alpha", "alpha0", "dalpha", "re"):
        if key in change:
            d[key] = change[key]
    if change.get("n_alpha_extra"):
        # 6 points with the same step: the grid runs to 3 pi / 2
        d["n_alpha"] = 6
        d["cl"] = np.hstack([d["cl"], d["cl"][:, :1]])
        d["cd"] = np.hstack([d["cd"], d["cd"][:, :1]])
        d["cm"] = np.hstack([d["cm"], d["cm"][:, :1]])
    t = CTable(clib, d["n_alpha"], d["alpha0"], d["dalpha"], d["re"], d["cl"], d["cd"], d["cm"])
    if "n_re" in change:
        t.s.n_re = change["n_re"]
    if change.get("null_cd"):
        t.s.cd = ctypes.POINTER(ctypes.c_double)()
    assert t.check() == 1, what


def test_c_index_guard_at_grid_ends(clib):
    # A grid that hs_airfoil_check accepts but that ends 5e-10 rad short of
    # +pi: alpha just below pi then lies beyond the last grid point, and the
    # index must be clamped to the last segment.  The buffers carry one NaN
    # sentinel past the table, so a read beyond the end gives NaN (0 * NaN).
    d = _demo()
    n, dal = 5, (2 * math.pi - 5e-10) / 4
    bufs = {}
    for key in ("cl", "cd", "cm"):
        bufs[key] = np.append(d[key][1], np.nan)  # one Re row + sentinel
    t = CTable(clib, n, -math.pi, dal, [1e5], bufs["cl"], bufs["cd"], bufs["cm"])
    t.s.n_alpha = n
    assert t.check() == 0
    for a in (math.pi - 1e-10, np.nextafter(math.pi, 0.0), -np.nextafter(math.pi, 0.0)):
        c = t.eval(a, 1e5)
        assert all(math.isfinite(v) for v in c), (a, c)
        assert abs(c[0] - d["cl"][1][-1]) < 1e-8 and abs(c[1] - d["cd"][1][-1]) < 1e-8
    # grid starting 5e-10 rad after -pi: alpha = -pi is clamped to the first point
    t2 = CTable(clib, n, -math.pi + 5e-10, dal, [1e5], bufs["cl"], bufs["cd"], bufs["cm"])
    assert t2.check() == 0
    c = t2.eval(-math.pi, 1e5)
    assert c[0] == d["cl"][1][0] and c[1] == d["cd"][1][0]


def test_c_single_re_row(clib):
    d = _demo()
    t = CTable(clib, 5, -math.pi, math.pi / 2, [1e5], d["cl"][:1], d["cd"][:1], d["cm"][:1])
    assert t.check() == 0
    py = AirfoilTable("demo", [1e5], [-180, -90, 0, 90, 180], d["cl"][:1], d["cd"][:1], step_deg=90)
    for a in (-3.0, -1.0, 0.3, 2.0, 10.0):
        for re in (1.0, 1e5, 1e9):
            c = t.eval(a, re)
            p = py.evaluate(a, re)
            for m in range(3):
                assert abs(c[m] - p[m]) <= TOL


# --------------------------------------------------------- loader errors
GOOD_ROWS = [
    "1e5,-180,0,0.02,0", "1e5,0,0,0.01,0", "1e5,180,0,0.02,0",
    "2e5,-180,0,0.02,0", "2e5,0,0,0.009,0", "2e5,180,0,0.02,0",
]
HEADER = ["# helisim-airfoil 1", "# name: test foil", "Re,alpha_deg,cl,cd,cm"]


def _write(tmp_path, lines):
    return write_lines(tmp_path / "foil.csv", lines)


def test_loader_accepts_minimal_file(tmp_path):
    t = AirfoilTable.from_file(_write(tmp_path, HEADER + GOOD_ROWS))
    assert t.name == "test foil" and list(t.re) == [1e5, 2e5]
    assert not t.meta


ERROR_CASES = header_error_cases(HEADER, GOOD_ROWS, "Re,alpha,cl,cd,cm") + [
    # (id, file lines, substrings the message must contain)
    ("field-count", HEADER + _replace(GOOD_ROWS, 1, "1e5,0,0,0.01"), ["line 5", "4 fields"]),
    ("not-number", HEADER + _replace(GOOD_ROWS, 1, "1e5,0,abc,0.01,0"),
     ["line 5", "column 'cl'", "not a number"]),
    ("nan", HEADER + _replace(GOOD_ROWS, 1, "1e5,0,0,nan,0"), ["line 5", "column 'cd'", "not finite"]),
    ("inf", HEADER + _replace(GOOD_ROWS, 1, "1e5,inf,0,0.01,0"),
     ["line 5", "column 'alpha_deg'", "not finite"]),
    ("re-nonpositive", HEADER + [r.replace("1e5", "-1e5") for r in GOOD_ROWS[:3]] + GOOD_ROWS[3:],
     ["line 4", "column 'Re'", "Re > 0"]),
    ("re-decreasing", HEADER + GOOD_ROWS[3:] + GOOD_ROWS[:3], ["line 7", "column 'Re'", "increasing Re"]),
    ("re-not-contiguous", HEADER + GOOD_ROWS[:2] + GOOD_ROWS[3:] + GOOD_ROWS[2:3],
     ["column 'Re'", "contiguous"]),
    ("alpha-order", HEADER + _replace(GOOD_ROWS, 1, "1e5,-180,0,0.02,0"),
     ["line 5", "column 'alpha_deg'", "strictly increasing"]),
    ("alpha-start", HEADER + _replace(GOOD_ROWS, 0, "1e5,-170,0,0.02,0"),
     ["line 4", "column 'alpha_deg'", "first row at -180"]),
    ("alpha-end", HEADER + _replace(GOOD_ROWS, 2, "1e5,170,0,0.02,0"),
     ["line 6", "column 'alpha_deg'", "last row at 180"]),
    ("cl-continuity", HEADER + _replace(GOOD_ROWS, 2, "1e5,180,0.1,0.02,0"),
     ["line 6", "column 'cl'", "continuity"]),
    ("cm-continuity", HEADER + _replace(GOOD_ROWS, 5, "2e5,180,0,0.02,0.01"),
     ["line 9", "column 'cm'", "continuity"]),
    ("cd-negative", HEADER + _replace(GOOD_ROWS, 4, "2e5,0,0,-0.001,0"),
     ["line 8", "column 'cd'", "cd >= 0"]),
]


@pytest.mark.parametrize("lines,expect", [c[1:] for c in ERROR_CASES], ids=[c[0] for c in ERROR_CASES])
def test_loader_errors(tmp_path, lines, expect):
    assert_load_error(AirfoilTable.from_file, _write(tmp_path, lines), expect)


def test_unequal_block_grids_are_merged(tmp_path):
    rows = ["1e5,-180,0,0.02,0", "1e5,0,0,0.01,0", "1e5,10,1,0.02,0", "1e5,180,0,0.02,0",
            "2e5,-180,0,0.02,0", "2e5,-5,-0.5,0.01,0", "2e5,0,0,0.009,0", "2e5,180,0,0.02,0"]
    t = AirfoilTable.from_file(_write(tmp_path, HEADER + rows))
    np.testing.assert_array_equal(t.alpha_deg, [-180, -5, 0, 10, 180])
    a = np.linspace(-180, 180, 721)
    blocks = {1e5: ([-180, 0, 10, 180], [0, 0, 1, 0]), 2e5: ([-180, -5, 0, 180], [0, -0.5, 0, 0])}
    for re, (ab, cb) in blocks.items():
        cl, _, _ = t.evaluate(a * DEG, re)
        np.testing.assert_allclose(cl, np.interp(a, ab, cb), rtol=0, atol=TOL)


def test_metadata_round_trip(tmp_path):
    lines = [HEADER[0], "# name: foil", "# source: line one", "# free text without a key",
             "# source: line two", "# columns: ignored, format-describing", HEADER[2]] + GOOD_ROWS
    t = AirfoilTable.from_file(_write(tmp_path, lines))
    assert t.meta == {"source": "line one\nline two"}
    p2 = tmp_path / "again.csv"
    t.to_file(p2)
    assert AirfoilTable.from_file(p2).meta == t.meta


def test_constructor_validates():
    with pytest.raises(ValueError, match="cd >= 0"):
        AirfoilTable("x", [1e5], [-180, 0, 180], [0, 0, 0], [0.02, -0.01, 0.02])
    with pytest.raises(ValueError, match="shape"):
        AirfoilTable("x", [1e5, 2e5], [-180, 0, 180], [0, 0, 0], [0.02, 0.01, 0.02])
    with pytest.raises(ValueError, match="divides 360"):
        AirfoilTable("x", [1e5], [-180, 0, 180], [0, 0, 0], [0.02, 0.01, 0.02], step_deg=7)


def test_module_is_standalone():
    # helisim/airfoil.py must not import the compiled core or anything from helisim.
    import ast
    tree = ast.parse((ROOT / "helisim" / "airfoil.py").read_text(encoding="utf-8"))
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            assert node.level == 0, "relative import in helisim/airfoil.py"
            names = [node.module]
        else:
            continue
        for n in names:
            assert n.split(".")[0] not in ("helisim", "_core"), n


def test_c_prepared_log_re_gives_the_same_bits(clib, table):
    """With the table's log(re) given (as hs_model_create prepares its copy: one log per
    lookup instead of three), every coefficient is bit for bit the unprepared one; a
    wrong log_re table is refused by the check."""
    g = table.grid()
    plain = CTable.from_grid(clib, g)
    prepared = CTable.from_grid(clib, g)
    # math.log is libm's log, as in the model (NumPy's may differ by an ulp)
    log_re = np.array([math.log(v) for v in g.re])
    prepared.arrays.append(log_re)
    prepared.s.log_re = _ptr(log_re)
    assert prepared.check() == 0
    rng = np.random.default_rng(7)
    alpha = rng.uniform(-4.0, 4.0, 500)
    re = np.exp(rng.uniform(np.log(g.re[0] / 2), np.log(g.re[-1] * 2), alpha.size))
    re[:g.n_re] = g.re  # the rows themselves
    for a, r in zip(alpha, re):
        assert plain.eval(a, r) == prepared.eval(a, r)
    log_re[3] = np.nextafter(log_re[3], 0.0)
    assert prepared.check() != 0
