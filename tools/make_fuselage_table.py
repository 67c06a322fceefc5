#!/usr/bin/env python3
"""Generate helisim/data/fuselage_bo105.csv from the shared Bo-105 reference data.

Sources (provenance in shared/reference/SOURCES.md):

- ``bo105_fuselage_padfield_smallangle_poly.csv``: Padfield's Bo-105 fuselage
  forces and moments (Helicopter Flight Dynamics, Bo105 data, Ch. 4 appendix)
  as cubic polynomials in alpha_f or beta_f [rad], DIMENSIONAL (N, N m) at
  V = 30.48 m/s, rho = 1.225 kg/m^3, valid for |angle| < 20 deg; transcribed
  from HEROES (UPM), heroes/heroesData/fuselage/PadBo105Fus.m (GitHub
  Musero45/TFG, commit 10dddfea8777252e00fd551db9567ab7edfe7b5c).
- ``bo105_fuselage_heroes_largeangle.csv``: the HEROES large-angle breakpoint
  tables (CX, CZ, CM against alpha_f; CY, CN against beta_f), linear
  interpolation, non-dimensional with the HEROES normalisation (q Sp for X, Z;
  q Sp lf for M; q Ss for Y; q Ss lf for N; Bo-105 Sp = 7.5 m^2, Ss = 8.3 m^2,
  lf = 8.56 m from heroes/heroesData/rigidHe/rigidBo105.m).

Construction (all of it is written into the data file's header too):

1. Reference quantities.  The paper (Eqs. 82-83) uses ONE reference area and
   ONE reference length.  The table's coefficients use S_ref = Sp = 7.5 m^2
   and L_ref = lf = 8.56 m of the Bo-105: X, Z, M are unchanged, the lateral
   ones (Y, N and the roll moment L) are rescaled by Ss/Sp = 8.3/7.5.
2. Small angles (|angle| <= 15 deg): the Padfield polynomials divided by
   q S_ref (forces) or q S_ref L_ref (moments), q = 1/2 1.225 30.48^2 Pa.
3. Large angles (|angle| >= 25 deg): the HEROES breakpoint tables, linear
   interpolation (their own ranges cover alpha -180..180 deg; the pitch table
   runs -205..200 deg and is periodic: -205 = 155, 200 = -160 deg).
4. Blend band 15 <= |angle| <= 25 deg (centred on the HEROES switch at 20 deg,
   where the two sources do not join: e.g. CX(0) is -0.136 from the
   polynomial but -0.08 in the table): c = (1 - w) P + w T with the C1
   smoothstep w = 3 s^2 - 2 s^3, s = (|angle| - 15) / 10.
5. Lateral symmetry (paper Sec. 2, assumption 1: a longitudinal plane of
   symmetry): the beta functions are made exactly odd, h(b) = (f(b) - f(-b))/2.
   This drops the sources' small even part: Padfield Y_f = -6.9 - 1.7 b^2 N
   (-6.9 N at b = 0, against a slope of -2399 N/rad) and HEROES CY(0) = -0.001213;
   N_f and the CN table are odd already.  The roll moment is zero (Padfield
   L_f = 0, HEROES K(4) = 0).
6. 2-D table as HEROES generalFus.m / generateGeneralFus.m build it: the
   longitudinal coefficients are the alpha functions times cos(beta_f)
   (even in beta), the lateral ones are the beta functions, independent of
   alpha (odd in beta):
       cx = gX(alpha) cos(beta), cz = gZ(alpha) cos(beta), my = gM(alpha) cos(beta),
       cy = hY(beta), mz = hN(beta), mx = 0.
   beta_f = asin(v/|V|) lies in [-90, 90] deg (HEROES getFuselageActions.m),
   so the HEROES lateral tables are used over |beta| <= 90 deg only; at
   beta = +-90 deg cos(beta) = 0 and the lateral functions do not depend on
   alpha, so the table is continuous at the poles, as the format requires.
7. Grid: alpha -180..180 deg in 2.5 deg steps, beta -90..90 deg in 5 deg steps
   (every HEROES breakpoint and the blend-band edges are grid points); values
   rounded to 6 significant digits (far below the accuracy of the data).

T-REX scaling: geometric similarity by the main-rotor radius ratio
k = 0.9 m / 4.91 m (paper Table 1; Bo-105 R = 4.91 m): S_ref = 7.5 k^2 m^2,
L_ref = 8.56 k m, written into the header as the suggested defaults.  The
coefficients themselves are scale-free (same shape, Reynolds-number effects
neglected).

Usage:
    python tools/make_fuselage_table.py            # (re)write the shipped file
    python tools/make_fuselage_table.py --check    # exit 1 if the shipped file is stale

Output is deterministic: the same sources give the same bytes.
"""
from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import numpy as np

