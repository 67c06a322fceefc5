"""Compile C programs and shared libraries from the repository's C sources, for tests.

The tests build small C programs (the public C example, C-level error-path
checks, harnesses for internal C functions) straight from ``csrc/`` with the
project's strict warning flags, so that the C core is exercised without Python
in between.  LAPACKE comes from the pinned ``scipy-openblas32`` wheel, exactly
as in the package build.
"""
from __future__ import annotations

import os
import re
import shutil
import subprocess
import sysconfig
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
CSRC = ROOT / "csrc"



def core_cflags() -> list[str]:
    """The core library's own compile flags, read from its ``c_args`` in meson.build
    (``lapacke_args + [...]``: -fno-math-errno, -fno-trapping-math, -ffp-contract=off),
    so that the tests' and the fuzz harness's builds compute what the package computes."""
    text = (ROOT / "meson.build").read_text()
    block = re.search(r"core_lib\s*=\s*static_library\(.*?c_args:\s*lapacke_args\s*\+\s*\[(.*?)\]",
                      text, re.S)
    if block is None:
        raise RuntimeError("meson.build has no core_lib c_args: lapacke_args + [...] list")
    return re.findall(r"'([^']+)'", block.group(1))


# The project's warning policy (DESIGN.md Section 3): any warning fails; the
# core's own flags as the package build has them.
STRICT_FLAGS = ["-std=c11", "-O2", *core_cflags(), "-Wall", "-Wextra", "-Wpedantic", "-Werror"]


def compiler() -> str | None:
    """The C compiler the tests use: $CC, else the one Python was built with, else cc."""
    for cand in (os.environ.get("CC"), sysconfig.get_config_var("CC"), "cc", "gcc"):
        if cand:
            exe = cand.split()[0]
            if shutil.which(exe):
                return exe
    return None


def openblas_flags() -> tuple[list[str], list[str]]:
    """Compile and link flags for LAPACKE from scipy-openblas32 (with an rpath)."""
    import scipy_openblas32 as ob

    cflags = [f"-I{ob.get_include_dir()}", "-DHS_SCIPY_OPENBLAS=1"]
    libdir = ob.get_lib_dir()
    lflags = [f"-L{libdir}", f"-Wl,-rpath,{libdir}", f"-l{ob.get_library()}", "-lm", "-pthread"]
    return cflags, lflags


def core_sources() -> list[Path]:
    """The C files of the core library, read from ``core_sources`` in meson.build (one list)."""
    text = (ROOT / "meson.build").read_text()
    block = re.search(r"core_sources\s*=\s*files\((.*?)\)", text, re.S)
    if block is None:
        raise RuntimeError("meson.build has no core_sources = files(...) list")
    return [ROOT / name for name in re.findall(r"'([^']+\.c)'", block.group(1))]


def build(out: Path, sources: list[Path], *, shared: bool = False,
          extra_cflags: list[str] | None = None) -> Path:
    """Compile ``sources`` (plus nothing else) into ``out``; raise with the compiler output on failure."""
    cc = compiler()
    if cc is None:
        raise RuntimeError("no C compiler found (set $CC)")
    cflags, lflags = openblas_flags()
    cmd = [cc, *STRICT_FLAGS, f"-I{CSRC / 'include'}", f"-I{CSRC}", *cflags,
           *(extra_cflags or [])]
    if shared:
        cmd += ["-shared", "-fPIC"]
    cmd += [str(s) for s in sources] + ["-o", str(out)] + lflags
    proc = subprocess.run(cmd, capture_output=True, text=True)
    if proc.returncode != 0:
        raise RuntimeError(f"compile failed: {' '.join(cmd)}\n{proc.stdout}\n{proc.stderr}")
    if proc.stderr.strip():
        raise RuntimeError(f"compiler printed diagnostics:\n{proc.stderr}")
    return out


def build_extension(out_dir: Path, *, extra_cflags: list[str] | None = None) -> Path:
    """Compile the binding ``helisim._core`` from ``csrc/`` (the core sources and
    csrc/python/coremodule.c) into ``out_dir/helisim/`` beside a copy of the
    Python package, so that ``PYTHONPATH=out_dir`` imports this build instead of
    the installed one (e.g. an AddressSanitizer build).  Returns the module path."""
    import numpy

    pkg = out_dir / "helisim"
    shutil.copytree(ROOT / "helisim", pkg, ignore=shutil.ignore_patterns("__pycache__", "_core*"),
                    dirs_exist_ok=True)
    target = pkg / ("_core" + sysconfig.get_config_var("EXT_SUFFIX"))
    flags = ["-isystem", sysconfig.get_paths()["include"], "-isystem", numpy.get_include(), "-pthread",
             *(extra_cflags or [])]
    return build(target, core_sources() + [CSRC / "python" / "coremodule.c"], shared=True,
                 extra_cflags=flags)
