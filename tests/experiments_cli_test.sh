#!/usr/bin/env bash
# evr-experiments end to end with a fake evr-fleet (a shell script that writes the output files
# of a run): the grid, a failing run, resume, --report-only on a grid and on one run directory,
# and command-line errors.
# With the optional arguments, also a tiny real grid: evr-fleet against a csdb-server and a
# router-server on loopback serving DATASET (skipped when a binary or the data set is missing).
# usage: experiments_cli_test.sh path/to/evr-experiments [EVR_FLEET ROUTER_SERVER CSDB_SERVER DATASET]
set -uo pipefail
exp=$1
real_fleet=${2:-}
router_server=${3:-}
csdb_server=${4:-}
dataset=${5:-}
source "$(dirname "$0")/cli_check.sh"

fake=$work/fake-fleet
cat >"$fake" <<'SH'
#!/bin/sh
out=; pen=; seed=; strategy=; stats=false
while [ $# -gt 0 ]; do
  case $1 in
    --out) out=$2; shift;; --penetration) pen=$2; shift;; --seed) seed=$2; shift;;
    --strategy) strategy=$2; shift;; --statistics) stats=true; [ -f "$2" ] || exit 4; shift;;
  esac
  shift
done
[ "$pen" = 1 ] && [ "$seed" = 2 ] && [ -z "${FAKE_FLEET_HEALED:-}" ] && { echo "simulated crash" >&2; exit 9; }
mkdir -p "$out"
w=$(awk "BEGIN { print (1 - $pen) * 20000 + 600 * $seed }")
cat >"$out/summary.json" <<JSON
{"vehicles":30,"penetration":$pen,"strategy":"$strategy","seed":$seed,"statistics":$stats,"wall_s":1,"cpu_s":0.5,
 "wall_ms_per_vehicle":3,"cpu_ms_per_vehicle":1,"unreachable":0,"failed":0,"mean_waiting_s":$w,"mean_driving_s":18000,
 "mean_charging_s":3000,"mean_total_s":40000,"by_level":{"0":{"vehicles":10,"mean_waiting_s":$w},
 "3":{"vehicles":10,"mean_waiting_s":$w}}}
JSON
printf 'station,hour,utilization,charge_points,sessions,mean_wait_s\nstations/0,16,%s,2,1,0\n' "$pen" >"$out/stations_hourly.csv"
printf 'method,calls,errors,p50_ms,p90_ms,p99_ms,max_ms,mean_ms\nEstimateWaits,10,0,1,2,3,4,1\n' >"$out/rpc_latency.csv"
printf 'station,weekday,hour,utilization\n' >"$out/statistics.csv"
echo "summary table"
SH
chmod +x "$fake"

cat >"$work/grid.conf" <<CONF
# a small grid
router = localhost:1
csdb = localhost:2
fleet = $fake
vehicles = 30
penetrations = 0, 50%, 1
seeds = 2
strategies = adaptive, economic
strategy_penetrations = 0.5
jobs = 2
CONF

out=$work/out
# 3 penetrations x 2 seeds, with statistics 2 x 2 (none at 0 %), economic at 50 % x 2: 12 runs; p100-s2 and
# its statistics run fail.
check "grid with a failing run" 3 "report: .*report.md \(12 runs, 2 failed" -- "$exp" --config "$work/grid.conf" --out "$out" --no-progress
[[ -f $out/runs/adaptive-p050-s1/summary.json ]] || fail "grid: run directory missing"
grep -q "simulated crash" "$out/runs/adaptive-p100-s2/fleet.log" || fail "grid: fleet.log lacks the crash"
grep -q "adaptive-p100-s2-stats | its statistics source adaptive-p100-s2 failed" "$out/report.md" || fail "report lacks the failure"
for n in 1 2 3 4 5; do grep -q "## Figure $n" "$out/report.md" || fail "report lacks figure $n"; done
if command -v gnuplot >/dev/null; then
  for f in fig1_waiting_by_level fig2_time_composition fig3_peak_utilization fig4_statistics_l3 fig5_strategies; do
    [[ -s $out/$f.svg ]] || fail "no $f.svg"
    grep -q "$f.svg" "$out/report.md" || fail "report does not show $f.svg"
  done
fi

