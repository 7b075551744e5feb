#!/usr/bin/env bash
# Plan quality against the exhaustive best pair (docs/QUALITY.md).
#   bench/plan/quality_table.sh [REF_BUILD_DIR] [PLAN_BUILD_DIR]
# REF_BUILD_DIR (default build/) supplies bench/plan/best_pair and the generator; PLAN_BUILD_DIR
# (default REF_BUILD_DIR) the `setup-planner` whose plans are judged, e.g. the build of an older commit for
# the baseline. Parts: every mesh of examples/, of the shared corpus and its step/ folder when
# present (the same file only once; STEP with --all-solids, every solid as one part), and generated parts.
# The corpus is $SP_CORPUS, else ../shared/corpus or ../../shared/corpus (from a worktree).
# Ball radii 0.5 % and 2 % of the bounding-box diagonal, weld tolerance 1e-6. Each plan's setup
# directions are scored by best_pair on the same exact per-face table as the candidate pairs.
# Environment: SP_QUALITY_CANDIDATES (default 300) evenly spread candidates besides the axes and
# planar normals; SP_QUALITY_RADII (default "0.005 0.02"); SP_QUALITY_PARTS (default all) a
# space-separated list of paths or gen:NAME to run instead; SP_QUALITY_PLAN_ARGS extra `plan`
# options (e.g. "--setups auto": every setup of the plan is scored, against the pairs and against
# the area reachable from any candidate); SP_QUALITY_DIAGONAL the length the radii are fractions of
# (default each part's bounding-box diagonal; turned copies of a part use the unturned one's).
# Prints a markdown table on stdout; rows that miss the target are marked.
set -euo pipefail
cd "$(dirname "$0")/../.."
ref_build=${1:-build}
plan_build=${2:-$ref_build}
best_pair="$ref_build"/bench/plan/best_pair
generator="$ref_build"/client/setup-planner
planner="$plan_build"/client/setup-planner
candidates=${SP_QUALITY_CANDIDATES:-300}
radii=${SP_QUALITY_RADII:-"0.005 0.02"}
for tool in "$best_pair" "$generator" "$planner"; do
  [[ -x "$tool" ]] || { echo "quality_table: $tool is missing (build it first)" >&2; exit 1; }
done
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

parts=()
if [[ -n "${SP_QUALITY_PARTS:-}" ]]; then
  read -r -a parts <<<"$SP_QUALITY_PARTS"
