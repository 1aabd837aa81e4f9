# The load-balancing entry in front of the router replicas: Debian's nginx proxying gRPC over
# HTTP/2 (docker/nginx.conf). Built on the router image, so that evr-health is there for the
# HEALTHCHECK and the entry doubles as a client box on the compose network (evr-query, csdb-call).
#
#   DOCKER_BUILDKIT=1 docker build -f docker/lb.Dockerfile -t evroute/lb .
ARG ROUTER_IMAGE=evroute/router
FROM ${ROUTER_IMAGE}
USER root
RUN apt-get update \
 && apt-get install -y --no-install-recommends nginx \
 && rm -rf /var/lib/apt/lists/* /etc/nginx/sites-enabled/* \
 && install -d -o evr -g evr /tmp/nginx
COPY docker/nginx.conf /etc/nginx/evr-grpc.conf.in
USER evr
# EVR_UPSTREAM: the routers' DNS name and port on the compose network (every replica answers to
# the service name); EVR_LISTEN: where the entry listens.
ENV EVR_LISTEN=0.0.0.0:50051 \
    EVR_UPSTREAM=router:50051 \
    EVR_HTTP_LISTEN=0.0.0.0:8080 \
    EVR_HTTP_UPSTREAM=router:8080
EXPOSE 50051 8080
HEALTHCHECK --interval=5s --timeout=5s --start-period=30s --retries=3 \
  CMD evr-health "127.0.0.1:${EVR_LISTEN##*:}" --service evr.router.v1.Router --timeout-ms 4000 --quiet || exit 1
# nginx runs in the foreground as tini's child, so SIGTERM reaches it (a fast shutdown).
# `-e stderr`: the compiled-in error log under /var/log is not writable for a non-root user.
ENTRYPOINT ["/usr/bin/tini", "--", "/bin/sh", "-c", \
  "sed -e \"s|@LISTEN@|${EVR_LISTEN##*:}|; s|@UPSTREAM@|$EVR_UPSTREAM|; s|@HTTP_LISTEN@|${EVR_HTTP_LISTEN##*:}|; s|@HTTP_UPSTREAM@|$EVR_HTTP_UPSTREAM|\" /etc/nginx/evr-grpc.conf.in >/tmp/nginx/nginx.conf && exec nginx -e stderr -c /tmp/nginx/nginx.conf -g 'daemon off;'"]
CMD []
