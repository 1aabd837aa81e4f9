#include "server/router_service.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <utility>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"
#include "router/export/route_geometry.h"
#include "router/model/energy_model.h"
#include "router/model/vehicle.h"
#include "router/network/network_summary.h"
#include "router/planner/planner.h"
#include "router/planner/reachable_range.h"
#include "server/input_limits.h"
#include "server/router_depart.h"
#include "server/router_plugs.h"
#include "server/router_range.h"
#include "server/router_trip.h"
#include "server/router_vehicle.h"
#include "server/tsan_handoff.h"

namespace evr::server {
namespace {

constexpr double kDefaultSnapM = 5000;
constexpr int kPolylinePrecision = 6;
// A CSDB call without a router deadline still must not hang a worker forever.
constexpr auto kMaxCsdbBudget = std::chrono::seconds(30);
// Searches stop here whatever the client's deadline: the longest plans (the generated country)
// take seconds, so this only bounds calls that set no deadline.
constexpr auto kMaxCallTime = std::chrono::minutes(10);

grpc::Status ToGrpc(const absl::Status& s) {
  if (s.ok()) return grpc::Status::OK;
  // absl and gRPC share the canonical code numbers.
  return grpc::Status(static_cast<grpc::StatusCode>(s.code()), BoundedMessage(s.message()));
}

// The call's deadline on the steady clock, at most kMaxCallTime away: a call without a deadline
// (gRPC's is then infinite) must not hold a worker for ever.
std::chrono::steady_clock::time_point SteadyDeadline(std::chrono::system_clock::time_point deadline) {
  const auto left =
      std::min<std::chrono::system_clock::duration>(deadline - std::chrono::system_clock::now(), kMaxCallTime);
  return std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::steady_clock::duration>(left);
}

double WallClockSeconds() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

absl::StatusOr<uint32_t> ParseStation(const std::string& name, uint32_t station_count) {
  absl::string_view id = name;
  uint32_t index = 0;
  if (!absl::ConsumePrefix(&id, "stations/") || id.empty() || !absl::ascii_isdigit(static_cast<unsigned char>(id[0])) ||
      !absl::SimpleAtoi(id, &index)) {
    return absl::InvalidArgumentError(absl::StrCat("station name must be 'stations/{id}', got ", Quoted(name)));
  }
  if (index >= station_count) {
    return absl::NotFoundError(absl::StrCat("unknown station ", Quoted(name), ": the data set has ", station_count,
                                            " stations (0..", station_count == 0 ? 0 : station_count - 1, ")"));
  }
  return index;
}

std::string StationName(uint32_t i) { return absl::StrCat("stations/", i); }

void SetLatLng(LatLon p, routerpb::LatLng* out) {
  out->set_lat(p.lat);
  out->set_lng(p.lon);
}

double Seconds(uint64_t ms) { return static_cast<double>(ms) / 1000.0; }
double Kwh(uint64_t mwh) { return static_cast<double>(mwh) / 1e6; }

struct Resolved {
  uint32_t node = 0;
  std::optional<uint32_t> station;
  LatLon location;
  double distance_m = 0;
};

// How far a location may be snapped, and the call's interrupt, which the snap search polls.
struct SnapBound {
  double max_m = kDefaultSnapM;
  const Interrupt* interrupt = nullptr;
};

// The limit is capped because the search's cost grows with it, and a request may not buy CPU.
absl::StatusOr<SnapBound> SnapLimit(double max_snap_distance_m, const Interrupt& interrupt) {
  if (!(max_snap_distance_m >= 0 && max_snap_distance_m <= kMaxSnapDistanceM)) {
    return absl::InvalidArgumentError(absl::StrCat("max_snap_distance_m must be in [0, ", kMaxSnapDistanceM,
                                                   "] m (0: 5000 m), got ", max_snap_distance_m));
  }
  return SnapBound{max_snap_distance_m == 0 ? kDefaultSnapM : max_snap_distance_m, &interrupt};
}

absl::StatusOr<Resolved> Resolve(const RoadNetworkView& net, const NodeSnapper& snapper, const routerpb::Waypoint& w,
                                 const SnapBound& snap, const char* which) {
  const auto prefixed = [which](const absl::Status& s) {
    return absl::Status(s.code(), absl::StrCat(which, ": ", s.message()));
  };
  Resolved r;
  switch (w.point_case()) {
    case routerpb::Waypoint::kLocation: {
      const LatLon p{w.location().lat(), w.location().lng()};
      absl::StatusOr<NodeSnapper::Result> snapped = snapper.Snap(p, snap.max_m, snap.interrupt);
      if (!snapped.ok()) return prefixed(snapped.status());
      r.node = snapped->node;
      r.distance_m = snapped->distance_m;
      break;
    }
    case routerpb::Waypoint::kStation: {
      absl::StatusOr<uint32_t> s = ParseStation(w.station(), net.station_count());
      if (!s.ok()) return prefixed(s.status());
      r.station = *s;
      r.node = net.station_node[*s];
      break;
    }
    case routerpb::Waypoint::kNode:
      if (w.node() >= net.node_count()) {
        return absl::NotFoundError(
            absl::StrCat(which, ": node ", w.node(), " is not in the network (", net.node_count(), " nodes)"));
      }
      r.node = w.node();
      break;
    default:
      return absl::InvalidArgumentError(absl::StrCat(which, " is required (location, station or node)"));
  }
  r.location = FromFixed(net.node_coord[r.node]);
  return r;
}

void FillSnapped(const Resolved& r, routerpb::SnappedWaypoint* out) {
  out->set_node(r.node);
  SetLatLng(r.location, out->mutable_location());
  out->set_distance_m(r.distance_m);
}

// The request's vias in order (their count and dwells checked by ToPlanRequest, before any
// snapping), into the planner's request and, as resolved, into the response.
absl::Status ResolveVias(const RoadNetworkView& net, const NodeSnapper& snapper,
                         const routerpb::PlanChargingRouteRequest& req, const SnapBound& snap, PlanRequest* plan_req,
                         routerpb::PlanChargingRouteResponse* resp) {
  for (int i = 0; i < req.vias_size(); ++i) {
    const std::string which = absl::StrCat("vias[", i, "]");
    absl::StatusOr<Resolved> r = Resolve(net, snapper, req.vias(i).point(), snap, which.c_str());
    if (!r.ok()) return r.status();
    plan_req->vias.push_back({r->node, r->station, req.vias(i).dwell_s()});
    FillSnapped(*r, resp->add_vias());
  }
  return absl::OkStatus();
}

// One route's numbers and, as asked, its geometry. Paths are unpacked unless the request wants
// costs only: the length needs them.
absl::Status FillRoute(const RoutingData& data, uint32_t source, const Cost& cost, uint32_t level,
                       const std::vector<PathStep>& steps, const routerpb::GeometryOptions& geometry, bool costs_only,
                       routerpb::Route* out) {
  out->set_duration_s(Seconds(cost.time_ms));
  out->set_energy_kwh(Kwh(cost.energy_mwh));
  out->set_speed_level(level);
  out->set_max_speed_kmh(level < data.level_caps.size() ? static_cast<double>(data.level_caps[level]) : 0.0);
  if (costs_only) return absl::OkStatus();
  absl::StatusOr<RouteTrace> trace = TraceRoute(data.network, source, steps);
  if (!trace.ok()) return absl::InternalError(absl::StrCat("route unpacking failed: ", trace.status().message()));
  out->set_length_m(trace->length_m);
  if (geometry.polyline()) out->set_polyline(EncodePolyline(trace->points, kPolylinePrecision));
  if (geometry.geojson()) {
    const std::vector<std::pair<std::string, double>> props = {{"length_m", trace->length_m},
                                                               {"duration_s", out->duration_s()},
                                                               {"energy_kwh", out->energy_kwh()},
                                                               {"speed_level", level},
                                                               {"max_speed_kmh", out->max_speed_kmh()}};
    out->set_geojson(LineStringFeature(trace->points, props));
  }
  if (geometry.nodes()) {
    out->mutable_nodes()->Add(trace->nodes.begin(), trace->nodes.end());
    out->mutable_node_time_s()->Add(trace->node_time_s.begin(), trace->node_time_s.end());
    out->mutable_node_energy_kwh()->Add(trace->node_energy_kwh.begin(), trace->node_energy_kwh.end());
  }
  return absl::OkStatus();
}

void FillStats(const PlanStats& s, double search_ms, uint64_t csdb_calls, routerpb::SearchStats* out) {
  out->set_search_ms(search_ms);
  out->set_pareto_queries(s.pareto_queries);
  out->set_exact_evaluations(s.exact_evaluations);
  out->set_cut_evaluations(s.cut_evaluations);
  out->set_expanded(s.expanded);
  out->set_oracle_queries(s.oracle_queries);
  out->set_oracle_batches(s.oracle_batches);
  out->set_csdb_calls(csdb_calls);
}

// The stations the request's filter excludes (by power, by name); no flags when it excludes none.
absl::Status ApplyStationFilter(const routerpb::StationFilter& filter, const RoadNetworkView& net,
                                PlanRequest* plan_req) {
  if (!(filter.min_power_kw() >= 0) || !std::isfinite(filter.min_power_kw())) {
    return absl::InvalidArgumentError(
        absl::StrCat("station_filter.min_power_kw must be >= 0, got ", filter.min_power_kw()));
  }
  if (static_cast<size_t>(filter.exclude_stations_size()) > kMaxExcludedStations) {
    return absl::InvalidArgumentError(absl::StrCat("station_filter.exclude_stations has ",
                                                   filter.exclude_stations_size(), " entries; at most ",
                                                   kMaxExcludedStations, " are accepted"));
  }
  if (filter.min_power_kw() > 0 || filter.exclude_stations_size() > 0) {
    plan_req->station_excluded.assign(net.station_count(), false);
    for (uint32_t s = 0; s < net.station_count(); ++s) {
      if (static_cast<double>(net.station_max_kw[s]) < filter.min_power_kw()) plan_req->station_excluded[s] = true;
    }
    for (const std::string& name : filter.exclude_stations()) {
      absl::StatusOr<uint32_t> s = ParseStation(name, net.station_count());
      if (!s.ok()) return absl::Status(s.status().code(), absl::StrCat("station_filter: ", s.status().message()));
      plan_req->station_excluded[*s] = true;
    }
  }
  return absl::OkStatus();
}

// The planner's request from the call's, between the resolved origin and destination; the first
// invalid field's error otherwise (in the order of the checks below).
absl::StatusOr<PlanRequest> ToPlanRequest(const routerpb::PlanChargingRouteRequest& req, const RoadNetworkView& net,
                                          const PaperEnergyModel& dataset_energy, const Resolved& from,
                                          const Resolved& to) {
  PlanRequest plan_req;
  plan_req.origin = from.node;
  plan_req.origin_station = from.station;
  plan_req.destination = to.node;
  plan_req.with_paths = true;
  if (req.departure_time() != 0) {
    if (absl::Status s = CheckEpoch(req.departure_time(), "departure_time (0: now)"); !s.ok()) return s;
  }
  plan_req.departure_s = req.departure_time() == 0 ? WallClockSeconds() : req.departure_time();
  absl::StatusOr<Vehicle> car = ToVehicle(req.vehicle(), dataset_energy);
  if (!car.ok()) return car.status();
  plan_req.vehicle = *std::move(car);
  absl::StatusOr<Strategy> strategy = ToStrategy(req.strategy());
  if (!strategy.ok()) return strategy.status();
  plan_req.strategy = *strategy;
  if (absl::Status s = CheckTripRequestRanges(req); !s.ok()) return s;
  plan_req.stop_overhead_s = req.stop_overhead_s();
  plan_req.alternatives = req.alternatives();
  if (absl::Status s = ApplyStationFilter(req.station_filter(), net, &plan_req); !s.ok()) return s;
  return plan_req;
}

// The legs of `plan` into `resp`, each with its route's numbers and the requested geometry.
// `Out` is PlanChargingRouteResponse or AlternativePlan (the same legs, stops and totals).
template <typename Out>
absl::Status FillLegs(const RoutingData& data, const Plan& plan, const Vehicle& car,
                      const routerpb::GeometryOptions& geometry, double* length_m, double* energy_kwh, Out* resp) {
  for (const PlanLeg& leg : plan.legs) {
    routerpb::Leg* out = resp->add_legs();
    if (absl::Status s = FillRoute(data, leg.from_node, leg.cost, leg.level, leg.steps, geometry, /*costs_only=*/false,
                                   out->mutable_route());
        !s.ok()) {
      return s;
    }
    if (car.HasConsumptionExtras()) AdjustNodeEnergies(car, out->mutable_route());
    out->set_departure_time(leg.departure_s);
    out->set_arrival_time(leg.arrival_s);
    out->set_soc_start(leg.soc_start);
    out->set_soc_end(leg.soc_end);
    *length_m += out->route().length_m();
    *energy_kwh += out->route().energy_kwh();
  }
  return absl::OkStatus();
}

template <typename Out>
void FillStops(const RoadNetworkView& n, const Plan& plan, const Vehicle& car, Out* resp) {
  for (size_t i = 0; i < plan.stops.size(); ++i) {
    const PlanStop& stop_at = plan.stops[i];
    routerpb::Stop* out = resp->add_stops();
    const uint32_t s = stop_at.station;
    if (s != PlanStop::kNoStation) {
      out->set_station(StationName(s));
      SetLatLng(FromFixed(n.station_coord[s]), out->mutable_location());
      out->set_max_power_kw(static_cast<double>(n.station_max_kw[s]));
      out->set_charge_points(n.station_points[s]);
    } else {  // a via on the road: where the leg before it ends
      SetLatLng(FromFixed(n.node_coord[plan.legs[i].to_node]), out->mutable_location());
    }
    if (stop_at.via >= 0) out->set_via(static_cast<uint32_t>(stop_at.via));
    out->set_dwell_s(stop_at.dwell_s);
    out->set_arrival_time(stop_at.arrival_s);
    out->set_expected_wait_s(stop_at.wait_s);
    out->set_soc_in(stop_at.soc_in);
    out->set_soc_out(stop_at.soc_out);
    out->set_charge_s(stop_at.charge_s);
    out->set_energy_kwh(car.KwhOfSoc(stop_at.soc_out - stop_at.soc_in));
    out->set_departure_time(stop_at.departure_s);
    out->set_overhead_s(stop_at.overhead_s);
    out->set_charge_power_kw(stop_at.power_kw);
  }
}

// Legs, stops and totals of an ok plan (not the stats).
template <typename Out>
absl::Status FillPlan(const RoutingData& data, const Plan& plan, const Vehicle& car,
                      const routerpb::GeometryOptions& geometry, Out* resp) {
  double length_m = 0, energy_kwh = 0;
  if (absl::Status s = FillLegs(data, plan, car, geometry, &length_m, &energy_kwh, resp); !s.ok()) return s;
  FillStops(data.network, plan, car, resp);
  routerpb::PlanTotals* totals = resp->mutable_totals();
  totals->set_driving_s(plan.driving_s);
  totals->set_waiting_s(plan.waiting_s);
  totals->set_charging_s(plan.charging_s);
  totals->set_total_s(plan.total_s);
  totals->set_length_m(length_m);
  totals->set_energy_kwh(energy_kwh);
  totals->set_arrival_time(plan.arrival_s);
  totals->set_overhead_s(plan.overhead_s);
  totals->set_dwell_s(plan.dwell_s);
  return absl::OkStatus();
}

// The energy model the data set's "meta" section records ("energy model: B(v) = ..."), which
// evr-prepare computed every arc's energy with; the paper's when the data set records none
// (evr-prepare has never used another).
PaperEnergyModel DataSetEnergyModel(const DataSet& dataset) {
  absl::StatusOr<absl::string_view> meta = dataset.GetText("meta");
  if (!meta.ok()) return PaperEnergyModel();
  for (absl::string_view line : absl::StrSplit(*meta, '\n')) {
    if (absl::ConsumePrefix(&line, "energy model: ")) {
      absl::StatusOr<PaperEnergyModel> m = ParsePaperEnergyModel(line);
      if (m.ok()) return *m;
    }
  }
  return PaperEnergyModel();
}

}  // namespace

// The per-thread query objects of one worker.
struct RouterService::Worker {
  Worker(const RoutingData& data, std::shared_ptr<const StationDistances> distances)
      : planner(data, std::move(distances)), router(data) {}
  Planner planner;
  ParetoRouter router;
};

// One call: its interrupt follows the deadline and the client's cancellation. Deletes itself once
// gRPC is done with it (after Finish). The TSan handoff makes visible that OnCancel (on a gRPC
// executor thread) comes after the constructor, an order TSan cannot see inside libgrpc.
class RouterService::Call final : public grpc::ServerUnaryReactor {
 public:
  explicit Call(grpc::CallbackServerContext* ctx)
      : deadline_(ctx->deadline()), interrupt_(SteadyDeadline(ctx->deadline())) {
    TsanHandoffRelease(this);
  }
  void OnCancel() override {
    TsanHandoffAcquire(this);
    interrupt_.Cancel();
  }
  void OnDone() override { delete this; }
  CallInterrupt& interrupt() { return interrupt_; }
  std::chrono::system_clock::time_point deadline() const { return deadline_; }

