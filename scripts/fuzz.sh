#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/) with clang, ASan and UBSan in build-fuzz/ and runs each
# one for SECONDS (default 30). Usage: scripts/fuzz.sh [SECONDS] [TARGET ...]
# Targets: stl_ascii stl_binary obj ply off mhp_json plan_request step threemf (default: all).
# The step target starts a child process and runs OpenCASCADE on every input (a tenth of a second
# to a second each) and threemf unzips a package: with a run count (SP_FUZZ_RUNS) they do at most
# SP_FUZZ_STEP_RUNS (default 30) and SP_FUZZ_3MF_RUNS (default 5000) runs.
# Seeds: fuzz_make_seeds (generated parts), the real parts in examples/, and fuzz/corpus/<target>/:
# a small part of what long runs grew (minimised, small files), so a run starts from the coverage
# earlier runs reached. The growing corpus stays in build-fuzz/corpus/<target>/. A crash leaves
# build-fuzz/artifacts/<target>/crash-*, makes this script exit 1, and is to be kept as
# tests/data/fuzz/<target>/<name> once fixed (tests/fuzz replays every file there and in
# fuzz/corpus/).
# SP_FUZZ_KEEP=1 then merges each target's grown corpus into fuzz/corpus/<target>/ (libFuzzer
# -merge=1 keeps only inputs that add coverage; files above SP_FUZZ_KEEP_BYTES, default 2048, are
# left out so the folder stays small).
set -euo pipefail
cd "$(dirname "$0")/.."

seconds=${1:-30}
shift || true
targets=("$@")
if [[ ${#targets[@]} -eq 0 ]]; then
  targets=(stl_ascii stl_binary obj ply off mhp_json plan_request step threemf)
fi
dir=${SP_FUZZ_BUILD_DIR:-build-fuzz}

if ! command -v clang++ >/dev/null; then
  echo "fuzz.sh: clang++ not found (apt-get install clang)" >&2
  exit 2
fi
# Line tables only (-g1): what a crash's stack trace reads.
CC=clang CXX=clang++ cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSP_BUILD_FUZZ=ON \
  -DSP_SANITIZE=ON -DSP_BUILD_TESTS=OFF -DSP_BUILD_BENCH=OFF "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O2 -g1 -DNDEBUG" >&2
build=(fuzz_make_seeds)
for t in "${targets[@]}"; do build+=("fuzz_$t"); done
cmake --build "$dir" -j"${SP_JOBS:-2}" --target "${build[@]}" >&2

rm -rf "$dir/seeds"
"$dir/fuzz/fuzz_make_seeds" "$dir/seeds"

export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$PWD/tests/sanitizers/lsan.supp}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
failed=()
for t in "${targets[@]}"; do
  corpus="$dir/corpus/$t"
  artifacts="$dir/artifacts/$t"
  mkdir -p "$corpus" "$artifacts"
  seeds=("$dir/seeds/$t")
  [[ -d fuzz/corpus/$t ]] && seeds+=("fuzz/corpus/$t")
  # Crash inputs already fixed stay seeds, so the fuzzer starts from what once broke.
  [[ -d tests/data/fuzz/$t ]] && seeds+=("tests/data/fuzz/$t")
  case $t in
    obj) seeds+=(examples/fandisk.obj) ;;
    step) seeds+=(tests/data/step/l_bracket_caxif.stp tests/data/step/pr2_four_solids.stp) ;;
  esac
  # libFuzzer takes seed files only inside folders: copy the example parts into one.
  extra="$dir/seeds/$t-examples"
  mkdir -p "$extra"
  for s in "${seeds[@]:1}"; do
    if [[ -f $s ]]; then cp "$s" "$extra/"; fi
  done
  if [[ $t == stl_binary ]]; then
    # The example STLs are binary: their 50-byte records (after the 84-byte header) are seeds.
    for s in examples/*.stl; do tail -c +85 "$s" >"$extra/$(basename "$s" .stl).body"; done
  fi
  dirs=()
  for s in "${seeds[@]}"; do [[ -d $s ]] && dirs+=("$s"); done
  echo "fuzz.sh: $t for ${seconds}s" >&2
  # -max_len 65536: the example parts are larger and enter the corpus truncated, which keeps
  # each execution fast; -rss_limit_mb 2048 turns a hostile header's allocation into a crash.
  # A fixed seed makes a pass repeatable; SP_FUZZ_RUNS (a run count instead of a time budget, as
  # CI uses) makes it exactly repeatable on any machine speed.
  budget=(-max_total_time="$seconds")
  if [[ -n "${SP_FUZZ_RUNS:-}" ]]; then
    runs=$SP_FUZZ_RUNS
    [[ $t == step ]] && runs=$((runs < ${SP_FUZZ_STEP_RUNS:-30} ? runs : ${SP_FUZZ_STEP_RUNS:-30}))
    [[ $t == threemf ]] && runs=$((runs < ${SP_FUZZ_3MF_RUNS:-5000} ? runs : ${SP_FUZZ_3MF_RUNS:-5000}))
    budget=(-runs="$runs")
  fi
  if ! "$dir/fuzz/fuzz_$t" "${budget[@]}" -seed="${SP_FUZZ_SEED:-1}" -max_len=65536 -rss_limit_mb=2048 \
      -timeout=25 -print_final_stats=1 -artifact_prefix="$artifacts/" \
      "$corpus" "${dirs[@]}" "$extra" >"$dir/fuzz_$t.log" 2>&1; then
    failed+=("$t")
    tail -n 60 "$dir/fuzz_$t.log" >&2
  fi
  grep -E "^stat::number_of_executed_units|^stat::peak_rss_mb" "$dir/fuzz_$t.log" |
    sed "s/^/fuzz.sh: $t /" >&2 || true
  # The last status line: coverage (cov: edges) and features (ft:) reached, corpus size.
  grep -E "^#[0-9]+" "$dir/fuzz_$t.log" | tail -n 1 | sed "s/^/fuzz.sh: $t /" >&2 || true
  if [[ "${SP_FUZZ_KEEP:-0}" == "1" ]]; then
    small="$dir/keep/$t"
    rm -rf "$small"
    mkdir -p "$small" "fuzz/corpus/$t"
    find "$corpus" -type f -size -"$((${SP_FUZZ_KEEP_BYTES:-2048} + 1))"c -exec cp {} "$small/" \;
    "$dir/fuzz/fuzz_$t" -merge=1 -max_len=65536 -timeout=25 "fuzz/corpus/$t" "$small" >"$dir/merge_$t.log" 2>&1
    echo "fuzz.sh: $t kept $(find "fuzz/corpus/$t" -type f | wc -l) files, $(du -sk "fuzz/corpus/$t" | cut -f1) KB" >&2
  fi
done
if [[ ${#failed[@]} -gt 0 ]]; then
  echo "fuzz.sh: FAILED: ${failed[*]} (inputs in $dir/artifacts/<target>/)" >&2
  exit 1
fi
done_text="${seconds}s"
[[ -n "${SP_FUZZ_RUNS:-}" ]] && done_text="$SP_FUZZ_RUNS runs"
echo "fuzz.sh: ${#targets[@]} targets ran $done_text each with no crash" >&2
