"""Fuselage aerodynamic coefficient tables (paper Section 5, Eqs. 81-83).

The paper's fuselage model gives the body-axis forces and moments of the
fuselage from six coefficients ``cx, cy, cz`` (forces) and ``mx, my, mz``
(roll, pitch, yaw moments), tabulated against the fuselage angle of attack
alpha_f and sideslip angle beta_f, interpolated bilinearly.  This module reads,
validates, writes and evaluates such tables.  It is pure Python + NumPy and
uses nothing else from helisim but the pure-Python file helpers of
helisim/_tablefile.py, so it can be used (and loaded straight from its file)
without the compiled core.  The C core's version is
csrc/fuselage.c; :meth:`FuselageTable.evaluate` and :meth:`FuselageTable.loads`
do the same arithmetic.

Angles, axes, reference quantities
----------------------------------
Body axes: x forward, y right, z down (paper F_b).  ``V = (u, v, w)`` is the
velocity of the fuselage aerodynamic centre relative to the air, in body axes
(paper Eq. 81: the CG velocity relative to the air plus omega x r_fus)::

    alpha_f = atan2(w, u)                      in [-pi, pi]
    beta_f  = asin(v / |V|) = atan2(v, sqrt(u^2 + w^2))   in [-pi/2, pi/2]

(the HEROES / Padfield definition; the atan2 form is the same angle and is
computed without a division).  Every direction of V has exactly one
(alpha_f, beta_f) in these ranges, except the two poles beta_f = +-pi/2 (pure
sideways flow), where alpha_f is undefined: a table must therefore give the
same coefficients for every alpha at beta = +-90 deg (rule below).  The
direction of V is ``(cos b cos a, sin b, cos b sin a)``; evaluation accepts
any finite (alpha, beta) and maps it onto the table ranges through that
formula (a beta outside [-90, 90] deg is replaced by 180 deg - beta together
with alpha + 180 deg, the same direction).

Loads (paper Eqs. 82-83), about the aerodynamic centre, body axes::

    q = 1/2 rho |V|^2
    F = q S_ref (cx, cy, cz)
    M = q S_ref L_ref (mx, my, mz)

with ONE reference area S_ref and ONE reference length L_ref for all six
coefficients (the paper's q_Fus = 1/2 rho S_ref |V|^2).  The moment about the
CG adds r_fus x F (r_fus: aerodynamic centre with respect to the CG).  At zero
airspeed the loads are zero.

File format "helisim-fuselage 1"
--------------------------------
A UTF-8 text file:

1. Line 1 is exactly ``# helisim-fuselage 1`` (format name and version).
2. Further lines starting with ``#`` before the column header are header
   comments.  Those of the form ``# key: value`` (key: lower-case letter, then
   lower-case letters, digits, ``_`` or ``-``) are metadata; a key that repeats
   continues its value on a new line.  ``name`` is required.  The optional
   keys ``suggested_s_ref_m2`` and ``suggested_l_ref_m`` are numbers > 0: the
   reference area [m^2] and length [m] the table suggests for its vehicle
   (attributes ``suggested_s_ref``, ``suggested_l_ref``).  The keys
   ``columns``, ``angles``, ``reference``, ``layout`` and ``interpolation``
   describe the format itself: they are written by :meth:`FuselageTable.to_file`
   and ignored on reading.  Other keys (``source``, ...) are kept in
   :attr:`FuselageTable.meta`.  Other ``#`` lines and blank lines are ignored.
3. The first other line is the column header, exactly
   ``alpha_deg,beta_deg,cx,cy,cz,mx,my,mz``.
4. Then one comma-separated row per grid point: ``alpha_deg`` = alpha_f [deg],
   ``beta_deg`` = beta_f [deg], then the six coefficients [-].

Rules (every one is checked; a breach raises ValueError naming the file, the
line, the column and the rule):

- every value is a finite number, 8 values per row;
- the rows form a full rectangular grid, ordered beta-major: a block of rows
  per beta_deg value (beta constant within a block), blocks in strictly
  increasing beta_deg from -90 to 90 with a uniform step, at least 2 blocks;
- within a block alpha_deg is strictly increasing from -180 to 180 with a
  uniform step, at least 2 rows; every block has the same alpha_deg values;
  "uniform" means within 1e-9 deg of first + k * (last - first) / (n - 1);
- continuity across the wrap: in every block each coefficient at alpha -180
  equals its value at +180;
- continuity at the poles: in the blocks beta = -90 and beta = +90 each
  coefficient has the same value at every alpha (the direction of the flow
  there does not depend on alpha).

Interpolation (same arithmetic as csrc/fuselage.c)
--------------------------------------------------
Bilinear on the uniform grid (:meth:`FuselageTable.grid`): (alpha, beta) mapped
onto [-pi, pi) x [-pi/2, pi/2] as above, then linear in alpha and in beta;
NaN or infinite angles give NaN.
"""
from __future__ import annotations