 private:
  std::chrono::system_clock::time_point deadline_;
  CallInterrupt interrupt_;
};

RouterService::RouterService(const DataSet& dataset, const RoutingData& data, Options options)
    : dataset_(dataset),
      data_(data),
      options_(std::move(options)),
      snapper_(data.network),
      energy_(DataSetEnergyModel(dataset)) {
  const RoadNetworkView& net = data_.network;
  const NetworkFigures figures = ComputeFigures(net);
  info_.set_path(options_.dataset_path);
  info_.set_format_version(dataset_.version());
  info_.set_fingerprint(absl::StrFormat("%016x", dataset_.fingerprint()));
  info_.set_nodes(net.node_count());
  info_.set_arcs(net.arc_count());
  info_.set_stations(net.station_count());
  if (net.node_count() > 0) {
    SetLatLng(figures.min_corner, info_.mutable_bbox_min());
    SetLatLng(figures.max_corner, info_.mutable_bbox_max());
  }
  for (float cap : data_.level_caps) info_.add_speed_level_caps_kmh(static_cast<double>(cap));
  info_.set_has_station_trees(!data_.trees.empty());
  info_.set_has_station_table(data_.table.has_value());
  info_.set_has_station_pairs(data_.pairs.has_value());
  info_.set_station_sets_budget_kwh(Kwh(StationSetsBudget(data_)));
  for (const std::string& name : VehiclePresetNames()) info_.add_vehicle_presets(name);
  info_.set_total_length_km(figures.km_total);
  SetCoefficients(energy_, info_.mutable_energy_model());
  for (uint32_t s = 0; s < net.station_count(); ++s) {
    routerpb::StationInfo* st = station_list_.Add();
    st->set_name(StationName(s));
    SetLatLng(FromFixed(net.station_coord[s]), st->mutable_location());
    st->set_node(net.station_node[s]);
    st->set_charge_points(net.station_points[s]);
    st->set_max_power_kw(static_cast<double>(net.station_max_kw[s]));
    st->set_snap_distance_m(static_cast<double>(net.station_snap_m[s]));
    FillStationPlugs(net, s, st);
  }
  info_.set_has_plugs(net.has_plugs());
  int threads = options_.threads > 0 ? options_.threads : static_cast<int>(std::thread::hardware_concurrency());
  threads = std::max(1, threads);
  distances_ = StationDistances::Build(data_, threads);
  for (int i = 0; i < threads; ++i) workers_.emplace_back([this] { WorkerLoop(); });
}

RouterService::~RouterService() { Shutdown(); }

void RouterService::Shutdown() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (stopping_) return;
    stopping_ = true;
  }
  cv_.notify_all();
  for (std::thread& t : workers_) t.join();
}

