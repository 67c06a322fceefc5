#!/usr/bin/env python3
"""Generate helisim/data/naca0015.csv from the shared reference data.

Reads ``naca0015_sheldahl_klimas_allRe.csv`` (NACA 0015 c_l, c_d over -180..180
deg at 11 Reynolds numbers; Sheldahl & Klimas, SAND80-2114, 1981, transcribed
from sandialabs/CACTUS; provenance in shared/reference/SOURCES.md) and writes
the package's own "helisim-airfoil 1" file (format: helisim/airfoil.py).  No
value is changed: the numbers are copied, a cm column of zeros is added (the
source has no pitching-moment data; the file header says so), and the result
is validated by reading it back.

Usage:
    python tools/make_airfoil_table.py            # (re)write the shipped file
    python tools/make_airfoil_table.py --check    # exit 1 if the shipped file is stale

Output is deterministic: the same source gives the same bytes.
"""
from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

TOOLS = Path(__file__).resolve().parent
if str(TOOLS) not in sys.path:  # tools/_gen.py, also when this file is loaded by path
    sys.path.insert(0, str(TOOLS))
import _gen  # noqa: E402

REPO = TOOLS.parent
# The package copy of the shared reference data (tools/sync_reference_data.py keeps it
# identical to ../shared/reference), so the generator runs in any clone.
REFERENCE = REPO / "helisim" / "data" / "reference"
SOURCE_NAME = "naca0015_sheldahl_klimas_allRe.csv"
DEFAULT_SOURCE = REFERENCE / SOURCE_NAME
DEFAULT_OUTPUT = REPO / "helisim" / "data" / "naca0015.csv"
SOURCE_COLUMNS = ("Re", "alpha_deg", "cl", "cd")

META = {
    "source": "\n".join((
        "Sheldahl, R.E. & Klimas, P.C., \"Aerodynamic Characteristics of Seven Symmetrical",
        "Airfoil Sections Through 180-Degree Angle of Attack for Use in Aerodynamic Analysis",
        "of Vertical Axis Wind Turbines\", SAND80-2114, Sandia National Laboratories, 1981",
        "(https://www.osti.gov/servlets/purl/6548367).",
    )),
    "transcription": "\n".join((
        "GitHub sandialabs/CACTUS, file test/Airfoil_Section_Data/NACA_0015.dat",
        "(commit 4ae4fafdf1d598428d9df43f1951a80170dc7780); the 0..27 deg part is Eppler-code",
        "data tabulated in the report; the negative-alpha half is the mirror image",
        "(cl(-a) = -cl(a), cd(-a) = cd(a)); the post-stall data (|alpha| >= 30 deg) are the",
        "same at every Re. cl and cd are copied unchanged.",
    )),
    "cm": "\n".join((
        "NOT MEASURED. The source has no pitching-moment data (the CACTUS Cm25 column is all",
        "zeros), so cm is tabulated as 0: the attached-flow value of a symmetric section about",
        "c/4. A real section's post-stall cm is not zero; replace this column if you have data.",
    )),
    "generated-by": f"tools/make_airfoil_table.py from shared/reference/{SOURCE_NAME}",
}


def _numbers(path, ln, s, fields):
    """The values of a data row of the reference CSV (all finite)."""
    try:
        vals = [float(f) for f in fields]
    except ValueError:
        raise ValueError(f"{path}, line {ln}: a field is not a number: {s!r}") from None
    if not all(math.isfinite(v) for v in vals):
        raise ValueError(f"{path}, line {ln}: non-finite value: {s!r}")
    return vals


def read_source(path: Path):
    """Per-Re blocks (re, alpha_deg, cl, cd, None, lines) of the reference CSV."""
    rows, _ = _gen.csv_rows(path, SOURCE_COLUMNS, _numbers)
    blocks = []
    start = 0
    for k in range(1, len(rows) + 1):
        if k == len(rows) or rows[k][1][0] != rows[start][1][0]:
            chunk = rows[start:k]
            blocks.append((chunk[0][1][0], [r[1][1] for r in chunk], [r[1][2] for r in chunk],
                           [r[1][3] for r in chunk], None, [r[0] for r in chunk]))
            start = k
    return blocks


def build_text(source: Path) -> str:
    af = _gen.load_helisim_module("airfoil")
    table = af.AirfoilTable.from_blocks("NACA 0015", read_source(source), meta=META, src=str(source))
    # The C core uses a uniform 1-deg grid; it is exact only if every source
    # breakpoint is a whole degree (they are: 1 deg to 27 deg, then 5 deg).
    assert table.grid_exact, "source breakpoints are not all multiples of 1 deg"
    text = table.to_text()
    # Round trip: the written text reads back to the same numbers.
    back = af.AirfoilTable.from_text(text, "<generated>")
    for col in ("re", "alpha_deg", "cl", "cd", "cm"):
        assert (getattr(back, col) == getattr(table, col)).all(), f"round trip changed {col}"
    assert back.to_text() == text, "round trip is not byte-identical"
    return text


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--source", type=Path, default=DEFAULT_SOURCE, help=f"reference CSV (default {DEFAULT_SOURCE})")
    ap.add_argument("--output", type=Path, default=DEFAULT_OUTPUT, help=f"table file (default {DEFAULT_OUTPUT})")
    ap.add_argument("--check", action="store_true",
                    help="do not write; exit 1 if the output file differs from a fresh conversion")
    args = ap.parse_args(argv)

    return _gen.generate("make_airfoil_table", [args.source], lambda: build_text(args.source),
                         args.output, args.source, args.check)


if __name__ == "__main__":
    sys.exit(main())
