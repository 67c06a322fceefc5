"""360-degree airfoil section tables for the main-rotor blade-element model.

The blade-element lift and drag of the paper (Eqs. 52-53) need the section
coefficients c_l, c_d (and c_m) of the NACA 0015 over the whole circle of
angle of attack.  This module reads, validates, writes and evaluates such
tables.  It is pure Python + NumPy and uses nothing else from helisim but the
pure-Python file helpers of helisim/_tablefile.py, so it can be used (and
loaded straight from its file) without the compiled core.

File format "helisim-airfoil 1"
-------------------------------
A UTF-8 text file:

1. Line 1 is exactly ``# helisim-airfoil 1`` (format name and version).
2. Further lines starting with ``#`` before the column header are header
   comments.  Those of the form ``# key: value`` (key: lower-case letter, then
   lower-case letters, digits, ``_`` or ``-``) are metadata; a key that repeats
   continues its value on a new line.  ``name`` is required (the airfoil's
   name).  The keys ``columns``, ``layout`` and ``interpolation`` describe the
   format itself: they are written by :meth:`AirfoilTable.to_file` and ignored
   on reading.  Other keys (``source``, ``cm``, ...) are kept in
   :attr:`AirfoilTable.meta`.  Other ``#`` lines and blank lines are ignored.
3. The first other line is the column header, exactly ``Re,alpha_deg,cl,cd,cm``.
4. Then one comma-separated row per point: ``Re`` chord Reynolds number [-],
   ``alpha_deg`` section angle of attack [deg], ``cl``, ``cd`` section lift
   and drag coefficients [-], ``cm`` section pitching-moment coefficient about
   the quarter chord, nose-up positive [-].

Rules (every one is checked; a breach raises ValueError naming the file, the
line, the column and the rule):

- every value is a finite number; ``Re`` > 0; ``cd`` >= 0;
- rows with the same ``Re`` are contiguous (one block per Re), and blocks come
  in strictly increasing ``Re``;
- within a block ``alpha_deg`` is strictly increasing, starts at -180 and ends
  at +180 (the full circle), and cl, cd and cm at -180 equal those at +180
  (the table is continuous across the wrap);
- blocks may use different alpha breakpoints: they are then merged onto the
  union of the breakpoints (exact for piecewise-linear data, since a point
  added on a straight segment changes nothing).

Interpolation (same arithmetic as csrc/airfoil.c)
-------------------------------------------------
The table is resampled onto a UNIFORM alpha grid from -pi to +pi inclusive
(:meth:`AirfoilTable.grid`, step 1 deg by default), which is what the C core
consumes.  Where every breakpoint is a multiple of the step (true for the
shipped NACA 0015 table: 1 deg steps for |alpha| <= 27 deg, 5 deg beyond), the
resampling is exact: the uniform-grid interpolant is the same piecewise-linear
function (:attr:`AirfoilTable.grid_exact`).  Evaluation then

- wraps alpha into [-pi, pi) (any finite alpha),
- interpolates linearly in alpha on the uniform grid,
- interpolates linearly in log(Re) between the bracketing blocks,
- CLAMPS Re to the table range: below the first block (including Re <= 0)
  the first block is used, above the last block the last one; no
  extrapolation,
- gives NaN for a NaN or infinite alpha or a NaN Re.
"""
from __future__ import annotations

import importlib
import importlib.util
import math
from pathlib import Path
from typing import NamedTuple

import numpy as np

# The table-file helpers shared with fuselage.py (pure Python, no compiled core);
# loaded from their file too when this module is loaded straight from its file.
if __package__:
    _tf = importlib.import_module(f"{__package__}._tablefile")
else:
    _spec = importlib.util.spec_from_file_location("_helisim_tablefile",
                                                   Path(__file__).with_name("_tablefile.py"))
    _tf = importlib.util.module_from_spec(_spec)
    _spec.loader.exec_module(_tf)

__all__ = ["AirfoilTable", "AirfoilGrid", "FORMAT_NAME", "FORMAT_VERSION", "COLUMNS"]

FORMAT_NAME = "helisim-airfoil"
FORMAT_VERSION = 1
COLUMNS = ("Re", "alpha_deg", "cl", "cd", "cm")
_RESERVED_KEYS = ("columns", "layout", "interpolation")

# The same doubles as the C literals in csrc/airfoil.c.
_PI = math.pi
_TWO_PI = 2.0 * math.pi

