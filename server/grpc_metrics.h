#ifndef EVROUTE_SERVER_GRPC_METRICS_H_
#define EVROUTE_SERVER_GRPC_METRICS_H_

// gRPC calls in the Prometheus metrics (issue #17): a server interceptor counts every call by
// method and status code, times it and keeps the number in flight, whether it came over the
// network or from the HTTP routes' in-process channel. For the router it also adds up the search
// counters its answers carry (SearchStats), so that the services themselves stay unchanged.
#include <memory>

#include <grpcpp/grpcpp.h>
#include <grpcpp/support/server_interceptor.h>

#include "server/metrics.h"

namespace evr::server {

// The canonical name of a gRPC code ("NOT_FOUND").
const char* GrpcCodeName(grpc::StatusCode code);

// For grpc::ServerBuilder::experimental().SetInterceptorCreators; `metrics` must outlive the
// server. `router`: also count the Router's search statistics.
std::unique_ptr<grpc::experimental::ServerInterceptorFactoryInterface> MetricsInterceptorFactory(Metrics* metrics,
                                                                                                 bool router);

}  // namespace evr::server

#endif  // EVROUTE_SERVER_GRPC_METRICS_H_
