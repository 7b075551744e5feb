#!/usr/bin/env bash
# Per-stage time on 1 and 2 cores, each stage's serial fraction, and Amdahl projections.
#   bench/plan/stage_scaling.sh [BUILD_DIR] [PART.ply] [TOOL_RADIUS] [REPEATS]
# Defaults: build/, a generated 1,004,000-face height-field block (bench/plan/heightfield.py 500),
# tool radius 1 (1 % of the part), 3 repeats. Each repeat runs the plan pinned to one core
# (`taskset -c 0`: oneTBB sizes its pool from the affinity mask) and then to two (`taskset -c 0,1`),
# interleaved so that drift of a shared machine hits both alike; stage times are the plan's own
# stats.timings_s, medians over the repeats. With t1, t2 the 1- and 2-core times, the serial
# fraction s solves t2 = t1 (s + (1 - s) / 2), and the projection for p cores is t1 (s + (1 - s) / p)
# (Amdahl; a projection from two points, not a measurement). The "outside" row is the wall time
# not in any stage (process start, mesh loading and validation, the JSON), fitted the same way;
# "whole plan" adds it to the stages.
set -euo pipefail
cd "$(dirname "$0")/../.."
source bench/plan/heightfield_part.sh
build=${1:-build}
part=${2:-}
radius=${3:-1}
repeats=${4:-3}
cli="$build"/client/setup-planner
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
part=$(heightfield_part "$part" 500 "$work")
for r in $(seq "$repeats"); do
  for cores in 0 0,1; do
    /usr/bin/time -f '%e %M' -o "$work/time" taskset -c "$cores" "$cli" plan "$part" --tool-radius "$radius" \
      --json "$work/plan.json" >/dev/null
    read -r wall rss <"$work/time"
    /usr/bin/python3 - "$work/plan.json" "$cores" "$wall" "$rss" >>"$work/runs.jsonl" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
print(json.dumps({"cores": sys.argv[2], "wall": float(sys.argv[3]), "rss_kb": int(sys.argv[4]),
                  "faces": j["stats"]["faces"], "t": j["stats"]["timings_s"]}))
PY
  done
done
/usr/bin/python3 - "$work/runs.jsonl" "$(uptime)" <<'PY'
import json, statistics, sys
runs = [json.loads(line) for line in open(sys.argv[1])]
one = [r for r in runs if r["cores"] == "0"]
two = [r for r in runs if r["cores"] == "0,1"]
stages = list(one[0]["t"].keys())
def med(rs, f):
    return statistics.median(f(r) for r in rs)
print(f"part: {one[0]['faces']} faces, {len(one)} repeats per core count; {sys.argv[2].strip()}")
print(f"{'stage':<12} {'1 core s':>9} {'2 cores s':>9} {'speedup':>8} {'serial':>7} {'16 cores s':>10} {'64 cores s':>10}")
tot = {1: 0.0, 2: 0.0, 16: 0.0, 64: 0.0}
for st in stages:
    t1 = med(one, lambda r: r["t"].get(st, 0.0))
    t2 = med(two, lambda r: r["t"].get(st, 0.0))
    s = min(1.0, max(0.0, 2.0 * t2 / t1 - 1.0)) if t1 > 0 else 1.0
    p16, p64 = t1 * (s + (1 - s) / 16), t1 * (s + (1 - s) / 64)
    tot[1] += t1; tot[2] += t2; tot[16] += p16; tot[64] += p64
    print(f"{st:<12} {t1:>9.3f} {t2:>9.3f} {t1 / t2 if t2 > 0 else 0:>8.2f} {s:>7.2f} {p16:>10.3f} {p64:>10.3f}")
s_all = min(1.0, max(0.0, 2.0 * tot[2] / tot[1] - 1.0))
print(f"{'stages':<12} {tot[1]:>9.3f} {tot[2]:>9.3f} {tot[1] / tot[2]:>8.2f} {s_all:>7.2f} {tot[16]:>10.3f} {tot[64]:>10.3f}")
w1, w2 = med(one, lambda r: r["wall"]), med(two, lambda r: r["wall"])
# Outside the stages: process start, mesh loading and validation, writing the JSON.
o1, o2 = max(0.0, w1 - tot[1]), max(0.0, w2 - tot[2])
s_o = min(1.0, max(0.0, 2.0 * o2 / o1 - 1.0)) if o1 > 0 else 1.0
p16, p64 = o1 * (s_o + (1 - s_o) / 16), o1 * (s_o + (1 - s_o) / 64)
print(f"{'outside':<12} {o1:>9.3f} {o2:>9.3f} {o1 / o2 if o2 > 0 else 0:>8.2f} {s_o:>7.2f} {p16:>10.3f} {p64:>10.3f}"
      "   (start, load, JSON)")
print(f"{'whole plan':<12} {w1:>9.3f} {w2:>9.3f} {w1 / w2:>8.2f} {'':>7} {tot[16] + p16:>10.3f} {tot[64] + p64:>10.3f}"
      f"   (wall; peak RSS {med(two, lambda r: r['rss_kb']) / 1024:.0f} MB = "
      f"{med(two, lambda r: r['rss_kb']) * 1024 / one[0]['faces']:.0f} B/face)")
PY
