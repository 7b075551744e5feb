#!/usr/bin/env bash
# ThreadSanitizer pass over the code that runs threads: builds build-tsan/ (SP_TSAN=1
# scripts/build.sh, only the binaries below) and runs their tests with the suppressions of
# tests/sanitizers/tsan.supp (Debian's uninstrumented libraries; races in project code are not
# suppressed). Exits non-zero on any report or failure.
#   server_test, server_mhp_test, server_plan_test  the gRPC server: worker pool, reactors,
#                  admission, cancellation, shutdown, uploads
#   plan_test, plan_cancel_test  the pipeline's parallel stages (oneTBB) and a cancel from another thread
#   mhp_test       the parallel sweep
#   common_test    the stop token and the parallel selection
#   mesh_test, visibility_test  the parallel mesh loading, scene build and ray casting
# Usage: scripts/tsan.sh [extra ctest arguments]
set -euo pipefail
cd "$(dirname "$0")/.."

start=$(date +%s)
binaries=(server_test server_mhp_test server_plan_test plan_test plan_cancel_test mhp_test common_test mesh_test
  visibility_test)
# halt_on_error: the first report fails its test. second_deadlock_stack: both stacks of a
# lock-order inversion. Set before the build: the build runs every binary once to list its tests.
export TSAN_OPTIONS=${TSAN_OPTIONS:-halt_on_error=1 second_deadlock_stack=1 suppressions=$PWD/tests/sanitizers/tsan.supp}
dir=$(SP_TSAN=1 SP_BUILD_BENCH=0 SP_TARGETS="${binaries[*]}" scripts/build.sh | tail -n 1)
built=$(date +%s)
ctest --test-dir "$dir" --output-on-failure --no-tests=error -j"${SP_JOBS:-2}" --timeout 1800 \
  -R '^(server|plan|mhp|common|mesh|visibility)\.' "$@"
echo "tsan.sh: build $((built - start)) s, tests $(($(date +%s) - built)) s"
