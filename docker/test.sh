#!/usr/bin/env bash
# End-to-end test of the containers: builds the images, starts compose with several routers,
# waits for health, checks the services through the load-balancing entry, runs a small fleet day
# and checks its summary, checks that the CSDB store survives a SIGTERM restart, stops everything.
# Exit 0 when all checks pass. Not part of .ci/run: a cold image build takes several minutes.
#
#   docker/test.sh [--no-build]        # --no-build: use the images as they are
#
# Environment: EVR_DATA_DIR (default ../shared/data beside the repository), EVR_TEST_ROUTERS
# (replicas, default 3), EVR_VEHICLES (fleet size, default 20), EVR_JOBS (compile jobs, default 2),
# EVR_BASE_IMAGE (default debian:bookworm-slim; built with docker/base-image.sh when it cannot be
# pulled). Needs a running Docker engine with BuildKit, and docker compose v2 or docker-compose 1.29.
set -euo pipefail

started=$(date +%s)
here=$(cd "$(dirname "$0")" && pwd)
repo=$(dirname "$here")
build=1
[[ ${1:-} == --no-build ]] && build=0
if [[ -z ${EVR_DATA_DIR:-} && -d $repo/../shared/data ]]; then EVR_DATA_DIR=$(cd "$repo/../shared/data" && pwd); fi
export EVR_DATA_DIR=${EVR_DATA_DIR:-}
routers=${EVR_TEST_ROUTERS:-3}
vehicles=${EVR_VEHICLES:-20}
base_image=${EVR_BASE_IMAGE:-debian:bookworm-slim}

say() { printf '[docker-test %4ds] %s\n' "$(($(date +%s) - started))" "$*"; }
die() { say "FAIL: $*"; exit 1; }

# --- tools ---------------------------------------------------------------------------------
docker info >/dev/null 2>&1 || die "no Docker engine answers (start dockerd: docs/containers.md)"
if docker compose version >/dev/null 2>&1; then compose_cmd=(docker compose)
elif command -v docker-compose >/dev/null; then compose_cmd=(docker-compose)
else die "neither 'docker compose' nor 'docker-compose' is installed"; fi

# The images need BuildKit (cache mount). Docker >= 23 has it through the buildx plugin; its
# legacy builder cannot build them. A 20.10 client (Debian's docker.io, /usr/bin/docker) has
# BuildKit built in behind DOCKER_BUILDKIT=1. The first docker on PATH may be a newer client
# without buildx, so each client is asked in turn.
builder=()
if docker buildx version >/dev/null 2>&1; then
  builder=(docker buildx build --load)
else
  for client in docker /usr/bin/docker; do
    command -v "$client" >/dev/null || continue
    major=$("$client" version --format '{{.Client.Version}}' 2>/dev/null | cut -d. -f1 || true)
    if [[ $major =~ ^[0-9]+$ ]] && ((major < 23)); then builder=(env DOCKER_BUILDKIT=1 "$client" build); break; fi
  done
fi

for f in osm/heidelberg-ors.osm.pbf charging/bnetza-ladesaeulenregister-2022-01-01.csv; do
  [[ -n $EVR_DATA_DIR && -s $EVR_DATA_DIR/$f ]] || die "$EVR_DATA_DIR/$f not found (set EVR_DATA_DIR)"
done

project=evroute-test-$$
out=$(mktemp -d /tmp/evr-docker-test.XXXXXX)
compose() { "${compose_cmd[@]}" -p "$project" -f "$here/compose.yaml" "$@"; }
cleanup() {
  local rc=$?
  if ((rc != 0)); then
    say "logs of the failed run (last 30 lines per service):"
    compose --profile fleet logs --no-color --tail 30 2>&1 | sed 's/^/  /' || true
  fi
  compose --profile fleet down -v --remove-orphans -t 20 >/dev/null 2>&1 || true
  rm -rf "$out"
  say "took $(($(date +%s) - started)) s in all; exit $rc"
}
trap cleanup EXIT

# --- images --------------------------------------------------------------------------------
# The build stage is written out in both Dockerfiles; if they drift apart, the project is
# compiled twice and the two images may ship different builds.
stage() { awk '/^# --- build:/,/^# --- runtime:/' "$here/$1.Dockerfile"; }
[[ $(stage router) == "$(stage csdb)" && -n $(stage router) ]] || die "the build stages of router.Dockerfile and csdb.Dockerfile differ"

