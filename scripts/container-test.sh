#!/usr/bin/env bash
# Builds docker/Dockerfile without a Docker daemon and checks the image (docs/DEPLOY.md, "Container").
#
#   scripts/container-test.sh            needs root, buildah and debootstrap (install-deps.sh --container)
#
# 1. Base images offline: no registry is reachable here, so `debootstrap --variant=minbase bookworm`
#    from the mirror the machine's apt sources name is committed under the names the Dockerfile uses
#    (docker.io/library/debian:bookworm and :bookworm-slim). The same Dockerfile builds unchanged
#    from Docker Hub elsewhere. The root is cached in $SP_CONTAINER_CACHE and rebuilt when absent.
# 2. `buildah bud` (chroot isolation, vfs storage, --pull=never, layers cached) on a clean checkout
#    of HEAD (git archive: uncommitted changes are not in the image).
# 3. Checks: the image runs as uid 10001 with entry point setup-planner-server; ldd inside the image
#    finds every library of the three programs, and only the STEP worker maps OpenCASCADE; the
#    server started from the image (its
#    entry point and CMD, only the port changed) answers health SERVING and lists the service by
#    reflection, from the host and to the image's own client (its HEALTHCHECK); `setup-planner plan --server` on a bundled part gives the same JSON as the in-process
#    plan, stage timings aside; a plan request with html_page returns the same page as the host's
#    `plan --html`; SIGTERM drains and exits 0 within the grace period.
# Prints the image size and the build time. Host binaries come from $SP_BUILD_DIR (default build/,
# built if missing).
set -euo pipefail
cd "$(dirname "$0")/.."
repo=$PWD

scripts/install-deps.sh --container
cache=${SP_CONTAINER_CACHE:-/var/cache/setup-planner/container}
mkdir -p "$cache"
# Private storage, so nothing else on the machine sees or disturbs these images.
bah=(buildah --root "$cache/storage" --runroot "$cache/run" --storage-driver vfs)
image=localhost/setup-planner:container-test
work=$(mktemp -d /tmp/sp-container.XXXXXX)
server_pid=""
ctr=""
cleanup() {
  if [[ -n "$server_pid" ]] && kill -0 "$server_pid" 2>/dev/null; then kill "$server_pid" 2>/dev/null || true; fi
  if [[ -n "$ctr" ]]; then "${bah[@]}" rm "$ctr" >/dev/null 2>&1 || true; fi
  rm -rf "$work"
}
trap cleanup EXIT
fail() { echo "container-test: FAIL: $*" >&2; exit 1; }
say() { echo "container-test: $*" >&2; }

