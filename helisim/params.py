"""Model parameters: :class:`Params`, the paper's Table 1 with SI units.

The parameter list, units and descriptions come from the C core's table
(``hs_param_info`` in csrc/params.c), so the Python and C sides cannot drift
apart.  Validation is done by the C core (``hs_params_validate``) and reports
the parameter and the rule it breaks.
"""
from __future__ import annotations

import dataclasses
import json
import math
import tomllib
from pathlib import Path
from typing import TYPE_CHECKING, Any

from . import _core
from ._core import ParameterError
from ._display import Table, html_table

_TABLE = _core.param_table()  # (name, unit, group, doc, kind)
_TREX = _core.trex_params()
_NAMES = tuple(e[0] for e in _TABLE)
_GROUPS = tuple(dict.fromkeys(e[2] for e in _TABLE))  # in table order


def _check_types(values: dict[str, Any]) -> dict[str, Any]:
    out = {}
    for name, unit, group, doc, kind in _TABLE:
        v = values[name]
        if kind == "int":
            if isinstance(v, bool) or not isinstance(v, int):
                if isinstance(v, float) and v.is_integer():
                    v = int(v)
                else:
                    raise ParameterError(f"parameter '{name}' must be an int, got {v!r}")
        else:
            if isinstance(v, (bool, complex, str, bytes)) or v is None:
                raise ParameterError(f"parameter '{name}' must be a real number [{unit}], got {v!r}")
            try:
                v = float(v)
            except (TypeError, ValueError):
                raise ParameterError(f"parameter '{name}' must be a real number [{unit}], got {v!r}") from None
            if not math.isfinite(v):
                raise ParameterError(f"parameter '{name}' must be finite, got {v!r}")
        out[name] = v
    return out


def _unknown(keys) -> None:
    bad = sorted(set(keys) - set(_NAMES))
    if bad:
        raise ParameterError(
            f"unknown parameter{'s' if len(bad) > 1 else ''} {', '.join(repr(b) for b in bad)}; "
            f"see helisim.Params.describe() for the {len(_NAMES)} known names")


