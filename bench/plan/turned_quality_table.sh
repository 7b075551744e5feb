#!/usr/bin/env bash
# Plan quality of turned copies (docs/QUALITY.md, "Turned copies"): each part, and three copies of
# it turned by bench/plan/turn_mesh.py's fixed rotations (and moved) and written as float32 binary
# STL, through bench/plan/quality_table.sh (the gap to the best pair of each copy), then per copy
# its difference to the unturned part's plan.
#   bench/plan/turned_quality_table.sh [BUILD_DIR] PART...
# Environment as quality_table.sh (SP_QUALITY_RADII, SP_QUALITY_CANDIDATES, SP_QUALITY_PLAN_ARGS).
set -euo pipefail
cd "$(dirname "$0")/../.."
build=build
if [[ $# -gt 0 && -d "$1" ]]; then
  build=$1
  shift
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
: >"$work/table.md"
first=1
for part in "$@"; do
  name=$(basename "$part")
  stem=${name%.*}
  mkdir -p "$work/$stem"
  cp "$part" "$work/$stem/$name"
  group=("$work/$stem/$name")
  for k in 1 2 3; do
    /usr/bin/python3 bench/plan/turn_mesh.py "$part" "$work/$stem/${stem}_turned$k.stl" "$k" >/dev/null
    group+=("$work/$stem/${stem}_turned$k.stl")
  done
  # The same ball for every copy: radii are fractions of the unturned part's diagonal (a turned
  # copy's bounding box is larger).
  diagonal=$("$build"/client/setup-planner mesh-info "$part" --weld-tolerance 1e-6 --json |
    /usr/bin/python3 -c 'import json,sys; print(repr(json.load(sys.stdin)["bbox_diagonal"]))')
  SP_QUALITY_DIAGONAL=$diagonal SP_QUALITY_PARTS="${group[*]}" bench/plan/quality_table.sh "$build" >"$work/part.md"
  if ((first)); then
    cat "$work/part.md"
    first=0
  else
    tail -n +3 "$work/part.md"
  fi
  tail -n +3 "$work/part.md" >>"$work/table.md"
done
echo
echo "| part | ball radius (of diagonal) | turned copy | coverage change (points) | Q ratio to the unturned plan | coverage gap to the best pair (points) |"
echo "|---|---|---|---:|---:|---:|"
/usr/bin/python3 - "$work/table.md" <<'PY'
import re, sys
rows = [l.split("|")[1:-1] for l in open(sys.argv[1]) if l.startswith("| ")]
base = {}
def num(s):
    return float(re.sub(r"[^0-9.+-]", "", s))
for r in rows:
    c = [x.strip() for x in r]
    label, radius = c[0], c[1]
    m = re.match(r"(.*)_turned(\d)\.stl$", label)
    if not m:
        base[(re.sub(r"\.[^.]*$", "", label), radius)] = c
        continue
    b = base.get((m.group(1), radius))
    if b is None or not c[4].endswith("%") or not b[4].endswith("%"):
        continue
    dcov = num(c[4]) - num(b[4])
    ratio = num(c[5]) / num(b[5]) if num(b[5]) > 0 else float("nan")
    print(f"| {m.group(1)} | {radius} | {m.group(2)} | {dcov:+.2f} | {ratio:.4f} | {c[8]} |")
PY
