# The CSDB image: csdb-server with its SQLite store on a volume, csdb-call (calls from the shell)
# and evr-health (the probe). Build from the repository root (docs/containers.md):
#
#   DOCKER_BUILDKIT=1 docker build -f docker/csdb.Dockerfile -t evroute/csdb .
#   docker run -d -v evr-data:/data:ro -v evr-csdb:/var/lib/evroute -p 50052:50052 evroute/csdb
#
# No `# syntax=` line on purpose: see router.Dockerfile.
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

COPY --from=build /opt/evroute/bin/csdb-server /opt/evroute/bin/csdb-call /opt/evroute/bin/evr-health /usr/local/bin/
COPY docker/entrypoint.sh /usr/local/bin/evr-entrypoint
# A library missing from the list above fails the build here, not at a user's first start.
RUN ! ldd /usr/local/bin/* 2>/dev/null | grep 'not found'

USER evr
WORKDIR /var/lib/evroute
# docker/entrypoint.sh turns these into csdb-server's flags; flags after the image name win.
# The stations come from the data set (EVR_DATASET), or from a register or CSV (EVR_STATIONS).
# HTTP/JSON and /metrics are on in the image, on port 8081 (EVR_HTTP_LISTEN= turns them off).
ENV EVR_LISTEN=0.0.0.0:50052 \
    EVR_HTTP_LISTEN=0.0.0.0:8081 \
    EVR_DATASET=/data/dataset.evr \
    EVR_STORE=/var/lib/evroute/csdb.db
# The store is SQLite in WAL mode: the database and its -wal and -shm files must stay together,
# so the whole directory is the volume.
VOLUME ["/var/lib/evroute"]
EXPOSE 50052 8081
HEALTHCHECK --interval=5s --timeout=5s --start-period=30s --retries=3 \
  CMD evr-health "127.0.0.1:${EVR_LISTEN##*:}" --service evr.csdb.v1.Csdb --timeout-ms 4000 --quiet || exit 1
# tini is PID 1: it forwards SIGTERM to the server (which drains, closes the store and exits 0).
ENTRYPOINT ["/usr/bin/tini", "--", "/usr/local/bin/evr-entrypoint"]
CMD ["csdb-server"]