import importlib
import importlib.util
import math
from pathlib import Path
from typing import NamedTuple

import numpy as np

# The table-file helpers shared with airfoil.py (pure Python, no compiled core);
# loaded from their file too when this module is loaded straight from its file.
if __package__:
    _tf = importlib.import_module(f"{__package__}._tablefile")
else:
    _spec = importlib.util.spec_from_file_location("_helisim_tablefile",
                                                   Path(__file__).with_name("_tablefile.py"))
    assert _spec is not None and _spec.loader is not None
    _tf = importlib.util.module_from_spec(_spec)
    _spec.loader.exec_module(_tf)

__all__ = ["FuselageTable", "FuselageGrid", "FORMAT_NAME", "FORMAT_VERSION", "COLUMNS",
           "COEFFS", "flow_angles"]

FORMAT_NAME = "helisim-fuselage"
FORMAT_VERSION = 1
COEFFS = ("cx", "cy", "cz", "mx", "my", "mz")
COLUMNS = ("alpha_deg", "beta_deg") + COEFFS
_RESERVED_KEYS = ("columns", "angles", "reference", "layout", "interpolation")
_NUMERIC_KEYS = ("suggested_s_ref_m2", "suggested_l_ref_m")

# The same doubles as the C literals in csrc/fuselage.c.
_PI = math.pi
_TWO_PI = 2.0 * math.pi
_HALF_PI = 0.5 * math.pi

# Uniform-grid tolerance [deg]: text values are decimal degrees; 1e-9 deg is far
# below any real step and far above the rounding of first + k * step.
_GRID_TOL_DEG = 1e-9

_DESCRIPTION = (
    ("columns", "alpha_deg = fuselage angle of attack alpha_f [deg]; beta_deg = sideslip beta_f [deg];"),
    ("columns", "cx, cy, cz = body-axis force coefficients [-]; mx, my, mz = body-axis roll,"),
    ("columns", "pitch, yaw moment coefficients about the aerodynamic centre [-]"),
    ("angles", "body axes x fwd, y right, z down; (u, v, w) = velocity of the aerodynamic centre"),
    ("angles", "relative to the air; alpha_f = atan2(w, u) in [-180, 180];"),
    ("angles", "beta_f = asin(v / |V|) in [-90, 90]"),
    ("reference", "F = q S_ref (cx, cy, cz), M = q S_ref L_ref (mx, my, mz), q = rho |V|^2 / 2;"),
    ("reference", "one S_ref and one L_ref for all six coefficients"),
    ("layout", "beta-major grid: one block per beta_deg, blocks increasing from -90 to 90,"),
    ("layout", "uniform step; in each block alpha_deg increasing from -180 to 180, uniform step,"),
    ("layout", "the same in every block; values at alpha -180 equal those at +180; at beta +-90"),
    ("layout", "each coefficient is the same for every alpha"),
    ("interpolation", "bilinear in (alpha, beta); angles mapped onto the table ranges first"),
)


