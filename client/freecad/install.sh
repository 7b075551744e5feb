#!/usr/bin/env bash
# Installs the setup-planner FreeCAD add-on for the current user:
#   1. generates the Python gRPC stubs from proto/ into SetupPlanner/generated/
#      (protoc + grpc_python_plugin: Debian's protobuf-compiler and protobuf-compiler-grpc);
#   2. links SetupPlanner/ into FreeCAD's user Mod folder and copies the macro into its Macro folder.
# Usage: client/freecad/install.sh [FREECADCMD]   (default: freecadcmd-python3 of Debian 12)
# Needs python3-grpcio and python3-protobuf for FreeCAD's Python (scripts/install-deps.sh --freecad).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
freecadcmd=${1:-/usr/lib/freecad/bin/freecadcmd-python3}
plugin=$(command -v grpc_python_plugin || true)
if [[ -z "$plugin" ]] || ! command -v protoc >/dev/null; then
  echo "install.sh: needs protoc and grpc_python_plugin (apt-get install protobuf-compiler protobuf-compiler-grpc)" >&2
  exit 1
fi
out="$here/SetupPlanner/generated"
mkdir -p "$out"
protoc -I "$root/proto" --python_out="$out" --grpc_python_out="$out" \
  --plugin=protoc-gen-grpc_python="$plugin" "$root/proto/setupplanner/v1/setup_planner.proto"
echo "install.sh: stubs in $out" >&2

# FreeCAD says where its user folders are (0.20: ~/.local/share/FreeCAD/ on Debian 12).
dirs=$("$freecadcmd" -c "import FreeCAD; print('SP_DIRS', FreeCAD.getUserAppDataDir(), FreeCAD.getUserMacroDir(True))" 2>/dev/null |
  grep '^SP_DIRS ' | tail -n 1)
read -r _ appdata macros <<<"$dirs"
if [[ -z "${appdata:-}" ]]; then
  echo "install.sh: could not ask $freecadcmd for its user folders" >&2
  exit 1
fi
mkdir -p "$appdata/Mod" "$macros"
ln -sfn "$here/SetupPlanner" "$appdata/Mod/SetupPlanner"
cp "$here/macros/PlanSetups.FCMacro" "$macros/"
echo "install.sh: add-on linked at $appdata/Mod/SetupPlanner, macro in $macros" >&2
