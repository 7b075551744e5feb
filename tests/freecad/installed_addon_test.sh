#!/usr/bin/env bash
# The add-on as a user installs it: client/freecad/install.sh into a fresh HOME, then
#   1. headless FreeCAD imports it from its user Mod folder and plans a part
#      (installed_addon_check.py);
#   2. the FreeCAD GUI under Xvfb loads the workbench, runs the "Plan setups" command and its
#      panel, and saves the window (client/freecad/tools/screenshot.py, which exits non-zero on
#      any failure).
# Usage: installed_addon_test.sh SETUP_PLANNER_SERVER   (CTest: freecad_installed_addon)
set -euo pipefail
server_bin=$1
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
work=$(mktemp -d)
server_pid=""
cleanup() {
  if [[ -n "$server_pid" ]]; then kill "$server_pid" 2>/dev/null || true; wait "$server_pid" 2>/dev/null || true; fi
  rm -rf "$work"
}
trap cleanup EXIT

export HOME=$work/home
mkdir -p "$HOME"
"$root/client/freecad/install.sh"

"$server_bin" --listen 127.0.0.1:0 --workers 2 2>"$work/server.log" &
server_pid=$!
port=""
for _ in $(seq 1 100); do
  port=$(sed -n 's/.*listening on port \([0-9]*\).*/\1/p' "$work/server.log" | head -n 1)
  [[ -n "$port" ]] && break
  sleep 0.1
done
if [[ -z "$port" ]]; then
  echo "installed_addon_test: setup-planner-server did not start" >&2
  cat "$work/server.log" >&2
  exit 1
fi
export SP_SERVER_ADDRESS=127.0.0.1:$port SP_STEP_PART=$root/tests/freecad/data/pocket_block.step
unset SETUP_PLANNER_STUBS

/usr/lib/freecad/bin/freecadcmd-python3 "$here/installed_addon_check.py" >"$work/headless.log" 2>&1 ||
  { cat "$work/headless.log"; exit 1; }
grep "installed add-on: OK" "$work/headless.log"

# The start page's web view refuses to run as root without this.
export QTWEBENGINE_DISABLE_SANDBOX=1 SP_SCREENSHOT=$work/gui.png
xvfb-run -a -s "-screen 0 1600x1000x24" /usr/lib/freecad/bin/freecad-python3 "$root/client/freecad/tools/screenshot.py" \
  >"$work/gui.log" 2>&1 || { cat "$work/gui.log"; exit 1; }
grep "screenshot: " "$work/gui.log"
test -s "$SP_SCREENSHOT"
echo "installed_addon_test: OK"
