#!/usr/bin/env bash
# The standard exactness check of a speed change: bench/plan/compare_plans.sh on the example parts, a
# generated pocket box and height-field blocks of 100k (and with --big 1M) faces, with 2 and 3 setups.
#   bench/plan/compare_plan_suite.sh BASE_CLI NEW_CLI [--big]
# Exit 0 only when every plan is identical.
set -euo pipefail
cd "$(dirname "$0")/../.."
base=$1 new=$2 big=${3:-}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$new" generate pocket_box "$work/pocket_box.stl" --resolution 3 >/dev/null
/usr/bin/python3 bench/plan/heightfield.py "$work/hf158.ply" 158 >/dev/null
parts=("examples/block_featuretype.stl 0.05" "examples/bracket_idler_riser.stl 0.03" "examples/fandisk.obj 0.02"
  "examples/torus.stl 0.05" "$work/pocket_box.stl 2" "$work/hf158.ply 1")
if [[ "$big" == --big ]]; then
  /usr/bin/python3 bench/plan/heightfield.py "$work/hf500.ply" 500 >/dev/null
  parts+=("$work/hf500.ply 1")
fi
failed=0
for entry in "${parts[@]}"; do
  read -r part radius <<<"$entry"
  for k in 2 3; do
    bench/plan/compare_plans.sh "$base" "$new" "$part" --tool-radius "$radius" --weld-tolerance 1e-6 --setups "$k" ||
      failed=1
  done
done
exit $failed
