#!/usr/bin/env bash
# What the CLI's linked libraries cost at start and in a small plan (docs/PERFORMANCE.md, "The
# CLI's start"): peak RSS and CPU of `plan missing.stl` (the start alone) and of a plan of
# examples/block_featuretype.stl, as built, and with the STEP worker's OpenCASCADE libraries
# preloaded (what linking OpenCASCADE into the CLI would cost).
#   bench/plan/cli_start_memory.sh [BUILD_DIR] [RUNS]
# Defaults: build/, 5 runs of each, interleaved.
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${1:-build}
runs=${2:-5}
cli=$build/client/setup-planner
occt=$(ldd "$build/app/setup-planner-step-worker" | grep -o '/[^ ]*libTK[^ ]*' | tr '\n' ' ')
measure() {  # LABEL PRELOAD ARGS...
  local label=$1 preload=$2
  shift 2
  LD_PRELOAD="$preload" /usr/bin/time -f "$label: %e s wall, %U s user, %S s sys, %M KB peak" "$cli" "$@" \
    >/dev/null 2>"$work/err" || true
  tail -n 1 "$work/err"
}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
part=(plan examples/block_featuretype.stl --weld-tolerance 1e-6 --tool-radius 0.5)
for ((i = 0; i < runs; ++i)); do
  measure "start alone" "" plan "$work/missing.stl"
  measure "start alone, OpenCASCADE preloaded" "$occt" plan "$work/missing.stl"
  measure "block plan" "" "${part[@]}"
  measure "block plan, OpenCASCADE preloaded" "$occt" "${part[@]}"
done
