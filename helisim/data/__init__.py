"""Data shipped with helisim: model tables and the public reference data.

``helisim/data/`` holds the package's own tables (``naca0015.csv``,
``fuselage_bo105.csv``, read by :mod:`helisim.airfoil` and
:mod:`helisim.fuselage`) and ``helisim/data/reference/``: the public
reference data that tests and users compare the model against, byte for byte
as collected in the developers' workspace, with their provenance
(``reference/SOURCES.md``) and a ``SHA256SUMS`` manifest.
``tools/sync_reference_data.py`` copies them from ``../shared/reference``.

>>> from helisim import data
>>> sorted(data.reference_files())[:2]
['bo105_flighttest_trim_padfield.csv', 'bo105_fuselage_heroes_largeangle.csv']
>>> ft = data.bo105_flight_test()
>>> ft["theta0_collective"].unit
'deg'

:func:`read_csv` is the loader for these files and for a user's own
reference files: its errors name the file, the line, the column and the row.
"""
from __future__ import annotations

import csv
import math
from dataclasses import dataclass
from importlib.resources import files
from pathlib import Path
from typing import Iterable

import numpy as np

__all__ = ["CsvTable", "FlightTestChannel", "ReferenceDataError", "bo105_flight_test",
           "bo105_params_table", "read_csv", "reference_files", "reference_path"]

_REF = "reference"


class ReferenceDataError(ValueError):
    """A reference data file is missing or malformed (the message names file, line, column, row)."""


def _folder() -> Path:
    return Path(str(files(__name__).joinpath(_REF)))


def reference_files() -> list[str]:
    """Names of the shipped reference files (CSV tables and SOURCES.md)."""
    return sorted(p.name for p in _folder().iterdir() if p.suffix in (".csv", ".md"))


def reference_path(name: str) -> Path:
    """Path of the shipped reference file ``name`` (e.g. "bo105_params_padfield.csv")."""
    if not isinstance(name, str) or "/" in name or "\\" in name:
        raise ReferenceDataError(f"argument 'name' must be a bare file name, got {name!r}")
    p = _folder() / name
    if not p.is_file():
        raise ReferenceDataError(f"no shipped reference file {name!r}; known: {', '.join(reference_files())}")
    return p


@dataclass(frozen=True)
class CsvTable:
    """A CSV file read by :func:`read_csv`.

    ``columns`` maps each column name to a NumPy float array (the ``numeric``
    columns) or a tuple of str; ``lines`` holds each row's line number in the
    file; ``comments`` the ``#`` lines; ``src`` the file name used in messages.
    """

    src: str
    header: tuple[str, ...]
    columns: dict
    lines: tuple[int, ...]
    comments: tuple[str, ...]

    def __len__(self) -> int:
        return len(self.lines)

    def __getitem__(self, column: str):
        try:
            return self.columns[column]
        except KeyError:
            raise KeyError(f"{self.src}: no column {column!r}; columns: {', '.join(self.header)}") from None

    def where(self, row: int, column: str | None = None) -> str:
        """'file, line L (row r[, column 'c'])' for messages about data row ``row`` (0-based)."""
        col = f", column '{column}'" if column is not None else ""
        return f"{self.src}, line {self.lines[row]} (data row {row + 1}{col})"

    def select(self, column: str, value: str) -> "CsvTable":
        """The rows whose str column ``column`` equals ``value``."""
        keep = [k for k, v in enumerate(self[column]) if v == value]
        if not keep:
            raise ReferenceDataError(f"{self.src}: no row with {column} = {value!r}")
        cols = {c: (v[keep] if isinstance(v, np.ndarray) else tuple(v[k] for k in keep))
                for c, v in self.columns.items()}
        return CsvTable(self.src, self.header, cols, tuple(self.lines[k] for k in keep), self.comments)


