#!/usr/bin/env bash
# Installs dependencies if missing, builds (Release) into build/, and plans the setups of a bundled
# real part, printing a readable summary and writing the plan as JSON, a coloured PLY, a PNG and
# the 3D page plan.html; then plans a STEP part (a CAx-IF test model) and prints its results per
# B-rep face.
set -euo pipefail
cd "$(dirname "$0")/.."

scripts/install-deps.sh
dir=$(scripts/build.sh | tail -n 1)
cli="$dir"/client/setup-planner
part=examples/bracket_idler_riser.stl
out="$dir"/demo
mkdir -p "$out"

echo
echo "== $part"
"$cli" mesh-info "$part" --weld-tolerance 1e-6
echo
echo "== setup-planner plan $part --weld-tolerance 1e-6 --tool-radius 0.03 --stepover 0.01"
"$cli" plan "$part" --weld-tolerance 1e-6 --tool-radius 0.03 --stepover 0.01 \
  --json "$out"/plan.json --ply "$out"/plan.ply --png "$out"/plan.png --html "$out"/plan.html
echo
echo "wrote $out/plan.json, $out/plan.ply (open in MeshLab), $out/plan.png and $out/plan.html"
page=$(realpath "$out"/plan.html)
echo "plan.html is the plan in 3D, one file that fetches nothing: open it in a browser with WebGL,"
echo "by double-clicking it, or: xdg-open $page"

step=tests/data/step/l_bracket_caxif.stp
echo
echo "== setup-planner plan $step --tool-radius 2 --color-by cad-face"
"$cli" plan "$step" --tool-radius 2 --color-by cad-face \
  --json "$out"/step_plan.json --ply "$out"/step_faces.ply --png "$out"/step_faces.png
echo
echo "wrote $out/step_plan.json (\"cad_faces\": one entry per FreeCAD FaceN), $out/step_faces.ply and $out/step_faces.png"
