#!/usr/bin/env bash
# Installs dependencies if missing, builds, and runs every test with CTest.
# Exits non-zero on any failure. SP_SANITIZE=1 runs the same tests under ASan + UBSan,
# SP_TSAN=1 under ThreadSanitizer.
set -euo pipefail
cd "$(dirname "$0")/.."

scripts/install-deps.sh
# Every test runs, so what the browser test (Chromium, Node, three.js from web/package-lock.json)
# and the FreeCAD add-on tests (freecadcmd, xvfb-run) need is installed too, and a missing piece
# fails the configure step (SP_REQUIRE_BROWSER, SP_REQUIRE_FREECAD).
scripts/install-deps.sh --browser --freecad
export SP_REQUIRE_BROWSER=${SP_REQUIRE_BROWSER:-1}
export SP_REQUIRE_FREECAD=${SP_REQUIRE_FREECAD:-1}
dir=$(scripts/build.sh | tail -n 1)
# The commands the docs show select registered tests and name files that exist (a doc's ctest -R
# that matches nothing would otherwise pass, reporting no test). Needs the benchmarks' tests, so
# only in a build with bench/ and no sanitizer.
if [[ "${SP_SANITIZE:-0}" != "1" && "${SP_TSAN:-0}" != "1" && "${SP_BUILD_BENCH:-1}" != "0" ]]; then
  python3 scripts/check-docs.py --build "$dir"
fi
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
# Leaks inside Debian's uninstrumented libraries (libzip under lib3mf) are suppressed, ours are not.
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$PWD/tests/sanitizers/lsan.supp}
# SP_TSAN=1: races inside Debian's uninstrumented libraries are suppressed, ours are not.
export TSAN_OPTIONS=${TSAN_OPTIONS:-halt_on_error=1 second_deadlock_stack=1 suppressions=$PWD/tests/sanitizers/tsan.supp}
# The FreeCAD add-on test (label freecad) and the heavy end-to-end tests (label heavy: the
# 1M-face upload) run once, in the plain pass: the sanitizer pass would only repeat them against
# an instrumented server that the other tests already exercise.
# The STEP / 3MF command-line and service tests (cad.CadCli, cad.StepSubprocess, server.StepRpc)
# run once too: they drive the binaries and OpenCASCADE (uninstrumented) in child processes, and
# the code they reach is run under the sanitizers by cad_test and fuzz_replay_test.
exclude=()
if [[ "${SP_SANITIZE:-0}" == "1" ]]; then
  exclude=(-LE "freecad|heavy" -E '^(cad\.CadCli|cad\.StepSubprocess|server\.StepRpc)\.')
fi
ctest --test-dir "$dir" --output-on-failure --no-tests=error -j"${SP_JOBS:-2}" --timeout 1200 "${exclude[@]}"

# A short libFuzzer pass over every target (scripts/fuzz.sh) when clang is installed:
# SP_FUZZ_SECONDS per target (default 20; 0 skips it, which this line then says).
fuzz_seconds=${SP_FUZZ_SECONDS:-20}
if [[ "$fuzz_seconds" != "0" ]] && command -v clang++ >/dev/null; then
  scripts/fuzz.sh "$fuzz_seconds"
else
  echo "test.sh: fuzz pass not run (SP_FUZZ_SECONDS=$fuzz_seconds, clang++: $(command -v clang++ || echo none))"
fi
