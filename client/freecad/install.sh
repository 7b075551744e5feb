#!/usr/bin/env bash
# Installs the setup-planner FreeCAD add-on for the current user:
#   1. copies SetupPlanner/ into FreeCAD's user Mod folder (--link: links it instead, for working
#      on the add-on in this clone) and the macro into FreeCAD's user Macro folder;
#   2. generates the Python gRPC stubs from proto/ into the installed SetupPlanner/generated/
#      (protoc + grpc_python_plugin: Debian's protobuf-compiler and protobuf-compiler-grpc).
# Usage: client/freecad/install.sh [--link] [FREECADCMD]   (default: Debian 12's freecadcmd-python3)
# FreeCAD's Python needs python3-grpcio and python3-protobuf (scripts/install-deps.sh --freecad).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
link=0
if [[ "${1:-}" == "--link" ]]; then
  link=1
  shift
fi
freecadcmd=${1:-/usr/lib/freecad/bin/freecadcmd-python3}
plugin=$(command -v grpc_python_plugin || true)
if [[ -z "$plugin" ]] || ! command -v protoc >/dev/null; then
  echo "install.sh: needs protoc and grpc_python_plugin (apt-get install protobuf-compiler protobuf-compiler-grpc)" >&2
  exit 1
fi

# FreeCAD says where its user folders are (0.20 on Debian 12: ~/.local/share/FreeCAD/).
dirs=$("$freecadcmd" -c "import FreeCAD; print('SP_DIRS', FreeCAD.getUserAppDataDir(), FreeCAD.getUserMacroDir(True))" 2>/dev/null |
  grep '^SP_DIRS ' | tail -n 1 || true)
read -r _ appdata macros <<<"$dirs"
if [[ -z "${appdata:-}" || -z "${macros:-}" ]]; then
  echo "install.sh: could not ask $freecadcmd for its user folders" >&2
  exit 1
fi
target="${appdata%/}/Mod/SetupPlanner"
mkdir -p "${appdata%/}/Mod" "$macros"
rm -rf "$target"
if [[ $link == 1 ]]; then
  ln -s "$here/SetupPlanner" "$target"
else
  mkdir -p "$target"
  cp -r "$here/SetupPlanner/Init.py" "$here/SetupPlanner/InitGui.py" "$here/SetupPlanner/setup_planner_freecad" "$target/"
  find "$target" -name __pycache__ -prune -exec rm -rf {} +
fi
mkdir -p "$target/generated"
protoc -I "$root/proto" --python_out="$target/generated" --grpc_python_out="$target/generated" \
  --plugin=protoc-gen-grpc_python="$plugin" "$root/proto/setupplanner/v1/setup_planner.proto"
cp "$here/macros/PlanSetups.FCMacro" "$macros/"
echo "install.sh: add-on in $target ($([[ $link == 1 ]] && echo linked || echo copied)), stubs in $target/generated, macro in $macros" >&2
