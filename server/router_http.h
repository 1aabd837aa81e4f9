#ifndef EVROUTE_SERVER_ROUTER_HTTP_H_
#define EVROUTE_SERVER_ROUTER_HTTP_H_

// The router's HTTP/JSON routes (issue #17): POST /v1/plan, POST /v1/pareto, GET /v1/dataset, the
// map page's GET /v1/network and GET /v1/map-config, the page itself (GET /, /web/, /leaflet/)
// and GET /metrics.
//
// The API routes call the Router service through the gRPC server's in-process channel rather
// than a function shared with the callback reactors: the reactors own the deadline, the
// cancellation, the worker queue and the CSDB choice, and going through the channel gives HTTP
// all of that unchanged (and leaves router_service.cc, which others edit, as it is). The cost is
// one protobuf encode and decode per call, microseconds against a search's milliseconds.
#include <functional>
#include <memory>
#include <string>

#include <grpcpp/grpcpp.h>

#include "absl/status/status.h"
#include "router/search/routing_data.h"
#include "server/http_server.h"
#include "server/router_service.h"

namespace evr::server {

struct RouterHttpOptions {
  std::string web_dir;      // the map page's files (index.html, map.js, map.css)
  std::string leaflet_dir;  // Leaflet's leaflet.js, leaflet.css and images/
  // The CSDB's HTTP base URL as the browser reaches it ("http://127.0.0.1:8081"): the page
  // colours the stations by its waits. Empty: by power only.
  std::string map_csdb_url;
};

// Where the page's files are when no flag names them: the source tree's server/web (a build
// tree's binaries) and Debian's libjs-leaflet.
std::string DefaultWebDir();
inline constexpr char kDefaultLeafletDir[] = "/usr/share/javascript/leaflet";

// Adds every router route to `http`; `channel` reaches `service`, and `data` is its data set.
// Adds the API and page routes to `http` (not /metrics); `channel` reaches the Router service over
// `data`.
absl::Status AddRouterRoutes(HttpServer& http, std::shared_ptr<grpc::Channel> channel, const RoutingData& data,
                             const RouterHttpOptions& options);

// The data set's figures as gauges of `metrics`; returns what updates the service's own before
// each scrape (HttpServer::ServeMetrics's argument).
std::function<void()> AddRouterGauges(Metrics& metrics, std::shared_ptr<grpc::Channel> channel, RouterService& service);

// The data set's roads for a map at `zoom` (0..18): the arcs' shapes cut into segments whose ends
// fall into different cells of a grid about three pixels wide, one per pair of cells, as a flat
// JSON array of lat, lng, lat, lng. Public for its test.
std::string NetworkJson(const RoadNetworkView& net, int zoom);

}  // namespace evr::server

#endif  // EVROUTE_SERVER_ROUTER_HTTP_H_
