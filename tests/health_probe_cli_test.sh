#!/usr/bin/env bash
# evr-health against a real csdb-server: SERVING, a named service, an unknown service, an
# unreachable address, a server that never answers, and bad command lines.
# Usage: health_probe_cli_test.sh PATH/TO/evr-health PATH/TO/csdb-server
set -uo pipefail
health=$1
csdb=$2
source "$(dirname "$0")/cli_check.sh"

printf 'id,name,lat,lon,points,kw\n1,A,49.40,8.69,2,150\n2,B,49.41,8.70,4,50\n' >"$work/stations.csv"
"$csdb" --listen 127.0.0.1:0 --store none --stations "$work/stations.csv" --port-file "$work/port" \
  --drain-s 0 --log-level warn 2>"$work/csdb.log" &
csdb_pid=$!
for _ in $(seq 100); do [[ -s $work/port ]] && break; sleep 0.1; done
port=$(cat "$work/port" 2>/dev/null)
if [[ -z $port ]]; then fail "csdb-server did not start"; cat "$work/csdb.log"; kill "$csdb_pid"; finish; exit; fi

check "whole server" 0 '^SERVING$' -- "$health" "127.0.0.1:$port"
check "named service" 0 '^SERVING$' -- "$health" "127.0.0.1:$port" --service evr.csdb.v1.Csdb --timeout-ms 3000
check "dns target" 0 '^SERVING$' -- "$health" "dns:///localhost:$port"
check "unknown service" 1 'SERVICE_UNKNOWN' -- "$health" "127.0.0.1:$port" --service no.such.Service
check "quiet prints nothing" 0 '' -- "$health" "127.0.0.1:$port" --quiet
[[ -z $("$health" "127.0.0.1:$port" --quiet 2>&1) ]] || fail "--quiet printed something"

kill -TERM "$csdb_pid"
wait "$csdb_pid"
check "stopped server" 1 'UNREACHABLE' -- "$health" "127.0.0.1:$port" --timeout-ms 1000

# A TCP server that accepts and never speaks HTTP/2: the deadline, not a hang, ends the probe.
if command -v python3 >/dev/null; then
  python3 -c '
import socket, sys, time
s = socket.socket(); s.bind(("127.0.0.1", 0)); s.listen(4)
open(sys.argv[1], "w").write(str(s.getsockname()[1]))
conns = []
while True:
    c, _ = s.accept(); conns.append(c)
' "$work/mute_port" &
  mute_pid=$!
  for _ in $(seq 50); do [[ -s $work/mute_port ]] && break; sleep 0.1; done
  check "silent server times out" 1 'UNREACHABLE' -- timeout 10 "$health" "127.0.0.1:$(cat "$work/mute_port")" --timeout-ms 300
  kill "$mute_pid"
fi

check "no address" 2 'ADDR is required' -- "$health"
check "two addresses" 2 'one address only' -- "$health" a:1 b:2
check "bad timeout" 2 'timeout-ms' -- "$health" a:1 --timeout-ms 0
check "timeout not a number" 2 'timeout-ms' -- "$health" a:1 --timeout-ms 5s
check "unknown flag" 2 'unknown argument .--tls.' -- "$health" a:1 --tls x
check "flag without value" 2 'needs a value' -- "$health" a:1 --service
check "help" 0 'usage: evr-health' -- "$health" --help
finish
