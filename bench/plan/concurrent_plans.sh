#!/usr/bin/env bash
# Several plans side by side through one server against one plan alone (docs/PERFORMANCE.md,
# "Plans side by side"): the parallel stages share oneTBB's one worker pool, so N concurrent plans
# should take about N times one plan's wall time on a saturated machine, not more.
#   bench/plan/concurrent_plans.sh [BUILD_DIR] [PART] [N] [WORKERS]
# Defaults: build/, a generated 101,120-face height-field block (heightfield.py 158), N = 4,
# --workers N. Tool radius 1.
set -euo pipefail
cd "$(dirname "$0")/../.."
source bench/plan/heightfield_part.sh
build=${1:-build}
part=${2:-}
n=${3:-4}
workers=${4:-$n}
source bench/plan/bench_server.sh
part=$(heightfield_part "$part" 158 "$work")
start_server "$build" --workers "$workers" --max-concurrent "$n"
plan() { "$build"/client/setup-planner plan "$part" --tool-radius 1 --server 127.0.0.1:$port --json "$1" >/dev/null; }
now() { date +%s.%N; }
t0=$(now); plan "$work/one.json"; t1=$(now)
pids=()
for i in $(seq "$n"); do
  plan "$work/c$i.json" &
  pids+=($!)
done
wait "${pids[@]}"  # not the server's
t2=$(now)
/usr/bin/python3 - "$t0" "$t1" "$t2" "$n" "$workers" "$(uptime)" <<'PY'
import sys
t0, t1, t2, n = float(sys.argv[1]), float(sys.argv[2]), float(sys.argv[3]), int(sys.argv[4])
one, many = t1 - t0, t2 - t1
print(f"one plan {one:.2f} s; {n} side by side {many:.2f} s = {many / one:.2f} x one plan "
      f"(ideal on a saturated machine: {n}); --workers {sys.argv[5]}; {sys.argv[6].strip()}")
PY
for i in $(seq "$n"); do cmp -s <(/usr/bin/python3 -c "import json,sys; j=json.load(open(sys.argv[1])); j['stats'].pop('timings_s'); print(json.dumps(j, sort_keys=True))" "$work/one.json") \
  <(/usr/bin/python3 -c "import json,sys; j=json.load(open(sys.argv[1])); j['stats'].pop('timings_s'); print(json.dumps(j, sort_keys=True))" "$work/c$i.json") \
  || echo "plan $i differs from the single plan"; done
