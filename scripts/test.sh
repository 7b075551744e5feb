#!/usr/bin/env bash
# Installs dependencies if missing, builds, and runs every test with CTest.
# Exits non-zero on any failure. SP_SANITIZE=1 runs the same tests under ASan + UBSan.
set -euo pipefail
cd "$(dirname "$0")/.."

scripts/install-deps.sh
dir=$(scripts/build.sh | tail -n 1)
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
ctest --test-dir "$dir" --output-on-failure -j"${SP_JOBS:-2}" --timeout 1200
