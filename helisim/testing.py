"""pytest helpers for comparing helisim models with reference data in a user's own suite.

Assertions (plain functions, usable without the plugin)::

    from helisim.testing import assert_trim_close, assert_vaf, load_reference_csv

    assert_trim_close(model_trims, reference, tol={"theta_0": 1.5})   # per-channel table on failure
    assert_vaf(sim_history, reference_history, min_vaf=90.0, names=("p", "q"))

Fixtures for the built-in vehicles come with the opt-in plugin::

    pytest -p helisim.testing

which provides ``helisim_trex`` (the T-REX :class:`helisim.Helicopter`),
``helisim_bo105`` (the Bo-105, :func:`helisim.bo105.helicopter`) and
``helisim_trex_hover`` (the T-REX trimmed in hover at 30 m), all session-scoped.

The metrics themselves (VAF with the paper's floor, trim-table deviations,
resampling and alignment) are in :mod:`helisim.validation`.
"""
from __future__ import annotations

from .data import CsvTable, ReferenceDataError, read_csv
from .validation import format_vaf_table, trim_deviations, vaf_table

__all__ = ["assert_trim_close", "assert_vaf", "load_reference_csv", "ReferenceDataError",
           "CsvTable"]


def load_reference_csv(path, *, columns=None, numeric=(), allow_na: bool = False) -> CsvTable:
    """Read a reference CSV (``#`` comments, a header, data rows); errors name the file,
    line, data row and column.  A bare name reads a file shipped in :mod:`helisim.data`.
    See :func:`helisim.data.read_csv`."""
    return read_csv(path, columns=columns, numeric=numeric, allow_na=allow_na)


def _per_channel(value, names, what):
    if isinstance(value, dict):
        missing = [n for n in names if n not in value]
        if missing:
            raise ValueError(f"{what} has no entry for channel {', '.join(map(repr, missing))}")
        return {n: float(value[n]) for n in names}
    return {n: float(value) for n in names}


def assert_trim_close(model_trims: dict, reference: dict, tol, *, ranges: dict | None = None,
                      relative: tuple = (), units: dict | None = None, x_name: str = "x"):
    """Assert that model trims match reference trims channel by channel.

    ``model_trims`` and ``reference`` map channel names to ``(x, y)`` (e.g. airspeed and
    collective); the model is interpolated at the reference points
    (:func:`helisim.validation.trim_deviations`).  ``tol``: the largest allowed
    |model - reference| (one number or ``{channel: value}``) in the channel's unit, or in
    percent of the reference value for the ``relative`` channels.  On failure the
    AssertionError shows the whole per-channel table (max and RMS deviation, percent of
    ``ranges``) with an ok/FAIL column.  Returns the :class:`~helisim.validation.TrimComparison`.
    """
    cmp = trim_deviations(model_trims, reference, ranges=ranges, relative=relative, units=units,
                          x_name=x_name)
    tols = _per_channel(tol, list(cmp.channels), "tol")
    bad = []
    for n, c in cmp.channels.items():
        val = c.max_pct if c.relative else c.max_abs
        if not val <= tols[n]:
            bad.append(n)
    if bad:
        raise AssertionError(f"trims differ from the reference in {', '.join(bad)}:\n{cmp.table(tols)}")
    return cmp


def assert_vaf(sim, ref, min_vaf, *, names=None, dt: float | None = None) -> dict:
    """Assert that the VAF of ``sim`` against ``ref`` is at least ``min_vaf`` [%] per channel.

    ``sim``, ``ref``: :class:`helisim.TimeHistory` objects or mappings ``name -> (t, y)``;
    they are aligned on their common time span (:func:`helisim.validation.align`).
    ``names``: channels (default: those in both).  ``min_vaf``: one number or
    ``{channel: value}``.  On failure the AssertionError shows the per-channel VAF table.
    Returns ``{channel: VAF}``.
    """
    if names is None:
        na = sim.state_names if hasattr(sim, "state_names") else tuple(sim)
        nb = set(ref.state_names if hasattr(ref, "state_names") else ref)
        names = tuple(n for n in na if n in nb)
    names = tuple(names)
    if not names:
        raise ValueError("no channels to compare: give names=... or histories with common channels")
    values = vaf_table(ref, sim, names, dt=dt)
    mins = _per_channel(min_vaf, names, "min_vaf")
    bad = [n for n in names if not values[n] >= mins[n]]
    if bad:
        raise AssertionError(f"VAF below the minimum in {', '.join(bad)}:\n"
                             + format_vaf_table(values, mins))
    return values


# ------------------------------------------------- opt-in pytest plugin: fixtures
try:
    import pytest
except ImportError:   # pragma: no cover - the assertions above work without pytest
    pytest = None  # type: ignore[assignment]

if pytest is not None:
    @pytest.fixture(scope="session")
    def helisim_trex():
        """The built-in Align T-REX (paper Table 1)."""
        from .helicopter import Helicopter

        return Helicopter()

    @pytest.fixture(scope="session")
    def helisim_bo105():
        """The built-in MBB Bo-105 (Padfield's data, helisim.bo105)."""
        from . import bo105

        return bo105.helicopter()

    @pytest.fixture(scope="session")
    def helisim_trex_hover(helisim_trex):
        """The T-REX trimmed in hover at 30 m (a :class:`helisim.TrimResult`)."""
        return helisim_trex.trim(altitude=30.0)

