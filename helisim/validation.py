"""Validation metrics (paper Section 7.2): VAF, trim-table deviations, time-history alignment.

- :func:`vaf`: Variance-Accounted-For of one channel, floored at 0 % as in the paper.
- :func:`vaf_table`: VAF of several channels of two aligned time histories.
- :func:`resample`, :func:`align`: put two time histories on one time grid.
- :func:`trim_deviations`: model trims against reference points per channel
  (max and RMS deviation in the channel's unit and in percent of a range),
  the paper's Tables 2-3 layout; :class:`TrimComparison` prints the table.

The assertions built on these for a user's pytest suite are in :mod:`helisim.testing`.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


def vaf(reference, model) -> float:
    """Variance-Accounted-For [%] of ``model`` with respect to ``reference`` (paper
    Section 7.2): 100 max(1 - var(reference - model) / var(reference), 0).

    Both are 1-D arrays of the same length (one state's time history)."""
    x = np.asarray(reference, dtype=float)
    y = np.asarray(model, dtype=float)
    if x.shape != y.shape or x.ndim != 1 or x.size < 2:
        raise ValueError("reference and model must be 1-D arrays of the same length >= 2")
    if not (np.all(np.isfinite(x)) and np.all(np.isfinite(y))):
        raise ValueError("reference and model must be finite")
    vx = np.var(x)
    if vx == 0.0:
        raise ValueError("reference has zero variance: the VAF is undefined")
    return 100.0 * max(1.0 - np.var(x - y) / vx, 0.0)


# ------------------------------------------------------------------ time histories
def resample(t, y, t_new) -> np.ndarray:
    """``y`` (n,) or (n, k) sampled at increasing times ``t`` [s], linearly interpolated at
    ``t_new`` (which must lie inside [t[0], t[-1]]: no extrapolation)."""
    t = np.asarray(t, dtype=float)
    y = np.asarray(y, dtype=float)
    t_new = np.asarray(t_new, dtype=float)
    if t.ndim != 1 or t.size < 2 or y.shape[0] != t.size:
        raise ValueError("t must be 1-D (n >= 2) and y must have n rows")
    if not np.all(np.diff(t) > 0):
        raise ValueError("t must be strictly increasing")
    if t_new.size and (t_new.min() < t[0] - 1e-12 or t_new.max() > t[-1] + 1e-12):
        raise ValueError(f"t_new spans [{t_new.min():g}, {t_new.max():g}] s, outside the data's "
                         f"[{t[0]:g}, {t[-1]:g}] s (rule: no extrapolation)")
    if y.ndim == 1:
        return np.interp(t_new, t, y)
    return np.column_stack([np.interp(t_new, t, y[:, j]) for j in range(y.shape[1])])


def _channels(h, names):
    """{name: (t, y)} of a TimeHistory (by state name) or a mapping name -> (t, y)."""
    out = {}
    for n in names:
        if hasattr(h, "state_names"):
            out[n] = (np.asarray(h.t), np.asarray(h[n]))
        else:
            t, y = h[n]
            out[n] = (np.asarray(t, dtype=float), np.asarray(y, dtype=float))
    return out


def align(a, b, names, *, dt: float | None = None):
    """Put channels ``names`` of two time histories on one grid over their common span.

    ``a`` and ``b`` are :class:`helisim.TimeHistory` objects or mappings
    ``name -> (t, y)``.  The grid has step ``dt`` [s] (default: the coarser
    median step of the two).  Returns ``(t, {name: y_a}, {name: y_b})``.
    """
    ca, cb = _channels(a, names), _channels(b, names)
    t0 = max(max(v[0][0] for v in ca.values()), max(v[0][0] for v in cb.values()))
    t1 = min(min(v[0][-1] for v in ca.values()), min(v[0][-1] for v in cb.values()))
    if not t1 > t0:
        raise ValueError(f"the time histories do not overlap (common span [{t0:g}, {t1:g}] s)")
    if dt is None:
        dt = max(float(np.median(np.diff(v[0]))) for v in (*ca.values(), *cb.values()))
    if not (np.isfinite(dt) and dt > 0):
        raise ValueError(f"argument 'dt' must be > 0 s, got {dt!r}")
    t = t0 + dt * np.arange(int(np.floor((t1 - t0) / dt + 1e-9)) + 1)
    return (t, {n: resample(ca[n][0], ca[n][1], t) for n in names},
            {n: resample(cb[n][0], cb[n][1], t) for n in names})


def vaf_table(reference, model, names, *, dt: float | None = None) -> dict[str, float]:
    """VAF [%] per channel of ``model`` against ``reference`` after :func:`align`."""
    _, ya, yb = align(reference, model, names, dt=dt)
    return {n: vaf(ya[n], yb[n]) for n in names}


def format_vaf_table(values: dict[str, float], min_vaf=None) -> str:
    """A printable per-channel VAF table; with ``min_vaf`` (a number or {channel: number})
    a minimum and an ok/FAIL column."""
    lines = [f"{'channel':<16} {'VAF [%]':>8}" + (f" {'min [%]':>8}  ok" if min_vaf is not None else "")]
    for n, v in values.items():
        row = f"{n:<16} {v:8.2f}"
        if min_vaf is not None:
            m = float(min_vaf[n] if isinstance(min_vaf, dict) else min_vaf)
            row += f" {m:8.2f}  {'ok' if v >= m else 'FAIL'}"
        lines.append(row)
    return "\n".join(lines)


# --------------------------------------------------------------------------- trims
@dataclass(frozen=True)
class ChannelDeviation:
    """Deviation of the model from the reference points of one channel.

    ``x``: reference abscissae (e.g. airspeed), ``reference`` and ``model``
    (model interpolated there), ``deviation`` = model - reference, in ``unit``;
    ``max_abs``, ``rms``; ``max_pct``, ``rms_pct``: in percent of ``range``
    (actuator range) or, with ``relative=True``, of each reference value.
    """

    name: str
    unit: str
    x: np.ndarray
    reference: np.ndarray
    model: np.ndarray
    deviation: np.ndarray
    max_abs: float
    rms: float
    max_pct: float | None
    rms_pct: float | None
    range: float | None = None
    relative: bool = False


@dataclass(frozen=True)
class TrimComparison:
    """Per-channel deviations of model trims from reference trims (paper Tables 2-3 layout)."""

    channels: dict = field(default_factory=dict)
    x_name: str = "x"

    def __getitem__(self, name: str) -> ChannelDeviation:
        try:
            return self.channels[name]
        except KeyError:
            raise KeyError(f"no channel {name!r}; channels: {', '.join(self.channels)}") from None

    def table(self, tol: dict | None = None) -> str:
        """The deviation table; with ``tol`` (``{channel: max |deviation|}``) a limit and ok column."""
        head = (f"{'channel':<26} {'unit':<5} {'n':>3} {'max |dev|':>10} {'RMS':>8} "
                f"{'max %':>7} {'RMS %':>7}  {'% of':<10}")
        if tol:
            head += f" {'limit':>7}  ok"
        lines = [head]
        for n, c in self.channels.items():
            pct = ("reference" if c.relative else (f"{c.range:.4g}" if c.range else "-"))

            def f(v):
                return f"{v:7.2f}" if v is not None else f"{'-':>7}"
            row = (f"{n:<26} {c.unit:<5} {c.x.size:3d} {c.max_abs:10.3f} {c.rms:8.3f} "
                   f"{f(c.max_pct)} {f(c.rms_pct)}  {pct:<10}")
            if tol and n in tol:
                lim = tol[n]
                val = c.max_pct if c.relative else c.max_abs
                row += f" {lim:7.3g}  {'ok' if val <= lim else 'FAIL'}"
            lines.append(row)
        return "\n".join(lines)

    def to_dict(self) -> dict:
        """JSON-ready {channel: {unit, max_abs, rms, max_pct, rms_pct, points: [[x, ref, model]]}}."""
        out = {}
        for n, c in self.channels.items():
            out[n] = {"unit": c.unit, "max_abs": c.max_abs, "rms": c.rms, "max_pct": c.max_pct,
                      "rms_pct": c.rms_pct, "percent_of": "reference" if c.relative else c.range,
                      "points": [[float(a), float(b), float(m)]
                                 for a, b, m in zip(c.x, c.reference, c.model)]}
        return out

    def __str__(self) -> str:
        return self.table()


def trim_deviations(model: dict, reference: dict, *, ranges: dict | None = None,
                    relative: tuple = (), units: dict | None = None,
                    x_name: str = "x") -> TrimComparison:
    """Compare model trims with reference trim points channel by channel.

    Parameters
    ----------
    model : {channel: (x, y)}
        Model trims along ``x`` (e.g. airspeed), increasing; interpolated
        linearly at the reference abscissae, which must lie within the model's
        span (no extrapolation).
    reference : {channel: (x, y)}
        Reference points (e.g. flight test); only channels present in both
        are compared, and every reference channel must be in ``model``.
    ranges : {channel: float}, optional
        Actuator range of a channel (same unit): deviations in percent of it.
    relative : tuple of str
        Channels whose percent deviation is relative to each reference value
        (e.g. power).
    units : {channel: str}, optional
    """
    ranges = ranges or {}
    units = units or {}
    missing = [k for k in reference if k not in model]
    if missing:
        raise ValueError(f"model has no channel {', '.join(map(repr, missing))} of the reference")
    out = {}
    for name, (xr, yr) in reference.items():
        xm, ym = (np.asarray(v, dtype=float) for v in model[name])
        xr, yr = np.asarray(xr, dtype=float), np.asarray(yr, dtype=float)
        if xm.ndim != 1 or xm.shape != ym.shape or xm.size < 2 or not np.all(np.diff(xm) > 0):
            raise ValueError(f"model channel {name!r}: x must be increasing 1-D (n >= 2) with y of the same shape")
        if xr.shape != yr.shape or xr.ndim != 1 or xr.size < 1:
            raise ValueError(f"reference channel {name!r}: x and y must be 1-D of one length >= 1")
        if not (np.all(np.isfinite(ym)) and np.all(np.isfinite(yr))):
            raise ValueError(f"channel {name!r}: values must be finite")
        if xr.min() < xm[0] - 1e-9 or xr.max() > xm[-1] + 1e-9:
            raise ValueError(f"channel {name!r}: reference {x_name} spans [{xr.min():g}, {xr.max():g}], "
                             f"beyond the model's [{xm[0]:g}, {xm[-1]:g}] (rule: no extrapolation)")
        m = np.interp(xr, xm, ym)
        d = m - yr
        max_abs, rms = float(np.max(np.abs(d))), float(np.sqrt(np.mean(d * d)))
        rel = name in relative
        rng = ranges.get(name)
        max_pct: float | None
        rms_pct: float | None
        if rel:
            if np.any(yr == 0):
                raise ValueError(f"channel {name!r}: a relative deviation needs non-zero reference values")
            p = 100.0 * d / np.abs(yr)
            max_pct, rms_pct = float(np.max(np.abs(p))), float(np.sqrt(np.mean(p * p)))
        elif rng is not None:
            if not (np.isfinite(rng) and rng > 0):
                raise ValueError(f"ranges[{name!r}] must be > 0, got {rng!r}")
            max_pct, rms_pct = 100.0 * max_abs / rng, 100.0 * rms / rng
        else:
            max_pct = rms_pct = None
        out[name] = ChannelDeviation(name, units.get(name, ""), xr, yr, m, d, max_abs, rms, max_pct,
                                     rms_pct, rng, rel)
    return TrimComparison(out, x_name)
