#!/usr/bin/env bash
# The single list of system dependencies (Debian 12 packages). Used by scripts/demo.sh,
# scripts/test.sh, CI and docker/Dockerfile. Idempotent: a fast no-op when everything is present.
#   scripts/install-deps.sh            build + test dependencies, and three.js for the HTML page:
#                                      `npm ci` in web/ (pinned by web/package-lock.json, from the
#                                      npm registry; node and npm are installed for it when needed)
#   scripts/install-deps.sh --runtime  only the shared libraries the binaries need at run time
#   (see below for --container, --browser and --freecad)
set -euo pipefail

build_packages=(
  build-essential cmake pkg-config git
  libcgal-dev libgmp-dev libmpfr-dev libboost-dev
  libembree-dev libtbb-dev
  libgrpc++-dev libgrpc-dev protobuf-compiler-grpc libprotobuf-dev protobuf-compiler
  libabsl-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  nlohmann-json3-dev libpng-dev zlib1g-dev
  libocct-data-exchange-dev libocct-modeling-algorithms-dev libocct-modeling-data-dev libocct-foundation-dev
  lib3mf-dev
  python3 python3-grpcio python3-protobuf python3-numpy
  clang libclang-rt-14-dev clang-format ccache
  openssl  # the server's TLS tests make their certificates at test time
)
runtime_packages=(
  libembree3-3 libtbb12 libgrpc++1.51 libgrpc29 libprotobuf32 libabsl20220623
  libc-ares2 libre2-9 libssl3
  libgmp10 libmpfr6 libpng16-16 zlib1g ca-certificates
  libocct-data-exchange-7.6 libocct-modeling-algorithms-7.6 libocct-modeling-data-7.6 libocct-foundation-7.6
  lib3mf1
)
# Extra groups, each for one kind of test that .ci/run adds (a flag each, combinable):
#   --container  buildah + debootstrap (scripts/container-test.sh)
#   --browser    headless Chromium + Node for the HTML page's browser test, then `npm ci` in web/
#                (playwright-core drives Chromium; three.js as by default)
#   --freecad    headless FreeCAD and its Python gRPC (tests of the FreeCAD CAM add-on)
container_packages=(buildah debootstrap)
browser_packages=(chromium)
freecad_packages=(freecad-python3 python3-grpcio python3-protobuf xvfb)

packages=()
for arg in "$@"; do
  case "$arg" in
    --runtime) packages+=("${runtime_packages[@]}") ;;
    --container) packages+=("${container_packages[@]}") ;;
    --browser) packages+=("${browser_packages[@]}") ;;
    --freecad) packages+=("${freecad_packages[@]}") ;;
    *) echo "install-deps: unknown option $arg" >&2; exit 2 ;;
  esac
done
if [[ $# -eq 0 ]]; then
  packages=("${build_packages[@]}")
fi
web=0
for arg in "$@"; do
  if [[ "$arg" == "--browser" ]]; then web=1; fi
done
if [[ $# -eq 0 ]]; then web=1; fi

# web/node_modules from the lock file, unless it already holds exactly the packages the lock file
# pins (npm keeps its copy of the lock in node_modules/.package-lock.json).
web_dir="$(cd "$(dirname "$0")/.." && pwd)/web"
web_current() {
  local want have
  want=$(grep '"integrity"' "$web_dir/package-lock.json" | sort)
  have=$(grep '"integrity"' "$web_dir/node_modules/.package-lock.json" 2>/dev/null | sort || true)
  [[ -n "$want" && "$want" == "$have" ]]
}
npm_ci() {
  if web_current; then return 0; fi
  echo "install-deps: npm ci in $web_dir" >&2
  (cd "$web_dir" && npm ci --ignore-scripts --no-audit --no-fund >&2)
}
# Node runs `npm ci` (and the browser test): installed when web/node_modules is not current or
# --browser asks for it. Debian's nodejs has npm in its own package; some repackaged nodejs builds
# include it.
if [[ $web == 1 ]]; then
  if [[ " $* " == *" --browser "* ]] || ! web_current; then
    packages+=(nodejs)
    if ! command -v npm >/dev/null; then packages+=(npm); fi
  fi
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [[ ${#missing[@]} -eq 0 ]]; then
  if [[ $web == 1 ]]; then npm_ci; fi
  exit 0
fi

sudo=""
if [[ $(id -u) -ne 0 ]]; then
  sudo="sudo"
fi
echo "install-deps: installing ${missing[*]}" >&2
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
if [[ $web == 1 ]]; then npm_ci; fi
