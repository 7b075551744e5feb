#!/usr/bin/env bash
# Served quality and MHP time against the number of clusters m (docs/PERFORMANCE.md, "Choosing m").
#   bench/plan/cluster_sweep.sh [BUILD_DIR]     (default build/)
set -euo pipefail
cd "$(dirname "$0")/../.."
cli=${1:-build}/client/setup-planner
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$cli" generate pocket_box "$work/pocket_box.stl" --resolution 2 >/dev/null
"$cli" generate overhang "$work/overhang.stl" --resolution 2 >/dev/null
for entry in "$work/pocket_box.stl:2" "$work/overhang.stl:1" examples/fandisk.obj:0.02 \
             examples/bracket_idler_riser.stl:0.03; do
  part=${entry%%:*}
  radius=${entry##*:}
  for m in 32 64 128 256 512; do
    "$cli" plan "$part" --weld-tolerance 1e-6 --tool-radius "$radius" --clusters "$m" --json "$work/p.json" >/dev/null
    /usr/bin/python3 - "$work/p.json" "$(basename "$part")" "$m" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
t = j["stats"]["timings_s"]
print(f"{sys.argv[2]:<26} m={int(sys.argv[3]):4d} clusters={j['stats']['clusters']:4d} "
      f"Q/A={j['served_quality'] / j['total_area']:.4f} cov={j['coverage']:.4f} mhp={t['mhp']:.2f}s")
PY
  done
done