# A breakpoint counts as "on the grid" when within this many degrees of a grid
# point (text values are decimal degrees; 1e-9 deg is far below any real step).
_GRID_TOL_DEG = 1e-9

_DESCRIPTION = (
    ("columns", "Re = chord Reynolds number [-]; alpha_deg = section angle of attack [deg];"),
    ("columns", "cl, cd = section lift, drag coefficients [-];"),
    ("columns", "cm = section pitching-moment coefficient about c/4, nose-up positive [-]"),
    ("layout", "one block of rows per Re, blocks in strictly increasing Re; in each block"),
    ("layout", "alpha_deg strictly increasing from -180 to 180, cl/cd/cm at -180 equal to +180"),
    ("interpolation", "linear in alpha (wrapped into [-180, 180)), linear in log(Re),"),
    ("interpolation", "Re clamped to the tabulated range"),
)


class AirfoilGrid(NamedTuple):
    """The arrays the C core consumes (``hs_airfoil_t``): uniform alpha grid.

    ``alpha_k = alpha0 + k * dalpha`` [rad], k = 0..n_alpha-1, from -pi to +pi
    inclusive; ``cl[r, k]`` etc. at Reynolds number ``re[r]``.  All arrays are
    C-contiguous float64 and read-only.
    """

    n_alpha: int
    alpha0: float
    dalpha: float
    n_re: int
    re: np.ndarray
    cl: np.ndarray
    cd: np.ndarray
    cm: np.ndarray

    @property
    def alpha(self) -> np.ndarray:
        """The grid angles [rad] (as the C code computes them)."""
        return self.alpha0 + np.arange(self.n_alpha) * self.dalpha


_fmt = _tf.fmt_number
_readonly = _tf.readonly


class _Block:
    """One Re block as read: values plus (optionally) the file line of each row."""

    __slots__ = ("re", "alpha_deg", "values", "lines", "re_line")

    def __init__(self, re, alpha_deg, cl, cd, cm, lines=None):
        self.re = float(re)
        self.alpha_deg = np.asarray(alpha_deg, dtype=np.float64).ravel()
        n = self.alpha_deg.size
        self.values = {}
        for col, v in (("cl", cl), ("cd", cd), ("cm", cm)):
            arr = np.zeros(n) if (v is None and col == "cm") else np.asarray(v, dtype=np.float64).ravel()
            if arr.size != n:
                raise ValueError(f"Re block {_fmt(self.re)}: column '{col}' has {arr.size} values, "
                                 f"alpha_deg has {n} (rule: one value per alpha)")
            self.values[col] = arr
        self.lines = None if lines is None else list(lines)
        self.re_line = None if not self.lines else self.lines[0]


def _where(src: str, block: _Block, k: int | None, col: str) -> str:
    """Location text for an error: file, line (or Re block and row), column."""
    if block.lines is not None and k is not None:
        return f"{src}, line {block.lines[k]}, column '{col}'"
    if block.re_line is not None:
        return f"{src}, line {block.re_line} (Re block {_fmt(block.re)}), column '{col}'"
    loc = f"{src}, Re block {_fmt(block.re)}"
    if k is not None:
        loc += f", row {k} (alpha_deg = {_fmt(block.alpha_deg[k])})"
    return loc + f", column '{col}'"


