#!/usr/bin/env bash
# Install clang with libFuzzer and the sanitizer runtimes from Debian's packages
# (for tools/fuzz.sh and tests/test_fuzz_c.py).  CI (.ci/run, as root) calls it
# before the tests; harmless when clang is already there.
set -euo pipefail
if command -v clang >/dev/null && [ -n "$(clang -print-file-name=libclang_rt.fuzzer-x86_64.a | grep /)" ] \
    && [ -f "$(clang -print-file-name=libclang_rt.fuzzer-x86_64.a)" ]; then
    exit 0
fi
export DEBIAN_FRONTEND=noninteractive
apt-get update -q
apt-get install -y -q clang
ver=$(clang --version | sed -n 's/.*clang version \([0-9]*\).*/\1/p' | head -1)
apt-get install -y -q "libclang-rt-${ver}-dev" || true   # Debian >= 12 splits libFuzzer out
