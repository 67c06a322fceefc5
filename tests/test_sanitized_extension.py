"""A part of the Python suite on an AddressSanitizer + UBSan build of the extension.

The binding and the C core are compiled with ``-fsanitize=address,undefined``
into a private folder (tests/cbuild.py ``build_extension``) and the fuzz
suite, the thread stress test, the envelope tests and the input-checking tests
run against it in a child pytest with the sanitizer runtime preloaded (the
Python interpreter itself is not instrumented).  Any sanitizer report fails
the test.  Bounded: a few minutes on a loaded 2-core machine.
"""
from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from cbuild import ROOT, build_extension, compiler

#: The tests run on the sanitized build (the C-program tests of these files are
#: deselected: they build their own sanitized programs elsewhere).
SUBSET = ["tests/test_fuzz_api.py", "tests/test_thread_stress.py", "tests/test_envelope.py",
          "tests/test_inputs.py"]

SAN_FLAGS = ["-O1", "-g", "-fno-omit-frame-pointer", "-fsanitize=address,undefined",
             "-fno-sanitize-recover=all"]


def _runtime(name: str) -> str | None:
    cc = compiler()
    if cc is None:
        return None
    out = subprocess.run([cc, f"-print-file-name={name}"], capture_output=True, text=True).stdout.strip()
    return out if os.path.isabs(out) and os.path.exists(out) else None


@pytest.fixture(scope="module")
def sanitized(tmp_path_factory):
    asan, ubsan = _runtime("libasan.so"), _runtime("libubsan.so")
    if compiler() is None or asan is None or ubsan is None:
        pytest.skip(f"no C compiler with the ASan/UBSan runtimes here (compiler {compiler()!r}, "
                    f"libasan {asan!r}, libubsan {ubsan!r})")
    out = tmp_path_factory.mktemp("asan_ext")
    build_extension(out, extra_cflags=SAN_FLAGS)
    env = {**os.environ, "PYTHONPATH": str(out), "LD_PRELOAD": f"{asan}:{ubsan}",
           # CPython's own allocations are not freed at exit: leak checking off
           "ASAN_OPTIONS": "detect_leaks=0:abort_on_error=1:halt_on_error=1",
           "UBSAN_OPTIONS": "print_stacktrace=1:halt_on_error=1",
           "PYTHONDONTWRITEBYTECODE": "1"}
    return out, env


def test_the_child_imports_the_sanitized_build(sanitized):
    out, env = sanitized
    proc = subprocess.run([sys.executable, "-c", "import helisim._core as c; print(c.__file__)"],
                          capture_output=True, text=True, env=env, cwd=out, timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert Path(proc.stdout.strip()).is_relative_to(out), proc.stdout


def test_python_suite_subset_under_address_and_ub_sanitizers(sanitized):
    out, env = sanitized
    # the venv's pytest script (not `python -m pytest`, which would put the source
    # tree's helisim/ without its extension first on sys.path)
    pytest_exe = Path(sys.executable).with_name("pytest")
    cmd = [str(pytest_exe), "-q", "-p", "no:randomly", "-p", "no:cacheprovider", "-x",
           "-k", "not from_c", *SUBSET]
    proc = subprocess.run(cmd, capture_output=True, text=True, env=env, cwd=ROOT, timeout=1500)
    text = proc.stdout + proc.stderr
    assert "ERROR: AddressSanitizer" not in text and "runtime error:" not in text, text[-8000:]
    assert proc.returncode == 0, text[-8000:]
    assert " passed" in proc.stdout and " failed" not in proc.stdout
