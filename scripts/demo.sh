#!/usr/bin/env bash
# Installs dependencies if missing, builds (Release) into build/, and runs the main job on a
# bundled example part, printing a readable summary.
set -euo pipefail
cd "$(dirname "$0")/.."

scripts/install-deps.sh
dir=$(scripts/build.sh | tail -n 1)
part=examples/block_featuretype.stl
echo
echo "== setup-planner mesh-info $part --weld-tolerance 1e-6"
"$dir"/client/setup-planner mesh-info "$part" --weld-tolerance 1e-6
