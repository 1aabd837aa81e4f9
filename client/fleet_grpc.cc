#include "client/fleet_grpc.h"

#include <chrono>
#include <cmath>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/strip.h"

namespace evr::fleet {

namespace routerpb = ::evr::router::v1;
namespace csdbpb = ::evr::csdb::v1;

namespace {

absl::Status ToAbsl(const grpc::Status& s) {
  if (s.ok()) return absl::OkStatus();
  return absl::Status(static_cast<absl::StatusCode>(s.error_code()), s.error_message());
}

template <typename Fn>
grpc::Status Timed(LatencyRecorder* latency, const char* method, Fn&& fn) {
  const auto start = std::chrono::steady_clock::now();
  grpc::Status s = fn();
  latency->Record(method, std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count(),
                  s.ok());
  return s;
}

std::chrono::system_clock::time_point Deadline(double seconds) {
  return std::chrono::system_clock::now() + std::chrono::milliseconds(static_cast<int64_t>(seconds * 1000));
}

std::string StationName(uint32_t id) { return absl::StrCat("stations/", id); }

absl::StatusOr<uint32_t> ParseStation(const std::string& name) {
  absl::string_view rest = name;
  uint32_t id = 0;
  if (!absl::ConsumePrefix(&rest, "stations/") || !absl::SimpleAtoi(rest, &id)) {
    return absl::InternalError(absl::StrCat("bad station name '", name, "'"));
  }
  return id;
}

routerpb::Strategy ToStrategy(const std::string& name) {
  if (name == "min-charge") return routerpb::STRATEGY_MIN_CHARGE;
  if (name == "charge-80") return routerpb::STRATEGY_CHARGE_80;
  if (name == "full-charge") return routerpb::STRATEGY_FULL_CHARGE;
  if (name == "fastest") return routerpb::STRATEGY_FASTEST;
  if (name == "economic") return routerpb::STRATEGY_ECONOMIC;
  return routerpb::STRATEGY_ADAPTIVE;
}

}  // namespace

std::shared_ptr<grpc::Channel> MakeChannel(const std::string& address) {
  grpc::ChannelArguments args;
  args.SetMaxReceiveMessageSize(-1);
  args.SetMaxSendMessageSize(-1);
  return grpc::CreateCustomChannel(address, grpc::InsecureChannelCredentials(), args);
}

// --- Router ---------------------------------------------------------------------------------------

GrpcRouter::GrpcRouter(std::shared_ptr<grpc::Channel> channel, LatencyRecorder* latency, double deadline_s)
    : stub_(routerpb::Router::NewStub(std::move(channel))), latency_(latency), deadline_s_(deadline_s) {}

absl::StatusOr<TripPlan> GrpcRouter::Plan(const PlanQuery& q) {
  routerpb::PlanChargingRouteRequest req;
  if (q.origin.at_station) {
    req.mutable_origin()->set_station(StationName(q.origin.id));
  } else {
    req.mutable_origin()->set_node(q.origin.id);
  }
  req.mutable_destination()->set_node(q.destination);
  req.set_departure_time(q.departure_time);
  req.mutable_vehicle()->set_battery_kwh(q.battery_kwh);
  req.mutable_vehicle()->set_initial_soc(q.initial_soc);
  // router.proto's Connector v is bit v - 1 of the mask.
  for (int bit = 0; bit < 8; ++bit) {
    if ((q.connectors >> bit) & 1) req.mutable_vehicle()->add_connectors(static_cast<routerpb::Connector>(bit + 1));
  }
  req.set_strategy(ToStrategy(q.strategy));
  if (q.use_csdb) {
    routerpb::CsdbOptions* c = req.mutable_csdb();
    c->set_enabled(true);
    c->set_scenario(q.scenario);
    c->set_use_statistics(q.use_statistics);
    c->set_now(q.now);
  }
  req.mutable_geometry()->set_nodes(q.want_nodes);
  routerpb::PlanChargingRouteResponse resp;
  grpc::ClientContext ctx;
  ctx.set_deadline(Deadline(deadline_s_));
  const auto start = std::chrono::steady_clock::now();
  const grpc::Status s = stub_->PlanChargingRoute(&ctx, req, &resp);
  // FAILED_PRECONDITION (unreachable) is an answer, not an error of the call.
  latency_->Record("router.PlanChargingRoute",
                   std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count(),
                   s.ok() || s.error_code() == grpc::StatusCode::FAILED_PRECONDITION);
  if (!s.ok()) return ToAbsl(s);
  TripPlan plan;
  for (const routerpb::Leg& in : resp.legs()) {
    LegPlan& l = plan.legs.emplace_back();
    l.departure_time = in.departure_time();
    l.arrival_time = in.arrival_time();
    l.duration_s = in.route().duration_s();
    l.energy_kwh = in.route().energy_kwh();
    l.length_m = in.route().length_m();
    l.soc_start = in.soc_start();
    l.soc_end = in.soc_end();
    l.nodes.assign(in.route().nodes().begin(), in.route().nodes().end());
    l.node_time_s.assign(in.route().node_time_s().begin(), in.route().node_time_s().end());
    l.node_energy_kwh.assign(in.route().node_energy_kwh().begin(), in.route().node_energy_kwh().end());
  }
  for (const routerpb::Stop& in : resp.stops()) {
    absl::StatusOr<uint32_t> id = ParseStation(in.station());
    if (!id.ok()) return id.status();
    StopPlan& st = plan.stops.emplace_back();
    st.station = *id;
    st.arrival_time = in.arrival_time();
    st.expected_wait_s = in.expected_wait_s();
    st.soc_in = in.soc_in();
    st.soc_out = in.soc_out();
    st.charge_s = in.charge_s();
    st.departure_time = in.departure_time();
  }
  plan.arrival_time = resp.totals().arrival_time();
  return plan;
}

absl::StatusOr<std::vector<RouteSummary>> GrpcRouter::Pareto(uint32_t from_node, uint32_t to_node) {
  routerpb::ComputeParetoRoutesRequest req;
  req.mutable_origin()->set_node(from_node);
  req.mutable_destination()->set_node(to_node);
  routerpb::ComputeParetoRoutesResponse resp;
  grpc::ClientContext ctx;
  ctx.set_deadline(Deadline(deadline_s_));
  const grpc::Status s =
      Timed(latency_, "router.ComputeParetoRoutes", [&] { return stub_->ComputeParetoRoutes(&ctx, req, &resp); });
  if (!s.ok()) return ToAbsl(s);
  std::vector<RouteSummary> out;
  for (const routerpb::Route& r : resp.routes()) out.push_back({r.length_m(), r.duration_s(), r.energy_kwh()});
  return out;
}

absl::StatusOr<DatasetSummary> GrpcRouter::Info() {
  routerpb::GetDatasetInfoRequest req;
  req.set_include_stations(true);
  routerpb::DatasetInfo resp;
  grpc::ClientContext ctx;
  ctx.set_deadline(Deadline(10));
  ctx.set_wait_for_ready(true);  // the server may still be starting
  const grpc::Status s =
      Timed(latency_, "router.GetDatasetInfo", [&] { return stub_->GetDatasetInfo(&ctx, req, &resp); });
  if (!s.ok()) return ToAbsl(s);
  DatasetSummary out;
  out.path = resp.path();
  out.nodes = resp.nodes();
  for (const routerpb::StationInfo& st : resp.station_list()) {
    absl::StatusOr<uint32_t> id = ParseStation(st.name());
    if (!id.ok()) return id.status();
    if (*id >= out.stations.size()) out.stations.resize(*id + 1);
    out.stations[*id] = {st.node(), st.charge_points(), st.max_power_kw()};
    // The points by kind, when any kind is known (otherwise every point takes every car, as before).
    std::vector<Connectors> points;
    bool known = false;
    for (const routerpb::ChargePointGroup& g : st.plugs()) {
      Connectors mask = 0;
      for (int c : g.connectors()) {
        if (c >= 1 && c <= 8) mask = static_cast<Connectors>(mask | (1u << (c - 1)));
      }
      known = known || mask != 0;
      points.insert(points.end(), g.points(), mask);
    }
    if (known && points.size() == st.charge_points()) out.stations[*id].point_connectors = std::move(points);
  }
  if (out.stations.size() != resp.stations()) {
    return absl::InternalError(
        absl::StrCat("GetDatasetInfo listed ", out.stations.size(), " of ", resp.stations(), " stations"));
  }
  return out;
}

// --- CSDB -----------------------------------------------------------------------------------------

// One Watch stream, read by the callback API; OnDone ends it (cancelled by Unwatch or by the server).
class GrpcCsdb::WatchStream final : public grpc::ClientReadReactor<csdbpb::WaitChange> {
 public:
  WatchStream(GrpcCsdb* owner, csdbpb::WatchRequest request, WatchSink sink)
      : owner_(owner), request_(std::move(request)), sink_(std::move(sink)) {}