TOOLS = Path(__file__).resolve().parent
if str(TOOLS) not in sys.path:  # tools/_gen.py, also when this file is loaded by path
    sys.path.insert(0, str(TOOLS))
import _gen  # noqa: E402

REPO = TOOLS.parent
# The package copy of the shared reference data (tools/sync_reference_data.py keeps it
# identical to ../shared/reference), so the generator runs in any clone.
REFERENCE = REPO / "helisim" / "data" / "reference"
POLY_NAME = "bo105_fuselage_padfield_smallangle_poly.csv"
TABLE_NAME = "bo105_fuselage_heroes_largeangle.csv"
DEFAULT_OUTPUT = REPO / "helisim" / "data" / "fuselage_bo105.csv"

# Bo-105 normalising constants of HEROES (rigidBo105.m, PadBo105Fus.m), also in
# the header of the polynomial file (checked on reading).
RHO = 1.225          # kg/m^3
V_REF = 30.48        # m/s (100 ft/s)
SP = 7.5             # m^2, HEROES Sp: reference area of X, Z, M
SS = 8.3             # m^2, HEROES Ss: reference area of Y, N
LF = 8.56            # m, HEROES lf: reference length of M, N
Q_REF = 0.5 * RHO * V_REF ** 2
S_REF_BO105 = SP
L_REF_BO105 = LF
LAT_SCALE = SS / SP  # HEROES lateral coefficient -> coefficient on S_ref = Sp

# T-REX scaling by the main-rotor radius ratio (paper Table 1: R = 0.9 m; Bo-105 R = 4.91 m).
R_TREX = 0.9
R_BO105 = 4.91
K_SCALE = R_TREX / R_BO105
S_REF_TREX = float(f"{SP * K_SCALE ** 2:.6g}")
L_REF_TREX = float(f"{LF * K_SCALE:.6g}")

BLEND_LO = 15.0      # deg: below, the Padfield polynomial alone
BLEND_HI = 25.0      # deg: above, the HEROES table alone
STEP_ALPHA = 2.5     # deg
STEP_BETA = 5.0      # deg
SIG_DIGITS = 6

POLY_QUANTITIES = {  # quantity -> (unit, variable, divisor of the dimensional value)
    "X_f": ("N", "alpha_f", Q_REF * S_REF_BO105),
    "Z_f": ("N", "alpha_f", Q_REF * S_REF_BO105),
    "M_f": ("N*m", "alpha_f", Q_REF * S_REF_BO105 * L_REF_BO105),
    "Y_f": ("N", "beta_f", Q_REF * S_REF_BO105),
    "N_f": ("N*m", "beta_f", Q_REF * S_REF_BO105 * L_REF_BO105),
    "L_f": ("N*m", "-", Q_REF * S_REF_BO105 * L_REF_BO105),
}
TABLE_COEFFS = {  # coefficient -> (variable, factor to our normalisation)
    "CX": ("alpha_f", 1.0), "CZ": ("alpha_f", 1.0), "CM": ("alpha_f", 1.0),
    "CY": ("beta_f", LAT_SCALE), "CN": ("beta_f", LAT_SCALE),
}
# Text that must appear in the polynomial file's header (the constants above).
POLY_HEADER_FACTS = ("30.48", "rho=1.225", "Sp=7.5", "Ss=8.3", "lf=8.56")

NAME = "Bo-105 fuselage (Padfield small-angle + HEROES large-angle), HEROES generalFus 2-D"


