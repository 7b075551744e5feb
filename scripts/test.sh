#!/usr/bin/env bash
# Installs dependencies if missing, builds, and runs every test with CTest.
# Exits non-zero on any failure. SP_SANITIZE=1 runs the same tests under ASan + UBSan,
# SP_TSAN=1 under ThreadSanitizer.
set -euo pipefail
cd "$(dirname "$0")/.."

scripts/install-deps.sh
# Every test runs, so what the browser test (Chromium, Node, three.js from web/package-lock.json)
# and the FreeCAD add-on test need is installed too, and a missing piece fails the build.
scripts/install-deps.sh --browser --freecad
export SP_REQUIRE_BROWSER=${SP_REQUIRE_BROWSER:-1}
dir=$(scripts/build.sh | tail -n 1)
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
# Leaks inside Debian's uninstrumented libraries (libzip under lib3mf) are suppressed, ours are not.
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$PWD/tests/sanitizers/lsan.supp}
# SP_TSAN=1: races inside Debian's uninstrumented libraries are suppressed, ours are not.
export TSAN_OPTIONS=${TSAN_OPTIONS:-halt_on_error=1 second_deadlock_stack=1 suppressions=$PWD/tests/sanitizers/tsan.supp}
# The FreeCAD add-on test (label freecad) and the heavy end-to-end tests (label heavy: the
# 1M-face upload) run once, in the plain pass: the sanitizer pass would only repeat them against
# an instrumented server that the other tests already exercise.
# The STEP / 3MF command-line and service tests (CadCli, StepRpc, StepSubprocess) run once too:
# they drive the binaries and OpenCASCADE (uninstrumented) in child processes, and the code they
# reach is run under the sanitizers by cad_test and fuzz_replay_test.
exclude=()
if [[ "${SP_SANITIZE:-0}" == "1" ]]; then
  exclude=(-LE "freecad|heavy" -E '^(CadCli|StepRpc|StepSubprocess)\.')
fi
ctest --test-dir "$dir" --output-on-failure -j"${SP_JOBS:-2}" --timeout 1200 "${exclude[@]}"

# A short libFuzzer pass over every target (scripts/fuzz.sh) when clang is installed:
# SP_FUZZ_SECONDS per target (default 20; 0 skips it, which this line then says).
fuzz_seconds=${SP_FUZZ_SECONDS:-20}
if [[ "$fuzz_seconds" != "0" ]] && command -v clang++ >/dev/null; then
  scripts/fuzz.sh "$fuzz_seconds"
else
  echo "test.sh: fuzz pass not run (SP_FUZZ_SECONDS=$fuzz_seconds, clang++: $(command -v clang++ || echo none))"
fi