  void Start(csdbpb::Csdb::Stub* stub) {
    // A CSDB may protect per-vehicle reads with its token (csdb-server --protect-vehicle-reads).
    if (!owner_->token_.empty()) ctx_.AddMetadata("authorization", "Bearer " + owner_->token_);
    stub->async()->Watch(&ctx_, &request_, this);
    StartRead(&message_);
    StartCall();
  }

  void OnReadDone(bool ok) override {
    if (!ok) return;  // OnDone follows
    WaitEvent e;
    e.trip = message_.trip();
    e.index = message_.index();
    if (absl::StatusOr<uint32_t> s = ParseStation(message_.station()); s.ok()) e.station = *s;
    e.arrival_time = message_.arrival_time();
    e.has_previous = message_.has_previous_wait();
    e.previous_wait = message_.previous_wait();
    e.wait = message_.estimate().wait();
    sink_(e);
    {
      std::lock_guard<std::mutex> lock(mu_);
      ++messages_;
    }
    cv_.notify_all();
    owner_->Received();
    StartRead(&message_);
  }

  void OnDone(const grpc::Status& s) override {
    std::lock_guard<std::mutex> lock(mu_);
    done_ = true;
    status_ = s;
    cv_.notify_all();
  }

  // Until the first message (the server has registered the watch) or the end; false on timeout.
  bool WaitFirst(std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lock(mu_);
    return cv_.wait_for(lock, timeout, [this] { return messages_ > 0 || done_; });
  }
  bool done() {
    std::lock_guard<std::mutex> lock(mu_);
    return done_;
  }
  grpc::Status status() {
    std::lock_guard<std::mutex> lock(mu_);
    return status_;
  }
  void Stop() {
    ctx_.TryCancel();
    std::unique_lock<std::mutex> lock(mu_);
    cv_.wait(lock, [this] { return done_; });
  }

