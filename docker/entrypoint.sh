#!/bin/sh
# Entrypoint of the evroute images, run under tini (PID 1), which forwards SIGTERM to the server
# and reaps children. Turns EVR_* environment variables into the servers' flags (docs/containers.md
# lists them). Flags given after the image name come later on the command line, and the servers
# keep the last value of a flag, so a flag beats the environment. Any other command (evr-prepare,
# evr-fleet, evr-query, csdb-call, evr-health, sh) runs as given.
set -eu

cmd=${1:-}
[ $# -gt 0 ] && shift

# The CSDB's bearer token never goes on a command line (/proc/PID/cmdline is world-readable):
# the programs read $EVR_TOKEN themselves, and a secret file (EVR_TOKEN_FILE, default the
# compose secret /run/secrets/evr_token) becomes --token-file.
token_file=${EVR_TOKEN_FILE:-/run/secrets/evr_token}
token_args=""
if [ -s "$token_file" ]; then token_args="--token-file $token_file"; fi
has_token() { [ -n "$token_args" ] || [ -n "${EVR_TOKEN:-}" ]; }

# has_flag FLAG ARGS...: whether FLAG is among ARGS.
has_flag() {
  flag=$1
  shift
  for a in "$@"; do [ "$a" = "$flag" ] && return 0; done
  return 1
}

case $cmd in
  router-server)
    set -- --listen "${EVR_LISTEN:-0.0.0.0:50051}" --dataset "${EVR_DATASET:-/data/dataset.evr}" \
      ${EVR_CSDB:+--csdb "$EVR_CSDB"} ${EVR_THREADS:+--threads "$EVR_THREADS"} \
      ${EVR_DRAIN_S:+--drain-s "$EVR_DRAIN_S"} ${EVR_LOG_LEVEL:+--log-level "$EVR_LOG_LEVEL"} \
      ${EVR_HTTP_LISTEN:+--http-listen "$EVR_HTTP_LISTEN"} --web-dir "${EVR_WEB_DIR:-/usr/share/evroute/web}" \
      ${EVR_MAP_CSDB_URL:+--map-csdb-url "$EVR_MAP_CSDB_URL"} "$@"
    ;;
  csdb-server)
    # csdb-server wants exactly one station source: the data set's stations unless EVR_STATIONS
    # or a --stations/--dataset flag names one.
    source=""
    if has_flag --stations "$@" || has_flag --dataset "$@"; then :
    elif [ -n "${EVR_STATIONS:-}" ]; then source="--stations $EVR_STATIONS"
    else source="--dataset ${EVR_DATASET:-/data/dataset.evr}"; fi
    # With a token, a vehicle's planned stops (ListVehicleStops, Watch) need it too, unless
    # EVR_PROTECT_VEHICLE_READS=0.
    protect=""
    if has_token && [ "${EVR_PROTECT_VEHICLE_READS:-1}" != 0 ]; then protect=--protect-vehicle-reads; fi
    # $source and $token_args are split on purpose (flag and path; the paths have no blanks).
    # shellcheck disable=SC2086
    set -- --listen "${EVR_LISTEN:-0.0.0.0:50052}" --store "${EVR_STORE:-/var/lib/evroute/csdb.db}" \
      $source ${EVR_STATION_TYPE:+--station-type "$EVR_STATION_TYPE"} $token_args $protect \
      ${EVR_SYNC:+--sync "$EVR_SYNC"} ${EVR_DRAIN_S:+--drain-s "$EVR_DRAIN_S"} \
      ${EVR_LOG_LEVEL:+--log-level "$EVR_LOG_LEVEL"} ${EVR_HTTP_LISTEN:+--http-listen "$EVR_HTTP_LISTEN"} "$@"
    ;;
  evr-fleet)
    # The fleet writes to the CSDB, so it needs the CSDB's token when the CSDB has one
    # ($EVR_TOKEN it reads itself).
    # shellcheck disable=SC2086
    set -- $token_args "$@"
    ;;
  "")
    echo "evr-entrypoint: no command (router-server, csdb-server, evr-prepare, evr-fleet, evr-query, csdb-call, evr-health)" >&2
    exit 2
    ;;
esac

exec "$cmd" "$@"
