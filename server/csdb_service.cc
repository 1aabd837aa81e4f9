#include "server/csdb_service.h"

#include <chrono>
#include <cmath>
#include <deque>

#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/strip.h"
#include "server/input_limits.h"

namespace evr::server {
namespace {

using csdb::DurationMs;
using csdb::TimeMs;

// The window of EstimateWaitProfiles when the request names none.
constexpr DurationMs kDefaultProfileHorizon = 48 * csdb::kMsPerHour;

// An absolute time in whole milliseconds (NaN, infinite, negative: the core's messages), and in
// the documented window (input_limits.h).
absl::StatusOr<TimeMs> ParseTime(double seconds, absl::string_view what) {
  absl::StatusOr<TimeMs> t = csdb::TimeFromSeconds(seconds, what);
  if (!t.ok()) return t;
  if (absl::Status s = CheckEpoch(seconds, what); !s.ok()) return s;
  return t;
}

absl::Status CheckVehicleAndTrip(absl::string_view vehicle, absl::string_view trip) {
  if (absl::Status s = CheckLength(vehicle, "vehicle", kMaxIdBytes); !s.ok()) return s;
  return CheckLength(trip, "trip", kMaxIdBytes);
}

absl::StatusOr<std::optional<TimeMs>> ParseNow(bool has_now, double now) {
  if (!has_now) return std::optional<TimeMs>();
  absl::StatusOr<TimeMs> t = ParseTime(now, "now");
  if (!t.ok()) return t.status();
  return std::optional<TimeMs>(*t);
}

// "stop 3: arrival_time is NaN": the position is added on the error path only.
template <typename T, typename I>
absl::StatusOr<T> Prefixed(absl::StatusOr<T> value, absl::string_view what, I index) {
  if (value.ok()) return value;
  return absl::Status(value.status().code(), absl::StrCat(what, " ", index, ": ", value.status().message()));
}

std::string StationName(csdb::StationId id) { return absl::StrCat("stations/", id.value()); }
std::string ScenarioResource(absl::string_view name) { return absl::StrCat("scenarios/", name); }

void FillScenario(const csdb::ScenarioRow& row, csdbpb::Scenario* out) {
  out->set_name(ScenarioResource(row.name));
  out->set_weekday_statistics(row.weekday_statistics);
  out->set_learn_statistics(row.learn_statistics);
}

void FillStation(const csdb::Station& s, csdbpb::Station* out) {
  out->set_name(StationName(s.id));
  out->set_display_name(s.name);
  out->set_source_id(s.source_id);
  out->set_lat(s.lat);
  out->set_lon(s.lon);
  for (const csdb::ChargePoint& p : s.points) {
    csdbpb::ChargePoint* cp = out->add_charge_points();
    cp->set_power_kw(p.power_kw);
    cp->set_in_service(true);
    cp->set_connectors(p.connectors);
  }
}

// A request's connector bitmask (csdb.proto: the bits of csdb::Connectors, 8 defined).
absl::StatusOr<csdb::Connectors> ParseConnectors(uint32_t mask) {
  if (mask > 0xFF) {
    return absl::InvalidArgumentError(
        absl::StrCat("connectors must be a bitmask of 1 (Type 2) .. 128 (other), 0..255, got ", mask));
  }
  return static_cast<csdb::Connectors>(mask);
}

void FillEstimate(const csdb::Estimate& e, csdbpb::WaitEstimate* out) {
  out->set_in_service(e.in_service);
  out->set_wait(e.in_service ? csdb::ToSeconds(e.wait) : 0);
  out->set_charge_start_time(e.in_service ? csdb::ToSeconds(e.start) : 0);
}

}  // namespace

grpc::Status ToGrpc(const absl::Status& status) {
  if (status.ok()) return grpc::Status::OK;
  return grpc::Status(static_cast<grpc::StatusCode>(status.code()), BoundedMessage(status.message()));
}

absl::StatusOr<uint32_t> ParseStationName(absl::string_view name) {
  absl::string_view id = name;
  uint32_t value = 0;
  if (!absl::ConsumePrefix(&id, "stations/") || !absl::SimpleAtoi(id, &value)) {
    return absl::InvalidArgumentError(absl::StrCat("station name must be 'stations/{id}', got ", Quoted(name)));
  }
  return value;
}

absl::StatusOr<std::string> ParseScenarioName(absl::string_view name) {
  if (name.empty()) return std::string(csdb::kDefaultScenario);
  absl::string_view id = name;
  if (!absl::ConsumePrefix(&id, "scenarios/")) {
    return absl::InvalidArgumentError(absl::StrCat("scenario name must be 'scenarios/{name}', got ", Quoted(name)));
  }
  if (absl::Status s = csdb::CheckScenarioName(id); !s.ok()) return s;
  return std::string(id);
}

CsdbService::CsdbService(csdb::Database* db, Options options) : db_(db), options_(std::move(options)) {}

CsdbService::~CsdbService() { Shutdown(); }

grpc::Status CsdbService::Admit(grpc::CallbackServerContext* ctx, bool needs_token, PlaceHandle* place) {
  if (ctx->deadline() < std::chrono::system_clock::now()) {
    return grpc::Status(grpc::StatusCode::DEADLINE_EXCEEDED, "deadline passed before the call was handled");
  }
  if (needs_token && !options_.token.empty()) {
    const auto& md = ctx->client_metadata();
    auto it = md.find("authorization");
    if (it == md.end()) {
      return grpc::Status(grpc::StatusCode::UNAUTHENTICATED, "this method needs 'authorization: Bearer <token>'");
    }
    const absl::string_view value(it->second.data(), it->second.size());
    if (!ConstantTimeEquals(value, absl::StrCat("Bearer ", options_.token))) {
      return grpc::Status(grpc::StatusCode::UNAUTHENTICATED, "wrong bearer token");
    }
  }
  if (place == nullptr) return grpc::Status::OK;
  // Taken first, checked after: the count never stays above the limit for an admitted call.
  const int before = places_taken_.fetch_add(1, std::memory_order_relaxed);
  *place = std::make_shared<Place>(&places_taken_);
  if (options_.max_queue > 0 && before >= options_.max_queue) {
    place->reset();
    rejected_.fetch_add(1, std::memory_order_relaxed);
    return grpc::Status(grpc::StatusCode::RESOURCE_EXHAUSTED,
                        absl::StrCat("the CSDB is overloaded: ", options_.max_queue,
                                     " calls are already in progress (--max-queue); retry later"));
  }
  return grpc::Status::OK;
}

void CsdbService::FinishWhenDurable(grpc::ServerUnaryReactor* reactor, PlaceHandle place,
                                    const absl::StatusOr<csdb::Written>& written) {
  if (!written.ok()) {
    reactor->Finish(ToGrpc(written.status()));
    return;
  }
  db_->WhenDurable(*written, [reactor, place = std::move(place)](absl::Status s) {
    if (s.ok()) {
      reactor->Finish(grpc::Status::OK);
    } else {
      reactor->Finish(grpc::Status(grpc::StatusCode::UNAVAILABLE, absl::StrCat("store failed: ", s.message())));
    }
  });
}

// Unary handlers share one shape: admit, parse, call the core, answer.
// `place` is held until the handler returns (FinishWhenDurable takes it on, for writes).
#define EVR_ADMIT(write)                                                   \
  grpc::ServerUnaryReactor* reactor = ctx->DefaultReactor();               \
  PlaceHandle place;                                                       \
  if (grpc::Status admitted = Admit(ctx, write, &place); !admitted.ok()) { \
    reactor->Finish(admitted);                                             \
    return reactor;                                                        \
  }
#define EVR_ASSIGN_OR_FINISH(lhs, expr)         \
  auto lhs##_or = (expr);                       \
  if (!lhs##_or.ok()) {                         \
    reactor->Finish(ToGrpc(lhs##_or.status())); \
    return reactor;                             \
  }                                             \
  auto lhs = *std::move(lhs##_or)
#define EVR_CHECK_OR_FINISH(expr)                               \
  if (absl::Status check_status = (expr); !check_status.ok()) { \
    reactor->Finish(ToGrpc(check_status));                      \
    return reactor;                                             \
  }

grpc::ServerUnaryReactor* CsdbService::GetStation(grpc::CallbackServerContext* ctx,
                                                  const csdbpb::GetStationRequest* req, csdbpb::Station* resp) {
  EVR_ADMIT(false);
  EVR_ASSIGN_OR_FINISH(id, ParseStationName(req->name()));
  EVR_ASSIGN_OR_FINISH(scenario, ParseScenarioName(req->scenario()));
  EVR_ASSIGN_OR_FINISH(now, ParseNow(req->has_now(), req->now()));
  EVR_ASSIGN_OR_FINISH(station, db_->FindStation(id));
  EVR_ASSIGN_OR_FINISH(view, db_->ViewStation(scenario, id, now));
  FillStation(*station, resp);
  const TimeMs t = db_->Now(now);
  for (size_t i = 0; i < view.busy_until.size(); ++i) {
    csdbpb::ChargePoint* cp = resp->mutable_charge_points(static_cast<int>(i));
    const TimeMs until = view.busy_until[i];
    cp->set_in_service(until < csdb::kNever);
    cp->set_busy(until < csdb::kNever && until > t);
    cp->set_busy_until(until < csdb::kNever && until > t ? csdb::ToSeconds(until) : 0);
  }
  resp->set_planned_stops(static_cast<uint32_t>(view.planned_stops));
  for (double u : view.utilization) resp->add_hourly_utilization(u);
  if (req->forecast_hours() > 0) {
    // The same core call as EstimateWaits, one query per hour from now on.
    const int64_t hours = req->forecast_hours();
    if (hours * csdb::kMsPerHour > db_->options().max_horizon) {
      reactor->Finish(grpc::Status(
          grpc::StatusCode::INVALID_ARGUMENT,
          absl::StrCat("forecast_hours must be 0..", db_->options().max_horizon / csdb::kMsPerHour, ", got ", hours)));
      return reactor;
    }
    std::vector<csdb::EstimateQuery> queries;
    queries.reserve(static_cast<size_t>(hours) + 1);
    for (int64_t k = 0; k <= hours; ++k) {
      queries.push_back({csdb::StationId(id), t + k * csdb::kMsPerHour});
    }
    std::vector<csdb::Estimate> estimates;
    EVR_CHECK_OR_FINISH(db_->EstimateWaits(scenario, queries, req->use_statistics(), t, &estimates));
    resp->mutable_forecast()->Reserve(static_cast<int>(estimates.size()));
    for (size_t k = 0; k < estimates.size(); ++k) {
      csdbpb::ForecastWait* f = resp->add_forecast();
      f->set_arrival_time(csdb::ToSeconds(queries[k].arrival));
      FillEstimate(estimates[k], f->mutable_estimate());
    }
  }
  reactor->Finish(grpc::Status::OK);
  return reactor;
}

grpc::ServerUnaryReactor* CsdbService::ListStations(grpc::CallbackServerContext* ctx,
                                                    const csdbpb::ListStationsRequest* req,
                                                    csdbpb::ListStationsResponse* resp) {
  EVR_ADMIT(false);
  if (req->page_size() < 0 || req->page_size() > 10'000) {
    reactor->Finish(grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, "page_size must be 0..10000"));
    return reactor;
  }
  const size_t size = req->page_size() == 0 ? 1000 : static_cast<size_t>(req->page_size());
  size_t start = 0;
  if (!req->page_token().empty() &&
      (req->page_token().size() > kMaxPageTokenBytes || !absl::SimpleAtoi(req->page_token(), &start))) {
    reactor->Finish(grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, "bad page_token"));
    return reactor;
  }
  const auto& stations = db_->stations();
  for (size_t i = start; i < stations.size() && i < start + size; ++i) FillStation(stations[i], resp->add_stations());
  if (start + size < stations.size()) resp->set_next_page_token(absl::StrCat(start + size));
  reactor->Finish(grpc::Status::OK);
  return reactor;
}

grpc::ServerUnaryReactor* CsdbService::CreateScenario(grpc::CallbackServerContext* ctx,
                                                      const csdbpb::CreateScenarioRequest* req,
                                                      csdbpb::Scenario* resp) {
  EVR_ADMIT(true);
  EVR_CHECK_OR_FINISH(CheckLength(req->scenario_id(), "scenario_id", kMaxResourceNameBytes));
  csdb::ScenarioRow row{req->scenario_id(), req->scenario().weekday_statistics(), req->scenario().learn_statistics()};
  FillScenario(row, resp);
  FinishWhenDurable(reactor, place, db_->CreateScenario(row));
  return reactor;
}

grpc::ServerUnaryReactor* CsdbService::GetScenario(grpc::CallbackServerContext* ctx,
                                                   const csdbpb::GetScenarioRequest* req, csdbpb::Scenario* resp) {
  EVR_ADMIT(false);
  EVR_ASSIGN_OR_FINISH(name, ParseScenarioName(req->name()));
  EVR_ASSIGN_OR_FINISH(row, db_->GetScenario(name));
  FillScenario(row, resp);
  reactor->Finish(grpc::Status::OK);
  return reactor;
}

grpc::ServerUnaryReactor* CsdbService::ListScenarios(grpc::CallbackServerContext* ctx,
                                                     const csdbpb::ListScenariosRequest*,
                                                     csdbpb::ListScenariosResponse* resp) {
  EVR_ADMIT(false);
  for (const csdb::ScenarioRow& row : db_->ListScenarios()) FillScenario(row, resp->add_scenarios());
  reactor->Finish(grpc::Status::OK);
  return reactor;
}

grpc::ServerUnaryReactor* CsdbService::ResetScenario(grpc::CallbackServerContext* ctx,
                                                     const csdbpb::ResetScenarioRequest* req, csdbpb::Scenario* resp) {
  EVR_ADMIT(true);
  EVR_ASSIGN_OR_FINISH(name, ParseScenarioName(req->name()));
  EVR_ASSIGN_OR_FINISH(row, db_->GetScenario(name));
  FillScenario(row, resp);
  FinishWhenDurable(reactor, place, db_->ResetScenario(name, req->keep_statistics()));
  return reactor;
}

grpc::ServerUnaryReactor* CsdbService::DeleteScenario(grpc::CallbackServerContext* ctx,
                                                      const csdbpb::DeleteScenarioRequest* req,
                                                      csdbpb::DeleteScenarioResponse*) {
  EVR_ADMIT(true);
  EVR_ASSIGN_OR_FINISH(name, ParseScenarioName(req->name()));
  FinishWhenDurable(reactor, place, db_->DropScenario(name));
  return reactor;
}

grpc::ServerUnaryReactor* CsdbService::AnnounceStops(grpc::CallbackServerContext* ctx,
                                                     const csdbpb::AnnounceStopsRequest* req,
                                                     csdbpb::AnnounceStopsResponse* resp) {
  EVR_ADMIT(true);
  EVR_ASSIGN_OR_FINISH(scenario, ParseScenarioName(req->scenario()));
  EVR_ASSIGN_OR_FINISH(now, ParseNow(req->has_now(), req->now()));
  EVR_CHECK_OR_FINISH(CheckVehicleAndTrip(req->vehicle(), req->trip()));
  EVR_ASSIGN_OR_FINISH(connectors, ParseConnectors(req->connectors()));
  if (static_cast<size_t>(req->stops_size()) > db_->options().max_batch) {
    reactor->Finish(grpc::Status(
        grpc::StatusCode::INVALID_ARGUMENT,
        absl::StrCat(req->stops_size(), " stops in one call; at most ", db_->options().max_batch, " are accepted")));
    return reactor;
  }
  std::vector<csdb::StopSpec> stops;
  stops.reserve(static_cast<size_t>(req->stops_size()));
  for (const csdbpb::PlannedStop& p : req->stops()) {
    EVR_ASSIGN_OR_FINISH(station, ParseStationName(p.station()));
    EVR_ASSIGN_OR_FINISH(arrival, Prefixed(ParseTime(p.arrival_time(), "arrival_time"), "stop", p.index()));
    EVR_ASSIGN_OR_FINISH(
        duration, Prefixed(csdb::DurationFromSeconds(p.charging_duration(), "charging_duration"), "stop", p.index()));
    stops.push_back({p.index(), csdb::StationId(station), arrival, duration, connectors});
  }
  csdb::AnnounceResult result;
  absl::StatusOr<csdb::Written> written =
      db_->AnnounceStops(scenario, req->vehicle(), req->trip(), stops, req->replace_trip(), now, &result);
  resp->set_stored(result.stored);
  resp->set_unchanged(result.unchanged);
  resp->set_past(result.past);
  resp->set_removed(result.removed);
  FinishWhenDurable(reactor, place, written);
  return reactor;
}

grpc::ServerUnaryReactor* CsdbService::CancelStops(grpc::CallbackServerContext* ctx,
                                                   const csdbpb::CancelStopsRequest* req,
                                                   csdbpb::CancelStopsResponse* resp) {
  EVR_ADMIT(true);
  EVR_ASSIGN_OR_FINISH(scenario, ParseScenarioName(req->scenario()));
  EVR_ASSIGN_OR_FINISH(now, ParseNow(req->has_now(), req->now()));
  EVR_CHECK_OR_FINISH(CheckVehicleAndTrip(req->vehicle(), req->trip()));
  int removed = 0;
  absl::StatusOr<csdb::Written> written =
      db_->CancelStops(scenario, req->vehicle(), req->trip(),
                       req->has_index() ? std::optional<uint32_t>(req->index()) : std::nullopt, now, &removed);
  resp->set_removed(removed);
  FinishWhenDurable(reactor, place, written);
  return reactor;
}

grpc::ServerUnaryReactor* CsdbService::ListVehicleStops(grpc::CallbackServerContext* ctx,
                                                        const csdbpb::ListVehicleStopsRequest* req,
                                                        csdbpb::ListVehicleStopsResponse* resp) {
  EVR_ADMIT(options_.protect_vehicle_reads);
  EVR_ASSIGN_OR_FINISH(scenario, ParseScenarioName(req->scenario()));
  EVR_CHECK_OR_FINISH(CheckLength(req->vehicle(), "vehicle", kMaxIdBytes));
  EVR_ASSIGN_OR_FINISH(stops, db_->VehicleStops(scenario, req->vehicle()));
  for (const auto& [key, spec] : stops) {
    csdbpb::VehicleStop* v = resp->add_stops();
    v->set_trip(key.trip);
    v->mutable_stop()->set_index(key.index);
    v->mutable_stop()->set_station(StationName(spec.station));
    v->mutable_stop()->set_arrival_time(csdb::ToSeconds(spec.arrival));
    v->mutable_stop()->set_charging_duration(csdb::ToSeconds(spec.duration));
    v->set_connectors(spec.connectors);
  }
  reactor->Finish(grpc::Status::OK);
  return reactor;
}

grpc::ServerUnaryReactor* CsdbService::ReportStatus(grpc::CallbackServerContext* ctx,
                                                    const csdbpb::ReportStatusRequest* req,
                                                    csdbpb::ReportStatusResponse*) {
  EVR_ADMIT(true);
  EVR_ASSIGN_OR_FINISH(scenario, ParseScenarioName(req->scenario()));
  EVR_ASSIGN_OR_FINISH(station, ParseStationName(req->station()));
  EVR_ASSIGN_OR_FINISH(now, ParseNow(req->has_now(), req->now()));
  if (static_cast<size_t>(req->charge_points_size()) > db_->options().max_batch) {
    reactor->Finish(grpc::Status(grpc::StatusCode::INVALID_ARGUMENT,
                                 absl::StrCat(req->charge_points_size(), " charge point reports in one call; at most ",
                                              db_->options().max_batch, " are accepted")));
    return reactor;
  }
  std::vector<csdb::PointUpdate> updates;
  updates.reserve(static_cast<size_t>(req->charge_points_size()));
  for (const csdbpb::ChargePointStatus& p : req->charge_points()) {
    EVR_CHECK_OR_FINISH(CheckLength(p.status(), "status", kMaxStatusBytes));
    EVR_ASSIGN_OR_FINISH(status, csdb::ParsePointStatus(p.status()));
    std::optional<TimeMs> end;
    if (p.has_expected_end_time()) {
      EVR_ASSIGN_OR_FINISH(e, ParseTime(p.expected_end_time(), "expected_end_time"));
      end = e;
    }
    updates.push_back({p.charge_point(), status, end});
  }
  FinishWhenDurable(reactor, place, db_->ReportStatus(scenario, station, updates, now));
  return reactor;
}

grpc::ServerUnaryReactor* CsdbService::ImportStatistics(grpc::CallbackServerContext* ctx,
                                                        const csdbpb::ImportStatisticsRequest* req,
                                                        csdbpb::ImportStatisticsResponse* resp) {
  EVR_ADMIT(true);
  EVR_ASSIGN_OR_FINISH(scenario, ParseScenarioName(req->scenario()));
  EVR_ASSIGN_OR_FINISH(now, ParseNow(req->has_now(), req->now()));
  size_t rows = 0;
  absl::StatusOr<csdb::Written> written = db_->ImportStatistics(scenario, req->csv(), now, &rows);
  resp->set_rows(static_cast<int32_t>(rows));
  FinishWhenDurable(reactor, place, written);
  return reactor;
}

grpc::ServerUnaryReactor* CsdbService::ExportStatistics(grpc::CallbackServerContext* ctx,
                                                        const csdbpb::ExportStatisticsRequest* req,
                                                        csdbpb::ExportStatisticsResponse* resp) {
  EVR_ADMIT(false);
  EVR_ASSIGN_OR_FINISH(scenario, ParseScenarioName(req->scenario()));
  EVR_ASSIGN_OR_FINISH(csv, db_->ExportStatistics(scenario));
  resp->set_csv(std::move(csv));
  reactor->Finish(grpc::Status::OK);
  return reactor;
}

grpc::ServerUnaryReactor* CsdbService::EstimateWaits(grpc::CallbackServerContext* ctx,
                                                     const csdbpb::EstimateWaitsRequest* req,
                                                     csdbpb::EstimateWaitsResponse* resp) {
  EVR_ADMIT(false);
  EVR_ASSIGN_OR_FINISH(scenario, ParseScenarioName(req->scenario()));
  EVR_ASSIGN_OR_FINISH(now, ParseNow(req->has_now(), req->now()));
  EVR_ASSIGN_OR_FINISH(connectors, ParseConnectors(req->connectors()));
  if (static_cast<size_t>(req->queries_size()) > db_->options().max_batch) {
    reactor->Finish(grpc::Status(grpc::StatusCode::INVALID_ARGUMENT,
                                 absl::StrCat(req->queries_size(), " queries in one call; at most ",
                                              db_->options().max_batch, " are accepted")));
    return reactor;
  }
  std::vector<csdb::EstimateQuery> queries;
  queries.reserve(static_cast<size_t>(req->queries_size()));
  for (int i = 0; i < req->queries_size(); ++i) {
    const csdbpb::WaitQuery& q = req->queries(i);
    EVR_ASSIGN_OR_FINISH(station, ParseStationName(q.station()));
    EVR_ASSIGN_OR_FINISH(arrival, Prefixed(ParseTime(q.arrival_time(), "arrival_time"), "query", i));
    queries.push_back({csdb::StationId(station), arrival, connectors});
  }
  std::vector<csdb::Estimate> estimates;
  if (absl::Status s = db_->EstimateWaits(scenario, queries, req->use_statistics(), now, &estimates); !s.ok()) {
    reactor->Finish(ToGrpc(s));
    return reactor;
  }
  resp->mutable_estimates()->Reserve(static_cast<int>(estimates.size()));
  for (const csdb::Estimate& e : estimates) FillEstimate(e, resp->add_estimates());
  reactor->Finish(grpc::Status::OK);
  return reactor;
}

grpc::ServerUnaryReactor* CsdbService::EstimateWaitProfiles(grpc::CallbackServerContext* ctx,
                                                            const csdbpb::EstimateWaitProfilesRequest* req,
                                                            csdbpb::EstimateWaitProfilesResponse* resp) {
  EVR_ADMIT(false);
  EVR_ASSIGN_OR_FINISH(scenario, ParseScenarioName(req->scenario()));
  EVR_ASSIGN_OR_FINISH(now_opt, ParseNow(req->has_now(), req->now()));
  EVR_ASSIGN_OR_FINISH(connectors, ParseConnectors(req->connectors()));
  if (static_cast<size_t>(req->stations_size()) > db_->options().max_batch) {
    reactor->Finish(grpc::Status(grpc::StatusCode::INVALID_ARGUMENT,
                                 absl::StrCat(req->stations_size(), " stations in one call; at most ",
                                              db_->options().max_batch, " are accepted")));
    return reactor;
  }
  std::vector<csdb::StationId> stations;
  stations.reserve(static_cast<size_t>(req->stations_size()));
  for (int i = 0; i < req->stations_size(); ++i) {
    absl::StatusOr<uint32_t> station = ParseStationName(req->stations(i));
    if (!station.ok()) {
      reactor->Finish(ToGrpc(
          absl::Status(station.status().code(), absl::StrCat("stations[", i, "]: ", station.status().message()))));
      return reactor;
    }
    stations.push_back(csdb::StationId(*station));
  }
  const TimeMs now = db_->Now(now_opt);
  TimeMs until = now + kDefaultProfileHorizon;
  if (req->window_case() == csdbpb::EstimateWaitProfilesRequest::kUntil) {
    EVR_ASSIGN_OR_FINISH(t, ParseTime(req->until(), "until"));
    until = t;
  } else if (req->window_case() == csdbpb::EstimateWaitProfilesRequest::kHorizon) {
    const double h = req->horizon();
    if (!(h >= 0) || !std::isfinite(h) || h * 1000.0 > static_cast<double>(db_->options().max_horizon)) {
      reactor->Finish(grpc::Status(
          grpc::StatusCode::INVALID_ARGUMENT,
          absl::StrCat("horizon must be 0..", csdb::ToSeconds(db_->options().max_horizon), " s, got ", h)));
      return reactor;
    }
    until = now + static_cast<DurationMs>(std::round(h * 1000.0));
  }
  std::vector<csdb::WaitProfile> profiles;
  if (absl::Status s =
          db_->EstimateWaitProfiles(scenario, stations, req->use_statistics(), now, until, &profiles, connectors);
      !s.ok()) {
    reactor->Finish(ToGrpc(s));
    return reactor;
  }
  resp->set_now(csdb::ToSeconds(now));
  resp->set_until(csdb::ToSeconds(std::max(until, now)));
  resp->mutable_profiles()->Reserve(static_cast<int>(profiles.size()));
  for (size_t i = 0; i < profiles.size(); ++i) {
    const csdb::WaitProfile& p = profiles[i];
    csdbpb::WaitProfile* out = resp->add_profiles();
    out->set_station(stations.empty() ? static_cast<uint32_t>(i) : stations[i].value());
    out->set_in_service(p.in_service);
    if (!p.in_service) continue;
    out->set_initial_start_time(csdb::ToSeconds(p.initial));
    out->mutable_arrival_times()->Reserve(static_cast<int>(p.arrivals.size()));
    out->mutable_charge_start_times()->Reserve(static_cast<int>(p.starts.size()));
    for (TimeMs a : p.arrivals) out->add_arrival_times(csdb::ToSeconds(a));
    for (TimeMs v : p.starts) out->add_charge_start_times(csdb::ToSeconds(v));
  }
  reactor->Finish(grpc::Status::OK);
  return reactor;
}

grpc::ServerUnaryReactor* CsdbService::Ping(grpc::CallbackServerContext* ctx, const csdbpb::PingRequest* req,
                                            csdbpb::PingResponse* resp) {
  grpc::ServerUnaryReactor* reactor = ctx->DefaultReactor();
  resp->set_payload(req->payload());
  reactor->Finish(grpc::Status::OK);
  return reactor;
}

// One Watch stream. Changes arrive from the core (under a scenario lock, on whatever thread made
// the change) and are queued; one write is in flight at a time. Deletes itself in OnDone.
class CsdbService::WatchReactor final : public grpc::ServerWriteReactor<csdbpb::WaitChange> {
 public:
  // `admitted`: the token check's answer; the stream ends at once when it is not ok.
  WatchReactor(CsdbService* service, const csdbpb::WatchRequest* req, const grpc::Status& admitted)
      : service_(service) {
    if (!admitted.ok()) {
      Finish(admitted);
      return;
    }
    absl::StatusOr<std::string> scenario = ParseScenarioName(req->scenario());
    absl::StatusOr<std::optional<TimeMs>> now = ParseNow(req->has_now(), req->now());
    absl::StatusOr<DurationMs> threshold = csdb::DurationFromSeconds(req->threshold(), "threshold");
    const absl::Status vehicle = CheckLength(req->vehicle(), "vehicle", kMaxIdBytes);
    absl::Status bad = !scenario.ok()  ? scenario.status()
                       : !now.ok()     ? now.status()
                       : !vehicle.ok() ? vehicle
                                       : threshold.status();
    if (!bad.ok()) {
      Finish(ToGrpc(bad));
      return;
    }
    absl::StatusOr<csdb::Database::WatchHandle> handle =
        service_->db_->Watch(*scenario, req->vehicle(), *threshold, req->use_statistics(), *now,
                             [this](const csdb::WaitChange& c) { Push(c); });
    if (!handle.ok()) {
      Finish(ToGrpc(handle.status()));
      return;
    }
    std::lock_guard<std::mutex> lock(mu_);
    handle_ = *handle;
    watching_ = true;
  }

  // Ends the stream from the server side.
  void End(grpc::Status status) {
    std::lock_guard<std::mutex> lock(mu_);
    EndLocked(std::move(status));
  }

  void OnWriteDone(bool ok) override {
    std::lock_guard<std::mutex> lock(mu_);
    queue_.pop_front();
    writing_ = false;
    if (!ok) {
      EndLocked(grpc::Status(grpc::StatusCode::CANCELLED, "stream broken"));
      return;
    }
    WriteNextLocked();
  }

  void OnCancel() override { End(grpc::Status::CANCELLED); }

  void OnDone() override {
    StopWatching();
    service_->Forget(this);
    delete this;
  }

 private:
  void Push(const csdb::WaitChange& c) {
    std::lock_guard<std::mutex> lock(mu_);
    if (c.closed) {
      EndLocked(grpc::Status(grpc::StatusCode::NOT_FOUND, "the scenario was deleted"));
      return;
    }
    if (finish_requested_) return;
    csdbpb::WaitChange& m = queue_.emplace_back();
    m.set_vehicle(c.key.vehicle);
    m.set_trip(c.key.trip);
    m.set_index(c.key.index);
    m.set_station(StationName(c.station));
    m.set_arrival_time(csdb::ToSeconds(c.arrival));
    if (c.previous_wait) m.set_previous_wait(csdb::ToSeconds(*c.previous_wait));
    FillEstimate(c.estimate, m.mutable_estimate());
    WriteNextLocked();
  }

  void WriteNextLocked() {
    if (writing_) return;
    if (!queue_.empty() && !finish_requested_) {
      writing_ = true;
      StartWrite(&queue_.front());
    } else if (finish_requested_ && !finished_) {
      finished_ = true;
      Finish(final_status_);
    }
  }

  void EndLocked(grpc::Status status) {
    if (finish_requested_) return;
    finish_requested_ = true;
    final_status_ = std::move(status);
    WriteNextLocked();
  }

  void StopWatching() {
    csdb::Database::WatchHandle handle;
    {
      std::lock_guard<std::mutex> lock(mu_);
      if (!watching_) return;
      watching_ = false;
      handle = handle_;
    }
    // Outside mu_: Unwatch waits for the scenario lock, under which Push takes mu_.
    service_->db_->Unwatch(handle);
  }

  CsdbService* service_;
  std::mutex mu_;
  std::deque<csdbpb::WaitChange> queue_;
  bool writing_ = false;
  bool finish_requested_ = false;
  bool finished_ = false;
  bool watching_ = false;
  grpc::Status final_status_;
  csdb::Database::WatchHandle handle_;
};

grpc::ServerWriteReactor<csdbpb::WaitChange>* CsdbService::Watch(grpc::CallbackServerContext* ctx,
                                                                 const csdbpb::WatchRequest* req) {
  auto* reactor = new WatchReactor(this, req, Admit(ctx, options_.protect_vehicle_reads));
  std::lock_guard<std::mutex> lock(watches_mu_);
  watches_.insert(reactor);
  if (shutting_down_) reactor->End(grpc::Status(grpc::StatusCode::UNAVAILABLE, "server is shutting down"));
  return reactor;
}

void CsdbService::Forget(WatchReactor* reactor) {
  std::lock_guard<std::mutex> lock(watches_mu_);
  watches_.erase(reactor);
}

void CsdbService::Shutdown() {
  std::lock_guard<std::mutex> lock(watches_mu_);
  shutting_down_ = true;
  for (WatchReactor* r : watches_) r->End(grpc::Status(grpc::StatusCode::UNAVAILABLE, "server is shutting down"));
}

}  // namespace evr::server
