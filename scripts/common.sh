# Shared by scripts/test and scripts/demo: paths and the build.
repo_root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build_dir=${EVR_BUILD_DIR:-$repo_root/build}
if [[ -z "${EVR_DATA_DIR:-}" && -d "$repo_root/../shared/data" ]]; then
  EVR_DATA_DIR=$(cd "$repo_root/../shared/data" && pwd)
fi
export EVR_DATA_DIR=${EVR_DATA_DIR:-}

evr_build() {
  cmake -S "$repo_root" -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE="${EVR_BUILD_TYPE:-RelWithDebInfo}" >/dev/null
  cmake --build "$build_dir" -j "${EVR_JOBS:-2}" "$@"
}

# Starts csdb-server and router-server on free loopback ports for data set $1 and sets $csdb and
# $router to their addresses. They are stopped by evr_stop_servers (call it from an EXIT trap).
evr_servers_dir=""
evr_server_pids=()
evr_start_servers() {
  local dataset=$1
  evr_servers_dir=$(mktemp -d /tmp/evr-servers.XXXXXX)
  "$build_dir/server/csdb-server" --listen 127.0.0.1:0 --port-file "$evr_servers_dir/csdb.port" --store none \
    --dataset "$dataset" --log-level warn >"$evr_servers_dir/csdb-server.log" 2>&1 &
  evr_server_pids+=($!)
  evr_wait_port "$evr_servers_dir/csdb.port" "${evr_server_pids[-1]}" csdb-server || return 1
  csdb=127.0.0.1:$(cat "$evr_servers_dir/csdb.port")
  "$build_dir/server/router-server" --listen 127.0.0.1:0 --port-file "$evr_servers_dir/router.port" \
    --dataset "$dataset" --csdb "$csdb" --log-level warn >"$evr_servers_dir/router-server.log" 2>&1 &
  evr_server_pids+=($!)
  evr_wait_port "$evr_servers_dir/router.port" "${evr_server_pids[-1]}" router-server || return 1
  router=127.0.0.1:$(cat "$evr_servers_dir/router.port")
  echo "csdb-server on $csdb, router-server on $router (logs in $evr_servers_dir)"
}
evr_wait_port() {
  for _ in $(seq 600); do
    [[ -s $1 ]] && return 0
    if ! kill -0 "$2" 2>/dev/null; then
      echo "$3 exited; its log:" >&2
      cat "$evr_servers_dir/$3.log" >&2
      return 1
    fi
    sleep 0.1
  done
  echo "$3 did not start within 60 s" >&2
  return 1
}
# SIGTERM lets both drain and exit cleanly.
evr_stop_servers() {
  local p
  for p in "${evr_server_pids[@]}"; do kill -TERM "$p" 2>/dev/null || true; done
  for p in "${evr_server_pids[@]}"; do wait "$p" 2>/dev/null || true; done
  evr_server_pids=()
  [[ -n $evr_servers_dir ]] && rm -rf "$evr_servers_dir"
  return 0
}