# The first deb URI of the machine's apt sources (deb822 or one-line format).
mirror() {
  local uri
  uri=$(grep -hs '^URIs:' /etc/apt/sources.list.d/*.sources | grep -v security | awk '{print $2; exit}')
  if [[ -z "$uri" ]]; then
    uri=$(grep -hs '^deb ' /etc/apt/sources.list /etc/apt/sources.list.d/*.list | grep -v security |
      awk '{print $2; exit}')
  fi
  echo "${uri:-http://deb.debian.org/debian}"
}

# 1. Base images.
root="$cache/bookworm-minbase"
if [[ ! -f "$root/.sp-complete" ]]; then
  say "debootstrap --variant=minbase bookworm from $(mirror) into $root"
  rm -rf "$root" "$root.tmp"
  debootstrap_args=(--variant=minbase)
  # Reuse the host's downloaded packages when there are any.
  [[ -d /var/cache/apt/archives ]] && debootstrap_args+=(--cache-dir=/var/cache/apt/archives)
  debootstrap "${debootstrap_args[@]}" bookworm "$root.tmp" "$(mirror)" >"$work/debootstrap.log" 2>&1 ||
    { tail -20 "$work/debootstrap.log" >&2; fail "debootstrap"; }
  # The same suites as the host (updates, security), so the image gets the host's package versions.
  if [[ -f /etc/apt/sources.list.d/debian.sources ]]; then
    cp /etc/apt/sources.list.d/debian.sources "$root.tmp/etc/apt/sources.list.d/debian.sources"
    rm -f "$root.tmp/etc/apt/sources.list"
  fi
  rm -rf "$root.tmp/var/cache/apt/archives/"*.deb "$root.tmp/var/lib/apt/lists/"*
  touch "$root.tmp/.sp-complete"
  mv "$root.tmp" "$root"
  "${bah[@]}" rmi -f docker.io/library/debian:bookworm docker.io/library/debian:bookworm-slim >/dev/null 2>&1 || true
fi
if ! "${bah[@]}" inspect --type image docker.io/library/debian:bookworm >/dev/null 2>&1; then
  say "committing $root as docker.io/library/debian:bookworm and :bookworm-slim"
  base=$("${bah[@]}" from scratch)
  mnt=$("${bah[@]}" mount "$base")
  tar -C "$root" --exclude=./.sp-complete -cf - . | tar -C "$mnt" -xf -
  "${bah[@]}" umount "$base" >/dev/null
  "${bah[@]}" config --cmd /bin/bash --env PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin "$base"
  "${bah[@]}" commit -q "$base" docker.io/library/debian:bookworm >/dev/null
  "${bah[@]}" rm "$base" >/dev/null
  "${bah[@]}" tag docker.io/library/debian:bookworm docker.io/library/debian:bookworm-slim
fi

# 2. Build on a clean checkout of HEAD, with the host's web/node_modules (three.js, as
# web/package-lock.json pins it) so that the build stage needs no node; the Dockerfile's
# install-deps.sh runs `npm ci` itself when it is absent or differs from the lock file.
git -C "$repo" archive --format=tar HEAD | tar -C "$work" --one-top-level=src -xf -
if [[ -d web/node_modules ]]; then cp -a web/node_modules "$work/src/web/"; fi
# apt inside the build reuses (and fills) the host's package cache when there is one; the
# compiler cache of the build stage lives in $cache/ccache, so a new commit recompiles only what
# changed (the Dockerfile's SP_CMAKE_ARGS and CCACHE_* arguments; empty, i.e. no cache, elsewhere).
mkdir -p "$cache/ccache"
volumes=(--volume "$cache/ccache:/ccache")
# SP_APT_CACHE= (empty) gives the build no host cache: two runs at once on one machine would
# otherwise wait on, or fail at, the one cache's lock.
apt_cache=${SP_APT_CACHE-/var/cache/apt/archives}
[[ -n "$apt_cache" && -d "$apt_cache" ]] && volumes+=(--volume "$apt_cache:/var/cache/apt/archives")
say "building docker/Dockerfile at $(git -C "$repo" rev-parse --short HEAD)"
build_start=$(date +%s)
"${bah[@]}" bud --isolation chroot --network host --pull=never --layers --format docker "${volumes[@]}" \
  --build-arg SP_CMAKE_ARGS=-DCMAKE_CXX_COMPILER_LAUNCHER=ccache --build-arg CCACHE_DIR=/ccache \
  --build-arg CCACHE_BASEDIR=/src -f "$work/src/docker/Dockerfile" -t "$image" "$work/src" >"$work/build.log" 2>&1 ||
  { tail -40 "$work/build.log" >&2; fail "buildah bud (log above)"; }
build_seconds=$(($(date +%s) - build_start))
grep -E "^\[[12]/2\] STEP|Using cache" "$work/build.log" | sed 's/^/container-test:   /' >&2 || true

# 3. Checks.
config() { "${bah[@]}" inspect --type image --format "$1" "$image"; }
[[ "$(config '{{.OCIv1.Config.User}}')" == "10001" ]] || fail "image user is '$(config '{{.OCIv1.Config.User}}')', not 10001"
[[ "$(config '{{.OCIv1.Config.Entrypoint}}')" == '[setup-planner-server]' ]] ||
  fail "entry point is $(config '{{.OCIv1.Config.Entrypoint}}')"
ctr=$("${bah[@]}" from --pull=never "$image")
run=("${bah[@]}" run --isolation chroot --network host "$ctr" --)
[[ "$("${run[@]}" id -u)" == "10001" ]] || fail "a process in the image does not run as uid 10001"
"${run[@]}" sh -c 'ldd /usr/local/bin/setup-planner-server /usr/local/bin/setup-planner /usr/local/bin/setup-planner-step-worker' \
  >"$work/ldd.txt" 2>&1 ||
  { cat "$work/ldd.txt" >&2; fail "ldd inside the image"; }
if grep -q "not found" "$work/ldd.txt"; then grep "not found" "$work/ldd.txt" >&2; fail "missing libraries"; fi
say "ldd: $(grep -c '=>' "$work/ldd.txt") library lines, none missing"
# OpenCASCADE (libTK*) is the STEP worker's alone: the server and the CLI read STEP through it.
"${run[@]}" sh -c 'ldd /usr/local/bin/setup-planner-server /usr/local/bin/setup-planner' >"$work/ldd-front.txt" 2>&1
if grep -q "libTK" "$work/ldd-front.txt"; then fail "the server or the CLI links OpenCASCADE"; fi
grep -q "libTKSTEP" <<<"$("${run[@]}" ldd /usr/local/bin/setup-planner-step-worker)" ||
  fail "the STEP worker does not link OpenCASCADE's STEP reader"

build=${SP_BUILD_DIR:-build}
if [[ ! -x "$build/client/setup-planner" ]]; then
  SP_BUILD_DIR=$build SP_TARGETS="setup-planner" scripts/build.sh >/dev/null
fi
client=$build/client/setup-planner
# The image's own entry point and CMD; only the port becomes a free one (the host network is shared).
port=$(/usr/bin/python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
mapfile -t cmd < <(config '{{range .OCIv1.Config.Entrypoint}}{{println .}}{{end}}{{range .OCIv1.Config.Cmd}}{{println .}}{{end}}' |
  sed '/^$/d' | sed -E "s/^(.*):50051$/\\1:$port/")
grace=$(printf '%s\n' "${cmd[@]}" | awk 'prev == "--shutdown-grace-seconds" {print} {prev = $0}')
grace=${grace:-10}
say "starting ${cmd[*]}"
"${run[@]}" "${cmd[@]}" 2>"$work/server.log" &
server_pid=$!
for _ in $(seq 100); do
  grep -q "listening on port" "$work/server.log" && break
  kill -0 "$server_pid" 2>/dev/null || { cat "$work/server.log" >&2; fail "the server exited at start"; }
  sleep 0.2
done
grep -q "listening on port $port" "$work/server.log" || { cat "$work/server.log" >&2; fail "the server does not listen on $port"; }

[[ "$("$client" health --server "127.0.0.1:$port" --timeout 10)" == "SERVING" ]] || fail "health is not SERVING"
# The image's own HEALTHCHECK command, with the image's client.
[[ "$("${run[@]}" setup-planner health --server "127.0.0.1:$port" --timeout 10)" == "SERVING" ]] ||
  fail "setup-planner health inside the image is not SERVING"
[[ "$("$client" health --server "127.0.0.1:$port" --service setupplanner.v1.SetupPlanner --timeout 10)" == "SERVING" ]] ||
  fail "health of setupplanner.v1.SetupPlanner is not SERVING"
protoc -I tests/server --python_out="$work" tests/server/reflection_wire.proto
/usr/bin/python3 - "$work" "127.0.0.1:$port" <<'EOF' || fail "reflection does not list setupplanner.v1.SetupPlanner"
import sys
sys.path.insert(0, sys.argv[1])
import grpc
import reflection_wire_pb2 as pb
channel = grpc.insecure_channel(sys.argv[2])
call = channel.stream_stream("/grpc.reflection.v1alpha.ServerReflection/ServerReflectionInfo",
                             request_serializer=pb.ServerReflectionRequest.SerializeToString,
                             response_deserializer=pb.ServerReflectionResponse.FromString)
names = [s.name for r in call(iter([pb.ServerReflectionRequest(list_services="")]), timeout=10)
         for s in r.list_services_response.service]
print("container-test: reflection lists", ", ".join(names), file=sys.stderr)
sys.exit(0 if "setupplanner.v1.SetupPlanner" in names else 1)
EOF

# An STL, and a STEP part: the image's server reads STEP with the worker beside it in the image and
# returns the results per B-rep face ("cad_faces") that the host computes with its own worker.
for part in examples/block_featuretype.stl tests/data/step/l_bracket_caxif.stp; do
plan_args=(plan "$part" --weld-tolerance 1e-6 --tool-radius 0.5 --json -)
"$client" "${plan_args[@]}" >"$work/local.json" || fail "in-process plan of $part"
"$client" "${plan_args[@]}" --server "127.0.0.1:$port" --timeout 300 >"$work/remote.json" || fail "plan --server of $part"
/usr/bin/python3 - "$work/local.json" "$work/remote.json" <<'EOF' || fail "plan --server of $part differs from the in-process plan"
import json, sys
def load(path):
    plan = json.load(open(path))
    def strip(x):
        if isinstance(x, dict):
            return {k: strip(v) for k, v in x.items() if k != "timings_s"}
        if isinstance(x, list):
            return [strip(v) for v in x]
        return x
    return strip(plan)
local, remote = load(sys.argv[1]), load(sys.argv[2])
sys.exit(0 if local == remote else 1)
EOF
say "plan --server on $part: same JSON as in-process (timings aside)"
done

# The HTML page: the image's server embeds three.js (a configure without it fails), so a request
# with html_page returns the page, the same bytes as the host's `plan --html` of the same file.
page_part=examples/block_featuretype.stl
"$client" plan "$page_part" --weld-tolerance 1e-6 --tool-radius 0.5 --html "$work/local.html" >/dev/null ||
  fail "in-process plan --html of $page_part"
protoc -I proto --python_out="$work" proto/setupplanner/v1/setup_planner.proto
/usr/bin/python3 - "$work" "127.0.0.1:$port" "$page_part" "$work/local.html" <<'EOF' || fail "the server's html_page of $page_part"
import sys
sys.path.insert(0, sys.argv[1])
import grpc
from setupplanner.v1 import setup_planner_pb2 as pb
path = sys.argv[3]
request = pb.PlanRequest(html_page=True)
request.mesh.file.format = pb.MESH_FORMAT_STL
request.mesh.file.data = open(path, "rb").read()
request.mesh.file.name = path
request.load.weld_relative_tolerance = 1e-6
request.tool.radius = 0.5
channel = grpc.insecure_channel(sys.argv[2], options=[("grpc.max_receive_message_length", 64 << 20)])
plan = channel.unary_unary("/setupplanner.v1.SetupPlanner/Plan", request_serializer=pb.PlanRequest.SerializeToString,
                           response_deserializer=pb.PlanResponse.FromString)
try:
    page = plan(request, timeout=300).html_page
except grpc.RpcError as e:
    print(f"container-test: html_page request: {e.code().name}: {e.details()}", file=sys.stderr)
    sys.exit(1)
same = page == open(sys.argv[4], "rb").read()
print(f"container-test: html_page of {path}: {len(page)} bytes, {'the same as' if same else 'DIFFERENT from'}"
      " the host's plan --html", file=sys.stderr)
sys.exit(0 if page and same else 1)
EOF

stop_start=$(date +%s.%N)
# SIGTERM to the server process itself (a child of buildah run), as a container runtime would send.
# The server process among the descendants of our `buildah run`.
descendants() {
  local child
  for child in $(pgrep -P "$1" || true); do
    echo "$child"
    descendants "$child"
  done
}
server_process=""
for p in $(descendants "$server_pid"); do
  [[ "$(cat "/proc/$p/comm" 2>/dev/null)" == setup-planner-s* ]] && server_process=$p
done
[[ -n "$server_process" ]] || fail "cannot find the server process under buildah run ($server_pid)"
kill -TERM "$server_process"
set +e
wait "$server_pid"
code=$?
set -e
server_pid=""
stop_seconds=$(/usr/bin/python3 -c "import time; print(f'{time.time() - $stop_start:.2f}')")
grep -q "SIGTERM received" "$work/server.log" || { cat "$work/server.log" >&2; fail "the server did not see SIGTERM"; }
[[ "$code" == "0" ]] || { cat "$work/server.log" >&2; fail "exit code $code after SIGTERM"; }
/usr/bin/python3 -c "import sys; sys.exit(0 if $stop_seconds < $grace else 1)" ||
  fail "stopping took $stop_seconds s, more than the grace period of $grace s"
say "SIGTERM: drained and exited 0 in $stop_seconds s (grace $grace s)"

size=$("${bah[@]}" images --noheading --format '{{.Size}}' "$image")
say "image $image: $size, build ${build_seconds} s"
# vfs stores every layer as a full copy, so drop the untagged images of this and earlier builds,
# except the ones the next build reuses: each stage's steps up to its install-deps.sh RUN (and
# the web/ copy before it).
keep=$(awk '/STEP [0-9]+\/[0-9]+:/ {step = $0; next}
            /^--> / && step ~ /FROM|WORKDIR|install-deps|COPY web/ {id = $NF; print substr(id, 1, 11)}' "$work/build.log")
for id in $("${bah[@]}" images --noheading --filter dangling=true --format '{{.ID}}'); do
  grep -qx "${id:0:11}" <<<"$keep" || "${bah[@]}" rmi "$id" >/dev/null 2>&1 || true
done
echo "container-test: OK"