def _meta() -> dict:
    return {
        "source": "\n".join((
            "Padfield, G.D., Helicopter Flight Dynamics (Bo105 configuration data, Ch. 4 appendix):",
            "fuselage X_f, Y_f, Z_f, M_f, N_f as cubic polynomials in alpha_f or beta_f [rad],",
            "dimensional at V = 30.48 m/s, rho = 1.225 kg/m^3, valid |angle| < 20 deg; and the",
            "HEROES (UPM) large-angle tables CX, CZ, CM (alpha_f), CY, CN (beta_f). Both as transcribed",
            "in HEROES heroes/heroesData/fuselage/PadBo105Fus.m (GitHub Musero45/TFG, commit",
            "10dddfea8777252e00fd551db9567ab7edfe7b5c); normalising constants Sp = 7.5 m^2,",
            "Ss = 8.3 m^2, lf = 8.56 m from heroes/heroesData/rigidHe/rigidBo105.m.",
        )),
        "normalisation": "\n".join((
            f"S_ref = Sp = {_num(S_REF_BO105)} m^2 and L_ref = lf = {_num(L_REF_BO105)} m of the Bo-105 "
            "for all six coefficients:",
            "HEROES CX, CZ, CM unchanged; CY, CN multiplied by Ss/Sp = 8.3/7.5; Padfield forces",
            "divided by q S_ref, moments by q S_ref L_ref, q = 1/2 1.225 30.48^2 Pa.",
        )),
        "construction": "\n".join((
            f"|angle| <= {_num(BLEND_LO)} deg: Padfield polynomials; |angle| >= {_num(BLEND_HI)} deg: "
            "HEROES tables (linear);",
            f"blend band {_num(BLEND_LO)}..{_num(BLEND_HI)} deg: (1 - w) P + w T, w = 3 s^2 - 2 s^3, "
            f"s = (|angle| - {_num(BLEND_LO)}) / {_num(BLEND_HI - BLEND_LO)}",
            "(the two sources do not join at the HEROES switch, 20 deg). Lateral functions made odd",
            "in beta (paper: longitudinal plane of symmetry), dropping the sources' small even part",
            "(Padfield Y_f offset -6.9 N, -1.7 beta^2 N; HEROES CY(0) = -0.001213); mx = 0 (Padfield",
            "L_f = 0). 2-D as HEROES generalFus.m: cx, cz, my = g(alpha) cos(beta) (even in beta);",
            "cy, mz = h(beta), independent of alpha (odd in beta). beta_f = asin(v/|V|) spans",
            "[-90, 90] deg, so the HEROES lateral tables are used for |beta| <= 90 deg only.",
            f"Grid {_num(STEP_ALPHA)} deg in alpha, {_num(STEP_BETA)} deg in beta; values rounded to "
            f"{SIG_DIGITS} significant digits.",
        )),
        "scaling": "\n".join((
            "the paper's T-REX tables are a scaled-down Bo-105 fuselage model: the coefficients are",
            f"used unchanged with S_ref = {_num(S_REF_BO105)} k^2 m^2 and L_ref = {_num(L_REF_BO105)} k m, "
            f"k = R_TREX / R_Bo105 = {_num(R_TREX)} / {_num(R_BO105)}",
            "(geometric similarity by the main-rotor radius; Reynolds-number effects neglected);",
            f"suggested_s_ref_m2, suggested_l_ref_m are these T-REX values. Full scale: "
            f"S_ref = {_num(S_REF_BO105)} m^2, L_ref = {_num(L_REF_BO105)} m.",
        )),
        "generated-by": (f"tools/make_fuselage_table.py from shared/reference/{POLY_NAME}\n"
                         f"and shared/reference/{TABLE_NAME}"),
    }


def _num(x: float) -> str:
    x = float(x)
    return str(int(x)) if x == int(x) else repr(x)


def _finite(path, ln, text):
    try:
        v = float(text)
    except ValueError:
        raise ValueError(f"{path}, line {ln}: {text!r} is not a number") from None
    if not math.isfinite(v):
        raise ValueError(f"{path}, line {ln}: {text!r} is not finite")
    return v


