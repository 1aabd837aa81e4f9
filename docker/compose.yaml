# evroute as containers: a one-shot `prepare` job that builds the data set into a volume, the
# CSDB, N stateless routers behind an nginx gRPC entry (`lb`), and a one-shot `fleet` day.
# Build the images first (docs/containers.md), then, from the repository root:
#
#   docker-compose -f docker/compose.yaml up -d --scale router=3    # or: docker compose (v2)
#   docker-compose -f docker/compose.yaml run --rm fleet            # a small fleet day
#   docker-compose -f docker/compose.yaml down                      # -v drops the volumes too
#
# Clients reach the routers through lb:50051 on the compose network, or through the published
# port. nginx spreads the calls over every router replica, whatever the client's gRPC load
# balancing. Every setting below can be changed from the environment or from an .env file.
# Needs docker-compose >= 1.29 or docker compose v2 (condition: service_completed_successfully).
#
# The CSDB's bearer token is a secret file (EVR_TOKEN_SECRET, default docker/secrets/evr_token),
# mounted at /run/secrets/evr_token in the csdb and fleet containers: it never appears in a
# command line or in `docker inspect`. Create it once, readable by the images' user (uid 10001):
#   mkdir -p docker/secrets && head -c 24 /dev/urandom | base64 >docker/secrets/evr_token
#   chmod 644 docker/secrets/evr_token
# With a token, writes and the per-vehicle reads (ListVehicleStops, Watch) need it.
x-evr-log: &evr-log
  EVR_LOG_LEVEL: ${EVR_LOG_LEVEL:-info}

services:
  # Builds the data set into the `dataset` volume from the raw data (mounted read-only) and
  # exits. Runs at every `up`: evr-prepare writes FILE.tmp and renames it, so servers that
  # already run keep the file they mapped.
  prepare:
    image: ${EVR_ROUTER_IMAGE:-evroute/router}
    command: >-
      evr-prepare --roads /input/${EVR_ROADS:-osm/heidelberg-ors.osm.pbf}
      --stations /input/${EVR_STATIONS_SOURCE:-charging/bnetza-ladesaeulenregister-2022-01-01.csv}
      --profile ${EVR_PROFILE:-paper} --max-snap-km ${EVR_MAX_SNAP_KM:-2} --no-progress
      --out /data/dataset.evr
    volumes:
      - ${EVR_DATA_DIR:-../../shared/data}:/input:ro
      - dataset:/data
    # The image's HEALTHCHECK is for router-server; a job that has exited would count as
    # unhealthy and docker-compose 1.29 then refuses to start what depends on the routers.
    healthcheck:
      disable: true
    restart: "no"

  csdb:
    image: ${EVR_CSDB_IMAGE:-evroute/csdb}
    depends_on:
      prepare:
        condition: service_completed_successfully
    environment:
      <<: *evr-log
      EVR_SYNC: ${EVR_CSDB_SYNC:-}
    secrets:
      - evr_token
    volumes:
      - dataset:/data:ro
      - csdb-store:/var/lib/evroute
    ports:
      - "${EVR_CSDB_PUBLISH:-127.0.0.1:50052}:50052"
      - "${EVR_CSDB_HTTP_PUBLISH:-127.0.0.1:8081}:8081"
    restart: unless-stopped
    stop_grace_period: 20s

  # Stateless: scale with `--scale router=N`. No published port (replicas would collide on it):
  # `lb` is the way in.
  router:
    image: ${EVR_ROUTER_IMAGE:-evroute/router}
    depends_on:
      prepare:
        condition: service_completed_successfully
      csdb:
        condition: service_healthy
    environment:
      <<: *evr-log
      EVR_CSDB: csdb:50052
      EVR_THREADS: ${EVR_ROUTER_THREADS:-2}
      # The map page's browser asks the CSDB for waits at its published HTTP port.
      EVR_MAP_CSDB_URL: ${EVR_MAP_CSDB_URL:-http://127.0.0.1:8081}
    volumes:
      - dataset:/data:ro
    restart: unless-stopped
    stop_grace_period: 20s

  lb:
    image: ${EVR_LB_IMAGE:-evroute/lb}
    depends_on:
      router:
        condition: service_healthy
    environment:
      EVR_UPSTREAM: router:50051
    ports:
      - "${EVR_ROUTER_PUBLISH:-127.0.0.1:50051}:50051"
      - "${EVR_ROUTER_HTTP_PUBLISH:-127.0.0.1:8080}:8080"
    restart: unless-stopped

  # A small day of the fleet against the entry and the CSDB (only with `run fleet` or
  # `--profile fleet`). Its files land in EVR_FLEET_OUT, a host directory that the container's
  # user (EVR_FLEET_USER, default the images' uid 10001) may write to. Heidelberg's trips are
  # ~40 km, so the default batteries are small (4-6 kWh): with evr-fleet's own 20-40 kWh no car
  # would charge and the day would not involve the CSDB. For a larger map, raise them.
  fleet:
    image: ${EVR_ROUTER_IMAGE:-evroute/router}
    profiles: ["fleet"]
    depends_on:
      lb:
        condition: service_healthy
      csdb:
        condition: service_healthy
    command: >-
      evr-fleet --router lb:50051 --csdb csdb:50052 --dataset /data/dataset.evr
      --vehicles ${EVR_VEHICLES:-20} --penetration ${EVR_PENETRATION:-0.5} --seed ${EVR_SEED:-1}
      --battery-min ${EVR_BATTERY_MIN:-4} --battery-max ${EVR_BATTERY_MAX:-6}
      ${EVR_FLEET_ARGS:-} --out /out --no-progress
    secrets:
      - evr_token
    user: ${EVR_FLEET_USER:-10001:10001}
    volumes:
      - dataset:/data:ro
      - ${EVR_FLEET_OUT:-./fleet-out}:/out
    healthcheck:
      disable: true
    restart: "no"

volumes:
  dataset:
  csdb-store:

secrets:
  evr_token:
    file: ${EVR_TOKEN_SECRET:-./secrets/evr_token}
