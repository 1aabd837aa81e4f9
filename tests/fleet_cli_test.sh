#!/usr/bin/env bash
# evr-fleet end to end: a small fleet on Heidelberg against real csdb-server and router-server
# processes on loopback; then a second day that loads the first day's statistics.
# usage: fleet_cli_test.sh EVR_FLEET ROUTER_SERVER CSDB_SERVER HEIDELBERG.evr
set -u
fleet=$1 router_server=$2 csdb_server=$3 dataset=$4
source "$(dirname "$0")/cli_check.sh"
for f in "$dataset" "$router_server" "$csdb_server"; do
  if [[ ! -e $f ]]; then echo "skipped: $f not found"; exit 0; fi
done

pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null; wait "$p" 2>/dev/null; done; rm -rf "$work"; }
trap cleanup EXIT
wait_port() { for _ in $(seq 300); do [[ -s $1 ]] && return 0; sleep 0.1; done; echo "no port in $1"; return 1; }

"$csdb_server" --listen 127.0.0.1:0 --store none --dataset "$dataset" --port-file "$work/csdb.port" \
  --log-level warn >"$work/csdb.log" 2>&1 &
pids+=($!)
wait_port "$work/csdb.port" || exit 1
csdb=127.0.0.1:$(cat "$work/csdb.port")
"$router_server" --listen 127.0.0.1:0 --dataset "$dataset" --csdb "$csdb" --port-file "$work/router.port" \
  --log-level warn >"$work/router.log" 2>&1 &
pids+=($!)
wait_port "$work/router.port" || exit 1
router=127.0.0.1:$(cat "$work/router.port")

# Small batteries, so that the short Heidelberg trips (the map is scaled) need charging.
args=(--router "$router" --csdb "$csdb" --vehicles 120 --penetration 60% --battery-min 4 --battery-max 6
      --dataset "$dataset" --no-progress --seed 3)
check "day" 0 "ok / unreachable / failed \| [1-9][0-9]* / [0-9]+ / 0 " -- "$fleet" "${args[@]}" --out "$work/day1"
for f in vehicles.csv stations_hourly.csv statistics.csv rpc_latency.csv rpc_latency_histogram.csv summary.json summary.md; do
  [[ -s $work/day1/$f ]] || fail "day1/$f missing"
done
check "vehicles.csv header" 0 "^vehicle,level,battery_kwh,origin_node,destination_node,distance_km,departure_time,arrival_time,stops,replans,driving_s,waiting_s,charging_s,total_s,status" -- head -1 "$work/day1/vehicles.csv"
check "vehicles.csv rows" 0 "^121$" -- bash -c "wc -l < '$work/day1/vehicles.csv'"
check "summary says scaled" 0 "scaled" -- cat "$work/day1/summary.md"
check "summary.json" 0 '"vehicles":120,"penetration":0.6' -- cat "$work/day1/summary.json"
check "some charged" 0 "." -- awk -F, 'NR > 1 && $9 > 0' "$work/day1/vehicles.csv"
# driving + waiting + charging = total for every vehicle that arrived.
check "times add up" 0 "^0$" -- awk -F, 'NR > 1 && $15 == "ok" { d = $11 + $12 + $13 - $14; if (d > 0.01 || d < -0.01) bad++ } END { print bad + 0 }' "$work/day1/vehicles.csv"
check "levels split" 0 "^24 24 24 48$" -- awk -F, 'NR > 1 { n[$2]++ } END { print n[1], n[2], n[3], n[0] }' "$work/day1/vehicles.csv"
check "latency rows" 0 "router.PlanChargingRoute,[0-9]+,0," -- cat "$work/day1/rpc_latency.csv"
# The histogram's buckets add up to the calls of each method.
check "histogram adds up" 0 "^ok$" -- awk -F, 'FNR == 1 { next } FILENAME ~ /histogram/ { h[$1] += $3; next } { c[$1] = $2 }
  END { for (m in c) if (h[m] != c[m]) { print "bad", m; exit } print "ok" }' "$work/day1/rpc_latency_histogram.csv" "$work/day1/rpc_latency.csv"
check "statistics rows" 0 "^0,0,0," -- cat "$work/day1/statistics.csv"
# Every station's hours carry its power (the report's "where the waiting is" names it).
check "stations_hourly header" 0 "^station,hour,utilization,charge_points,sessions,mean_wait_s,max_kw$" -- head -1 "$work/day1/stations_hourly.csv"
check "stations_hourly power" 0 "^0$" -- awk -F, 'NR > 1 && !($7 > 0) { bad++ } END { print bad + 0 }' "$work/day1/stations_hourly.csv"

# The same seed again: the same vehicles (the scenario is reset at the start).
check "day again" 0 "" -- "$fleet" "${args[@]}" --out "$work/day1b"
check "same seed, same day" 0 "" -- cmp <(cut -d, -f1-15 "$work/day1/vehicles.csv") <(cut -d, -f1-15 "$work/day1b/vehicles.csv")

check "with statistics" 0 "statistics \| yes" -- "$fleet" "${args[@]}" --statistics "$work/day1/statistics.csv" --out "$work/day2"
check "bad penetration" 2 "penetration" -- "$fleet" --router "$router" --csdb "$csdb" --out "$work/x" --penetration 150
check "missing flags" 2 "required" -- "$fleet" --router "$router"
check "no router" 1 "GetDatasetInfo failed" -- timeout 60 "$fleet" --router 127.0.0.1:1 --csdb "$csdb" --out "$work/x"
finish
