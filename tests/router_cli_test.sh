#!/usr/bin/env bash
# End-to-end checks of router-server, csdb-server and evr-query as processes: plan, pareto, range
# and info answer (tables and --json), --geojson writes a FeatureCollection, errors exit 1 with the
# gRPC status name, bad command lines exit 2, and SIGTERM stops the servers cleanly.
# Usage: router_cli_test.sh ROUTER_SERVER CSDB_SERVER EVR_QUERY EVR_PREPARE
set -uo pipefail
router_server=$1 csdb_server=$2 query=$3 prepare=$4
source "$(dirname "$0")/cli_check.sh"

data=${EVR_DATA_DIR:-${EVR_SOURCE_DIR:-$(dirname "$0")/..}/../shared/data}
roads=$data/roads/de-etisplus-impact-graph.graphml
stations=$data/charging/bnetza-ladesaeulenregister-2022-01-01.csv
if [[ ! -f $roads || ! -f $stations ]]; then
  echo "skipped: $roads or $stations not found"
  exit 0
fi
"$prepare" --roads "$roads" --stations "$stations" --profile autobahn --max-snap-km 2 --no-progress \
  --log-level warn --out "$work/de.evr" >/dev/null || { echo "FAIL prepare"; exit 1; }

pids=()
stop_servers() { for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null; done; }
trap 'stop_servers; rm -rf "$work"' EXIT
wait_port() { for _ in $(seq 100); do [[ -s $1 ]] && return 0; sleep 0.1; done; return 1; }

"$csdb_server" --listen 127.0.0.1:0 --store none --dataset "$work/de.evr" --port-file "$work/csdb.port" \
  --log-level warn 2>"$work/csdb.log" &
pids+=($!)
wait_port "$work/csdb.port" || { echo "FAIL csdb-server did not start"; cat "$work/csdb.log"; exit 1; }
csdb=127.0.0.1:$(cat "$work/csdb.port")
# 127.0.0.1:1 is allowed but closed (the CSDB-down checks); 127.0.0.1:2 is not allowed.
"$router_server" --listen 127.0.0.1:0 --dataset "$work/de.evr" --csdb "$csdb" --csdb-allow 127.0.0.1:1 --threads 2 \
  --port-file "$work/router.port" --log-level warn 2>"$work/router.log" &
router_pid=$!
pids+=($router_pid)
wait_port "$work/router.port" || { echo "FAIL router-server did not start"; cat "$work/router.log"; exit 1; }
q=("$query" --router "127.0.0.1:$(cat "$work/router.port")")

check "server usage" 2 "usage:" -- "$router_server"
check "server bad threads" 2 "threads" -- "$router_server" --dataset x --threads 0
check "server missing data set" 1 "nope.evr" -- "$router_server" --dataset "$work/nope.evr" --listen 127.0.0.1:0
check "query usage" 2 "usage:" -- "$query"
check "query unknown command" 2 "unknown command" -- "$query" fly
check "query needs --to" 2 "needs --from and --to" -- "$query" plan --from 53.55,9.99 --battery 40
check "query bad waypoint" 2 "LAT,LNG" -- "$query" plan --from here --to 48.14,11.58 --battery 40
check "query bad strategy" 2 "strategy" -- "${q[@]}" plan --from 53.55,9.99 --to 48.14,11.58 --battery 40 --strategy slow

check "info" 0 "^stations: [0-9]+" -- "${q[@]}" info
check "info stations" 0 "^stations/0 " -- "${q[@]}" info --stations
check "plan Hamburg-Munich with CSDB waits" 0 "^total [0-9]+h[0-9]+m .* stops" -- "${q[@]}" plan --from 53.55,9.99 \
  --to 48.14,11.58 --battery 40 --strategy adaptive --csdb "$csdb"
check "plan table has stops" 0 "stop stations/[0-9]+" -- "${q[@]}" plan --from 53.55,9.99 --to 48.14,11.58 \
  --battery 40 --strategy min-charge --depart 1700000000
check "plan best departure" 0 "^best departure \(least total time\)" -- "${q[@]}" plan --from 53.55,9.99 \
  --to 48.14,11.58 --battery 40 --depart 1700000000 --latest-departure 1700003600 --departure-step-s 1800 \
  --csdb "$csdb" --csdb-now 1700000000
check "query bad --minimize" 2 "minimize" -- "${q[@]}" plan --from 53.55,9.99 --to 48.14,11.58 --battery 40 \
  --latest-departure 1700003600 --minimize soon
