#!/usr/bin/env bash
# The 1M-face comparison of docs/PERFORMANCE.md: the whole plan against a plain Embree cast of D rays from every face
# centroid (bench/plan/plain_cast.cc), both whole processes (load, build, work) on the same part,
# interleaved so that drift of a shared machine hits both alike.
#   bench/plan/plan_vs_plain_cast.sh [BUILD_DIR] [PART] [TOOL_RADIUS] [REPEATS] [CORES]
# Defaults: build/, a generated 1,004,000-face height-field block (heightfield.py 500), tool radius 1,
# 3 repeats, every core (CORES is a taskset list, e.g. 0 for one core). Prints the medians of the
# wall times and their ratio (target: plan / plain cast <= 0.6).
set -euo pipefail
cd "$(dirname "$0")/../.."
source bench/plan/heightfield_part.sh
build=${1:-build}
part=${2:-}
radius=${3:-1}
repeats=${4:-3}
cores=${5:-$(seq -s, 0 $(($(nproc) - 1)))}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
part=$(heightfield_part "$part" 500 "$work")
plans=() casts=()
for _ in $(seq "$repeats"); do
  /usr/bin/time -f '%e' -o "$work/t" taskset -c "$cores" "$build"/client/setup-planner plan "$part" \
    --tool-radius "$radius" --json "$work/plan.json" >/dev/null
  plans+=("$(cat "$work/t")")
  /usr/bin/time -f '%e' -o "$work/t" taskset -c "$cores" "$build"/bench/plan/plain_cast "$part" >"$work/cast.txt"
  casts+=("$(cat "$work/t")")
done
/usr/bin/python3 - "$part" "$cores" "$(uptime)" "$(cat "$work/cast.txt")" "${plans[*]}" "${casts[*]}" <<'PY'
import statistics, sys
part, cores, load, cast_line = sys.argv[1:5]
plans = [float(x) for x in sys.argv[5].split()]
casts = [float(x) for x in sys.argv[6].split()]
p, c = statistics.median(plans), statistics.median(casts)
print(f"{part} on cores {cores}; {load.strip()}")
print(f"  last plain cast: {cast_line}")
print(f"  plan wall s:       {' '.join(f'{x:.2f}' for x in plans)}  median {p:.2f}")
print(f"  plain cast wall s: {' '.join(f'{x:.2f}' for x in casts)}  median {c:.2f}")
print(f"  plan / plain cast = {p / c:.2f} (target <= 0.6)")
PY