if ((build)); then
  if ! docker image inspect "$base_image" >/dev/null 2>&1; then
    say "no $base_image: pulling it, else building it with debootstrap (docker/base-image.sh)"
    timeout 300 docker pull "$base_image" >/dev/null 2>&1 || "$here/base-image.sh" --tag "$base_image"
  fi
  ((${#builder[@]})) || die "no BuildKit: install docker-buildx, or use a Docker 20.10 client with DOCKER_BUILDKIT=1"
  # All three images build from one snapshot of the files the Dockerfiles copy: a source edited
  # while the (long) builds run would otherwise give the two images different binaries and
  # compile the project twice. The layer cache is by content, so an unchanged snapshot is a hit.
  ctx=$out/context
  mkdir -p "$ctx/scripts"
  cp -a "$repo"/{CMakeLists.txt,cmake,proto,router,csdb,server,client,docker} "$ctx/"
  cp -a "$repo/scripts/setup" "$ctx/scripts/"
  rm -rf "$ctx/docker/fleet-out"
  for image in router csdb lb; do
    t=$(date +%s)
    "${builder[@]}" --progress=plain --build-arg BASE_IMAGE="$base_image" --build-arg EVR_JOBS="${EVR_JOBS:-2}" \
      -f "$ctx/docker/$image.Dockerfile" -t "evroute/$image" "$ctx" >"$out/$image.log" 2>&1 \
      || { tail -40 "$out/$image.log"; die "building evroute/$image"; }
    hits=$(grep -o 'Hits: *[0-9]* */ *[0-9]*' "$out/$image.log" | tail -1 | tr -s ' ' || true)
    say "evroute/$image built in $(($(date +%s) - t)) s ($(docker image inspect -f '{{.Size}}' "evroute/$image" \
      | awk '{printf "%.0f MB", $1 / 1e6}')${hits:+; ccache $hits})"
  done
fi
for image in router csdb lb; do docker image inspect "evroute/$image" >/dev/null 2>&1 || die "image evroute/$image missing"; done

# The images' user must not be root (checked again in the running containers below).
for image in router csdb lb; do
  user=$(docker image inspect -f '{{.Config.User}}' "evroute/$image")
  [[ -n $user && $user != root && $user != 0 ]] || die "evroute/$image runs as root"
done

# --- start ---------------------------------------------------------------------------------
# The settings the checks below rely on are set here, so that neither the caller's environment
# nor a docker/.env file changes them. Published ports are random (host port left empty), so the
# test never collides with servers already running on this machine.
export EVR_ROADS=osm/heidelberg-ors.osm.pbf EVR_STATIONS_SOURCE=charging/bnetza-ladesaeulenregister-2022-01-01.csv
export EVR_PROFILE=paper EVR_MAX_SNAP_KM=2 EVR_CSDB_SYNC='' EVR_LOG_LEVEL=info EVR_FLEET_USER=10001:10001
export EVR_ROUTER_IMAGE=evroute/router EVR_CSDB_IMAGE=evroute/csdb EVR_LB_IMAGE=evroute/lb
export EVR_CSDB_PUBLISH=127.0.0.1: EVR_ROUTER_PUBLISH=127.0.0.1: EVR_FLEET_OUT=$out/fleet EVR_VEHICLES=$vehicles
# The compose file's small batteries (4-6 kWh) make the cars charge on Heidelberg's short trips.
export EVR_PENETRATION=0.6 EVR_SEED=7 EVR_BATTERY_MIN=4 EVR_BATTERY_MAX=6 EVR_FLEET_ARGS=''
# A fresh token for this run, as a compose secret (readable by the images' user, uid 10001).
token=$(head -c 24 /dev/urandom | base64 | tr -d '/+=')
export EVR_TOKEN_SECRET=$out/evr_token
printf '%s\n' "$token" >"$EVR_TOKEN_SECRET"
chmod 644 "$EVR_TOKEN_SECRET"
mkdir -p "$EVR_FLEET_OUT"
chmod 0777 "$EVR_FLEET_OUT"
t=$(date +%s)
compose up -d --scale router="$routers" csdb router lb >"$out/up.log" 2>&1 || { cat "$out/up.log"; die "compose up"; }

prepare_id=$(compose ps -a -q prepare)
[[ $(docker inspect -f '{{.State.ExitCode}}' "$prepare_id") == 0 ]] || die "prepare failed"
attached=$(docker logs "$prepare_id" 2>/dev/null | sed -n 's/^stations attached: //p')
if ! [[ $attached =~ ^[0-9]+$ ]] || ((attached == 0)); then die "prepare attached no stations"; fi
say "prepare: data set built, $attached stations attached"

# Health as Docker sees it (the images' HEALTHCHECK runs evr-health).
wait_healthy() {  # wait_healthy SECONDS CONTAINER...
  local deadline=$(($(date +%s) + $1)) c s pending
  shift
  while :; do
    pending=0
    for c in "$@"; do
      s=$(docker inspect -f '{{if .State.Health}}{{.State.Health.Status}}{{else}}none{{end}}' "$c")
      [[ $s == healthy ]] || pending=$((pending + 1))
      [[ $s == unhealthy || $(docker inspect -f '{{.State.Running}}' "$c") == false ]] && die "container $c is $s"
    done
    ((pending == 0)) && return 0
    (($(date +%s) > deadline)) && die "$pending containers not healthy after the wait"
    sleep 1
  done
}
mapfile -t router_ids < <(compose ps -q router)
((${#router_ids[@]} == routers)) || die "${#router_ids[@]} routers running, expected $routers"
csdb_id=$(compose ps -q csdb)
lb_id=$(compose ps -q lb)
wait_healthy 180 "$csdb_id" "${router_ids[@]}" "$lb_id"
say "healthy after $(($(date +%s) - t)) s: csdb, $routers routers, lb"
for c in "$csdb_id" "${router_ids[@]}" "$lb_id"; do
  [[ $(docker exec "$c" id -u) != 0 ]] || die "container $c runs as root"
done

# --- checks --------------------------------------------------------------------------------
# A client on the compose network: the lb container has the router image's tools (evr-health,
# evr-query, csdb-call), and exec is much faster than a new container per call.
client() { docker exec "$lb_id" "$@"; }
# The same with the CSDB's token, for writes and per-vehicle reads (in the environment, not argv).
client_token() { docker exec -e EVR_TOKEN="$token" "$lb_id" "$@"; }

client evr-health csdb:50052 --service evr.csdb.v1.Csdb >/dev/null || die "evr-health csdb"
client evr-health lb:50051 --service evr.router.v1.Router >/dev/null || die "evr-health through lb"
if client evr-health csdb:50052 --service no.such.Service >/dev/null 2>&1; then die "evr-health: unknown service passed"; fi
say "evr-health: csdb and the routers (through lb) SERVING; an unknown service is refused"

# From the host through the published ports.
csdb_port=$(compose port csdb 50052 | sed 's/.*://')
lb_port=$(compose port lb 50051 | sed 's/.*://')
[[ $csdb_port =~ ^[0-9]+$ && $lb_port =~ ^[0-9]+$ ]] || die "published ports not found"
docker run --rm --network host --entrypoint evr-health evroute/csdb "127.0.0.1:$csdb_port" --service evr.csdb.v1.Csdb \
  >/dev/null || die "csdb not reachable on the published port $csdb_port"
docker run --rm --network host --entrypoint evr-health evroute/router "127.0.0.1:$lb_port" \
  --service evr.router.v1.Router >/dev/null || die "routers not reachable on the published port $lb_port"
say "published ports: csdb 127.0.0.1:$csdb_port, lb 127.0.0.1:$lb_port"

# HTTP/JSON through lb's published HTTP port (from the host, with curl): one plan, and /metrics.
lb_http_port=$(compose port lb 8080 | sed 's/.*://')
[[ $lb_http_port =~ ^[0-9]+$ ]] || die "lb's published HTTP port not found"
curl -sf -X POST "http://127.0.0.1:$lb_http_port/v1/plan" -H 'Content-Type: application/json' \
  -d '{"origin": {"location": {"lat": 49.51, "lng": 8.70}}, "destination": {"location": {"lat": 49.33, "lng": 8.68}},
       "vehicle": {"preset": "generic-20kwh", "initial_soc": 0.12}}' | grep -q '"totals"' ||
  die "POST /v1/plan through lb"
curl -sf "http://127.0.0.1:$lb_http_port/metrics" | grep -q '^evr_http_requests_total{' || die "GET /metrics through lb"
say "HTTP through lb 127.0.0.1:$lb_http_port: /v1/plan answers a plan, /metrics counts it"

# nginx spreads calls over the replicas: its access log names the upstream of each call.
upstreams_used() {  # upstreams_used [SINCE]: how many replicas served calls (since SINCE, epoch s)
  docker logs ${1:+--since "$1"} "$lb_id" 2>/dev/null | grep -o 'upstream=[0-9.]*:50051' | sort -u | wc -l
}
# shellcheck disable=SC2016  # $(seq) runs in the container's shell
client sh -c 'for i in $(seq 30); do evr-health lb:50051 --quiet || exit 1; done' || die "health calls through lb"
sleep 1
used=$(upstreams_used)
((used == routers)) || die "lb used $used of $routers routers"
say "lb: 30 calls spread over all $used routers"

# Router -> CSDB: a trip across Heidelberg that must charge once. Then every charge point of the
# station it chose is announced as taken for an hour from just before the car would arrive; the
# same trip planned again must wait there or go elsewhere. Bad input is refused, not fatal.
now=$(date +%s)
plan() {
  client evr-query --router lb:50051 plan --from 49.51,8.70 --to 49.33,8.68 --preset generic-20kwh --soc 0.12 \
    --depart "$now" --csdb csdb:50052 --json
}
plan >"$out/plan1.json" || die "evr-query plan through lb"
read -r station points arrival < <(python3 -c '
import json, sys
p = json.load(open(sys.argv[1]))
assert p.get("stops"), "the trip needs a charging stop"
s = p["stops"][0]
print(s["station"], s["charge_points"], int(s["arrival_time"]))' "$out/plan1.json") \
  || die "plan 1 has no stop: $(head -c 400 "$out/plan1.json")"
for ((i = 0; i < points; i++)); do
  client_token csdb-call --target csdb:50052 AnnounceStops \
    "{\"vehicle\":\"docker-test-$i\",\"trip\":\"t1\",\"now\":$now,\"stops\":[{\"index\":0,\"station\":\"$station\",\"arrival_time\":$((arrival - 300)),\"charging_duration\":3600}]}" \
    >"$out/announce.json" || die "csdb-call AnnounceStops"
  grep -q '"stored": *1' "$out/announce.json" || die "AnnounceStops did not store the stop: $(cat "$out/announce.json")"
done
plan >"$out/plan2.json" || die "evr-query plan 2 through lb"
python3 - "$out/plan2.json" "$station" <<'PY' || die "the router ignored the CSDB: $(head -c 600 "$out/plan2.json")"
import json, sys
p = json.load(open(sys.argv[1]))
s = p["stops"][0]
wait = s.get("expected_wait_s", 0)
assert s["station"] != sys.argv[2] or wait > 60, (s["station"], wait)
print(f"  plan 2: stop at {s['station']} (plan 1: {sys.argv[2]}), expected wait {wait:.0f} s")
PY
if client evr-query --router lb:50051 plan --from 0,0 --to 49.33,8.68 --preset generic-20kwh >/dev/null 2>&1; then
  die "a plan from (0, 0) passed"
fi
client evr-health lb:50051 --quiet || die "routers unhealthy after a bad request"
say "router -> csdb: $points taken point(s) at $station changed the plan; a bad request is refused"

# --- the fleet day -------------------------------------------------------------------------
t=$(date +%s)
sleep 1  # the lb log lines of the fleet day start after t (docker logs --since has 1 s steps)
compose --profile fleet run --rm -T fleet >"$out/fleet.log" 2>&1 || { tail -30 "$out/fleet.log"; die "evr-fleet failed"; }
for f in summary.json summary.md vehicles.csv stations_hourly.csv statistics.csv rpc_latency.csv; do
  [[ -s $EVR_FLEET_OUT/$f ]] || die "evr-fleet wrote no $f"
done
python3 - "$EVR_FLEET_OUT" "$vehicles" "$EVR_PENETRATION" <<'PY' || die "fleet summary check failed: $(head -c 800 "$EVR_FLEET_OUT/summary.json")"
import csv, json, math, sys
d, want, pen = sys.argv[1], int(sys.argv[2]), float(sys.argv[3])
s = json.load(open(f"{d}/summary.json"))
assert s["vehicles"] == want, f"vehicles {s['vehicles']} != {want}"
assert s["failed"] == 0, f"{s['failed']} vehicles failed"
ok = want - s["unreachable"] - s["failed"]
assert ok > 0, "no vehicle arrived"
for k in ("mean_waiting_s", "mean_driving_s", "mean_charging_s", "mean_total_s"):
    assert math.isfinite(s[k]) and s[k] >= 0, f"{k} = {s[k]}"
assert s["mean_driving_s"] > 0 and s["mean_charging_s"] > 0, "the cars neither drove nor charged"
levels = {l: s["by_level"][l]["vehicles"] for l in "0123"}
assert sum(levels.values()) == want, levels
assert want - levels["0"] == round(pen * want), f"levels {levels} for penetration {pen}"
assert s["plans"] >= want and s["csdb_writes"] > 0, (s["plans"], s["csdb_writes"])
rows = list(csv.DictReader(open(f"{d}/vehicles.csv")))
assert len(rows) == want, f"{len(rows)} rows in vehicles.csv"
for r in rows:
    if r["status"] == "ok":
        parts = float(r["driving_s"]) + float(r["waiting_s"]) + float(r["charging_s"])
        assert abs(parts - float(r["total_s"])) < 1e-2, r
rpc = {r["method"]: r for r in csv.DictReader(open(f"{d}/rpc_latency.csv"))}
plans = rpc["router.PlanChargingRoute"]
assert int(plans["errors"]) == 0, plans
print(f"  summary: {s['vehicles']} vehicles ({ok} ok, levels {levels}), {s['plans']} plans, "
      f"{s['csdb_writes']} CSDB writes, mean waiting {s['mean_waiting_s']:.0f} s, "
      f"charging {s['mean_charging_s']:.0f} s, plan p50 {float(plans['p50_ms']):.1f} ms")
PY
used=$(upstreams_used "$t")
((used == routers)) || die "the fleet day used $used of $routers routers"
say "fleet day: $vehicles vehicles in $(($(date +%s) - t)) s, spread over $used routers"

# --- SIGTERM -------------------------------------------------------------------------------
# The CSDB drains, closes its store and exits 0; the stops announced above are still there after
# a restart (the store is on a volume).
compose stop -t 20 csdb >/dev/null 2>&1
code=$(docker inspect -f '{{.State.ExitCode}}' "$csdb_id")
[[ $code == 0 ]] || die "csdb exited $code on SIGTERM"
docker logs "$csdb_id" 2>&1 | grep -q 'stopped cleanly' || die "csdb did not log a clean stop"
compose start csdb >/dev/null 2>&1
wait_healthy 60 "$csdb_id"
if client csdb-call --target csdb:50052 ListVehicleStops '{"vehicle":"docker-test-0"}' >/dev/null 2>&1; then
  die "ListVehicleStops without the token was answered"
fi
client_token csdb-call --target csdb:50052 ListVehicleStops '{"vehicle":"docker-test-0"}' >"$out/stops.json" \
  || die "ListVehicleStops after the restart"
grep -q '"trip": *"t1"' "$out/stops.json" || die "the announced stop did not survive the restart: $(cat "$out/stops.json")"
say "csdb: SIGTERM -> exit 0, store kept across the restart"

# The routers drain and exit 0 within the grace period.
compose stop -t 20 router >/dev/null 2>&1
for id in "${router_ids[@]}"; do
  code=$(docker inspect -f '{{.State.ExitCode}}' "$id")
  [[ $code == 0 ]] || die "router ${id:0:12} exited $code on SIGTERM"
  docker logs "$id" 2>&1 | grep -q 'stopped cleanly' || die "router ${id:0:12} did not log a clean stop"
done
say "routers: SIGTERM -> exit 0"
say "PASS"