def _validate_blocks(blocks: list[_Block], src: str) -> None:
    """Apply the format rules (module docstring) to the blocks; raise ValueError."""
    if not blocks:
        raise ValueError(f"{src}: no data rows (rule: at least one Re block from -180 to 180 deg)")
    # Re first (a block order error explains later "incomplete block" errors).
    prev = None
    for b in blocks:
        if not math.isfinite(b.re):
            raise ValueError(f"{_where(src, b, 0, 'Re')}: Re = {b.re} is not finite "
                             "(rule: every value is a finite number)")
        if not b.re > 0.0:
            raise ValueError(f"{_where(src, b, 0, 'Re')}: Re = {_fmt(b.re)} is not positive (rule: Re > 0)")
        if prev is not None and not b.re > prev.re:
            raise ValueError(f"{_where(src, b, 0, 'Re')}: Re = {_fmt(b.re)} follows the block "
                             f"Re = {_fmt(prev.re)} (rule: one contiguous block per Re, blocks in "
                             "strictly increasing Re)")
        prev = b
    for b in blocks:
        a = b.alpha_deg
        for k in range(a.size):
            if not math.isfinite(a[k]):
                raise ValueError(f"{_where(src, b, k, 'alpha_deg')}: value {a[k]} is not finite "
                                 "(rule: every value is a finite number)")
        for col, v in b.values.items():
            for k in range(v.size):
                if not math.isfinite(v[k]):
                    raise ValueError(f"{_where(src, b, k, col)}: value {v[k]} is not finite "
                                     "(rule: every value is a finite number)")
        if a.size < 2:
            raise ValueError(f"{_where(src, b, 0, 'alpha_deg')}: the block has {a.size} row(s) "
                             "(rule: alpha_deg runs from -180 to 180 in each block)")
        for k in range(1, a.size):
            if not a[k] > a[k - 1]:
                raise ValueError(f"{_where(src, b, k, 'alpha_deg')}: alpha_deg = {_fmt(a[k])} after "
                                 f"{_fmt(a[k - 1])} (rule: alpha_deg strictly increasing within a Re block)")
        if a[0] != -180.0:
            raise ValueError(f"{_where(src, b, 0, 'alpha_deg')}: the block starts at alpha_deg = "
                             f"{_fmt(a[0])} (rule: each block covers [-180, 180], first row at -180)")
        if a[-1] != 180.0:
            raise ValueError(f"{_where(src, b, a.size - 1, 'alpha_deg')}: the block ends at alpha_deg = "
                             f"{_fmt(a[-1])} (rule: each block covers [-180, 180], last row at 180)")
        for col, v in b.values.items():
            if v[0] != v[-1]:
                raise ValueError(f"{_where(src, b, a.size - 1, col)}: {col} = {_fmt(v[-1])} at +180 deg "
                                 f"but {_fmt(v[0])} at -180 deg (rule: continuity, the value at -180 "
                                 "equals the value at +180)")
        cd = b.values["cd"]
        for k in range(cd.size):
            if cd[k] < 0.0:
                raise ValueError(f"{_where(src, b, k, 'cd')}: cd = {_fmt(cd[k])} is negative (rule: cd >= 0)")