check "reversed window exits 1" 1 "INVALID_ARGUMENT: departure_window.latest" -- "${q[@]}" plan --from 53.55,9.99 \
  --to 48.14,11.58 --battery 40 --depart 1700000000 --latest-departure 1699990000
check "pareto" 0 "Pareto-optimal routes" -- "${q[@]}" pareto --from 53.55,9.99 --to 48.14,11.58
check "plan --geojson" 0 "" -- "${q[@]}" plan --from 53.55,9.99 --to 48.14,11.58 --battery 40 --geojson "$work/plan.geojson"
check "range" 0 "^reachable with up to 1 charging stops: [0-9]+ nodes" -- "${q[@]}" range --from 53.55,9.99 \
  --battery 40 --soc 0.8 --max-stops 1 --geojson "$work/range.geojson"
check "range needs a battery" 2 "range needs --battery or --preset" -- "${q[@]}" range --from 53.55,9.99
check "range takes no --to" 2 "no --to" -- "${q[@]}" range --from 53.55,9.99 --to 48.14,11.58 --battery 40
check "range too many stops exits 1" 1 "INVALID_ARGUMENT: max_charging_stops" -- "${q[@]}" range --from 53.55,9.99 \
  --battery 40 --max-stops 11

json_ok() {  # json_ok NAME FILE: python parses it and it has the key
  if python3 -c "import json,sys; d=json.load(open(sys.argv[1])); assert sys.argv[2] in d, d.keys()" "$2" "$3" 2>"$work/err"; then
    passes=$((passes + 1))
  else
    fail "$1: not JSON with '$3'"; tail -3 "$work/err"
  fi
}
"${q[@]}" plan --from 53.55,9.99 --to 48.14,11.58 --battery 40 --json >"$work/plan.json" 2>&1
json_ok "plan --json" "$work/plan.json" totals
"${q[@]}" pareto --from stations/0 --to stations/100 --json >"$work/pareto.json" 2>&1
json_ok "pareto --json" "$work/pareto.json" routes
"${q[@]}" info --json >"$work/info.json" 2>&1
json_ok "info --json" "$work/info.json" fingerprint
json_ok "geojson" "$work/plan.geojson" features
if python3 -c "import json,sys; d=json.load(open(sys.argv[1])); t=[f['geometry']['type'] for f in d['features']]; assert t == ['Polygon', 'Point'], t" "$work/range.geojson"; then
  passes=$((passes + 1))
else
  fail "range geojson has the outline and the origin"
fi
if python3 -c "import json,sys; d=json.load(open(sys.argv[1])); t=[f['geometry']['type'] for f in d['features']]; assert 'LineString' in t and 'Point' in t" "$work/plan.geojson"; then
  passes=$((passes + 1))
else
  fail "geojson has routes and stops"
fi

check "unknown station exits 1" 1 "NOT_FOUND" -- "${q[@]}" plan --from stations/999999 --to 48.14,11.58 --battery 40
check "bad battery exits 1" 1 "INVALID_ARGUMENT" -- "${q[@]}" plan --from 53.55,9.99 --to 48.14,11.58 --battery 0
check "too far exits 1" 1 "NOT_FOUND: .*km" -- "${q[@]}" pareto --from 40,0 --to 48.14,11.58
check "CSDB down exits 1" 1 "UNAVAILABLE" -- "${q[@]}" plan --from 53.55,9.99 --to 48.14,11.58 --battery 40 \
  --csdb 127.0.0.1:1
check "CSDB down with fallback" 0 "waits are zero" -- "${q[@]}" plan --from 53.55,9.99 --to 48.14,11.58 \
  --battery 40 --csdb 127.0.0.1:1 --waits-fallback
check "a CSDB not allowed exits 1" 1 "PERMISSION_DENIED" -- "${q[@]}" plan --from 53.55,9.99 --to 48.14,11.58 \
  --battery 40 --csdb 127.0.0.1:2 --waits-fallback
check "deadline exits 1" 1 "DEADLINE_EXCEEDED" -- "${q[@]}" --deadline-ms 1 plan --from 53.55,9.99 \
  --to 48.14,11.58 --battery 20 --strategy economic --csdb "$csdb"
check "no router exits 1" 1 "UNAVAILABLE" -- "$query" --router 127.0.0.1:1 --deadline-ms 2000 info

kill -TERM "$router_pid"
if wait "$router_pid"; then
  passes=$((passes + 1))
else
  fail "router-server SIGTERM"; tail -3 "$work/router.log"
fi
finish