class FuselageGrid(NamedTuple):
    """The arrays the C core consumes (``hs_fuselage_table_t``).

    ``alpha_i = alpha0 + i * dalpha`` [rad], i = 0..n_alpha-1, from -pi to +pi
    inclusive; ``beta_j = beta0 + j * dbeta`` [rad], j = 0..n_beta-1, from
    -pi/2 to +pi/2 inclusive.  ``c[k, j, i]`` is coefficient ``COEFFS[k]`` at
    (alpha_i, beta_j); each ``c[k]`` is C-contiguous (n_beta, n_alpha), i.e.
    element (j, i) at index ``j * n_alpha + i``.  Arrays are float64, read-only.
    """

    n_alpha: int
    n_beta: int
    alpha0: float
    dalpha: float
    beta0: float
    dbeta: float
    c: np.ndarray

    @property
    def alpha(self) -> np.ndarray:
        """Grid angles of attack [rad] (as the C code computes them)."""
        return self.alpha0 + np.arange(self.n_alpha) * self.dalpha

    @property
    def beta(self) -> np.ndarray:
        """Grid sideslip angles [rad] (as the C code computes them)."""
        return self.beta0 + np.arange(self.n_beta) * self.dbeta


_fmt = _tf.fmt_number
_readonly = _tf.readonly


def _wrap_pi(a):
    """Angles wrapped into [-pi, pi) (fmod and the one correction are exact)."""
    a = np.fmod(a, _TWO_PI)
    return np.where(a >= _PI, a - _TWO_PI, np.where(a < -_PI, a + _TWO_PI, a))


def flow_angles(v):
    """(alpha_f, beta_f) [rad] of velocities ``v`` (..., 3) in body axes.

    alpha_f = atan2(w, u), beta_f = atan2(v, sqrt(u^2 + w^2)) (= asin(v/|V|));
    both 0 for a zero vector.  Same arithmetic as csrc/fuselage.c.
    """
    v = np.asarray(v, dtype=np.float64)
    uw2 = v[..., 0] * v[..., 0] + v[..., 2] * v[..., 2]
    alpha = np.arctan2(v[..., 2], v[..., 0])
    beta = np.arctan2(v[..., 1], np.sqrt(uw2))
    return alpha, beta


class _Where:
    """Builds the location text of an error (file, line or grid point, column)."""

    def __init__(self, src, alpha_deg, beta_deg, lines=None):
        self.src = src
        self.alpha_deg = alpha_deg
        self.beta_deg = beta_deg
        self.lines = lines  # (n_beta, n_alpha) file line numbers, or None

    def __call__(self, j, i, col):
        if self.lines is not None:
            return f"{self.src}, line {int(self.lines[j, i])}, column '{col}'"
        return (f"{self.src}, grid point (alpha_deg = {_fmt(self.alpha_deg[i])}, "
                f"beta_deg = {_fmt(self.beta_deg[j])}), column '{col}'")


def _check_axis(vals, first, last, name, where_k):
    """Axis rules: finite, >= 2 values, strictly increasing, first..last, uniform."""
    n = vals.size
    for k in range(n):
        if not math.isfinite(vals[k]):
            raise ValueError(f"{where_k(k)}: value {vals[k]} is not finite "
                             "(rule: every value is a finite number)")
    if n < 2:
        raise ValueError(f"{where_k(0)}: {n} distinct {name} value(s) (rule: {name} runs from "
                         f"{_fmt(first)} to {_fmt(last)}, at least 2 values)")
    for k in range(1, n):
        if not vals[k] > vals[k - 1]:
            raise ValueError(f"{where_k(k)}: {name} = {_fmt(vals[k])} after {_fmt(vals[k - 1])} "
                             f"(rule: {name} strictly increasing)")
    if vals[0] != first:
        raise ValueError(f"{where_k(0)}: {name} starts at {_fmt(vals[0])} (rule: {name} runs from "
                         f"{_fmt(first)} to {_fmt(last)})")
    if vals[-1] != last:
        raise ValueError(f"{where_k(n - 1)}: {name} ends at {_fmt(vals[-1])} (rule: {name} runs "
                         f"from {_fmt(first)} to {_fmt(last)})")
    step = (last - first) / (n - 1)
    for k in range(n):
        if abs(vals[k] - (first + k * step)) > _GRID_TOL_DEG:
            raise ValueError(f"{where_k(k)}: {name} = {_fmt(vals[k])}, expected {_fmt(first + k * step)} "
                             f"(rule: uniform {name} step, here {_fmt(step)} deg)")