 private:
  GrpcCsdb* owner_;
  grpc::ClientContext ctx_;
  csdbpb::WatchRequest request_;
  csdbpb::WaitChange message_;
  WatchSink sink_;
  std::mutex mu_;
  std::condition_variable cv_;
  uint64_t messages_ = 0;
  bool done_ = false;
  grpc::Status status_;
};

GrpcCsdb::GrpcCsdb(std::shared_ptr<grpc::Channel> channel, LatencyRecorder* latency, std::string token,
                   double settle_quiet_ms)
    : stub_(csdbpb::Csdb::NewStub(std::move(channel))),
      latency_(latency),
      token_(std::move(token)),
      settle_quiet_ms_(settle_quiet_ms) {}

GrpcCsdb::~GrpcCsdb() {
  std::map<uint64_t, std::unique_ptr<WatchStream>> streams;
  {
    std::lock_guard<std::mutex> lock(mu_);
    streams.swap(streams_);
  }
  for (auto& [id, s] : streams) s->Stop();
}

std::unique_ptr<grpc::ClientContext> GrpcCsdb::Context(bool write, double deadline_s) const {
  auto ctx = std::make_unique<grpc::ClientContext>();
  ctx->set_deadline(Deadline(deadline_s));
  if (write && !token_.empty()) ctx->AddMetadata("authorization", "Bearer " + token_);
  return ctx;
}

void GrpcCsdb::Received() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    ++received_;
  }
  cv_.notify_all();
}