def read_sources(reference: Path = REFERENCE):
    """(poly, tables): poly = {quantity: (c0, c1, c2, c3)} dimensional;
    tables = {coefficient: (angle_deg array, value array)} in HEROES normalisation."""
    ppath = reference / POLY_NAME
    rows, comments = _gen.csv_rows(ppath, ("quantity", "unit", "variable", "c0", "c1", "c2", "c3"))
    compact = comments.replace(" ", "")
    for fact in POLY_HEADER_FACTS:
        if fact.replace(" ", "") not in compact:
            raise ValueError(f"{ppath}: header does not state {fact!r} (the normalising constants "
                             "this tool assumes)")
    poly = {}
    for ln, f in rows:
        q = f[0]
        if q not in POLY_QUANTITIES:
            raise ValueError(f"{ppath}, line {ln}: unknown quantity {q!r}")
        if q in poly:
            raise ValueError(f"{ppath}, line {ln}: quantity {q!r} repeats")
        unit, var, _ = POLY_QUANTITIES[q]
        if (f[1], f[2]) != (unit, var):
            raise ValueError(f"{ppath}, line {ln}: {q} in {f[1]!r} of {f[2]!r}, expected {unit!r}, {var!r}")
        poly[q] = tuple(_finite(ppath, ln, x) for x in f[3:])
    missing = set(POLY_QUANTITIES) - set(poly)
    if missing:
        raise ValueError(f"{ppath}: quantities missing: {sorted(missing)}")

    tpath = reference / TABLE_NAME
    rows, _ = _gen.csv_rows(tpath, ("coefficient", "variable", "angle_deg", "value"))
    tabs: dict[str, list] = {}
    for ln, f in rows:
        c = f[0]
        if c not in TABLE_COEFFS:
            raise ValueError(f"{tpath}, line {ln}: unknown coefficient {c!r}")
        if f[1] != TABLE_COEFFS[c][0]:
            raise ValueError(f"{tpath}, line {ln}: {c} against {f[1]!r}, expected {TABLE_COEFFS[c][0]!r}")
        tabs.setdefault(c, []).append((_finite(tpath, ln, f[2]), _finite(tpath, ln, f[3]), ln))
    tables = {}
    for c in TABLE_COEFFS:
        if c not in tabs:
            raise ValueError(f"{tpath}: coefficient {c} missing")
        a = np.array([t[0] for t in tabs[c]])
        v = np.array([t[1] for t in tabs[c]])
        if np.any(np.diff(a) <= 0):
            raise ValueError(f"{tpath}: {c} breakpoints not strictly increasing")
        if a[0] > -180.0 or a[-1] < 180.0:
            raise ValueError(f"{tpath}: {c} breakpoints do not cover -180..180 deg")
        tables[c] = (a, v)
    return poly, tables


class Curves:
    """The 1-D functions of the construction (module docstring), in our normalisation.

    ``longitudinal(alpha_deg)`` -> (gX, gZ, gM); ``lateral(beta_deg)`` -> (hY, hN, hL);
    ``poly_*`` and ``table_*`` give the two sources alone (for tests).
    """

    def __init__(self, poly, tables):
        self.poly = poly
        self.tables = tables

    # the sources, converted
    def poly_value(self, q, x_deg):
        c0, c1, c2, c3 = self.poly[q]
        x = np.deg2rad(np.asarray(x_deg, dtype=np.float64))
        return (c0 + x * (c1 + x * (c2 + x * c3))) / POLY_QUANTITIES[q][2]

    def poly_odd(self, q, x_deg):
        """Odd part of a beta polynomial: (c1 x + c3 x^3) / divisor."""
        _, c1, _, c3 = self.poly[q]
        x = np.deg2rad(np.asarray(x_deg, dtype=np.float64))
        return x * (c1 + x * x * c3) / POLY_QUANTITIES[q][2]

    def table_value(self, c, x_deg):
        a, v = self.tables[c]
        return np.interp(np.asarray(x_deg, dtype=np.float64), a, v) * TABLE_COEFFS[c][1]

    @staticmethod
    def weight(x_deg):
        """Blend weight of the table: 0 for |x| <= 15, 1 for |x| >= 25, C1 smoothstep between."""
        s = np.clip((np.abs(np.asarray(x_deg, dtype=np.float64)) - BLEND_LO) / (BLEND_HI - BLEND_LO), 0.0, 1.0)
        return s * s * (3.0 - 2.0 * s)

    def blend(self, p, t, x_deg):
        w = self.weight(x_deg)
        return np.where(w == 0.0, p, np.where(w == 1.0, t, (1.0 - w) * p + w * t))

    def longitudinal(self, alpha_deg):
        a = np.asarray(alpha_deg, dtype=np.float64)
        return tuple(self.blend(self.poly_value(q, a), self.table_value(c, a), a)
                     for q, c in (("X_f", "CX"), ("Z_f", "CZ"), ("M_f", "CM")))

    def _odd(self, q, c, b):
        ab = np.abs(b)
        t = 0.5 * (self.table_value(c, ab) - self.table_value(c, -ab))
        v = self.blend(self.poly_odd(q, ab), t, ab)
        return np.where(b < 0, -v, v)

    def lateral(self, beta_deg):
        b = np.asarray(beta_deg, dtype=np.float64)
        return self._odd("Y_f", "CY", b), self._odd("N_f", "CN", b), np.zeros(b.shape)


