"""Helpers shared by the generators tools/make_airfoil_table.py,
tools/make_fuselage_table.py and tools/make_lane_math.py (not a tool itself).

The generators load helisim modules straight from their files, so that they
run without the compiled core (and before the package is built).
"""
from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]


def load_helisim_module(name: str):
    """helisim/<name>.py loaded from its file (the compiled core need not exist)."""
    spec = importlib.util.spec_from_file_location(f"_helisim_{name}_tool", REPO / "helisim" / f"{name}.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def csv_rows(path: Path, columns: tuple, convert=None):
    """(rows, comments) of a reference CSV: ``rows`` = [(line, fields)] of the
    data rows after the header line ``columns`` (fields stripped; with
    ``convert``, ``convert(path, line, text, fields)`` instead of the fields),
    ``comments`` = the '#' lines joined by '\n'.  Blank lines are skipped."""
    rows, header_seen, comments = [], False, []
    for ln, raw in enumerate(path.read_text(encoding="utf-8").splitlines(), start=1):
        s = raw.strip()
        if not s:
            continue
        if s.startswith("#"):
            comments.append(s)
            continue
        fields = [f.strip() for f in s.split(",")]
        if not header_seen:
            if tuple(fields) != columns:
                raise ValueError(f"{path}, line {ln}: header {s!r}, expected {','.join(columns)}")
            header_seen = True
            continue
        if len(fields) != len(columns):
            raise ValueError(f"{path}, line {ln}: {len(fields)} fields, expected {len(columns)}")
        rows.append((ln, fields if convert is None else convert(path, ln, s, fields)))
    if not rows:
        raise ValueError(f"{path}: no data rows")
    return rows, "\n".join(comments)


def generate(tool: str, required, build, output: Path, source, check: bool) -> int:
    """A generator's main: exit status 2 if a file of ``required`` is missing,
    else :func:`check_or_write` of the text ``build()`` returns."""
    for path in required:
        if not path.is_file():
            print(f"{tool}: reference data not found: {path}", file=sys.stderr)
            return 2
    return check_or_write(tool, build(), output, source, check)


def check_or_write(tool: str, text: str, output: Path, source, check: bool) -> int:
    """Write ``text`` to ``output`` (UTF-8, '\\n' line ends), or with ``check``
    only compare: exit status 0 if the file holds exactly ``text``, else 1.
    ``tool`` (e.g. "make_airfoil_table") and ``source`` (what ``text`` was
    converted from) appear in the messages."""
    if check:
        try:
            current = output.read_bytes()
        except FileNotFoundError:
            print(f"{tool}: {output} is missing; run tools/{tool}.py", file=sys.stderr)
            return 1
        if current != text.encode("utf-8"):
            print(f"{tool}: {output} differs from a fresh conversion of {source}; run tools/{tool}.py",
                  file=sys.stderr)
            return 1
        print(f"{tool}: {output} is current")
        return 0
    output.parent.mkdir(parents=True, exist_ok=True)
    with open(output, "w", encoding="utf-8", newline="\n") as fh:
        fh.write(text)
    print(f"{tool}: wrote {output}")
    return 0
