#!/usr/bin/env bash
# Interleaved runs of several CLIs on one part (docs/PERFORMANCE.md, "100k plan"): round after
# round each CLI plans once; prints per CLI the medians of wall time, user+sys CPU and the plan's
# stats.timings_s.
#   bench/plan/side_by_side.sh ROUNDS PART RADIUS CLI...
set -euo pipefail
rounds=$1 part=$2 radius=$3; shift 3
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
for ((r = 0; r < rounds; ++r)); do
  i=0
  for cli in "$@"; do
    /usr/bin/time -f "%e %U %S" -o "$out/t_${i}_$r" "$cli" plan "$part" --tool-radius "$radius" --json "$out/p_${i}_$r.json" >/dev/null
    i=$((i + 1))
  done
done
python3 - "$out" "$rounds" "$@" <<'PY'
import json, statistics, sys
out, rounds, clis = sys.argv[1], int(sys.argv[2]), sys.argv[3:]
for i, cli in enumerate(clis):
    wall, cpu, stages = [], [], {}
    for r in range(rounds):
        e, u, s = map(float, open(f"{out}/t_{i}_{r}").read().split())
        wall.append(e); cpu.append(u + s)
        for k, v in json.load(open(f"{out}/p_{i}_{r}.json"))["stats"]["timings_s"].items():
            stages.setdefault(k, []).append(v)
    med = {k: round(statistics.median(v), 3) for k, v in stages.items()}
    print(f"{cli}\n  wall median {statistics.median(wall):.3f} s (min {min(wall):.3f}), CPU median {statistics.median(cpu):.3f} s (min {min(cpu):.3f})")
    print("  stages (median):", " ".join(f"{k} {v}" for k, v in sorted(med.items())))
PY