def _validate(alpha_deg, beta_deg, coeffs, where: _Where) -> None:
    """Apply the format rules (module docstring) to axes and (6, n_beta, n_alpha) values."""
    _check_axis(beta_deg, -90.0, 90.0, "beta_deg", lambda k: where(min(k, beta_deg.size - 1), 0, "beta_deg"))
    _check_axis(alpha_deg, -180.0, 180.0, "alpha_deg", lambda k: where(0, min(k, alpha_deg.size - 1), "alpha_deg"))
    nb, na = beta_deg.size, alpha_deg.size
    for m, col in enumerate(COEFFS):
        c = coeffs[m]
        bad = np.argwhere(~np.isfinite(c))
        if bad.size:
            j, i = bad[0]
            raise ValueError(f"{where(j, i, col)}: value {c[j, i]} is not finite "
                             "(rule: every value is a finite number)")
    for m, col in enumerate(COEFFS):
        c = coeffs[m]
        for j in range(nb):
            if c[j, 0] != c[j, na - 1]:
                raise ValueError(f"{where(j, na - 1, col)}: {col} = {_fmt(c[j, na - 1])} at alpha_deg = 180 "
                                 f"but {_fmt(c[j, 0])} at -180 (beta_deg = {_fmt(beta_deg[j])}) (rule: "
                                 "continuity across the wrap, the value at alpha -180 equals the value at +180)")
        for j in (0, nb - 1):
            for i in range(1, na):
                if c[j, i] != c[j, 0]:
                    raise ValueError(f"{where(j, i, col)}: {col} = {_fmt(c[j, i])} at beta_deg = "
                                     f"{_fmt(beta_deg[j])} but {_fmt(c[j, 0])} at alpha_deg = -180 (rule: "
                                     "continuity at the poles, at beta +-90 each coefficient is the same "
                                     "for every alpha)")


def _check_positive(key, value, src):
    if value is None:
        return None
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{src}: {key} = {value!r} is not a number (rule: {key} is a number > 0)") from None
    if not (math.isfinite(v) and v > 0.0):
        raise ValueError(f"{src}: {key} = {value!r} (rule: {key} is a finite number > 0)")
    return v


