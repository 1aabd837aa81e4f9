#include "server/csdb_http.h"

#include <cstdint>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "proto/csdb.grpc.pb.h"

namespace evr::server {
namespace {

namespace cpb = ::evr::csdb::v1;
using Stub = cpb::Csdb::Stub;

// GET /v1/stations/{id} answers with the next hours' waits unless ?forecast_hours says otherwise.
constexpr uint32_t kDefaultForecastHours = 6;

constexpr char kPlannedStops[] = "evr_csdb_planned_stops";
constexpr char kPlannedStopsHelp[] = "Planned (announced) stops the CSDB holds, by scenario";

// A POST route whose body is the request message.
#define EVR_CSDB_POST(path, Method, Request, Response)                                                                 \
  http.Handle("POST", path, [stub](const HttpRequest& r) {                                                             \
    return CallWithBody<cpb::Request, cpb::Response>(r, [&](grpc::ClientContext* c, const cpb::Request& in,            \
                                                            cpb::Response* out) { return stub->Method(c, in, out); }); \
  })

// The request of a GET or DELETE route, made from its path and query; the route's 400 otherwise.
template <typename Request, typename Response>
HttpHandler FromUrl(std::shared_ptr<Stub> stub, absl::Status (*fill)(const HttpRequest&, Request*),
                    grpc::Status (Stub::*method)(grpc::ClientContext*, const Request&, Response*)) {
  return [stub = std::move(stub), fill, method](const HttpRequest& r) {
    Request in;
    if (absl::Status s = fill(r, &in); !s.ok()) return ErrorResponse(400, "INVALID_ARGUMENT", std::string(s.message()));
    return CallUnary<Response>(r, [&](grpc::ClientContext* c, Response* out) { return ((*stub).*method)(c, in, out); });
  };
}

// ?now=SECONDS, the simulated clock every CSDB call may carry.
absl::Status ParseNow(const HttpRequest& r, double* now, bool* has_now) {
  const std::string v = r.query("now");
  *has_now = !v.empty();
  if (*has_now && !absl::SimpleAtod(v, now)) return absl::InvalidArgumentError("now must be a number of seconds");
  return absl::OkStatus();
}

absl::Status FillGetStation(const HttpRequest& r, cpb::GetStationRequest* in) {
  in->set_name(absl::StrCat("stations/", r.path_params[0]));
  in->set_scenario(r.query("scenario"));
  double now = 0;
  bool has_now = false;
  if (absl::Status s = ParseNow(r, &now, &has_now); !s.ok()) return s;
  if (has_now) in->set_now(now);
  in->set_forecast_hours(kDefaultForecastHours);
  if (const std::string hours = r.query("forecast_hours"); !hours.empty()) {
    uint32_t n = 0;
    if (!absl::SimpleAtoi(hours, &n)) return absl::InvalidArgumentError("forecast_hours must be a whole number");
    in->set_forecast_hours(n);
  }
  if (const std::string stats = r.query("use_statistics"); !stats.empty()) {
    bool use = false;
    if (!absl::SimpleAtob(stats, &use)) return absl::InvalidArgumentError("use_statistics must be true or false");
    in->set_use_statistics(use);
  }
  return absl::OkStatus();
}

absl::Status FillListStations(const HttpRequest& r, cpb::ListStationsRequest* in) {
  if (const std::string size = r.query("page_size"); !size.empty()) {
    int32_t n = 0;
    if (!absl::SimpleAtoi(size, &n)) return absl::InvalidArgumentError("page_size must be a whole number");
    in->set_page_size(n);
  }
  in->set_page_token(r.query("page_token"));
  return absl::OkStatus();
}

absl::Status FillListScenarios(const HttpRequest&, cpb::ListScenariosRequest*) { return absl::OkStatus(); }

absl::Status FillGetScenario(const HttpRequest& r, cpb::GetScenarioRequest* in) {
  in->set_name(absl::StrCat("scenarios/", r.path_params[0]));
  return absl::OkStatus();
}

absl::Status FillDeleteScenario(const HttpRequest& r, cpb::DeleteScenarioRequest* in) {
  in->set_name(absl::StrCat("scenarios/", r.path_params[0]));
  return absl::OkStatus();
}

absl::Status FillListVehicleStops(const HttpRequest& r, cpb::ListVehicleStopsRequest* in) {
  in->set_vehicle(r.path_params[0]);
  in->set_scenario(r.query("scenario"));
  return absl::OkStatus();
}

absl::Status FillExportStatistics(const HttpRequest& r, cpb::ExportStatisticsRequest* in) {
  in->set_scenario(r.query("scenario"));
  return absl::OkStatus();
}

// ResetScenario's body holds its options (keep_statistics); the name comes from the path.
HttpResponse ResetScenario(Stub& stub, const HttpRequest& r) {
  cpb::ResetScenarioRequest in;
  if (absl::Status s = ParseJsonBody(r.body, &in); !s.ok()) {
    return ErrorResponse(400, "INVALID_ARGUMENT", std::string(s.message()));
  }
  in.set_name(absl::StrCat("scenarios/", r.path_params[0]));
  return CallUnary<cpb::Scenario>(
      r, [&](grpc::ClientContext* c, cpb::Scenario* out) { return stub.ResetScenario(c, in, out); });
}

void AddReadRoutes(HttpServer& http, const std::shared_ptr<Stub>& stub) {
  EVR_CSDB_POST("/v1/waits", EstimateWaits, EstimateWaitsRequest, EstimateWaitsResponse);
  EVR_CSDB_POST("/v1/wait-profiles", EstimateWaitProfiles, EstimateWaitProfilesRequest, EstimateWaitProfilesResponse);
  http.Handle("GET", "/v1/stations", FromUrl(stub, &FillListStations, &Stub::ListStations));
  http.Handle("GET", "/v1/stations/{id}", FromUrl(stub, &FillGetStation, &Stub::GetStation));
  http.Handle("GET", "/v1/scenarios", FromUrl(stub, &FillListScenarios, &Stub::ListScenarios));
  http.Handle("GET", "/v1/scenarios/{name}", FromUrl(stub, &FillGetScenario, &Stub::GetScenario));
  http.Handle("GET", "/v1/vehicles/{vehicle}/stops", FromUrl(stub, &FillListVehicleStops, &Stub::ListVehicleStops));
  http.Handle("GET", "/v1/statistics", FromUrl(stub, &FillExportStatistics, &Stub::ExportStatistics));
}

void AddWriteRoutes(HttpServer& http, const std::shared_ptr<Stub>& stub) {
  EVR_CSDB_POST("/v1/scenarios", CreateScenario, CreateScenarioRequest, Scenario);
  http.Handle("POST", "/v1/scenarios/{name}:reset", [stub](const HttpRequest& r) { return ResetScenario(*stub, r); });
  http.Handle("DELETE", "/v1/scenarios/{name}", FromUrl(stub, &FillDeleteScenario, &Stub::DeleteScenario));
  EVR_CSDB_POST("/v1/stops:announce", AnnounceStops, AnnounceStopsRequest, AnnounceStopsResponse);
  EVR_CSDB_POST("/v1/stops:cancel", CancelStops, CancelStopsRequest, CancelStopsResponse);
  EVR_CSDB_POST("/v1/status", ReportStatus, ReportStatusRequest, ReportStatusResponse);
  EVR_CSDB_POST("/v1/statistics:import", ImportStatistics, ImportStatisticsRequest, ImportStatisticsResponse);
}

}  // namespace

void AddCsdbRoutes(HttpServer& http, std::shared_ptr<grpc::Channel> channel) {
  std::shared_ptr<Stub> stub = cpb::Csdb::NewStub(std::move(channel));
  AddReadRoutes(http, stub);
  AddWriteRoutes(http, stub);
}

std::function<void()> AddCsdbGauges(Metrics& metrics, const csdb::Database& db) {
  metrics.Gauge("evr_csdb_stations", "Charging stations the CSDB serves")
      .Set(static_cast<double>(db.stations().size()));
  prometheus::Gauge& scenarios = metrics.Gauge("evr_csdb_scenarios", "Scenarios in the CSDB");
  // The planned stops of each scenario; a scenario that is gone loses its series. Scrapes may run
  // at once on several HTTP threads, hence the lock around the names seen last time.
  struct Seen {
    std::mutex mu;
    std::set<std::string> names;
  };
  auto seen = std::make_shared<Seen>();
  return [&db, &scenarios, &metrics, seen] {
    scenarios.Set(static_cast<double>(db.ListScenarios().size()));
    const std::vector<std::pair<std::string, size_t>> stops = db.PlannedStops();
    std::lock_guard<std::mutex> lock(seen->mu);
    std::set<std::string> now;
    for (const auto& [name, count] : stops) {
      metrics.Gauge(kPlannedStops, kPlannedStopsHelp, {{"scenario", name}}).Set(static_cast<double>(count));
      now.insert(name);
    }
    for (const std::string& name : seen->names) {
      if (!now.contains(name)) metrics.RemoveGauge(kPlannedStops, {{"scenario", name}});
    }
    seen->names = std::move(now);
  };
}

std::function<void(double, size_t)> CsdbCommitObserver(Metrics& metrics) {
  prometheus::Histogram& latency =
      metrics.Histogram("evr_csdb_store_commit_duration_seconds",
                        "SQLite store transactions from BEGIN to COMMIT (group commit: one per batch of writes)",
                        {0.0001, 0.00025, 0.0005, 0.001, 0.0025, 0.005, 0.01, 0.025, 0.05, 0.1, 0.25, 0.5, 1, 2.5, 5});
  prometheus::Counter& batches =
      metrics.Counter("evr_csdb_store_committed_writes_total", "Write batches made durable by the store's commits");
  return [&latency, &batches](double seconds, size_t n) {
    latency.Observe(seconds);
    batches.Increment(static_cast<double>(n));
  };
}

}  // namespace evr::server