class _ParamsMethods:
    """Methods shared by the generated Params dataclass."""

    def __post_init__(self) -> None:
        values = _check_types({n: getattr(self, n) for n in _NAMES})
        for n, v in values.items():
            object.__setattr__(self, n, v)
        _core.validate_params(values)

    @classmethod
    def trex(cls, **overrides: Any) -> "Params":
        """The built-in Align T-REX (paper Table 1), with keyword overrides.

        >>> Params.trex(mass=8.0).mass
        8.0
        """
        _unknown(overrides)
        return cls(**{**_TREX, **overrides})  # type: ignore[return-value]

    @classmethod
    def bo105(cls, **overrides: Any) -> "Params":
        """The MBB Bo-105 from Padfield's configuration data (bo105_params_padfield.csv in
        :mod:`helisim.data`), with keyword overrides.

        Every value cites its row of the file or states its assumption:
        ``print(helisim.bo105.describe())``; the modelling choices (centre-spring
        hingeless rotor, assumed lag, section model) are in :mod:`helisim.bo105`.

        >>> Params.bo105().N_b, Params.bo105().Gamma
        (4, 1)
        """
        from . import bo105

        _unknown(overrides)
        vals = {k: v for k, (v, _src) in bo105.values().items()}
        missing = [n for n in _NAMES if n not in vals]
        if missing:   # a parameter appended to the C table needs its Bo-105 value in helisim/bo105.py
            raise ParameterError(f"helisim.bo105 gives no value for {', '.join(missing)}")
        return cls(**{**vals, **overrides})  # type: ignore[return-value]

    def replace(self, **changes: Any) -> "Params":
        """A copy with some parameters changed (validated)."""
        _unknown(changes)
        return dataclasses.replace(self, **changes)  # type: ignore[type-var,return-value]

    def to_dict(self) -> dict[str, Any]:
        """All parameters as a flat ``{name: value}`` dict."""
        return {n: getattr(self, n) for n in _NAMES}

    @classmethod
    def from_dict(cls, values: dict[str, Any], *, strict: bool = False) -> "Params":
        """Build from a flat dict or one grouped like the TOML file.

        Missing parameters take the T-REX values unless ``strict`` is true.
        """
        flat: dict[str, Any] = {}
        for k, v in values.items():
            if k in _GROUPS and isinstance(v, dict):
                flat.update(v)
            else:
                flat[k] = v
        _unknown(flat)
        if strict:
            missing = [n for n in _NAMES if n not in flat]
            if missing:
                raise ParameterError(f"missing parameters: {', '.join(missing)}")
        return cls(**{**_TREX, **flat})  # type: ignore[return-value]

    def to_file(self, path: str | Path) -> Path:
        """Write to ``.json`` or ``.toml`` (chosen by the suffix); round-trips exactly."""
        path = Path(path)
        if path.suffix == ".json":
            path.write_text(json.dumps(self.to_dict(), indent=2) + "\n")
        elif path.suffix == ".toml":
            lines = ["# helisim model parameters (SI units, radians)"]
            for g in _GROUPS:
                lines.append(f"\n[{g}]")
                for name, unit, group, doc, kind in _TABLE:
                    if group == g:
                        lines.append(f"{name} = {getattr(self, name)!r}  # [{unit}] {doc}")
            path.write_text("\n".join(lines) + "\n")
        else:
            raise ValueError(f"path must end in .json or .toml, got {path.name!r}")
        return path

    @classmethod
    def from_file(cls, path: str | Path, *, strict: bool = False) -> "Params":
        """Read a ``.json`` or ``.toml`` file written by :meth:`to_file` (or by hand)."""
        path = Path(path)
        if path.suffix == ".json":
            data = json.loads(path.read_text())
        elif path.suffix == ".toml":
            data = tomllib.loads(path.read_text())
        else:
            raise ValueError(f"path must end in .json or .toml, got {path.name!r}")
        if not isinstance(data, dict):
            raise ParameterError(f"{path}: expected a table of parameters")
        return cls.from_dict(data, strict=strict)

    @staticmethod
    def describe() -> Table:
        """A table of every parameter: group, name, T-REX value, unit, description.

        A ``str`` (print it); a notebook shows it as an HTML table."""
        rows = [f"{'group':<12} {'name':<18} {'T-REX':>12}  {'unit':<10} description"]
        for name, unit, group, doc, kind in _TABLE:
            rows.append(f"{group:<12} {name:<18} {_TREX[name]!s:>12}  {unit:<10} {doc}")
        return Table("\n".join(rows), ("group", "name", "T-REX", "unit", "description"),
                     [(g, n, _TREX[n], u, d) for n, u, g, d, k in _TABLE], "helisim parameters")

    def _repr_html_(self) -> str:
        """These parameters as an HTML table (name, value, unit, T-REX default, description)."""
        rows = [(n, getattr(self, n), u, _TREX[n], d) for n, u, g, d, k in _TABLE]
        return html_table(("name", "value", "unit", "T-REX", "description"), rows, "Params")


def _make_params_class():
    fields = []
    for name, unit, group, doc, kind in _TABLE:
        typ = int if kind == "int" else float
        fields.append((name, typ, dataclasses.field(
            default=_TREX[name], metadata={"unit": unit, "group": group, "doc": doc})))
    doc_lines = [
        "Helicopter model parameters (immutable, validated on creation).",
        "",
        "Defaults are the Align T-REX of the paper's Table 1.  Build with",
        "``Params.trex(**overrides)``, ``Params.from_file(path)`` or ``Params(...)``;",
        "a bad value raises :class:`helisim.ParameterError` naming the parameter",
        "and its rule.  Inertia products follow Etkin: the inertia matrix is",
        "[[I_xx, -I_xy, -I_xz], [-I_xy, I_yy, -I_yz], [-I_xz, -I_yz, I_zz]].",
        "",
        "Parameters",
        "----------",
    ]
    for name, unit, group, doc, kind in _TABLE:
        doc_lines.append(f"{name} : {'int' if kind == 'int' else 'float'}")
        doc_lines.append(f"    [{unit}] {doc} ({group}; T-REX {_TREX[name]!r})")
    cls = dataclasses.make_dataclass(
        "Params", fields, bases=(_ParamsMethods,), frozen=True)
    cls.__module__ = __name__
    cls.__doc__ = "\n".join(doc_lines)
    return cls


if TYPE_CHECKING:
    class Params(_ParamsMethods):
        """Static view of the generated dataclass for type checkers: one attribute
        per entry of the C core's parameter table (float, or int for counts)."""

        def __init__(self, **values: float | int) -> None: ...
        def __getattr__(self, name: str) -> Any: ...
else:
    Params = _make_params_class()
