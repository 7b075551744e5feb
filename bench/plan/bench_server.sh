# Sourced by the bench/plan scripts that drive a setup-planner-server: a scratch directory
# ($work), a server on a random loopback port ($port, $server_pid, its log in $work/server.log)
# started by start_server BUILD_DIR FLAGS..., and a trap that stops it and removes $work.
work=$(mktemp -d)
server_pid=
port=
cleanup() {
  if [[ -n "$server_pid" ]]; then kill "$server_pid" 2>/dev/null || true; wait "$server_pid" 2>/dev/null || true; fi
  rm -rf "$work"
}
trap cleanup EXIT
# start_server BUILD_DIR [SERVER FLAGS...]: returns once the server answers health checks.
start_server() {
  local build=$1
  shift
  port=$((50000 + RANDOM % 10000))
  "$build"/server/setup-planner-server --listen 127.0.0.1:$port "$@" 2>"$work/server.log" &
  server_pid=$!
  for _ in $(seq 100); do
    "$build"/client/setup-planner health --server 127.0.0.1:$port >/dev/null 2>&1 && return 0
    sleep 0.1
  done
  echo "$0: the server did not start; its log:" >&2
  cat "$work/server.log" >&2
  return 1
}
