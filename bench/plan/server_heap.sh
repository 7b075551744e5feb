#!/usr/bin/env bash
# A one-worker server planning the same part again and again, with glibc's malloc defaults and
# with the huge-page heap the CLI gives itself (app/memory/huge_page_heap.h), interleaved
# (docs/DEPLOY.md, "Huge pages"): per server, the wall time of each plan at the client and the
# server's resident memory after the last (VmRSS) and at its peak (VmHWM).
#   bench/plan/server_heap.sh [BUILD_DIR] [PART] [PLANS] [ROUNDS]
# Defaults: build/, a generated 101,120-face height-field block (heightfield.py 158), 8 plans
# per server, 2 rounds of the two servers. Tool radius 1.
set -euo pipefail
cd "$(dirname "$0")/../.."
source bench/plan/heightfield_part.sh
build=${1:-build}
part=${2:-}
plans=${3:-8}
rounds=${4:-2}
source bench/plan/bench_server.sh
part=$(heightfield_part "$part" 158 "$work")
heap=glibc.malloc.hugetlb=1:glibc.malloc.mmap_threshold=2097152
for _ in $(seq "$rounds"); do
  for mode in default heap; do
    if [[ $mode == heap ]]; then
      GLIBC_TUNABLES=$heap start_server "$build" --workers 1
    else
      start_server "$build" --workers 1
    fi
    times=()
    for _ in $(seq "$plans"); do
      t0=$(date +%s.%N)
      "$build"/client/setup-planner plan "$part" --tool-radius 1 --server 127.0.0.1:$port --json "$work/p.json" >/dev/null
      t1=$(date +%s.%N)
      times+=("$(/usr/bin/python3 -c "print(f'{$t1 - $t0:.3f}')")")
    done
    memory=$(grep -E '^(VmRSS|VmHWM)' /proc/$server_pid/status | tr -s ' \t' ' ' | tr '\n' ' ')
    printf '%-8s plans (s): %s | %s\n' "$mode" "${times[*]}" "$memory"
    kill "$server_pid"
    wait "$server_pid" 2>/dev/null || true
    server_pid=
  done
done
echo "$(uptime)"
