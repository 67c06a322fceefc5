"""Argument checks shared by the Python facade: strict types, messages naming the argument.

A bool is never taken for a number, a str never for a number or a bool, and
NumPy's own errors (e.g. ``np.isfinite(None)``) never reach the user.
"""
from __future__ import annotations

import numbers

import numpy as np


def real(name: str, value, *, finite: bool = True) -> float:
    """``value`` as a float: a real number (int, float, NumPy real scalar; not bool,
    str or complex), finite unless ``finite=False``; TypeError/ValueError naming ``name``."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Real):
        raise TypeError(f"argument '{name}' must be a real number, got {value!r} ({type(value).__name__})")
    try:
        v = float(value)
    except OverflowError:
        raise ValueError(f"argument '{name}' must be finite, got {value!r}") from None
    if finite and not np.isfinite(v):
        raise ValueError(f"argument '{name}' must be finite, got {value!r}")
    return v


def integer(name: str, value, lo: int | None = None, hi: int | None = None) -> int:
    """``value`` as an int (Python or NumPy integer; not bool or float) in ``lo..hi``."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (numbers.Integral, np.integer)):
        raise TypeError(f"argument '{name}' must be an int, got {value!r} ({type(value).__name__})")
    v = int(value)
    if (lo is not None and v < lo) or (hi is not None and v > hi):
        lo_s = "" if lo is None else str(lo)
        hi_s = "" if hi is None else str(hi)
        raise ValueError(f"argument '{name}' must be an int in {lo_s}..{hi_s}, got {v}")
    return v


def boolean(name: str, value) -> bool:
    """``value`` as a bool: only True or False (Python's or NumPy's), never a truthy str or number."""
    if not isinstance(value, (bool, np.bool_)):
        raise TypeError(f"argument '{name}' must be True or False, got {value!r} ({type(value).__name__})")
    return bool(value)


def vector(name: str, value, n: int) -> np.ndarray:
    """``value`` as a finite float64 array of shape (n,)."""
    try:
        a = np.asarray(value)
    except Exception as e:  # ragged nesting and the like
        raise TypeError(f"argument '{name}' must be {n} real numbers ({e})") from None
    if a.dtype.kind not in "iuf" or a.dtype == np.bool_:
        raise TypeError(f"argument '{name}' must be {n} real numbers, got dtype {a.dtype}")
    if a.shape != (n,):
        raise ValueError(f"argument '{name}' must have shape ({n},), got {a.shape}")
    a = a.astype(float)
    if not np.all(np.isfinite(a)):
        raise ValueError(f"argument '{name}' must be finite, got {value!r}")
    return a