# Resume: only the two failed runs start again, and now succeed.
before=$(stat -c %Y "$out/runs/adaptive-p000-s1/summary.json")
FAKE_FLEET_HEALED=1 check "resume" 0 "report: .*\(12 runs, 0 failed" -- "$exp" --config "$work/grid.conf" --out "$out" --no-progress
[[ $(stat -c %Y "$out/runs/adaptive-p000-s1/summary.json") == "$before" ]] || fail "resume re-ran a finished run"
[[ -f $out/runs/adaptive-p100-s2-stats/summary.json ]] || fail "resume did not run the dependant"

check "report only" 0 "12 runs, 0 failed" -- "$exp" --report-only --out "$out"
check "dry run lists runs" 0 "^12 runs" -- "$exp" --config "$work/grid.conf" --dry-run --out "$out"
check "flags override the file" 0 "^2 runs" -- "$exp" --config "$work/grid.conf" --penetrations 0 --no-statistics-experiment --strategies none --dry-run --out "$work/other"

# One evr-fleet directory.
single=$work/single
"$fake" --out "$single" --penetration 0.5 --seed 1 --strategy adaptive >/dev/null
check "report of one run" 0 "1 runs, 0 failed" -- "$exp" --report-only --out "$single"
grep -q "| 50 % |" "$single/report.md" || fail "single-run report lacks its penetration"

# Errors.
printf 'router = x\nvehicle = 3\n' >"$work/bad.conf"
check "config error names the line" 2 "bad.conf: line 2: unknown key 'vehicle'" -- "$exp" --config "$work/bad.conf" --out "$work/x"
check "needs --out" 2 "need --out" -- "$exp" --router a --csdb b
check "needs the servers" 2 "router address" -- "$exp" --out "$work/x"
check "bad penetration flag" 2 "--penetrations: penetration '2' is outside" -- "$exp" --penetrations 0,2 --out "$work/x"
check "missing fleet binary" 1 "evr-fleet not found" -- "$exp" --router a --csdb b --fleet "$work/nope" --penetrations 0 --seeds 1 --strategies none --no-statistics-experiment --out "$work/y"
check "report of nothing" 1 "holds no runs" -- "$exp" --report-only --out "$work"
check "help" 0 "penetrations = 0,0.1" -- "$exp" --help

# A real grid: 20 vehicles at 0 % and 100 %, and 100 % with the statistics of the first.
if [[ -x $real_fleet && -x $router_server && -x $csdb_server && -f $dataset ]]; then
  "$csdb_server" --listen 127.0.0.1:0 --store none --dataset "$dataset" --port-file "$work/csdb.port" \
    --drain-s 0 --log-level warn 2>"$work/csdb.log" &
  csdb_pid=$!
  for _ in $(seq 100); do [[ -s $work/csdb.port ]] && break; sleep 0.1; done
  "$router_server" --listen 127.0.0.1:0 --dataset "$dataset" --csdb "127.0.0.1:$(cat "$work/csdb.port" 2>/dev/null)" \
    --port-file "$work/router.port" --drain-s 0 --log-level warn 2>"$work/router.log" &
  router_pid=$!
  for _ in $(seq 300); do [[ -s $work/router.port ]] && break; sleep 0.1; done
  if [[ -s $work/csdb.port && -s $work/router.port ]]; then
    real=$work/real
    check "real grid" 0 "3 runs, 0 failed or unfinished; 4 of 5 figures drawn" -- "$exp" \
      --router "127.0.0.1:$(cat "$work/router.port")" --csdb "127.0.0.1:$(cat "$work/csdb.port")" \
      --fleet "$real_fleet" --vehicles 20 --seeds 1 --penetrations 0,1 --strategies none --jobs 2 \
      --no-progress --out "$real"
    for f in summary.json stations_hourly.csv rpc_latency.csv statistics.csv vehicles.csv; do
      [[ -s $real/runs/adaptive-p100-s1/$f ]] || fail "real grid: no $f"
    done
    grep -q -- "--statistics $real/runs/adaptive-p100-s1/statistics.csv" "$real/runs/adaptive-p100-s1-stats/command.txt" ||
      fail "real grid: the statistics run did not load the recorded statistics"
    grep -q "## Figure 4" "$real/report.md" || fail "real grid: report lacks figure 4"
    [[ $failures -eq 0 ]] || tail -n 20 "$real"/runs/*/fleet.log
  else
    fail "real grid: the servers did not start"
    cat "$work/csdb.log" "$work/router.log"
  fi
  kill -TERM "$router_pid" "$csdb_pid" 2>/dev/null
  wait "$router_pid" "$csdb_pid" 2>/dev/null
else
  echo "skipped: real grid (needs evr-fleet, router-server, csdb-server and a data set)"
fi
finish
