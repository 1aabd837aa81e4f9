#!/usr/bin/env bash
# csdb-server and csdb-call as processes with the bearer token out of the command line (issue
# #20 items 10, 11, 3): --token-file and $EVR_TOKEN work and leave /proc/PID/cmdline clean,
# --token works with a warning, --protect-vehicle-reads guards ListVehicleStops, and a station
# file with 2^31 - 1 points at one station is served at once (the row is rejected, not allocated).
# Loopback only. Usage: token_cli_test.sh CSDB_SERVER CSDB_CALL
set -uo pipefail
csdb_server=$1 csdb_call=$2
source "$(dirname "$0")/cli_check.sh"

pids=()
stop_servers() { for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null; done; }
trap 'stop_servers; rm -rf "$work"' EXIT
wait_port() { for _ in $(seq 100); do [[ -s $1 ]] && return 0; sleep 0.1; done; return 1; }

token=tok-$RANDOM-$RANDOM-secret
printf '%s\n' "$token" >"$work/token"
chmod 600 "$work/token"
printf 'id,name,lat,lon,points,kw\na,A,52.5,13.4,2,50\nb,B,52.6,13.5,2147483647,50\nc,C,52.7,13.6,4,150\n' \
  >"$work/stations.csv"

# start NAME ARGS...: a csdb-server on a free loopback port; sets $port and $pid.
start() {
  local name=$1
  shift
  rm -f "$work/$name.port"
  "$csdb_server" --listen 127.0.0.1:0 --store none --stations "$work/stations.csv" --port-file "$work/$name.port" \
    "$@" 2>"$work/$name.log" &
  pid=$!
  pids+=("$pid")
  wait_port "$work/$name.port" || { fail "$name: csdb-server did not start"; cat "$work/$name.log"; return 1; }
  port=$(cat "$work/$name.port")
}

announce='{"vehicle":"car-1","trip":"a","now":1700000000,"stops":[{"index":0,"station":"stations/1","arrival_time":1700000600,"charging_duration":1800}]}'
list='{"vehicle":"car-1"}'

start file --token-file "$work/token" --protect-vehicle-reads
c=("$csdb_call" --timeout-s 5 --target "127.0.0.1:$port")
check "the oversized station row is rejected, the others served" 0 '"stations/1"' -- "${c[@]}" ListStations '{}'
check "2 stations loaded" 0 "2 stations" -- cat "$work/file.log"
check "the row left out is logged" 0 "line 3: points '2147483647' is not an integer in 1..1000" -- cat "$work/file.log"
check "no token: UNAUTHENTICATED" 1 "error 16" -- "${c[@]}" AnnounceStops "$announce"
check "--token-file" 0 '"stored":1' -- "${c[@]}" --token-file "$work/token" AnnounceStops "$announce"
check "\$EVR_TOKEN" 0 '"unchanged":1' -- env EVR_TOKEN="$token" "${c[@]}" AnnounceStops "$announce"
check "--token warns" 0 "warning: --token shows the token" -- "${c[@]}" --token "$token" AnnounceStops "$announce"
check "wrong token" 1 "error 16" -- env EVR_TOKEN=wrong "${c[@]}" AnnounceStops "$announce"
check "protected vehicle read without token" 1 "error 16" -- "${c[@]}" ListVehicleStops "$list"
check "protected vehicle read with token" 0 '"trip":"a"' -- "${c[@]}" --token-file "$work/token" ListVehicleStops "$list"
check "station reads stay open" 0 '"estimates"' -- "${c[@]}" EstimateWaits \
  '{"now":1700000000,"queries":[{"station":"stations/1","arrival_time":1700000600}]}'
if tr '\0' ' ' <"/proc/$pid/cmdline" | grep -q -- "$token"; then fail "the token is in /proc/PID/cmdline"; else
  passes=$((passes + 1)); fi
check "no --token warning with --token-file" 1 "" -- grep -q "warning: --token" "$work/file.log"

export EVR_TOKEN=$token
start env
unset EVR_TOKEN
c=("$csdb_call" --timeout-s 5 --target "127.0.0.1:$port")
check "server token from \$EVR_TOKEN" 0 '"stored":1' -- "${c[@]}" --token-file "$work/token" AnnounceStops "$announce"
check "and required" 1 "error 16" -- "${c[@]}" AnnounceStops "$announce"
check "unprotected vehicle read" 0 '"trip":"a"' -- "${c[@]}" ListVehicleStops "$list"

start flag --token "$token"
check "server --token warns" 0 "warning: --token shows the token" -- cat "$work/flag.log"

check "--protect-vehicle-reads needs a token" 2 "needs a token" -- env -u EVR_TOKEN "$csdb_server" \
  --listen 127.0.0.1:0 --store none --stations "$work/stations.csv" --protect-vehicle-reads
check "--token and --token-file exclude each other" 2 "not both" -- "$csdb_server" --listen 127.0.0.1:0 \
  --store none --stations "$work/stations.csv" --token x --token-file "$work/token"
printf 'two words\n' >"$work/bad-token"
check "a malformed token file is refused" 2 "printable ASCII" -- "$csdb_server" --listen 127.0.0.1:0 \
  --store none --stations "$work/stations.csv" --token-file "$work/bad-token"
check "an unreadable token file is refused" 2 "cannot read --token-file" -- "$csdb_call" \
  --token-file "$work/none" Ping '{}'

echo "$passes passed, $failures failed"
[[ $failures -eq 0 ]]