def read_csv(path, *, columns: Iterable[str] | None = None, numeric: Iterable[str] = (),
             allow_na: bool = False) -> CsvTable:
    """Read a reference CSV file: ``#`` comment lines, one header line, data rows.

    Parameters
    ----------
    path : str or Path
        A file, or the bare name of a shipped reference file (see :func:`reference_files`).
    columns : iterable of str, optional
        Columns that must be present (a missing one is an error naming the file).
    numeric : iterable of str
        Columns converted to float; a cell that is not a finite number raises
        :class:`ReferenceDataError` naming the file, line, data row and column.
    allow_na : bool
        Accept ``NA`` in the numeric columns (read as NaN).
    """
    p = Path(path)
    if not p.is_file() and isinstance(path, str) and "/" not in path:
        try:
            p = reference_path(path)
        except ReferenceDataError:
            pass
    src = str(path)
    if not p.is_file():
        raise ReferenceDataError(f"{src}: reference data file not found")
    try:
        text = p.read_text(encoding="utf-8")
    except UnicodeDecodeError as e:
        raise ReferenceDataError(f"{src}: not UTF-8 text ({e})") from None
    header = None
    rows: list[list[str]] = []
    lines: list[int] = []
    comments: list[str] = []
    for ln, fields in _records(text):
        if fields and fields[0].lstrip().startswith("#"):
            comments.append(",".join(fields).strip())
            continue
        if not any(f.strip() for f in fields):
            continue
        fields = [f.strip() for f in fields]
        if header is None:
            header = tuple(fields)
            if len(set(header)) != len(header) or "" in header:
                raise ReferenceDataError(f"{src}, line {ln}: header {','.join(header)!r} has an empty "
                                         "or repeated column name")
            continue
        if len(fields) != len(header):
            raise ReferenceDataError(f"{src}, line {ln} (data row {len(rows) + 1}): {len(fields)} fields, "
                                     f"expected {len(header)} ({','.join(header)})")
        rows.append(fields)
        lines.append(ln)
    if header is None:
        raise ReferenceDataError(f"{src}: no header line")
    if not rows:
        raise ReferenceDataError(f"{src}: no data rows")
    need = list(columns or ()) + [c for c in numeric if c not in (columns or ())]
    missing = [c for c in need if c not in header]
    if missing:
        raise ReferenceDataError(f"{src}: missing column{'s' if len(missing) > 1 else ''} "
                                 f"{', '.join(map(repr, missing))}; header: {','.join(header)}")
    numeric = set(numeric)
    cols: dict[str, np.ndarray | tuple[str, ...]] = {}
    for j, name in enumerate(header):
        vals = [r[j] for r in rows]
        if name in numeric:
            out = np.empty(len(vals))
            for k, s in enumerate(vals):
                if allow_na and s == "NA":
                    out[k] = math.nan
                    continue
                try:
                    v = float(s)
                except ValueError:
                    v = math.nan
                if not math.isfinite(v):
                    raise ReferenceDataError(f"{src}, line {lines[k]} (data row {k + 1}, column '{name}'): "
                                             f"{s!r} is not a finite number")
                out[k] = v
            out.flags.writeable = False
            cols[name] = out
        else:
            cols[name] = tuple(vals)
    return CsvTable(src, header, cols, tuple(lines), tuple(comments))


def _records(text: str):
    """(line number, fields) of each CSV record (quoted fields may hold commas)."""
    rdr = csv.reader(text.splitlines())
    for fields in rdr:
        yield rdr.line_num, fields


@dataclass(frozen=True)
class FlightTestChannel:
    """One quantity of the Bo-105 flight-test trims: ``airspeed_kn`` (n,), ``value`` (n,) in ``unit``."""

    quantity: str
    unit: str
    figure: str
    airspeed_kn: np.ndarray
    value: np.ndarray
    lines: tuple[int, ...]


def bo105_flight_test() -> dict[str, FlightTestChannel]:
    """Padfield's Bo-105 level-flight trim flight tests (bo105_flighttest_trim_padfield.csv).

    Keys: Theta_fuselage_pitch, theta0_collective, theta1s_long_cyclic,
    theta1c_lat_cyclic, theta0tr_tail_collective [deg] and power_total [kW].
    """
    t = read_csv("bo105_flighttest_trim_padfield.csv",
                 columns=("quantity", "unit", "padfield_figure"), numeric=("airspeed_kn", "value"))
    out = {}
    for q in dict.fromkeys(t["quantity"]):
        s = t.select("quantity", q)
        units = set(s["unit"])
        if len(units) != 1:
            raise ReferenceDataError(f"{t.src}: quantity {q!r} has several units {sorted(units)}")
        out[q] = FlightTestChannel(q, s["unit"][0], s["padfield_figure"][0], s["airspeed_kn"],
                                   s["value"], s.lines)
    return out


@dataclass(frozen=True)
class ParamRow:
    """One row of bo105_params_padfield.csv (``value`` NaN where the source says NA)."""

    quantity: str
    symbol: str
    value: float
    unit: str
    source_file: str
    note: str
    line: int


def bo105_params_table() -> dict[str, ParamRow]:
    """Padfield's Bo-105 configuration data as transcribed by HEROES (bo105_params_padfield.csv),
    by quantity name."""
    t = read_csv("bo105_params_padfield.csv", columns=("quantity", "symbol", "unit", "source_file", "note"),
                 numeric=("value",), allow_na=True)
    return {t["quantity"][k]: ParamRow(t["quantity"][k], t["symbol"][k], float(t["value"][k]), t["unit"][k],
                                       t["source_file"][k], t["note"][k], t.lines[k])
            for k in range(len(t))}