class FuselageTable:
    """Six fuselage coefficient tables c(alpha_f, beta_f) on a uniform grid.

    Attributes (read-only NumPy arrays):
        name:       table name (str)
        meta:       further header metadata, {key: value} (str -> str)
        alpha_deg:  (n_alpha,) angles of attack [deg], -180 .. 180, uniform
        beta_deg:   (n_beta,) sideslip angles [deg], -90 .. 90, uniform
        alpha, beta: the same in rad
        coeffs:     (6, n_beta, n_alpha), coefficient COEFFS[k] at (alpha_i, beta_j)
        cx, cy, cz, mx, my, mz: (n_beta, n_alpha) views of coeffs
        suggested_s_ref, suggested_l_ref: suggested S_ref [m^2], L_ref [m] or None

    Construct with :meth:`from_file`, :meth:`bo105`, :meth:`from_text` or
    directly: ``coeffs`` is a (6, n_beta, n_alpha) array in COEFFS order or a
    mapping {name: (n_beta, n_alpha)} with all six names.
    """

    def __init__(self, name, alpha_deg, beta_deg, coeffs, *, meta=None, suggested_s_ref=None,
                 suggested_l_ref=None, src="<FuselageTable>", _lines=None):
        alpha_deg = np.asarray(alpha_deg, dtype=np.float64)
        beta_deg = np.asarray(beta_deg, dtype=np.float64)
        if alpha_deg.ndim != 1 or beta_deg.ndim != 1:
            raise ValueError(f"{src}: alpha_deg and beta_deg must be 1-D "
                             "(rule: alpha_deg (n_alpha,), beta_deg (n_beta,))")
        shape = (beta_deg.size, alpha_deg.size)
        if isinstance(coeffs, dict):
            missing = [c for c in COEFFS if c not in coeffs]
            extra = [c for c in coeffs if c not in COEFFS]
            if missing or extra:
                raise ValueError(f"{src}: coefficient names {sorted(coeffs)} (rule: exactly {COEFFS})")
            arrs = [np.asarray(coeffs[c], dtype=np.float64) for c in COEFFS]
            for c, a in zip(COEFFS, arrs):
                if a.shape != shape:
                    raise ValueError(f"{src}: '{c}' has shape {a.shape}, expected {shape} "
                                     "(rule: (n_beta, n_alpha), one row per beta)")
            arr = np.stack(arrs)
        else:
            arr = np.asarray(coeffs, dtype=np.float64)
            if arr.shape != (6,) + shape:
                raise ValueError(f"{src}: coeffs has shape {arr.shape}, expected {(6,) + shape} "
                                 "(rule: (6, n_beta, n_alpha) in the order cx, cy, cz, mx, my, mz)")
        meta = _tf.check_name_and_meta(name, meta, src, "table name", _RESERVED_KEYS, _NUMERIC_KEYS)
        self.suggested_s_ref = _check_positive("suggested_s_ref_m2", suggested_s_ref, src)
        self.suggested_l_ref = _check_positive("suggested_l_ref_m", suggested_l_ref, src)
        self.name = name.strip()
        self.meta = meta
        self.alpha_deg = _readonly(alpha_deg)
        self.beta_deg = _readonly(beta_deg)
        self.coeffs = _readonly(arr)
        self._src = src
        self._lines = _lines
        self.validate()
        self.alpha = _readonly(np.deg2rad(self.alpha_deg))
        self.beta = _readonly(np.deg2rad(self.beta_deg))
        for k, c in enumerate(COEFFS):
            setattr(self, c, self.coeffs[k])
        self._grid = None

    # ------------------------------------------------------------ validation
    def validate(self) -> None:
        """Check the format rules (module docstring); ValueError names file, line/point, column, rule."""
        where = _Where(self._src, self.alpha_deg, self.beta_deg, self._lines)
        _validate(self.alpha_deg, self.beta_deg, self.coeffs, where)

    # ------------------------------------------------------------ construction
    @classmethod
    def from_text(cls, text: str, src: str = "<text>"):
        """Parse a "helisim-fuselage 1" text (see the module docstring)."""
        lines = text.splitlines()
        meta, meta_lines, header_line = _tf.parse_header(lines, src, FORMAT_NAME, FORMAT_VERSION,
                                                         COLUMNS, _RESERVED_KEYS)
        name = _tf.pop_name(meta, src, "table name")
        numeric = {}
        for key in _NUMERIC_KEYS:
            if key in meta:
                val = meta.pop(key)
                loc = f"{src}, line {meta_lines[key]}"
                if "\n" in val:
                    raise ValueError(f"{loc}: the '{key}' header line repeats (rule: one '# {key}: ...' line)")
                numeric[key] = _check_positive(key, val.strip(), loc)

        rows = _tf.parse_rows(lines, header_line, src, COLUMNS,
                              "a full (alpha, beta) grid follows the header")

        # Blocks of constant beta (beta-major layout).
        blocks: list[list[tuple[int, list[float]]]] = []
        for row in rows:
            if blocks and row[1][1] == blocks[-1][0][1][1]:
                blocks[-1].append(row)
            else:
                blocks.append([row])
        seen: dict[float, int] = {}
        for b in blocks:
            beta, ln = b[0][1][1], b[0][0]
            if beta in seen:
                raise ValueError(f"{src}, line {ln}, column 'beta_deg': beta_deg = {_fmt(beta)} again after "
                                 f"line {seen[beta]} (rule: beta-major grid, one contiguous block per beta_deg)")
            seen[beta] = ln
        first = blocks[0]
        alpha_deg = np.array([r[1][0] for r in first])
        # The alpha axis (the first block) first: its errors explain later block mismatches.
        _check_axis(alpha_deg, -180.0, 180.0, "alpha_deg",
                    lambda k: f"{src}, line {first[min(k, len(first) - 1)][0]}, column 'alpha_deg'")
        for b in blocks[1:]:
            if len(b) != len(first):
                ln = b[min(len(b), len(first)) - 1][0] if len(b) < len(first) else b[len(first)][0]
                raise ValueError(f"{src}, line {ln}, column 'alpha_deg': the block beta_deg = "
                                 f"{_fmt(b[0][1][1])} has {len(b)} rows, the first block has {len(first)} "
                                 "(rule: full rectangular grid, every block has the same alpha_deg values)")
            for k, r in enumerate(b):
                if r[1][0] != alpha_deg[k]:
                    raise ValueError(f"{src}, line {r[0]}, column 'alpha_deg': alpha_deg = {_fmt(r[1][0])}, "
                                     f"the first block has {_fmt(alpha_deg[k])} in this row (rule: full "
                                     "rectangular grid, every block has the same alpha_deg values)")
        beta_deg = np.array([b[0][1][1] for b in blocks])
        arr = np.array([[r[1][2:] for r in b] for b in blocks])  # (n_beta, n_alpha, 6)
        line_no = np.array([[r[0] for r in b] for b in blocks])
        return cls(name, alpha_deg, beta_deg, np.moveaxis(arr, 2, 0), meta=meta,
                   suggested_s_ref=numeric.get("suggested_s_ref_m2"),
                   suggested_l_ref=numeric.get("suggested_l_ref_m"), src=src, _lines=line_no)

    @classmethod
    def from_file(cls, path):
        """Read a "helisim-fuselage 1" file; ValueError names file, line, column and rule."""
        return cls.from_text(*_tf.read_text(path))

    @classmethod
    def bo105(cls):
        """The shipped Bo-105 table (Padfield + HEROES; helisim/data/fuselage_bo105.csv)."""
        return cls.from_text(*_tf.read_data(__package__, __file__, "fuselage_bo105.csv"))

    # ------------------------------------------------------------------ output
    def to_text(self) -> str:
        """The table as "helisim-fuselage 1" text (deterministic: same table, same bytes)."""
        numeric = [(k, v) for k, v in zip(_NUMERIC_KEYS, (self.suggested_s_ref, self.suggested_l_ref))
                   if v is not None]
        out = _tf.format_header(FORMAT_NAME, FORMAT_VERSION, self.name, self.meta, _DESCRIPTION, COLUMNS,
                                numeric)
        for j in range(self.beta_deg.size):
            b = _fmt(self.beta_deg[j])
            for i in range(self.alpha_deg.size):
                out.append(",".join([_fmt(self.alpha_deg[i]), b]
                                    + [_fmt(self.coeffs[k, j, i]) for k in range(6)]))
        return "\n".join(out) + "\n"

    def to_file(self, path) -> None:
        """Write the table as a "helisim-fuselage 1" file (UTF-8, '\\n' line ends)."""
        _tf.write_text(path, self.to_text())

    # ---------------------------------------------------------- uniform grid
    def grid(self) -> FuselageGrid:
        """The arrays for the C core (see :class:`FuselageGrid`); exact (the file grid is uniform)."""
        if self._grid is None:
            na, nb = self.alpha_deg.size, self.beta_deg.size
            self._grid = FuselageGrid(n_alpha=na, n_beta=nb, alpha0=-_PI, dalpha=_TWO_PI / (na - 1),
                                      beta0=-_HALF_PI, dbeta=_PI / (nb - 1), c=self.coeffs)
        return self._grid

    # ------------------------------------------------------------- evaluation
    def evaluate(self, alpha, beta):
        """(cx, cy, cz, mx, my, mz) at ``alpha`` = alpha_f, ``beta`` = beta_f [rad].

        NumPy version of ``hs_fuselage_coeffs`` (csrc/fuselage.c), same
        arithmetic: beta wrapped into [-pi, pi); a beta beyond +-pi/2 becomes
        +-pi - beta with alpha + pi (the same flow direction); alpha wrapped
        into [-pi, pi); bilinear on the uniform grid.  NaN or infinite angles
        give NaN.  Inputs broadcast; 0-d inputs give NumPy scalars.
        """
        g = self.grid()
        a_in, b_in = np.broadcast_arrays(np.asarray(alpha, dtype=np.float64),
                                         np.asarray(beta, dtype=np.float64))
        bad = ~(np.isfinite(a_in) & np.isfinite(b_in))
        a = np.where(bad, 0.0, a_in)
        b = _wrap_pi(np.where(bad, 0.0, b_in))
        hi = b > _HALF_PI
        lo = b < -_HALF_PI
        b = np.where(hi, _PI - b, np.where(lo, -_PI - b, b))
        a = np.where(hi | lo, a + _PI, a)
        a = _wrap_pi(a)

        def index(x, x0, dx, n):
            t = (x - x0) / dx
            t = np.where(t > 0.0, t, 0.0)
            t = np.where(t > float(n - 1), float(n - 1), t)
            i = np.minimum(t.astype(np.intp), n - 2)
            return i, t - i

        i, f = index(a, g.alpha0, g.dalpha, g.n_alpha)
        j, h = index(b, g.beta0, g.dbeta, g.n_beta)
        out = []
        for k in range(6):
            c = g.c[k]
            v0 = (1.0 - f) * c[j, i] + f * c[j, i + 1]
            v1 = (1.0 - f) * c[j + 1, i] + f * c[j + 1, i + 1]
            v = (1.0 - h) * v0 + h * v1
            v = np.where(bad, np.nan, v)
            out.append(v[()] if v.ndim == 0 else v)
        return tuple(out)

    def loads(self, rho, s_ref, l_ref, r_fus, v_air_b, omega_b):
        """Fuselage force and moment about the CG, body axes (paper Eqs. 81-83).

        NumPy version of ``hs_fuselage_loads``: ``v_air_b`` CG velocity relative
        to the air [m/s], ``omega_b`` body rates [rad/s], ``r_fus`` aerodynamic
        centre with respect to the CG [m], all (..., 3) in body axes.  The local
        velocity is V = v_air_b + omega_b x r_fus; F = q S_ref (cx, cy, cz),
        M = q S_ref L_ref (mx, my, mz) + r_fus x F, q = rho |V|^2 / 2; zero
        loads at zero local airspeed.  Returns (F, M), each (..., 3).  The C
        code takes the angles with its lane kernels' atan2 (csrc/lane_math.h,
        within 4 ulp of NumPy's), so the two agree to rounding, not bit for bit.
        """
        r = np.asarray(r_fus, dtype=np.float64)
        v = np.asarray(v_air_b, dtype=np.float64)
        w = np.asarray(omega_b, dtype=np.float64)
        r, v, w = np.broadcast_arrays(r, v, w)
        va = np.stack([v[..., 0] + (w[..., 1] * r[..., 2] - w[..., 2] * r[..., 1]),
                       v[..., 1] + (w[..., 2] * r[..., 0] - w[..., 0] * r[..., 2]),
                       v[..., 2] + (w[..., 0] * r[..., 1] - w[..., 1] * r[..., 0])], axis=-1)
        uw2 = va[..., 0] * va[..., 0] + va[..., 2] * va[..., 2]
        v2 = uw2 + va[..., 1] * va[..., 1]
        alpha = np.arctan2(va[..., 2], va[..., 0])
        beta = np.arctan2(va[..., 1], np.sqrt(uw2))
        c = self.evaluate(alpha, beta)
        qs = 0.5 * rho * s_ref * v2
        qsl = qs * l_ref
        zero = v2 == 0.0
        F = np.stack([np.where(zero, 0.0, qs * c[0]), np.where(zero, 0.0, qs * c[1]),
                      np.where(zero, 0.0, qs * c[2])], axis=-1)
        Ma = np.stack([np.where(zero, 0.0, qsl * c[3]), np.where(zero, 0.0, qsl * c[4]),
                       np.where(zero, 0.0, qsl * c[5])], axis=-1)
        M = np.stack([Ma[..., 0] + (r[..., 1] * F[..., 2] - r[..., 2] * F[..., 1]),
                      Ma[..., 1] + (r[..., 2] * F[..., 0] - r[..., 0] * F[..., 2]),
                      Ma[..., 2] + (r[..., 0] * F[..., 1] - r[..., 1] * F[..., 0])], axis=-1)
        return F, M

    def __repr__(self) -> str:
        return (f"FuselageTable({self.name!r}, n_alpha={self.alpha_deg.size}, "
                f"n_beta={self.beta_deg.size})")