def _cos_deg(x_deg):
    """cos of degrees, even by construction, exactly 0 at +-90 deg."""
    ax = np.abs(np.asarray(x_deg, dtype=np.float64))
    return np.where(ax == 90.0, 0.0, np.cos(np.deg2rad(ax)))


def _round(x):
    """Round to SIG_DIGITS significant digits (sign-symmetric); -0 becomes 0."""
    out = np.array([float(f"{v:.{SIG_DIGITS}g}") for v in np.ravel(x)]).reshape(np.shape(x))
    return out + 0.0


def build_arrays(poly, tables):
    """(alpha_deg, beta_deg, coeffs (6, n_beta, n_alpha)) of the shipped table."""
    alpha_deg = np.linspace(-180.0, 180.0, int(round(360.0 / STEP_ALPHA)) + 1)
    beta_deg = np.linspace(-90.0, 90.0, int(round(180.0 / STEP_BETA)) + 1)
    cur = Curves(poly, tables)
    gX, gZ, gM = cur.longitudinal(alpha_deg)
    for g in (gX, gZ, gM):  # the HEROES tables join at +-180; make it exact
        assert abs(g[0] - g[-1]) < 1e-12, "alpha tables differ at -180 and +180"
        g[-1] = g[0]
    hY, hN, hL = cur.lateral(beta_deg)
    cb = _cos_deg(beta_deg)[:, None]
    ones = np.ones((1, alpha_deg.size))
    coeffs = np.stack([
        cb * gX[None, :], hY[:, None] * ones, cb * gZ[None, :],
        hL[:, None] * ones, cb * gM[None, :], hN[:, None] * ones,
    ])
    return alpha_deg, beta_deg, _round(coeffs)


def build_text(reference: Path = REFERENCE) -> str:
    fus = _gen.load_helisim_module("fuselage")
    poly, tables = read_sources(reference)
    alpha_deg, beta_deg, coeffs = build_arrays(poly, tables)
    table = fus.FuselageTable(NAME, alpha_deg, beta_deg, coeffs, meta=_meta(),
                              suggested_s_ref=S_REF_TREX, suggested_l_ref=L_REF_TREX,
                              src="<make_fuselage_table>")
    text = table.to_text()
    back = fus.FuselageTable.from_text(text, "<generated>")
    assert np.array_equal(back.coeffs, table.coeffs), "round trip changed the coefficients"
    assert back.to_text() == text, "round trip is not byte-identical"
    return text


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--reference", type=Path, default=REFERENCE,
                    help=f"folder with the two reference CSVs (default {REFERENCE})")
    ap.add_argument("--output", type=Path, default=DEFAULT_OUTPUT, help=f"table file (default {DEFAULT_OUTPUT})")
    ap.add_argument("--check", action="store_true",
                    help="do not write; exit 1 if the output file differs from a fresh conversion")
    args = ap.parse_args(argv)

    return _gen.generate("make_fuselage_table", [args.reference / POLY_NAME, args.reference / TABLE_NAME],
                         lambda: build_text(args.reference), args.output, args.reference, args.check)


if __name__ == "__main__":
    sys.exit(main())