bool RouterService::Submit(Job job) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (options_.max_queue > 0 && queue_.size() >= static_cast<size_t>(options_.max_queue)) return false;
    queue_.push_back(std::move(job));
  }
  cv_.notify_one();
  return true;
}

grpc::Status RouterService::Overloaded() {
  rejected_.fetch_add(1, std::memory_order_relaxed);
  return grpc::Status(grpc::StatusCode::RESOURCE_EXHAUSTED,
                      absl::StrCat("the router is overloaded: ", options_.max_queue,
                                   " searches are already waiting for a worker (--max-queue); retry later"));
}

void RouterService::FinishStopped(Call* call, const absl::Status& s) {
  if (s.code() == absl::StatusCode::kDeadlineExceeded || s.code() == absl::StatusCode::kCancelled) {
    interrupted_.fetch_add(1, std::memory_order_relaxed);
  }
  call->Finish(ToGrpc(s));
}

void RouterService::WorkerLoop() {
  Worker worker(data_, distances_);
  while (true) {
    Job job;
    {
      std::unique_lock<std::mutex> lock(mu_);
      cv_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
      if (queue_.empty()) return;  // stopping, and everything queued is done
      job = std::move(queue_.front());
      queue_.pop_front();
    }
    job(worker);
  }
}

grpc::ServerUnaryReactor* RouterService::GetDatasetInfo(grpc::CallbackServerContext* ctx,
                                                        const routerpb::GetDatasetInfoRequest* req,
                                                        routerpb::DatasetInfo* resp) {
  grpc::ServerUnaryReactor* reactor = ctx->DefaultReactor();
  *resp = info_;
  if (req->include_stations()) *resp->mutable_station_list() = station_list_;
  reactor->Finish(grpc::Status::OK);
  return reactor;
}