absl::Status GrpcCsdb::PrepareScenario(const std::string& scenario, double now) {
  csdbpb::CreateScenarioRequest create;
  create.set_scenario_id(scenario);
  csdbpb::Scenario created;
  auto ctx = Context(true);
  ctx->set_wait_for_ready(true);  // the server may still be starting
  const auto start = std::chrono::steady_clock::now();
  grpc::Status s = stub_->CreateScenario(ctx.get(), create, &created);
  // ALREADY_EXISTS is the expected answer for a scenario used before: not an error.
  latency_->Record("csdb.CreateScenario",
                   std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count(),
                   s.ok() || s.error_code() == grpc::StatusCode::ALREADY_EXISTS);
  if (s.error_code() == grpc::StatusCode::ALREADY_EXISTS) {
    csdbpb::ResetScenarioRequest reset;
    reset.set_name("scenarios/" + scenario);
    csdbpb::Scenario out;
    auto rctx = Context(true);
    s = Timed(latency_, "csdb.ResetScenario", [&] { return stub_->ResetScenario(rctx.get(), reset, &out); });
  }
  (void)now;
  return ToAbsl(s);
}

absl::Status GrpcCsdb::Announce(const std::string& scenario, const std::string& vehicle, const std::string& trip,
                                const std::vector<AnnouncedStop>& stops, Connectors connectors, double now) {
  csdbpb::AnnounceStopsRequest req;
  req.set_connectors(connectors);
  req.set_scenario("scenarios/" + scenario);
  req.set_vehicle(vehicle);
  req.set_trip(trip);
  req.set_replace_trip(true);
  req.set_now(now);
  for (const AnnouncedStop& s : stops) {
    csdbpb::PlannedStop* p = req.add_stops();
    p->set_index(s.index);
    p->set_station(StationName(s.station));
    p->set_arrival_time(s.arrival_time);
    p->set_charging_duration(s.charging_s);
  }
  csdbpb::AnnounceStopsResponse resp;
  auto ctx = Context(true);
  return ToAbsl(Timed(latency_, "csdb.AnnounceStops", [&] { return stub_->AnnounceStops(ctx.get(), req, &resp); }));
}

absl::Status GrpcCsdb::Cancel(const std::string& scenario, const std::string& vehicle, const std::string& trip,
                              double now) {
  csdbpb::CancelStopsRequest req;
  req.set_scenario("scenarios/" + scenario);
  req.set_vehicle(vehicle);
  req.set_trip(trip);
  req.set_now(now);
  csdbpb::CancelStopsResponse resp;
  auto ctx = Context(true);
  return ToAbsl(Timed(latency_, "csdb.CancelStops", [&] { return stub_->CancelStops(ctx.get(), req, &resp); }));
}

absl::Status GrpcCsdb::Report(const std::string& scenario, uint32_t station, const std::vector<PointStatus>& points,
                              double now) {
  csdbpb::ReportStatusRequest req;
  req.set_scenario("scenarios/" + scenario);
  req.set_station(StationName(station));
  req.set_now(now);
  for (const PointStatus& p : points) {
    csdbpb::ChargePointStatus* c = req.add_charge_points();
    c->set_charge_point(p.point);
    c->set_status(p.charging ? "CHARGING" : "AVAILABLE");
    if (p.charging) c->set_expected_end_time(p.expected_end);
  }
  csdbpb::ReportStatusResponse resp;
  auto ctx = Context(true);
  return ToAbsl(Timed(latency_, "csdb.ReportStatus", [&] { return stub_->ReportStatus(ctx.get(), req, &resp); }));
}