else
  corpus=${SP_CORPUS:-}
  if [[ -z "$corpus" ]]; then
    for c in ../shared/corpus ../../shared/corpus; do [[ -d "$c" ]] && { corpus=$c; break; }; done
  fi
  declare -A seen=()
  for f in examples/*.stl examples/*.obj examples/*.ply examples/*.off \
           "$corpus"/*.stl "$corpus"/*.obj "$corpus"/*.ply "$corpus"/*.off \
           "$corpus"/step/*.stp "$corpus"/step/*.step; do
    [[ -f "$f" ]] || continue
    sum=$(sha256sum "$f" | cut -d' ' -f1)
    [[ -n "${seen[$sum]:-}" ]] && continue
    seen[$sum]=1
    parts+=("$f")
  done
  for g in pocket_hole double_pocket pocket_box slot overhang bowl; do parts+=("gen:$g"); done
fi

rows="$work/rows.tsv"
: >"$rows"
for part in "${parts[@]}"; do
  if [[ "$part" == gen:* ]]; then
    name=${part#gen:}
    path="$work/$name.ply"
    "$generator" generate "$name" "$path" --resolution 2 >/dev/null
    label="$name (generated)"
  else
    path=$part
    label=$(basename "$part")
  fi
  # Every solid of a STEP file, planned and judged as one part (for one solid, that solid).
  solids=()
  [[ "$path" == *.stp || "$path" == *.step ]] && solids=(--all-solids)
  if ! "$generator" mesh-info "$path" "${solids[@]}" --weld-tolerance 1e-6 --json >"$work/info.json" 2>"$work/err"; then
    echo "quality_table: skipped $label: $(head -c 200 "$work/err")" >&2
    continue
  fi
  solid_count=$(/usr/bin/python3 -c 'import json,sys; print(len(json.load(open(sys.argv[1])).get("source", {}).get("solids", [])))' "$work/info.json")
  ((solid_count > 1)) && label="$label (all solids)"
  diagonal=${SP_QUALITY_DIAGONAL:-$(/usr/bin/python3 -c 'import json,sys; print(repr(json.load(open(sys.argv[1]))["bbox_diagonal"]))' "$work/info.json")}
  for fraction in $radii; do
    radius=$(/usr/bin/python3 -c "import sys; print('%.4g' % (float(sys.argv[1]) * float(sys.argv[2])))" "$fraction" "$diagonal")
    plan_json="$work/plan.json"
    ref_json="$work/ref.json"
    status=ok
    # shellcheck disable=SC2086  # the extra options are meant to split
    if ! "$planner" plan "$path" "${solids[@]}" --weld-tolerance 1e-6 --tool-radius "$radius" ${SP_QUALITY_PLAN_ARGS:-} \
         --json "$plan_json" >/dev/null \
         2>"$work/err"; then
      echo "quality_table: plan failed on $label r=$radius: $(head -c 200 "$work/err")" >&2
      status=plan_failed
    fi
    plan_arg=()
    [[ $status == ok ]] && plan_arg=(--plan "$plan_json")
    if ! "$best_pair" "$path" "${solids[@]}" --tool-radius "$radius" --weld-tolerance 1e-6 --candidates "$candidates" \
         "${plan_arg[@]}" --json "$ref_json" >/dev/null 2>"$work/err"; then
      echo "quality_table: best_pair failed on $label r=$radius: $(head -c 200 "$work/err")" >&2
      continue
    fi
    /usr/bin/python3 - "$ref_json" "$label" "$fraction" "$radius" "$status" "$plan_json" >>"$rows" <<'PY'
import json, sys
ref = json.load(open(sys.argv[1]))
label, fraction, radius, status, plan_path = sys.argv[2:7]
best = ref["best"]
row = [label, f"{100 * float(fraction):g} % ({radius})", f"{100 * ref['reachable']:.2f} %"]
if "scored" not in ref:
    print("\t".join(row + [status] + [""] * 9 + ["plan failed"]))
    sys.exit(0)
plan = ref["scored"]
dirs = " ".join("(" + ", ".join(f"{c:.2f}" for c in d) + ")" for d in plan["directions"])
gap = 100 * (ref["max_coverage"] - plan["coverage"])
ratio = plan["q"] / best["q"] if best["q"] > 0 else float("nan")
angles = ", ".join(f"{a:.1f}" for a in plan["axis_angles_deg"])
def fmt(pair):
    return " ".join("(" + ", ".join(f"{c:.2f}" for c in d) + ")" for d in pair["directions"])
best_dirs = fmt(best)
frame = fmt(ref["frame_pair"]) if ref.get("frame_pair") else "none"
# Target (docs/QUALITY.md): no coverage gap beyond the 0.25 % tolerance, Q >= 0.99 of the best Q.
miss = []
if gap > 100 * ref["coverage_tolerance"] + 1e-9: miss.append("coverage")
if ratio < 0.99: miss.append("Q")
verdict = "misses " + " and ".join(miss) if miss else "meets"
# The plan's own coverage (its exact per-face assignment) must be what the reference scores.
plan_json = json.load(open(plan_path))
reported = plan_json.get("coverage")
if reported is not None and abs(reported - plan["coverage"]) > 1e-6:
    verdict += f"; plan reports coverage {100 * reported:.2f} %"
if plan_json.get("served_quality") is not None and plan_json.get("total_area"):
    reported_q = plan_json["served_quality"] / plan_json["total_area"]
    if abs(reported_q - plan["q"]) > 1e-5:
        verdict += f"; plan reports Q {reported_q:.4f}"
print("\t".join(row + [dirs, f"{100 * plan['coverage']:.2f} %", f"{plan['q']:.4f}",
                       f"{100 * ref['max_coverage']:.2f} %", f"{best['q']:.4f}", f"{gap:+.2f}",
                       f"{ratio:.3f}", angles, best_dirs, frame, verdict]))
PY
  done
done

echo "| part | ball radius (of diagonal) | reachable (any candidate) | plan directions | plan coverage | plan Q | best-pair coverage | best Q at that coverage | coverage gap (points) | Q ratio | plan axis angles (deg) | best pair | frame pair | target |"
echo "|---|---|---:|---|---:|---:|---:|---:|---:|---:|---|---|---|---|"
while IFS=$'\t' read -r -a c; do
  printf '|'
  for v in "${c[@]}"; do printf ' %s |' "$v"; done
  printf '\n'
done <"$rows"
