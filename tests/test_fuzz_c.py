"""The libFuzzer harness over the C entry points (tests/fuzz/fuzz_core.c), run for a
bounded time through tools/fuzz.sh: no crash, no sanitizer report, no broken
contract.  ``HELISIM_FUZZ_SECONDS`` sets the time (default 45 s); for long runs
by hand call ``tools/fuzz.sh SECONDS WORKDIR`` directly."""
from __future__ import annotations

import os
import re
import shutil
import subprocess

import pytest

from cbuild import ROOT

SECONDS = int(os.environ.get("HELISIM_FUZZ_SECONDS", "45"))


def _libfuzzer_available() -> bool:
    clang = shutil.which(os.environ.get("CLANG", "clang"))
    if clang is None:
        return False
    lib = subprocess.run([clang, "-print-file-name=libclang_rt.fuzzer-x86_64.a"],
                         capture_output=True, text=True).stdout.strip()
    return os.path.isabs(lib) and os.path.exists(lib)


@pytest.mark.skipif(not _libfuzzer_available(),
                    reason="clang with libFuzzer is not installed (tools/install_clang.sh installs it; CI runs it)")
def test_libfuzzer_finds_no_crash_in_the_c_core(tmp_path, record_property):
    proc = subprocess.run([str(ROOT / "tools" / "fuzz.sh"), str(SECONDS), str(tmp_path)],
                          capture_output=True, text=True, timeout=SECONDS + 900)
    text = proc.stdout + proc.stderr
    crashes = sorted(p.name for p in tmp_path.glob("crash-*")) + sorted(p.name for p in tmp_path.glob("timeout-*"))
    assert proc.returncode == 0 and not crashes, text[-6000:]
    m = re.search(r"stat::number_of_executed_units:\s*(\d+)", text)
    assert m is not None, text[-3000:]
    runs = int(m.group(1))
    record_property("fuzz_executions", runs)
    print(f"libFuzzer: {runs} executions in {SECONDS} s")
    # at least a few hundred inputs even on a loaded machine (about 50/s under ASan here)
    assert runs >= 5 * SECONDS
