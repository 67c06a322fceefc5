"""The libFuzzer harness over the C entry points (tests/fuzz/fuzz_core.c), run
through tools/fuzz.sh for a fixed number of inputs from a fixed seed (so that a
CI run is reproducible; HELISIM_FUZZ_RUNS, default 3000, and a time cap
HELISIM_FUZZ_SECONDS, default 120 s): no crash, no sanitizer report, no broken
contract.  For long runs by hand call ``tools/fuzz.sh SECONDS WORKDIR``."""
from __future__ import annotations

import os
import re
import shutil
import subprocess

import pytest

from cbuild import ROOT

SECONDS = int(os.environ.get("HELISIM_FUZZ_SECONDS", "120"))
RUNS = int(os.environ.get("HELISIM_FUZZ_RUNS", "3000"))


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
    env = {**os.environ, "FUZZ_RUNS": str(RUNS), "FUZZ_SEED": "1"}
    proc = subprocess.run([str(ROOT / "tools" / "fuzz.sh"), str(SECONDS), str(tmp_path)],
                          capture_output=True, text=True, timeout=SECONDS + 900, env=env)
    text = proc.stdout + proc.stderr
    crashes = sorted(p.name for p in tmp_path.glob("crash-*")) + sorted(p.name for p in tmp_path.glob("timeout-*"))
    assert proc.returncode == 0 and not crashes, text[-6000:]
    m = re.search(r"stat::number_of_executed_units:\s*(\d+)", text)
    assert m is not None, text[-3000:]
    runs = int(m.group(1))
    record_property("fuzz_executions", runs)
    print(f"libFuzzer: {runs} executions")
    # every input ran unless the time cap stopped it first (about 20-50 inputs/s under
    # ASan on this loaded 2-core machine): at least a few hundred in any case
    assert runs >= min(RUNS, 300)
