#ifndef EVROUTE_SERVER_CSDB_HTTP_H_
#define EVROUTE_SERVER_CSDB_HTTP_H_

// The CSDB's HTTP/JSON routes (issue #17), each one Csdb method called through the gRPC server's
// in-process channel (the reason is in router_http.h): the service's bearer-token check, deadline
// and durable-write acknowledgement apply to HTTP calls unchanged. The Authorization header is
// passed on as the gRPC metadata of the same name.
//
//   POST   /v1/waits                         EstimateWaits
//   POST   /v1/wait-profiles                 EstimateWaitProfiles
//   GET    /v1/stations                      ListStations (?page_size, ?page_token)
//   GET    /v1/stations/{id}                 GetStation (?scenario, ?now, ?forecast_hours (default 6),
//                                            ?use_statistics): status and the hourly forecast
//   GET    /v1/scenarios                     ListScenarios
//   POST   /v1/scenarios                     CreateScenario                 (write)
//   GET    /v1/scenarios/{name}              GetScenario
//   POST   /v1/scenarios/{name}:reset        ResetScenario                  (write)
//   DELETE /v1/scenarios/{name}              DeleteScenario                 (write)
//   POST   /v1/stops:announce                AnnounceStops                  (write)
//   POST   /v1/stops:cancel                  CancelStops                    (write)
//   GET    /v1/vehicles/{vehicle}/stops      ListVehicleStops (?scenario)
//   POST   /v1/status                        ReportStatus                   (write)
//   POST   /v1/statistics:import             ImportStatistics               (write)
//   GET    /v1/statistics                    ExportStatistics (?scenario)
//   GET    /metrics                          Prometheus metrics
#include <cstddef>
#include <functional>
#include <memory>

#include <grpcpp/grpcpp.h>

#include "csdb/database.h"
#include "server/http_server.h"

namespace evr::server {

// Every route above but /metrics.
void AddCsdbRoutes(HttpServer& http, std::shared_ptr<grpc::Channel> channel);

// The stations, scenarios and planned-stops gauges; returns what updates them before each scrape.
// `db` must outlive the metrics' servers.
std::function<void()> AddCsdbGauges(Metrics& metrics, const csdb::Database& db);

// The store's commit latency histogram (and committed writes counter), fed by what this returns:
// pass it as csdb::SqliteOptions::on_commit. `metrics` must outlive the store.
std::function<void(double seconds, size_t batches)> CsdbCommitObserver(Metrics& metrics);

}  // namespace evr::server

#endif  // EVROUTE_SERVER_CSDB_HTTP_H_