class AirfoilTable:
    """A 360-degree section table c_l, c_d, c_m (alpha, Re).

    Attributes (read-only NumPy arrays):
        name:       airfoil name (str)
        meta:       further header metadata, {key: value} (str -> str)
        re:         (n_re,) chord Reynolds numbers, strictly increasing
        alpha_deg:  (n_alpha,) breakpoints [deg], -180 .. 180
        alpha:      (n_alpha,) the same in rad
        cl, cd, cm: (n_re, n_alpha) coefficients, row r at re[r]
        step_deg:   step of the uniform grid of :meth:`grid` [deg]

    Construct with :meth:`from_file`, :meth:`naca0015`, :meth:`from_blocks`
    or directly (common breakpoints for all Re; ``cm=None`` means zeros).
    """

    def __init__(self, name, re, alpha_deg, cl, cd, cm=None, *, meta=None, step_deg=1.0):
        re = np.atleast_1d(np.asarray(re, dtype=np.float64))
        alpha_deg = np.asarray(alpha_deg, dtype=np.float64)
        if re.ndim != 1 or alpha_deg.ndim != 1:
            raise ValueError("re and alpha_deg must be 1-D (rule: re (n_re,), alpha_deg (n_alpha,))")
        shape = (re.size, alpha_deg.size)
        arrs = {}
        for col, v in (("cl", cl), ("cd", cd), ("cm", cm)):
            a = np.zeros(shape) if (v is None and col == "cm") else np.asarray(v, dtype=np.float64)
            if a.ndim == 1 and shape[0] == 1:
                a = a[None, :]
            if a.shape != shape:
                raise ValueError(f"column '{col}' has shape {a.shape}, expected {shape} "
                                 "(rule: (n_re, n_alpha), one row per Re)")
            arrs[col] = a
        blocks = [_Block(re[r], alpha_deg, arrs["cl"][r], arrs["cd"][r], arrs["cm"][r])
                  for r in range(re.size)]
        self._init_from_blocks(name, blocks, meta, step_deg, "<AirfoilTable>")

    # ------------------------------------------------------------ construction
    def _init_from_blocks(self, name, blocks, meta, step_deg, src):
        meta = _tf.check_name_and_meta(name, meta, src, "airfoil name", _RESERVED_KEYS)
        step_deg = float(step_deg)
        n_steps = 360.0 / step_deg if step_deg > 0 else float("nan")
        if not (math.isfinite(n_steps) and abs(n_steps - round(n_steps)) < 1e-9 and round(n_steps) >= 1):
            raise ValueError(f"{src}: step_deg = {step_deg} (rule: a positive step that divides 360 deg)")
        _validate_blocks(blocks, src)

        # Merge onto the union of breakpoints when the blocks differ (exact for
        # piecewise-linear data: the added points lie on the segments).
        grids = [b.alpha_deg for b in blocks]
        if all(g.shape == grids[0].shape and np.array_equal(g, grids[0]) for g in grids):
            alpha_deg = grids[0]
            vals = {c: np.vstack([b.values[c] for b in blocks]) for c in ("cl", "cd", "cm")}
        else:
            alpha_deg = np.unique(np.concatenate(grids))
            vals = {c: np.vstack([np.interp(alpha_deg, b.alpha_deg, b.values[c]) for b in blocks])
                    for c in ("cl", "cd", "cm")}

        self.name = name.strip()
        self.meta = meta
        self.re = _readonly([b.re for b in blocks])
        self.alpha_deg = _readonly(alpha_deg)
        self.alpha = _readonly(np.deg2rad(alpha_deg))
        self.cl = _readonly(vals["cl"])
        self.cd = _readonly(vals["cd"])
        self.cm = _readonly(vals["cm"])
        self.step_deg = step_deg
        self._n_steps = int(round(n_steps))
        self._grid = None

    @classmethod
    def from_blocks(cls, name, blocks, *, meta=None, step_deg=1.0, src="<blocks>"):
        """Build from per-Re blocks ``(re, alpha_deg, cl, cd, cm)`` or
        ``(re, alpha_deg, cl, cd, cm, lines)`` (``cm`` may be None = zeros;
        ``lines``: the source line of each row, for error messages)."""
        bl = []
        for item in blocks:
            if len(item) == 5:
                bl.append(_Block(*item))
            elif len(item) == 6:
                bl.append(_Block(*item[:5], lines=item[5]))
            else:
                raise ValueError(f"{src}: a block is (re, alpha_deg, cl, cd, cm[, lines]), got {len(item)} items")
        self = cls.__new__(cls)
        self._init_from_blocks(name, bl, meta, step_deg, src)
        return self

    @classmethod
    def from_text(cls, text: str, src: str = "<text>", *, step_deg=1.0):
        """Parse a "helisim-airfoil 1" text (see the module docstring)."""
        lines = text.splitlines()
        meta, _, header_line = _tf.parse_header(lines, src, FORMAT_NAME, FORMAT_VERSION, COLUMNS,
                                                _RESERVED_KEYS)
        name = _tf.pop_name(meta, src, "airfoil name")
        rows = _tf.parse_rows(lines, header_line, src, COLUMNS,
                              "at least one Re block from -180 to 180 deg")

        blocks = []
        start = 0
        for k in range(1, len(rows) + 1):
            if k == len(rows) or rows[k][1][0] != rows[start][1][0]:
                chunk = rows[start:k]
                arr = np.array([r[1] for r in chunk])
                blocks.append(_Block(arr[0, 0], arr[:, 1], arr[:, 2], arr[:, 3], arr[:, 4],
                                     lines=[r[0] for r in chunk]))
                start = k
        self = cls.__new__(cls)
        self._init_from_blocks(name, blocks, meta, step_deg, src)
        return self

    @classmethod
    def from_file(cls, path, *, step_deg=1.0):
        """Read a "helisim-airfoil 1" file; ValueError names file, line, column and rule."""
        text, src = _tf.read_text(path)
        return cls.from_text(text, src, step_deg=step_deg)

    @classmethod
    def naca0015(cls):
        """The shipped NACA 0015 table (Sheldahl & Klimas 1981; helisim/data/naca0015.csv)."""
        return cls.from_text(*_tf.read_data(__package__, __file__, "naca0015.csv"))

    # ------------------------------------------------------------------ output
    def to_text(self) -> str:
        """The table as "helisim-airfoil 1" text (deterministic: same table, same bytes)."""
        out = _tf.format_header(FORMAT_NAME, FORMAT_VERSION, self.name, self.meta, _DESCRIPTION, COLUMNS)
        for r in range(self.re.size):
            re_s = _fmt(self.re[r])
            for k in range(self.alpha_deg.size):
                out.append(",".join((re_s, _fmt(self.alpha_deg[k]), _fmt(self.cl[r, k]),
                                     _fmt(self.cd[r, k]), _fmt(self.cm[r, k]))))
        return "\n".join(out) + "\n"

    def to_file(self, path) -> None:
        """Write the table as a "helisim-airfoil 1" file (UTF-8, '\\n' line ends)."""
        _tf.write_text(path, self.to_text())

    # ---------------------------------------------------------- uniform grid
    @property
    def grid_exact(self) -> bool:
        """True when every breakpoint is a multiple of step_deg, so that the
        uniform grid of :meth:`grid` reproduces the table exactly."""
        q = (self.alpha_deg + 180.0) / self.step_deg
        return bool(np.all(np.abs(q - np.round(q)) * self.step_deg <= _GRID_TOL_DEG))

    def grid(self) -> AirfoilGrid:
        """The uniform-grid arrays for the C core (see :class:`AirfoilGrid`).

        Linear resampling of each Re block onto -180, -180 + step, ..., 180
        deg; exact when :attr:`grid_exact` (always for the shipped table).
        """
        if self._grid is None:
            n = self._n_steps + 1
            grid_deg = np.arange(n) * self.step_deg - 180.0
            grid_deg[-1] = 180.0
            vals = {c: np.vstack([np.interp(grid_deg, self.alpha_deg, getattr(self, c)[r])
                                  for r in range(self.re.size)]) for c in ("cl", "cd", "cm")}
            self._grid = AirfoilGrid(n_alpha=n, alpha0=-_PI, dalpha=_TWO_PI / self._n_steps,
                                     n_re=int(self.re.size), re=self.re, cl=_readonly(vals["cl"]),
                                     cd=_readonly(vals["cd"]), cm=_readonly(vals["cm"]))
        return self._grid

    # ------------------------------------------------------------- evaluation
    def evaluate(self, alpha, re):
        """(cl, cd, cm) at angle of attack ``alpha`` [rad] and Reynolds number ``re``.

        NumPy version of ``hs_airfoil_eval`` (csrc/airfoil.c), same arithmetic:
        alpha wrapped into [-pi, pi), linear on the uniform grid; linear in
        log(Re); Re clamped to [re[0], re[-1]] (no extrapolation; Re <= 0 gives
        the first block); NaN/inf alpha or NaN Re give NaN.  ``alpha`` and
        ``re`` broadcast; 0-d inputs give NumPy scalars.
        """
        g = self.grid()
        a_in, r_in = np.broadcast_arrays(np.asarray(alpha, dtype=np.float64),
                                         np.asarray(re, dtype=np.float64))
        bad = ~np.isfinite(a_in) | np.isnan(r_in)
        a = np.fmod(np.where(bad, 0.0, a_in), _TWO_PI)
        a = np.where(a >= _PI, a - _TWO_PI, np.where(a < -_PI, a + _TWO_PI, a))
        tmax = float(g.n_alpha - 1)
        t = (a - g.alpha0) / g.dalpha
        t = np.where(t > 0.0, t, 0.0)
        t = np.where(t > tmax, tmax, t)
        i = np.minimum(t.astype(np.intp), g.n_alpha - 2)
        f = t - i

        r = np.where(bad, g.re[0], r_in)
        if g.n_re > 1:
            lo = r <= g.re[0]
            hi = r >= g.re[-1]
            j = np.clip(np.searchsorted(g.re, r, side="left") - 1, 0, g.n_re - 2)
            rr = np.where(lo | hi, g.re[j], r)  # keep log() finite where it is not used
            l0, l1 = np.log(g.re[j]), np.log(g.re[j + 1])
            w = (np.log(rr) - l0) / (l1 - l0)
            w = np.where(lo, 0.0, np.where(hi, 1.0, w))
            j1 = j + 1
        else:
            j = np.zeros(r.shape, dtype=np.intp)
            j1 = j
            w = np.zeros(r.shape)

        out = []
        for tab in (g.cl, g.cd, g.cm):
            v0 = (1.0 - f) * tab[j, i] + f * tab[j, i + 1]
            v1 = (1.0 - f) * tab[j1, i] + f * tab[j1, i + 1]
            v = (1.0 - w) * v0 + w * v1
            v = np.where(bad, np.nan, v)
            out.append(v[()] if v.ndim == 0 else v)
        return tuple(out)

    def __repr__(self) -> str:
        return (f"AirfoilTable({self.name!r}, n_re={self.re.size}, n_alpha={self.alpha_deg.size}, "
                f"Re {_fmt(self.re[0])}..{_fmt(self.re[-1])})")
