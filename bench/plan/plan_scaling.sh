#!/usr/bin/env bash
# End-to-end plan time, stage breakdown and peak memory against face count.
#   bench/plan/plan_scaling.sh [BUILD_DIR]     (default build/)
# Parts: generated spheres (convex) and tori (non-convex, genus 1) at growing resolution, and the
# real example parts. Prints one row per part: faces, wall seconds, peak RSS, stage timings.
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${1:-build}
cli="$build"/client/setup-planner
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

parts=()
for r in 4 5 7; do "$cli" generate sphere "$work/sphere_r$r.ply" --resolution "$r" >/dev/null; parts+=("$work/sphere_r$r.ply:1"); done
for r in 4 13 48; do "$cli" generate torus "$work/torus_r$r.ply" --resolution "$r" >/dev/null; parts+=("$work/torus_r$r.ply:0.5"); done
for p in examples/bracket_idler_riser.stl:0.03 examples/block_featuretype.stl:0.05 examples/fandisk.obj:0.02 \
         examples/torus.stl:0.05; do
  parts+=("$p")
done

printf '%-22s %9s %8s %9s  %s\n' part faces wall_s peak_MB "stages (s)"
for entry in "${parts[@]}"; do
  path=${entry%%:*}
  radius=${entry##*:}
  json="$work/plan.json"
  /usr/bin/time -f '%e %M' -o "$work/time" "$cli" plan "$path" --weld-tolerance 1e-6 --tool-radius "$radius" \
    --json "$json" >/dev/null
  read -r wall rss <"$work/time"
  /usr/bin/python3 - "$json" "$(basename "$path")" "$wall" "$rss" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
t = j["stats"]["timings_s"]
stages = " ".join(f"{k} {v:.2f}" for k, v in t.items())
print(f"{sys.argv[2]:<22} {j['stats']['faces']:>9} {float(sys.argv[3]):>8.2f} {int(sys.argv[4]) / 1024:>9.0f}  {stages}")
PY
done
