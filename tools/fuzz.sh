#!/usr/bin/env bash
# Build the libFuzzer harness tests/fuzz/fuzz_core.c over the C core with
# AddressSanitizer and UndefinedBehaviorSanitizer (clang) and run it.
#
#   tools/fuzz.sh [SECONDS] [WORKDIR]     default 60 s, WORKDIR a temporary folder
#
# FUZZ_RUNS=N stops after N inputs instead (SECONDS stays a cap) and FUZZ_SEED=S
# fixes libFuzzer's seed (default 0: a random seed), for reproducible runs.
# PYTHON: an interpreter with scipy-openblas32 (default .venv/bin/python).
#
# CI runs it for a bounded time (tests/test_fuzz_c.py); run it for hours by
# hand, e.g. `tools/fuzz.sh 3600 /tmp/hsfuzz` (the corpus in WORKDIR/corpus
# is kept and grows between runs).  Prints libFuzzer's final statistics,
# among them stat::number_of_executed_units (executions in this run), and
# exits non-zero on any crash, sanitizer report or broken contract (the
# reproducer is written to WORKDIR/crash-*).  Needs clang with libFuzzer:
# on Debian, tools/install_clang.sh.
set -euo pipefail
cd "$(dirname "$0")/.."
SECONDS_TO_RUN="${1:-60}"
WORK="${2:-$(mktemp -d -t hsfuzz.XXXXXX)}"
CLANG="${CLANG:-clang}"
PY="${PYTHON:-$( [ -x .venv/bin/python ] && echo .venv/bin/python || echo python3 )}"
command -v "$CLANG" >/dev/null || { echo "tools/fuzz.sh: $CLANG not found (tools/install_clang.sh)" >&2; exit 2; }
mkdir -p "$WORK/corpus"
# LAPACKE from the pinned scipy-openblas32 wheel, as in the package build
read -r OB_INC OB_LIB OB_NAME < <("$PY" -c 'import scipy_openblas32 as s; print(s.get_include_dir(), s.get_lib_dir(), s.get_library())')
# the core's sources and its own compile flags (-ffp-contract=off, ...), read
# from meson.build as the tests' builds read them (tests/cbuild.py): the
# harness fuzzes the arithmetic the package ships
SRCS=$("$PY" -c 'import sys; sys.path.insert(0, "tests"); import cbuild; print(" ".join(str(p.relative_to(cbuild.ROOT)) for p in cbuild.core_sources()))')
CORE_FLAGS=$("$PY" -c 'import sys; sys.path.insert(0, "tests"); import cbuild; print(" ".join(cbuild.core_cflags()))')
"$CLANG" -std=c11 -O1 -g -fno-omit-frame-pointer $CORE_FLAGS -Wall -Wextra -Werror \
    -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all \
    -Icsrc/include -Icsrc -I"$OB_INC" -DHS_SCIPY_OPENBLAS=1 \
    $SRCS tests/fuzz/fuzz_core.c -o "$WORK/fuzz_core" \
    -L"$OB_LIB" -Wl,-rpath,"$OB_LIB" -l"$OB_NAME" -lm
# seeds: one input per entry point, so that every branch is reached from the start
"$PY" - "$WORK/corpus" <<'PYEOF'
import sys, pathlib
d = pathlib.Path(sys.argv[1])
for op in range(6 * 3 * 2):
    o = (op % 6) | ((op // 6) % 3) << 4 | (op // 18) << 3
    (d / f"seed-{op:02d}").write_bytes(bytes([o]) + bytes(range(1, 64)))
PYEOF
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
cd "$WORK"
exec ./fuzz_core -max_total_time="$SECONDS_TO_RUN" -runs="${FUZZ_RUNS:--1}" -seed="${FUZZ_SEED:-0}" \
    -timeout=10 -rss_limit_mb=2048 -max_len=256 -print_final_stats=1 -artifact_prefix="$WORK/" corpus