absl::StatusOr<std::vector<double>> GrpcCsdb::EstimateWaits(const std::string& scenario,
                                                            const std::vector<WaitQuery>& queries, bool use_statistics,
                                                            double now) {
  csdbpb::EstimateWaitsRequest req;
  req.set_scenario("scenarios/" + scenario);
  req.set_use_statistics(use_statistics);
  req.set_now(now);
  for (const WaitQuery& q : queries) {
    csdbpb::WaitQuery* w = req.add_queries();
    w->set_station(StationName(q.station));
    w->set_arrival_time(q.arrival_time);
  }
  csdbpb::EstimateWaitsResponse resp;
  auto ctx = Context(false);
  const grpc::Status s =
      Timed(latency_, "csdb.EstimateWaits", [&] { return stub_->EstimateWaits(ctx.get(), req, &resp); });
  if (!s.ok()) return ToAbsl(s);
  std::vector<double> out;
  for (const csdbpb::WaitEstimate& e : resp.estimates()) out.push_back(e.wait());
  return out;
}

absl::StatusOr<uint64_t> GrpcCsdb::Watch(const std::string& scenario, const std::string& vehicle, double threshold_s,
                                         bool use_statistics, double now, int expected_initial, WatchSink sink) {
  csdbpb::WatchRequest req;
  req.set_scenario("scenarios/" + scenario);
  req.set_vehicle(vehicle);
  req.set_threshold(threshold_s);
  req.set_use_statistics(use_statistics);
  req.set_now(now);
  auto stream = std::make_unique<WatchStream>(this, std::move(req), std::move(sink));
  const auto start = std::chrono::steady_clock::now();
  stream->Start(stub_.get());
  // The first report of the vehicle's stops tells that the server has registered the watch.
  const bool registered = expected_initial <= 0 || stream->WaitFirst(std::chrono::seconds(10));
  const bool failed = stream->done();
  latency_->Record("csdb.Watch(open)",
                   std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count(),
                   registered && !failed);
  if (failed) {
    absl::Status s = ToAbsl(stream->status());
    stream->Stop();
    return s.ok() ? absl::UnavailableError("watch stream ended at once") : s;
  }
  if (!registered) {
    stream->Stop();
    return absl::DeadlineExceededError("watch stream sent no first report within 10 s");
  }
  std::lock_guard<std::mutex> lock(mu_);
  const uint64_t id = next_handle_++;
  streams_.emplace(id, std::move(stream));
  return id;
}

void GrpcCsdb::Unwatch(uint64_t handle) {
  std::unique_ptr<WatchStream> stream;
  {
    std::lock_guard<std::mutex> lock(mu_);
    auto it = streams_.find(handle);
    if (it == streams_.end()) return;
    stream = std::move(it->second);
    streams_.erase(it);
  }
  stream->Stop();
}

// The server queues a change before it acknowledges the write that caused it, but the message may
// still be on its way: wait until no message has arrived for settle_quiet_ms (at most 1 s).
void GrpcCsdb::Settle() {
  const auto quiet = std::chrono::microseconds(static_cast<int64_t>(settle_quiet_ms_ * 1000));
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(1);
  std::unique_lock<std::mutex> lock(mu_);
  for (;;) {
    const uint64_t seen = received_;
    const bool changed = cv_.wait_for(lock, quiet, [&] { return received_ != seen; });
    if (!changed || std::chrono::steady_clock::now() > give_up) return;
  }
}

absl::Status GrpcCsdb::ImportStatistics(const std::string& scenario, const std::string& csv, double now) {
  csdbpb::ImportStatisticsRequest req;
  req.set_scenario("scenarios/" + scenario);
  req.set_csv(csv);
  req.set_now(now);
  csdbpb::ImportStatisticsResponse resp;
  auto ctx = Context(true, 120);
  return ToAbsl(
      Timed(latency_, "csdb.ImportStatistics", [&] { return stub_->ImportStatistics(ctx.get(), req, &resp); }));
}

absl::StatusOr<std::string> GrpcCsdb::ExportStatistics(const std::string& scenario) {
  csdbpb::ExportStatisticsRequest req;
  req.set_scenario("scenarios/" + scenario);
  csdbpb::ExportStatisticsResponse resp;
  auto ctx = Context(false, 120);
  const grpc::Status s =
      Timed(latency_, "csdb.ExportStatistics", [&] { return stub_->ExportStatistics(ctx.get(), req, &resp); });
  if (!s.ok()) return ToAbsl(s);
  return resp.csv();
}

}  // namespace evr::fleet
