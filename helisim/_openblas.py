"""The LAPACKE/OpenBLAS copy that travels inside the package, kept single-threaded.

The default build links ``helisim._core`` against the ``scipy_``-prefixed
OpenBLAS of the pinned ``scipy-openblas32`` wheel and installs that library
inside the package: ``helisim/libscipy_openblas.so`` beside the extension
(source installs, RUNPATH ``$ORIGIN``), or ``helisim.libs/`` in a wheel
repaired by ``auditwheel``.  The wheel ``scipy-openblas32`` is therefore a
build requirement only.  Its symbols are prefixed, so it coexists with the
OpenBLAS copies of NumPy and SciPy.

The core's matrices are tiny (at most a few dozen rows), so a thread pool
only costs: :func:`load_core` imports the extension with
``OPENBLAS_NUM_THREADS=1`` in the environment, so the library creates no
worker threads when it loads (the environment is restored afterwards, and
NumPy is imported first, so NumPy's own OpenBLAS is unaffected), then also
sets the count to one through ``scipy_openblas_set_num_threads``.  A build
against a system LAPACKE (``-Dlapacke=system``) has no bundled copy, and
nothing is done.
"""
from __future__ import annotations

import ctypes
import glob
import importlib
import os
import sys
from types import ModuleType

_PKG = os.path.dirname(os.path.abspath(__file__))


def library_path() -> str | None:
    """Path of the bundled OpenBLAS library, or None (system-LAPACKE build).

    In an editable install, the library of the scipy-openblas32 build requirement."""
    for pattern in (os.path.join(_PKG, "libscipy_openblas*.so*"),
                    os.path.join(os.path.dirname(_PKG), "helisim.libs", "libscipy_openblas*.so*")):
        found = sorted(glob.glob(pattern))
        if found:
            return found[0]
    ob = sys.modules.get("scipy_openblas32")  # imported by _preload_build_requirement
    if ob is not None:
        return os.path.join(ob.get_lib_dir(), f"lib{ob.get_library()}.so")
    return None


def _library() -> ctypes.CDLL | None:
    path = library_path()
    return None if path is None else ctypes.CDLL(path)


def num_threads() -> int | None:
    """Threads the bundled OpenBLAS uses (None without a bundled copy)."""
    lib = _library()
    return None if lib is None else int(lib.scipy_openblas_get_num_threads())


def _preload_build_requirement() -> None:
    """Editable installs: the extension lives in meson's build folder, without the
    bundled copy beside it; load the library from the scipy-openblas32 build
    requirement (same soname), so that the extension's dependency resolves to it."""
    try:
        import scipy_openblas32  # type: ignore[import-untyped]
    except ImportError:
        raise ImportError("helisim._core cannot find libscipy_openblas.so: reinstall helisim, or for an "
                          "editable install, install its build requirements (see README)") from None
    path = os.path.join(scipy_openblas32.get_lib_dir(), f"lib{scipy_openblas32.get_library()}.so")
    ctypes.CDLL(path, mode=ctypes.RTLD_GLOBAL)


def load_core() -> ModuleType:
    """Import and return ``helisim._core`` with its OpenBLAS limited to one thread."""
    import numpy  # noqa: F401  (NumPy's OpenBLAS loads before the variable is set)

    saved = os.environ.get("OPENBLAS_NUM_THREADS")
    os.environ["OPENBLAS_NUM_THREADS"] = "1"
    try:
        try:
            core = importlib.import_module("helisim._core")
        except ImportError as e:
            if "libscipy_openblas" not in str(e):
                raise
            _preload_build_requirement()
            core = importlib.import_module("helisim._core")
    finally:
        if saved is None:
            del os.environ["OPENBLAS_NUM_THREADS"]
        else:
            os.environ["OPENBLAS_NUM_THREADS"] = saved
    lib = _library()
    if lib is not None:
        lib.scipy_openblas_set_num_threads(1)
    return core
