# The router image: router-server, and the tools that work around it (evr-prepare builds the
# data set, evr-fleet and evr-query are clients, evr-health is the probe, csdb-call talks to the
# CSDB). Build from the repository root (docs/containers.md):
#
#   DOCKER_BUILDKIT=1 docker build -f docker/router.Dockerfile -t evroute/router .
#   docker run --rm -v evr-data:/data -v "$EVR_DATA_DIR":/input:ro evroute/router \
#     evr-prepare --roads /input/osm/heidelberg-ors.osm.pbf --out /data/dataset.evr
#   docker run -d -v evr-data:/data:ro -p 50051:50051 -e EVR_CSDB=csdb:50052 evroute/router
#
# BuildKit is needed for the ccache cache mount. There is no `# syntax=` line on purpose: it
# would make BuildKit pull a frontend image from Docker Hub, and an air-gapped machine cannot.
ARG BASE_IMAGE=debian:bookworm-slim

# --- build: the -dev packages and the compiler. This stage is the same in router.Dockerfile
# and csdb.Dockerfile (docker/test.sh checks it): BuildKit then builds it once for both images.
FROM ${BASE_IMAGE} AS build
# scripts/setup is the one place the package list is kept (a developer's machine uses it too).
COPY scripts/setup /usr/local/sbin/evr-setup
RUN apt-get update && EVR_SETUP_NO_BROWSER=1 /usr/local/sbin/evr-setup && rm -rf /var/lib/apt/lists/*
ARG EVR_JOBS=2
ENV CCACHE_DIR=/ccache
WORKDIR /src
# The sources only: tests/ and docker/ stay out, so that editing them does not rebuild this.
COPY CMakeLists.txt ./
COPY cmake cmake
COPY proto proto
COPY router router
COPY csdb csdb
COPY server server
COPY client client
# The cache mount keeps ccache's objects across builds (and across the two images): a warm
# rebuild after a source change compiles only what changed.
RUN --mount=type=cache,target=/ccache \
    set -e; \
    ccache --zero-stats >/dev/null; \
    cmake -S /src -B /build -G Ninja -DCMAKE_BUILD_TYPE=Release -DEVR_BUILD_TESTS=OFF >/dev/null; \
    cmake --build /build -j"${EVR_JOBS}" --target \
      router-server evr-prepare evr-fleet evr-query evr-health csdb-server csdb-call; \
    ccache --show-stats | grep -iE 'hits|misses' || true
RUN mkdir -p /opt/evroute/bin \
 && for t in router-server evr-prepare evr-fleet evr-query evr-health csdb-server csdb-call; do \
      install -m 0755 -s "$(find /build -type f -name "$t" -perm -u+x | head -n1)" /opt/evroute/bin/; \
    done

# --- runtime: debian:bookworm-slim with the shared libraries the binaries link, nothing else.
FROM ${BASE_IMAGE}
# The packages owning the .so files the binaries need (ldd + dpkg -S). The same instruction in
# both images, so they share this layer.
RUN apt-get update \
 && apt-get install -y --no-install-recommends tini \
      libgrpc++1.51 libgrpc29 libprotobuf32 libabsl20220623 libc-ares2 libre2-9 libssl3 \
      libspdlog1.10 libfmt9 libsqlite3-0 libxxhash0 zlib1g libbz2-1.0 libexpat1 \
      libcpp-httplib0.11 libbrotli1 libprometheus-cpp-core1.0 \
 && rm -rf /var/lib/apt/lists/* \
 && groupadd --gid 10001 evr \
 && useradd --uid 10001 --gid evr --home-dir /var/lib/evroute --shell /usr/sbin/nologin evr \
 && install -d -o evr -g evr /data /var/lib/evroute

# The map page (GET / with HTTP on): its files and Leaflet, which the router serves itself.
RUN apt-get update && apt-get install -y --no-install-recommends libjs-leaflet && rm -rf /var/lib/apt/lists/*
COPY server/web /usr/share/evroute/web
COPY --from=build /opt/evroute/bin/ /usr/local/bin/
COPY docker/entrypoint.sh /usr/local/bin/evr-entrypoint
# A library missing from the list above fails the build here, not at a user's first start.
RUN ! ldd /usr/local/bin/* 2>/dev/null | grep 'not found'

USER evr
WORKDIR /var/lib/evroute
# docker/entrypoint.sh turns these into router-server's flags; flags after the image name win.
# HTTP/JSON, /metrics and the map page are on in the image, on port 8080 (EVR_HTTP_LISTEN= turns
# them off).
ENV EVR_LISTEN=0.0.0.0:50051 \
    EVR_HTTP_LISTEN=0.0.0.0:8080 \
    EVR_DATASET=/data/dataset.evr
# The data set: written by evr-prepare (the compose file's `prepare`), read by the servers.
VOLUME ["/data"]
EXPOSE 50051 8080
# NOT_SERVING while starting (the station matrix is built first) and while draining after
# SIGTERM, so a balancer stops sending calls before the process goes away.
HEALTHCHECK --interval=5s --timeout=5s --start-period=120s --retries=3 \
  CMD evr-health "127.0.0.1:${EVR_LISTEN##*:}" --service evr.router.v1.Router --timeout-ms 4000 --quiet || exit 1
# tini is PID 1: it forwards SIGTERM to the server (which drains and exits 0) and reaps children.
ENTRYPOINT ["/usr/bin/tini", "--", "/usr/local/bin/evr-entrypoint"]
CMD ["router-server"]