namespace {

// What answered a Pareto query, for SearchStats.search.
const char* SearchName(const RoutingData& data, const ParetoRouter& router, bool precomputed, double epsilon) {
  if (precomputed) return data.pairs.has_value() ? "station_pairs" : "station_trees";
  return epsilon == 0 && router.UsesBoaStar() ? "boa_star" : "pareto_ch";
}

}  // namespace

grpc::ServerUnaryReactor* RouterService::ComputeParetoRoutes(grpc::CallbackServerContext* ctx,
                                                             const routerpb::ComputeParetoRoutesRequest* req,
                                                             routerpb::ComputeParetoRoutesResponse* resp) {
  Call* call = new Call(ctx);
  const auto fail = [call](const absl::Status& s) {
    call->Finish(ToGrpc(s));
    return call;
  };
  absl::StatusOr<SnapBound> snap_m = SnapLimit(req->max_snap_distance_m(), call->interrupt());
  if (!snap_m.ok()) return fail(snap_m.status());
  absl::StatusOr<Resolved> from = Resolve(data_.network, snapper_, req->origin(), *snap_m, "origin");
  if (!from.ok()) return fail(from.status());
  absl::StatusOr<Resolved> to = Resolve(data_.network, snapper_, req->destination(), *snap_m, "destination");
  if (!to.ok()) return fail(to.status());
  uint64_t budget_mwh = kInfDistance;
  if (req->has_energy_budget_kwh()) {
    const double b = req->energy_budget_kwh();
    if (!(b >= 0) || !std::isfinite(b)) {
      return fail(absl::InvalidArgumentError(absl::StrCat("energy_budget_kwh must be >= 0 and finite, got ", b)));
    }
    budget_mwh = static_cast<uint64_t>(std::min(b * 1e6, 1e15));
  }
  const double epsilon = req->epsilon();
  if (!(epsilon >= 0) || !std::isfinite(epsilon)) {
    return fail(absl::InvalidArgumentError(absl::StrCat("epsilon must be >= 0 and finite, got ", epsilon)));
  }
  const routerpb::GeometryOptions& geometry = req->geometry();
  const bool costs_only = req->costs_only();
  if (costs_only && (geometry.polyline() || geometry.geojson() || geometry.nodes())) {
    return fail(absl::InvalidArgumentError("costs_only leaves paths out: it cannot be asked with geometry"));
  }
  // Station -> station within the precomputed budget is looked up, not searched.
  const uint64_t precomputed_mwh = StationSetsBudget(data_);
  const bool precomputed = from->station.has_value() && to->station.has_value() && epsilon == 0 &&
                           precomputed_mwh > 0 && budget_mwh <= precomputed_mwh;
  FillSnapped(*from, resp->mutable_origin());
  FillSnapped(*to, resp->mutable_destination());
  const bool queued = Submit([this, call, resp, from = *from, to = *to, budget_mwh, epsilon, geometry, costs_only,
                              precomputed](Worker& w) {
    CallInterrupt& interrupt = call->interrupt();
    if (absl::Status s = interrupt.Check(); !s.ok()) {
      interrupted_.fetch_add(1, std::memory_order_relaxed);
      call->Finish(ToGrpc(s));
      return;
    }
    const auto start = std::chrono::steady_clock::now();
    w.router.set_interrupt(&interrupt);
    const bool with_paths = !costs_only;
    std::vector<ParetoRoute> routes = precomputed
                                          ? w.router.StationRoutes(*from.station, *to.station, with_paths, budget_mwh)
                                          : w.router.Routes(from.node, to.node, budget_mwh, epsilon, with_paths);
    const absl::Status stopped = w.router.interrupted();
    w.router.set_interrupt(nullptr);
    if (!stopped.ok()) {
      interrupted_.fetch_add(1, std::memory_order_relaxed);
      call->Finish(ToGrpc(stopped));
      return;
    }
    for (const ParetoRoute& r : routes) {
      if (absl::Status s =
              FillRoute(data_, from.node, r.cost, r.level, r.steps, geometry, costs_only, resp->add_routes());
          !s.ok()) {
        call->Finish(ToGrpc(s));
        return;
      }
    }
    routerpb::SearchStats* stats = resp->mutable_stats();
    stats->set_search_ms(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
    stats->set_pareto_queries(1);
    stats->set_search(SearchName(data_, w.router, precomputed, epsilon));
    call->Finish(grpc::Status::OK);
  });
  if (!queued) call->Finish(Overloaded());
  return call;
}

// Whether a request may name `address`: only the server's --csdb and its --csdb-allow list, so
// that a client cannot make the router dial anything else (and learn from the errors what lies
// behind it). One message for every refused address: the answer must not tell them apart.
absl::Status RouterService::CheckCsdbAddress(const std::string& address) const {
  if (address == options_.csdb_address) return absl::OkStatus();
  for (const std::string& allowed : options_.csdb_allow) {
    if (address == allowed) return absl::OkStatus();
  }
  return absl::PermissionDeniedError(
      "csdb.address is not a CSDB this router may ask: leave it empty for the server's --csdb, or name one of its "
      "--csdb-allow addresses");
}

// The CSDB a plan asks for its waits: none (`stub` left empty) unless csdb.enabled; with it, the
// request's address (which must be allowed) or the server's default, and the oracle's options.
// `fallback_now`: waits are wanted but there is no CSDB to ask, and the request allows zero waits
// instead.
absl::Status RouterService::ChooseCsdb(const routerpb::CsdbOptions& csdb,
                                       std::chrono::system_clock::time_point call_deadline,
                                       std::shared_ptr<csdb::v1::Csdb::Stub>* stub, CsdbOracle::Options* oracle_options,
                                       bool* fallback_now) {
  if (!csdb.enabled()) return absl::OkStatus();
  if (!csdb.address().empty()) {
    if (absl::Status s = CheckCsdbAddress(csdb.address()); !s.ok()) return s;
  }
  const std::string& address = csdb.address().empty() ? options_.csdb_address : csdb.address();
  if (csdb.has_now()) {
    if (absl::Status s = CheckEpoch(csdb.now(), "csdb.now"); !s.ok()) return s;
    oracle_options->now = csdb.now();
  }
  if (absl::Status s = CheckLength(csdb.scenario(), "csdb.scenario", kMaxResourceNameBytes); !s.ok()) return s;
  if (address.empty()) {
    if (!csdb.fallback_to_zero_waits()) {
      return absl::InvalidArgumentError(
          "csdb.enabled needs csdb.address: this router-server was started without --csdb");
    }
    *fallback_now = true;
  } else {
    *stub = csdb_.Get(address);
  }
  oracle_options->scenario = csdb.scenario();
  if (!oracle_options->scenario.empty() && !absl::StartsWith(oracle_options->scenario, "scenarios/")) {
    oracle_options->scenario = absl::StrCat("scenarios/", oracle_options->scenario);
  }
  oracle_options->use_statistics = csdb.use_statistics();
  oracle_options->deadline = std::min(call_deadline, std::chrono::system_clock::now() + kMaxCsdbBudget);
  return absl::OkStatus();
}

grpc::ServerUnaryReactor* RouterService::PlanChargingRoute(grpc::CallbackServerContext* ctx,
                                                           const routerpb::PlanChargingRouteRequest* req,
                                                           routerpb::PlanChargingRouteResponse* resp) {
  Call* call = new Call(ctx);
  const auto fail = [call](const absl::Status& s) {
    call->Finish(ToGrpc(s));
    return call;
  };
  const RoadNetworkView& net = data_.network;
  absl::StatusOr<SnapBound> snap_m = SnapLimit(req->max_snap_distance_m(), call->interrupt());
  if (!snap_m.ok()) return fail(snap_m.status());
  absl::StatusOr<Resolved> from = Resolve(net, snapper_, req->origin(), *snap_m, "origin");
  if (!from.ok()) return fail(from.status());
  absl::StatusOr<Resolved> to = Resolve(net, snapper_, req->destination(), *snap_m, "destination");
  if (!to.ok()) return fail(to.status());
  absl::StatusOr<PlanRequest> plan_req = ToPlanRequest(*req, net, energy_, *from, *to);
  if (!plan_req.ok()) return fail(plan_req.status());
  absl::StatusOr<std::optional<DepartureWindow>> window = ToDepartureWindow(*req, plan_req->departure_s);
  if (!window.ok()) return fail(window.status());
  if (absl::Status s = ResolveVias(net, snapper_, *req, *snap_m, &*plan_req, resp); !s.ok()) return fail(s);
  std::shared_ptr<csdb::v1::Csdb::Stub> stub;
  CsdbOracle::Options oracle_options;
  bool fallback_now = false;
  if (absl::Status s = ChooseCsdb(req->csdb(), call->deadline(), &stub, &oracle_options, &fallback_now); !s.ok()) {
    return fail(s);
  }
  oracle_options.connectors = plan_req->vehicle.connectors;  // waits over the points this car can use
  FillSnapped(*from, resp->mutable_origin());
  FillSnapped(*to, resp->mutable_destination());
  resp->set_strategy(StrategyName(plan_req->strategy));
  resp->set_waits_fallback(fallback_now);
  const bool queued =
      Submit([this, call, req, resp, plan_req = *std::move(plan_req), window = *window, stub = std::move(stub),
              oracle_options, fallback = req->csdb().fallback_to_zero_waits()](Worker& w) mutable {
        RunPlan(w, call, *req, plan_req, window, stub.get(), oracle_options, fallback, resp);
      });
  if (!queued) call->Finish(Overloaded());
  return call;
}

// On a worker: the plan (again on zero waits if the CSDB failed and the request allows that),
// then the answer.
void RouterService::RunPlan(Worker& w, Call* call, const routerpb::PlanChargingRouteRequest& req, PlanRequest& plan_req,
                            const std::optional<DepartureWindow>& window, csdb::v1::Csdb::Stub* stub,
                            const CsdbOracle::Options& oracle_options, bool fallback,
                            routerpb::PlanChargingRouteResponse* resp) {
  CallInterrupt& interrupt = call->interrupt();
  const auto stop = [&](const absl::Status& s) { FinishStopped(call, s); };
  if (absl::Status s = interrupt.Check(); !s.ok()) return stop(s);
  const auto start = std::chrono::steady_clock::now();
  plan_req.interrupt = &interrupt;
  std::optional<CsdbOracle> oracle;
  if (stub != nullptr) {
    oracle.emplace(stub, oracle_options);
    if (!fallback) interrupt.set_oracle(&*oracle);
  }
  const ZeroOracle zero;
  std::optional<DepartureChoice> choice;  // with a departure window
  absl::StatusOr<Plan> plan =
      PlanDepartures(w.planner, plan_req, oracle ? static_cast<const WaitingOracle&>(*oracle) : zero, window, &choice);
  interrupt.set_oracle(nullptr);
  if (absl::Status s = interrupt.CheckCall(); !s.ok()) return stop(s);
  if (oracle && !oracle->failed().ok()) {
    if (!fallback) return stop(oracle->failed());
    // Waits asked before the failure may be real and later ones zero: plan again on zeros
    // alone so that the answer is one consistent zero-wait plan.
    resp->set_waits_fallback(true);
    plan = PlanDepartures(w.planner, plan_req, zero, window, &choice);
  }
  if (!plan.ok()) return stop(plan.status());
  if (plan->status == PlanStatus::kUnreachable) {
    return stop(absl::FailedPreconditionError(absl::StrCat("unreachable: ", plan->reason)));
  }
  if (absl::Status s = FillPlan(data_, *plan, plan_req.vehicle, req.geometry(), resp); !s.ok()) return stop(s);
  for (const Plan& alternative : plan->alternatives) {
    if (absl::Status s = FillPlan(data_, alternative, plan_req.vehicle, req.geometry(), resp->add_alternatives());
        !s.ok()) {
      return stop(s);
    }
  }
  if (choice) {
    FillDepartureChoice(*choice, window->minimize, resp->mutable_departure());
    if (choice->earliest_plan.status == PlanStatus::kOk) {
      if (absl::Status s = FillPlan(data_, choice->earliest_plan, plan_req.vehicle, req.geometry(),
                                    resp->mutable_departure()->mutable_earliest());
          !s.ok()) {
        return stop(s);
      }
    }
  }
  FillStats(plan->stats, std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count(),
            oracle ? oracle->calls() : 0, resp->mutable_stats());
  call->Finish(grpc::Status::OK);
}

grpc::ServerUnaryReactor* RouterService::ComputeReachableRange(grpc::CallbackServerContext* ctx,
                                                               const routerpb::ComputeReachableRangeRequest* req,
                                                               routerpb::ComputeReachableRangeResponse* resp) {
  Call* call = new Call(ctx);
  const auto fail = [call](const absl::Status& s) {
    call->Finish(ToGrpc(s));
    return call;
  };
  absl::StatusOr<SnapBound> snap_m = SnapLimit(req->max_snap_distance_m(), call->interrupt());
  if (!snap_m.ok()) return fail(snap_m.status());
  absl::StatusOr<Resolved> from = Resolve(data_.network, snapper_, req->origin(), *snap_m, "origin");
  if (!from.ok()) return fail(from.status());
  if (absl::Status s = CheckRangeRequest(*req); !s.ok()) return fail(s);
  absl::StatusOr<Vehicle> car = ToVehicle(req->vehicle(), energy_);
  if (!car.ok()) return fail(car.status());
  PlanRequest filtered;  // only for its station flags
  if (absl::Status s = ApplyStationFilter(req->station_filter(), data_.network, &filtered); !s.ok()) return fail(s);
  RangeRequest range{from->node, *std::move(car), req->max_charging_stops(), std::move(filtered.station_excluded)};
  FillSnapped(*from, resp->mutable_origin());
  const bool queued = Submit([this, call, req, resp, range = std::move(range)](Worker&) mutable {
    CallInterrupt& interrupt = call->interrupt();
    range.interrupt = &interrupt;
    const auto start = std::chrono::steady_clock::now();
    const absl::Status queued_too_long = interrupt.Check();
    absl::StatusOr<RangeResult> result = queued_too_long.ok()
                                             ? ::evr::ComputeReachableRange(data_.network, data_.level_caps, range)
                                             : absl::StatusOr<RangeResult>(queued_too_long);
    if (!result.ok()) return FinishStopped(call, result.status());
    FillRangeResponse(data_.network, *result, range.origin, *req, resp);
    resp->mutable_stats()->set_search_ms(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
    call->Finish(grpc::Status::OK);
  });
  if (!queued) call->Finish(Overloaded());
  return call;
}

}  // namespace evr::server
