#!/usr/bin/env bash
# Configures and builds into BUILD_DIR (default build/). Shared by demo.sh, test.sh, CI and Docker.
#   SP_SANITIZE=1  AddressSanitizer + UBSan build in build-asan/ (RelWithDebInfo with line tables
#                  only, -g1: what the sanitizers' stack traces read, at a fraction of -g's build time)
#   SP_TSAN=1      ThreadSanitizer build in build-tsan/
#   SP_BUILD_DIR   override the build folder
#   SP_CCACHE=0    do not use ccache
#   SP_TARGETS     build only these targets (space-separated), e.g. the container's two binaries
#   SP_BUILD_BENCH=0  leave out bench/ (and the tests of its exhaustive reference)
#   SP_REQUIRE_BROWSER=1  fail to configure unless three.js is there to embed into the HTML page
#                  and the page's browser test can run (CI; scripts/install-deps.sh --browser)
#   SP_REQUIRE_FREECAD=1  fail to configure unless the FreeCAD add-on tests can run (freecadcmd and
#                  xvfb-run; CI; scripts/install-deps.sh --freecad)
set -euo pipefail
cd "$(dirname "$0")/.."

build_type=Release
flags=()
dir=build
if [[ "${SP_SANITIZE:-0}" == "1" ]]; then
  build_type=RelWithDebInfo
  flags+=(-DSP_SANITIZE=ON "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O2 -g1 -DNDEBUG")
  dir=build-asan
elif [[ "${SP_TSAN:-0}" == "1" ]]; then
  build_type=RelWithDebInfo
  flags+=(-DSP_TSAN=ON)
  dir=build-tsan
fi
dir=${SP_BUILD_DIR:-$dir}
if [[ "${SP_BUILD_BENCH:-1}" == "0" ]]; then
  flags+=(-DSP_BUILD_BENCH=OFF)
fi
if [[ "${SP_REQUIRE_BROWSER:-0}" == "1" ]]; then
  flags+=(-DSP_REQUIRE_BROWSER_TEST=ON)
fi
if [[ "${SP_REQUIRE_FREECAD:-0}" == "1" ]]; then
  flags+=(-DSP_REQUIRE_FREECAD_TEST=ON)
fi

# A compiler cache when one is installed (scripts/install-deps.sh installs ccache): paths are taken
# relative to the checkout, so a fresh clone elsewhere on the same machine (CI) reuses the objects.
# SP_CCACHE=0 builds without it.
if [[ "${SP_CCACHE:-1}" == "1" ]] && command -v ccache >/dev/null; then
  export CCACHE_BASEDIR=${CCACHE_BASEDIR:-$PWD}
  flags+=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
fi

cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE="$build_type" "${flags[@]}" "$@" >&2
targets=()
for t in ${SP_TARGETS:-}; do targets+=(--target "$t"); done
cmake --build "$dir" -j"${SP_JOBS:-2}" "${targets[@]}" >&2
echo "$dir"
