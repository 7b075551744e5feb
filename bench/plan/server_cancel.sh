#!/usr/bin/env bash
# The cancellation scenario of docs/PERFORMANCE.md: a server with one worker, a big plan through `plan --server --timeout T`,
# then at once a small plan. Prints, per T: the big call's wall time at the client, how long the
# server's worker ran on after the deadline (its log's stop_to_free_ms; target <= 200 ms) and the
# small plan's wall time against the same plan alone (the time it waited behind the big one).
#   bench/plan/server_cancel.sh [BUILD_DIR] [BIG_PART] [TIMEOUTS...]
# Defaults: build/, a generated 1,004,000-face height-field block (heightfield.py 500), timeouts
# 0.5 1 2 3 6 (tool radius 1). The small plan is a generated pocket box (576 faces, tool radius 2).
set -euo pipefail
cd "$(dirname "$0")/../.."
source bench/plan/heightfield_part.sh
build=${1:-build}
big=${2:-}
shift $(($# > 2 ? 2 : $#))
timeouts=("$@")
[[ ${#timeouts[@]} -gt 0 ]] || timeouts=(0.5 1 2 3 6)
cli="$build"/client/setup-planner
source bench/plan/bench_server.sh
big=$(heightfield_part "$big" 500 "$work")
"$cli" generate pocket_box "$work/small.stl" --resolution 3 >/dev/null
start_server "$build" --workers 1 --max-faces 4000000
now_ms() { echo $(($(date +%s%N) / 1000000)); }
seconds() { printf '%d.%03d' $(($1 / 1000)) $(($1 % 1000)); }
small() {
  local t0
  t0=$(now_ms)
  "$cli" plan "$work/small.stl" --tool-radius 2 --server 127.0.0.1:$port --json "$work/small.json" >/dev/null
  seconds $(($(now_ms) - t0))
}
alone=$(small)
alone=$(small)
echo "$big through a one-worker server; small plan alone ${alone} s; $(uptime)"
printf '%-9s %12s %18s %14s\n' timeout big_wall_s stop_to_free_ms small_wall_s
for t in "${timeouts[@]}"; do
  seen=$(wc -l <"$work/server.log")
  t0=$(now_ms)
  "$cli" plan "$big" --tool-radius 1 --server 127.0.0.1:$port --timeout "$t" --json "$work/big.json" \
    >/dev/null 2>&1 || true
  wall=$(seconds $(($(now_ms) - t0)))
  s=$(small)
  # This call's line in the server log, if the call reached the server before its deadline (a
  # short one ends at the client, while it still reads the mesh): "finished" without a stop.
  line=$(tail -n +$((seen + 1)) "$work/server.log" | grep -E 'faces=[0-9]{6,}' | tail -1 || true)
  free=$(sed -n 's/.*stop_to_free_ms=\([0-9.]*\).*/\1/p' <<<"$line")
  [[ -n "$line" && -z "$free" ]] && free="(finished)"
  printf '%-9s %12s %18s %14s\n' "$t" "$wall" "${free:-(not sent)}" "$s"
done
