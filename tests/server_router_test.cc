// The router server end to end on loopback: a real RouterServer (in process, port 0) over data
// sets prepared from EVR_DATA_DIR by evr-prepare, and a real CsdbServer for waits. Answers are
// compared with the core called directly; every error status, health, reflection, deadlines,
// cancellation, CSDB waits and outages, and concurrent clients are covered.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <random>
#include <thread>

#include <catch2/catch.hpp>
#include <google/protobuf/unknown_field_set.h>
#include <grpcpp/generic/generic_stub.h>
#include <grpcpp/grpcpp.h>

#include "absl/strings/str_cat.h"
#include "csdb/database.h"
#include "proto/csdb.grpc.pb.h"
#include "proto/router.grpc.pb.h"
#include "router/export/route_geometry.h"
#include "router/planner/planner.h"
#include "router/planner/station_distances.h"
#include "server/csdb_oracle.h"
#include "server/csdb_server.h"
#include "server/csdb_stations.h"
#include "server/router_server.h"
#include "tests/csdb_server_fixture.h"
#include "tests/grpc_raw_calls.h"
#include "tests/router_server_fixture.h"
#include "tests/test_data.h"

namespace evr::server {
namespace {

namespace pb = ::evr::router::v1;
namespace cpb = ::evr::csdb::v1;

constexpr double kDepart = 1'700'000'000;  // a fixed clock: plans and CSDB answers repeat
constexpr LatLon kHamburg{53.55, 9.99}, kMunich{48.14, 11.58}, kFrankfurt{50.11, 8.68};

using testing::DeadlineContext;
using Router = testing::InProcessRouter;

// The shared in-process CSDB, plus a stub with gRPC's default message limit.
struct Csdb : testing::InProcessCsdb {
  explicit Csdb(const std::string& dataset) : InProcessCsdb(dataset) {
    small_stub = cpb::Csdb::NewStub(grpc::CreateChannel(address, grpc::InsecureChannelCredentials()));
  }
  std::unique_ptr<cpb::Csdb::Stub> small_stub;  // gRPC's default message limit
};

// A CSDB from before EstimateWaitProfiles: only EstimateWaits (forwarded to a real one); every
// other method is UNIMPLEMENTED.
class OldCsdb final : public cpb::Csdb::Service {
 public:
  explicit OldCsdb(cpb::Csdb::Stub* real) : real_(real) {
    grpc::ServerBuilder builder;
    builder.AddListeningPort("127.0.0.1:0", grpc::InsecureServerCredentials(), &port_);
    builder.RegisterService(this);
    server_ = builder.BuildAndStart();
    REQUIRE(server_ != nullptr);
    stub_ = cpb::Csdb::NewStub(
        grpc::CreateChannel("127.0.0.1:" + std::to_string(port_), grpc::InsecureChannelCredentials()));
  }
  ~OldCsdb() override { server_->Shutdown(); }
  grpc::Status EstimateWaits(grpc::ServerContext*, const cpb::EstimateWaitsRequest* req,
                             cpb::EstimateWaitsResponse* resp) override {
    grpc::ClientContext ctx;
    return real_->EstimateWaits(&ctx, *req, resp);
  }
  cpb::Csdb::Stub* stub() { return stub_.get(); }
  std::string address() const { return "127.0.0.1:" + std::to_string(port_); }

 private:
  cpb::Csdb::Stub* real_;
  int port_ = 0;
  std::unique_ptr<grpc::Server> server_;
  std::unique_ptr<cpb::Csdb::Stub> stub_;
};

// Forwards to another oracle with a batch size of its own.
class BatchedAs final : public WaitingOracle {
 public:
  BatchedAs(const WaitingOracle& oracle, size_t batch) : oracle_(oracle), batch_(batch) {}
  void ExpectedWait(std::span<const WaitQuery> q, std::span<double> w) const override { oracle_.ExpectedWait(q, w); }
  size_t PreferredBatch() const override { return batch_; }

 private:
  const WaitingOracle& oracle_;
  size_t batch_;
};

void SetPoint(LatLon p, pb::Waypoint* w) {
  w->mutable_location()->set_lat(p.lat);
  w->mutable_location()->set_lng(p.lon);
}

pb::PlanChargingRouteRequest PlanReq(LatLon from, LatLon to, double battery, pb::Strategy strategy) {
  pb::PlanChargingRouteRequest req;
  SetPoint(from, req.mutable_origin());
  SetPoint(to, req.mutable_destination());
  req.set_departure_time(kDepart);
  req.mutable_vehicle()->set_battery_kwh(battery);
  req.set_strategy(strategy);
  return req;
}

grpc::StatusCode Code(Router& r, const pb::PlanChargingRouteRequest& req, std::string* message = nullptr) {
  pb::PlanChargingRouteResponse resp;
  const grpc::Status s = r.stub->PlanChargingRoute(DeadlineContext().get(), req, &resp);
  if (message) *message = s.error_message();
  return s.error_code();
}

grpc::StatusCode ParetoCode(Router& r, const pb::ComputeParetoRoutesRequest& req, std::string* message = nullptr) {
  pb::ComputeParetoRoutesResponse resp;
  const grpc::Status s = r.stub->ComputeParetoRoutes(DeadlineContext().get(), req, &resp);
  if (message) *message = s.error_message();
  return s.error_code();
}

// Random road nodes (not stations) of a network, as node waypoints.
std::vector<uint32_t> RoadNodes(const RoadNetworkView& n, size_t count, uint32_t seed) {
  std::vector<bool> is_station(n.node_count(), false);
  for (uint32_t s : n.station_node) is_station[s] = true;
  std::mt19937 rng(seed);
  std::uniform_int_distribution<uint32_t> pick(0, n.node_count() - 1);
  std::vector<uint32_t> out;
  while (out.size() < count) {
    const uint32_t v = pick(rng);
    if (!is_station[v]) out.push_back(v);
  }
  return out;
}

TEST_CASE("GetDatasetInfo describes the mapped data set", "[router_server]") {
  for (const char* name : {"heidelberg", "germany"}) {
    EVR_REQUIRE_ROUTER_DATASET(path, name, "");
    Router r(path);
    pb::GetDatasetInfoRequest req;
    req.set_include_stations(true);
    pb::DatasetInfo info;
    REQUIRE(r.stub->GetDatasetInfo(DeadlineContext().get(), req, &info).ok());
    const RoadNetworkView& n = r.data().network;
    CHECK(info.path() == path);
    CHECK(info.nodes() == n.node_count());
    CHECK(info.arcs() == n.arc_count());
    CHECK(info.stations() == n.station_count());
    CHECK(std::stoull(info.fingerprint(), nullptr, 16) == r.server->dataset().fingerprint());
    CHECK(info.speed_level_caps_kmh_size() == static_cast<int>(r.data().level_caps.size()));
    CHECK(info.has_station_trees() == !r.data().trees.empty());
    CHECK(info.total_length_km() > 0);
    REQUIRE(info.station_list_size() == static_cast<int>(n.station_count()));
    for (uint32_t s = 0; s < n.station_count(); ++s) {
      const pb::StationInfo& st = info.station_list(static_cast<int>(s));
      CHECK(st.name() == "stations/" + std::to_string(s));
      CHECK(st.node() == n.station_node[s]);
      CHECK(st.location().lat() == Approx(FromFixed(n.station_coord[s]).lat));
      CHECK(info.bbox_min().lat() <= FromFixed(n.node_coord[st.node()]).lat);
      CHECK(info.bbox_max().lng() >= FromFixed(n.node_coord[st.node()]).lon);
    }
    req.set_include_stations(false);
    REQUIRE(r.stub->GetDatasetInfo(DeadlineContext().get(), req, &info).ok());
    CHECK(info.station_list_size() == 0);
  }
}

TEST_CASE("ComputeParetoRoutes equals the core's Pareto sets, with geometry", "[router_server]") {
  for (const char* name : {"heidelberg", "germany"}) {
    EVR_REQUIRE_ROUTER_DATASET(path, name, "");
    Router r(path);
    const RoadNetworkView& n = r.data().network;
    ParetoRouter core(r.data());
    const std::vector<uint32_t> nodes = RoadNodes(n, 12, 5);
    for (size_t i = 0; i + 1 < nodes.size(); i += 2) {
      pb::ComputeParetoRoutesRequest req;
      req.mutable_origin()->set_node(nodes[i]);
      req.mutable_destination()->set_node(nodes[i + 1]);
      req.mutable_geometry()->set_polyline(true);
      req.mutable_geometry()->set_nodes(true);
      req.mutable_geometry()->set_geojson(i == 0);
      pb::ComputeParetoRoutesResponse resp;
      REQUIRE(r.stub->ComputeParetoRoutes(DeadlineContext().get(), req, &resp).ok());
      const std::vector<ParetoRoute> want = core.Routes(nodes[i], nodes[i + 1], kInfDistance, 0, true);
      REQUIRE(resp.routes_size() == static_cast<int>(want.size()));
      CHECK(resp.origin().node() == nodes[i]);
      for (size_t k = 0; k < want.size(); ++k) {
        const pb::Route& got = resp.routes(static_cast<int>(k));
        CHECK(std::llround(got.duration_s() * 1000) == static_cast<long long>(want[k].cost.time_ms));
        CHECK(std::llround(got.energy_kwh() * 1e6) == static_cast<long long>(want[k].cost.energy_mwh));
        CHECK(got.speed_level() == want[k].level);
        // The nodes follow the steps; the last cumulative time and energy are the route's.
        REQUIRE(got.nodes_size() == static_cast<int>(want[k].steps.size() + 1));
        CHECK(got.nodes(0) == nodes[i]);
        CHECK(got.nodes(got.nodes_size() - 1) == nodes[i + 1]);
        CHECK(got.node_time_s(got.node_time_s_size() - 1) == Approx(got.duration_s()));
        CHECK(got.node_energy_kwh(got.node_energy_kwh_size() - 1) == Approx(got.energy_kwh()));
        double length = 0;
        for (const PathStep& s : want[k].steps) length += static_cast<double>(n.length_m[s.arc]);
        CHECK(got.length_m() == Approx(length));
        absl::StatusOr<std::vector<LatLon>> line = DecodePolyline(got.polyline(), 6);
        REQUIRE(line.ok());
        REQUIRE(line->size() >= 2);
        CHECK(line->front().lat == Approx(FromFixed(n.node_coord[nodes[i]]).lat).margin(1e-6));
        CHECK(line->back().lon == Approx(FromFixed(n.node_coord[nodes[i + 1]]).lon).margin(1e-6));
        CHECK(got.geojson().empty() == (i != 0));
      }
      // A budget below the most economic route leaves nothing; one at it keeps that route.
      if (!want.empty()) {
        req.set_energy_budget_kwh(static_cast<double>(want.back().cost.energy_mwh) / 1e6);
        req.clear_geometry();
        resp.Clear();
        REQUIRE(r.stub->ComputeParetoRoutes(DeadlineContext().get(), req, &resp).ok());
        REQUIRE(resp.routes_size() >= 1);
        CHECK(resp.routes(resp.routes_size() - 1).energy_kwh() ==
              Approx(static_cast<double>(want.back().cost.energy_mwh) / 1e6));
        CHECK(resp.routes(0).polyline().empty());
      }
    }
  }
}

TEST_CASE("PlanChargingRoute equals the core's plan for every strategy", "[router_server]") {
  EVR_REQUIRE_ROUTER_DATASET(path, "germany", "");
  Router r(path);
  Planner core(r.data(), StationDistances::Build(r.data(), 1));
  const pb::Strategy strategies[] = {pb::STRATEGY_ADAPTIVE,    pb::STRATEGY_MIN_CHARGE, pb::STRATEGY_CHARGE_80,
                                     pb::STRATEGY_FULL_CHARGE, pb::STRATEGY_FASTEST,    pb::STRATEGY_ECONOMIC};
  const std::pair<LatLon, LatLon> trips[] = {{kHamburg, kMunich}, {kFrankfurt, kHamburg}};
  for (const auto& [from, to] : trips) {
    for (pb::Strategy strategy : strategies) {
      pb::PlanChargingRouteRequest req = PlanReq(from, to, 40, strategy);
      req.mutable_geometry()->set_polyline(true);
      pb::PlanChargingRouteResponse resp;
      REQUIRE(r.stub->PlanChargingRoute(DeadlineContext().get(), req, &resp).ok());
      PlanRequest want_req;
      want_req.origin = resp.origin().node();
      want_req.destination = resp.destination().node();
      want_req.departure_s = kDepart;
      want_req.vehicle = GenericVehicle(40);
      want_req.strategy = static_cast<Strategy>(static_cast<int>(strategy) - 1);
      absl::StatusOr<Plan> want = core.PlanTrip(want_req, ZeroOracle());
      REQUIRE(want.ok());
      REQUIRE(want->status == PlanStatus::kOk);
      CHECK(resp.strategy() == StrategyName(want_req.strategy));
      CHECK(resp.totals().total_s() == Approx(want->total_s));
      CHECK(resp.totals().charging_s() == Approx(want->charging_s));
      CHECK(resp.totals().driving_s() == Approx(want->driving_s));
      CHECK(resp.totals().arrival_time() == Approx(want->arrival_s));
      REQUIRE(resp.stops_size() == static_cast<int>(want->stops.size()));
      REQUIRE(resp.legs_size() == static_cast<int>(want->legs.size()));
      double length = 0;
      for (size_t i = 0; i < want->stops.size(); ++i) {
        CHECK(resp.stops(static_cast<int>(i)).station() == "stations/" + std::to_string(want->stops[i].station));
        CHECK(resp.stops(static_cast<int>(i)).soc_out() == Approx(want->stops[i].soc_out));
        CHECK(resp.stops(static_cast<int>(i)).expected_wait_s() == 0);
      }
      for (const pb::Leg& leg : resp.legs()) {
        CHECK_FALSE(leg.route().polyline().empty());
        length += leg.route().length_m();
      }
      CHECK(resp.totals().length_m() == Approx(length));
      CHECK(resp.totals().length_m() > 400'000);  // Hamburg-Munich, Frankfurt-Hamburg by road
    }
  }
}

TEST_CASE("A station origin means the car stands there and filters exclude stations", "[router_server]") {
  EVR_REQUIRE_ROUTER_DATASET(path, "germany", "");
  Router r(path);
  const RoadNetworkView& n = r.data().network;
  Planner core(r.data(), StationDistances::Build(r.data(), 1));
  pb::PlanChargingRouteRequest req = PlanReq(kHamburg, kMunich, 40, pb::STRATEGY_ADAPTIVE);
  req.mutable_origin()->set_station("stations/0");
  req.mutable_vehicle()->set_initial_soc(0.1);
  pb::PlanChargingRouteResponse resp;
  REQUIRE(r.stub->PlanChargingRoute(DeadlineContext().get(), req, &resp).ok());
  PlanRequest want_req;
  want_req.origin_station = 0;
  want_req.destination = resp.destination().node();
  want_req.departure_s = kDepart;
  want_req.vehicle = GenericVehicle(40);
  want_req.vehicle.initial_soc = 0.1;
  absl::StatusOr<Plan> want = core.PlanTrip(want_req, ZeroOracle());
  REQUIRE(want.ok());
  CHECK(resp.origin().node() == n.station_node[0]);
  CHECK(resp.totals().total_s() == Approx(want->total_s));
  REQUIRE(resp.stops_size() == static_cast<int>(want->stops.size()));

  // Only stations of at least 300 kW, and not the first one used without the filter.
  req = PlanReq(kHamburg, kMunich, 40, pb::STRATEGY_ADAPTIVE);
  resp.Clear();
  REQUIRE(r.stub->PlanChargingRoute(DeadlineContext().get(), req, &resp).ok());
  REQUIRE(resp.stops_size() > 0);
  const std::string first = resp.stops(0).station();
  req.mutable_station_filter()->set_min_power_kw(300);
  req.mutable_station_filter()->add_exclude_stations(first);
  resp.Clear();
  REQUIRE(r.stub->PlanChargingRoute(DeadlineContext().get(), req, &resp).ok());
  for (const pb::Stop& s : resp.stops()) {
    CHECK(s.max_power_kw() >= 300);
    CHECK(s.station() != first);
  }
}

TEST_CASE("Bad requests get the documented status codes", "[router_server]") {
  EVR_REQUIRE_ROUTER_DATASET(path, "germany", "");
  Router r(path);
  const auto invalid = grpc::StatusCode::INVALID_ARGUMENT;
  pb::PlanChargingRouteRequest req = PlanReq(kHamburg, kMunich, 40, pb::STRATEGY_ADAPTIVE);
  REQUIRE(Code(r, req) == grpc::StatusCode::OK);

  auto bad = req;
  bad.mutable_origin()->mutable_location()->set_lat(std::nan(""));
  CHECK(Code(r, bad) == invalid);
  bad = req;
  bad.mutable_destination()->mutable_location()->set_lng(181);
  CHECK(Code(r, bad) == invalid);
  bad = req;
  bad.clear_origin();
  CHECK(Code(r, bad) == invalid);
  bad = req;
  bad.set_departure_time(std::nan(""));
  CHECK(Code(r, bad) == invalid);
  bad = req;
  bad.mutable_vehicle()->set_battery_kwh(0);
  CHECK(Code(r, bad) == invalid);
  bad = req;
  bad.mutable_vehicle()->set_battery_kwh(-5);
  CHECK(Code(r, bad) == invalid);
  bad = req;
  bad.mutable_vehicle()->clear_battery_kwh();
  CHECK(Code(r, bad) == invalid);  // neither battery nor preset
  bad = req;
  bad.mutable_vehicle()->set_initial_soc(1.5);
  CHECK(Code(r, bad) == invalid);
  bad = req;
  bad.mutable_vehicle()->set_reserve_soc(-0.1);
  CHECK(Code(r, bad) == invalid);
  bad = req;
  bad.mutable_vehicle()->set_initial_soc(std::nan(""));
  CHECK(Code(r, bad) == invalid);
  bad = req;
  bad.set_strategy(static_cast<pb::Strategy>(99));
  CHECK(Code(r, bad) == invalid);
  bad = req;
  bad.mutable_vehicle()->set_protocol(static_cast<pb::ChargingProtocol>(7));
  CHECK(Code(r, bad) == invalid);
  bad = req;
  bad.mutable_vehicle()->mutable_energy()->set_drag_divisor(-1);
  CHECK(Code(r, bad) == invalid);
  bad = req;
  bad.mutable_station_filter()->set_min_power_kw(std::nan(""));
  CHECK(Code(r, bad) == invalid);
  bad = req;
  bad.set_max_snap_distance_m(-1);
  CHECK(Code(r, bad) == invalid);
  bad = req;
  bad.mutable_origin()->set_station("station/3");
  CHECK(Code(r, bad) == invalid);

  std::string message;
  bad = req;
  bad.mutable_origin()->set_station("stations/999999");
  CHECK(Code(r, bad, &message) == grpc::StatusCode::NOT_FOUND);
  CHECK_THAT(message, Catch::Contains("stations/999999"));
  bad = req;
  bad.mutable_destination()->set_node(10'000'000);
  CHECK(Code(r, bad) == grpc::StatusCode::NOT_FOUND);
  bad = req;
  bad.mutable_station_filter()->add_exclude_stations("stations/999999");
  CHECK(Code(r, bad) == grpc::StatusCode::NOT_FOUND);
  bad = req;
  bad.mutable_vehicle()->set_preset("no-such-car");
  CHECK(Code(r, bad) == grpc::StatusCode::NOT_FOUND);
  bad = req;
  SetPoint({40.0, 0.0}, bad.mutable_origin());  // Spain: far off the German network
  CHECK(Code(r, bad, &message) == grpc::StatusCode::NOT_FOUND);
  CHECK_THAT(message, Catch::Contains("5.0 km"));
  bad = req;
  SetPoint({53.6, 10.5}, bad.mutable_origin());
  bad.set_max_snap_distance_m(10);  // 10 m from a node is rare, so this one is too far
  CHECK(Code(r, bad, &message) == grpc::StatusCode::NOT_FOUND);
  CHECK_THAT(message, Catch::Contains("0.0 km"));

  // No station may be used and the car cannot drive the distance on one charge.
  bad = req;
  bad.mutable_station_filter()->set_min_power_kw(100'000);
  CHECK(Code(r, bad, &message) == grpc::StatusCode::FAILED_PRECONDITION);
  CHECK_THAT(message, Catch::Contains("unreachable"));

  // The CSDB is asked only when stops are needed; without an address (and fallback) it is refused.
  bad = req;
  bad.mutable_csdb()->set_enabled(true);
  CHECK(Code(r, bad) == invalid);

  pb::ComputeParetoRoutesRequest p;
  SetPoint(kHamburg, p.mutable_origin());
  SetPoint(kMunich, p.mutable_destination());
  REQUIRE(ParetoCode(r, p) == grpc::StatusCode::OK);
  auto bp = p;
  bp.set_epsilon(-1);
  CHECK(ParetoCode(r, bp) == invalid);
  bp = p;
  bp.set_energy_budget_kwh(std::nan(""));
  CHECK(ParetoCode(r, bp) == invalid);
  bp = p;
  bp.mutable_origin()->mutable_location()->set_lat(-91);
  CHECK(ParetoCode(r, bp) == invalid);
  bp = p;
  bp.mutable_destination()->set_station("stations/123456");
  CHECK(ParetoCode(r, bp) == grpc::StatusCode::NOT_FOUND);
  bp = p;
  bp.clear_destination();
  CHECK(ParetoCode(r, bp) == invalid);

  // The server still answers after all of that.
  CHECK(Code(r, req) == grpc::StatusCode::OK);
}

TEST_CASE("Health is SERVING and reflection lists the Router", "[router_server]") {
  EVR_REQUIRE_ROUTER_DATASET(path, "heidelberg", "");
  Router r(path);
  // grpc.health.v1.HealthCheckRequest{service}: field 1, length-delimited; answer status = 1.
  const std::string service = "evr.router.v1.Router";
  std::string response;
  REQUIRE(testing::RawUnary(r.channel, "/grpc.health.v1.Health/Check",
                            std::string("\x0a", 1) + static_cast<char>(service.size()) + service, &response)
              .ok());
  CHECK(response == std::string("\x08\x01", 2));

  // Reflection lists the services.
  const std::vector<std::string> services = testing::ReflectionServices(r.channel);
  CHECK(std::find(services.begin(), services.end(), "evr.router.v1.Router") != services.end());
  CHECK(std::find(services.begin(), services.end(), "grpc.health.v1.Health") != services.end());

  // After Shutdown the port no longer answers.
  r.server->Shutdown(std::chrono::milliseconds(100));
  pb::DatasetInfo info;
  CHECK(r.stub->GetDatasetInfo(DeadlineContext(2000).get(), pb::GetDatasetInfoRequest(), &info).error_code() ==
        grpc::StatusCode::UNAVAILABLE);
}

TEST_CASE("Deadlines and cancellation stop long searches", "[router_server]") {
  EVR_REQUIRE_ROUTER_DATASET(path, "germany", "");
  Csdb csdb(path);
  // With waits from a CSDB without wait profiles a Germany plan makes hundreds of EstimateWaits
  // calls: long enough.
  OldCsdb old(csdb.stub.get());
  Router r(path, old.address(), /*threads=*/1);
  pb::PlanChargingRouteRequest req = PlanReq(kHamburg, kMunich, 20, pb::STRATEGY_ECONOMIC);
  req.mutable_csdb()->set_enabled(true);
  req.mutable_csdb()->set_now(kDepart);
  const uint64_t before = r.server->service().interrupted_searches();
  pb::PlanChargingRouteResponse resp;
  grpc::Status s = r.stub->PlanChargingRoute(DeadlineContext(1).get(), req, &resp);
  CHECK(s.error_code() == grpc::StatusCode::DEADLINE_EXCEEDED);
  s = r.stub->PlanChargingRoute(DeadlineContext(5).get(), req, &resp);
  CHECK(s.error_code() == grpc::StatusCode::DEADLINE_EXCEEDED);

  // A client that gives up: the server's search sees the cancellation.
  {
    grpc::ClientContext ctx;
    std::thread canceller([&ctx] {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
      ctx.TryCancel();
    });
    s = r.stub->PlanChargingRoute(&ctx, req, &resp);
    canceller.join();
    CHECK(s.error_code() == grpc::StatusCode::CANCELLED);
  }
  // The one worker is free again and answers in full.
  resp.Clear();
  const auto start = std::chrono::steady_clock::now();
  REQUIRE(r.stub->PlanChargingRoute(DeadlineContext().get(), req, &resp).ok());
  const auto full_ms =
      std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now() - start).count();
  CHECK(resp.stats().csdb_calls() > 10);
  // A deadline of a quarter of that search reaches the server (the 1 ms ones above may be refused
  // by gRPC before any handler runs, so they prove nothing about the search) and must stop it
  // midway: the server counts the interrupted search.
  const uint64_t mid = r.server->service().interrupted_searches();
  const int quarter_ms = static_cast<int>(std::max<int64_t>(10, full_ms / 4));
  s = r.stub->PlanChargingRoute(DeadlineContext(quarter_ms).get(), req, &resp);
  CHECK(s.error_code() == grpc::StatusCode::DEADLINE_EXCEEDED);
  for (int i = 0; i < 200 && r.server->service().interrupted_searches() < mid + 1; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  INFO("full search " << full_ms << " ms, deadline " << quarter_ms << " ms");
  CHECK(r.server->service().interrupted_searches() >= mid + 1);
  CHECK(r.server->service().interrupted_searches() >= before + 1);
}

TEST_CASE("Waits from the CSDB change the plan and an unreachable CSDB is UNAVAILABLE or a flagged fallback",
          "[router_server]") {
  EVR_REQUIRE_ROUTER_DATASET(path, "germany", "");
  Csdb csdb(path);
  Router r(path, csdb.address, 2, {"127.0.0.1:1"});  // allowed, but no CSDB listens there
  pb::PlanChargingRouteRequest req = PlanReq(kHamburg, kMunich, 40, pb::STRATEGY_ADAPTIVE);
  req.mutable_csdb()->set_enabled(true);
  req.mutable_csdb()->set_now(kDepart);
  pb::PlanChargingRouteResponse free_plan;
  REQUIRE(r.stub->PlanChargingRoute(DeadlineContext().get(), req, &free_plan).ok());
  REQUIRE(free_plan.stops_size() > 0);
  CHECK(free_plan.totals().waiting_s() == 0);
  CHECK(free_plan.stats().csdb_calls() >= 1);
  CHECK(free_plan.stats().csdb_calls() <= free_plan.stats().oracle_batches());
  CHECK_FALSE(free_plan.waits_fallback());

  // Fill every charge point of the plan's first stop for hours around the planned arrival.
  const pb::Stop& first = free_plan.stops(0);
  cpb::AnnounceStopsRequest announce;
  announce.set_vehicle("others");
  announce.set_trip("queue");
  announce.set_now(kDepart);
  for (uint32_t i = 0; i < first.charge_points() * 6; ++i) {
    cpb::PlannedStop* stop = announce.add_stops();
    stop->set_index(i);
    stop->set_station(first.station());
    stop->set_arrival_time(first.arrival_time() - 600);
    stop->set_charging_duration(3600);
  }
  cpb::AnnounceStopsResponse announced;
  REQUIRE(csdb.stub->AnnounceStops(DeadlineContext().get(), announce, &announced).ok());

  pb::PlanChargingRouteResponse busy_plan;
  REQUIRE(r.stub->PlanChargingRoute(DeadlineContext().get(), req, &busy_plan).ok());
  bool waits_there = false, avoided = true;
  for (const pb::Stop& s : busy_plan.stops()) {
    if (s.station() == first.station()) {
      avoided = false;
      waits_there = s.expected_wait_s() > 0;
    }
  }
  CHECK((waits_there || avoided));
  CHECK(busy_plan.totals().total_s() > free_plan.totals().total_s());
  // Asked through the server's default CSDB or an explicit address: the same answer.
  req.mutable_csdb()->set_address(csdb.address);
  pb::PlanChargingRouteResponse explicit_plan;
  REQUIRE(r.stub->PlanChargingRoute(DeadlineContext().get(), req, &explicit_plan).ok());
  CHECK(explicit_plan.totals().total_s() == busy_plan.totals().total_s());

  // An unknown scenario is the request's mistake.
  req.mutable_csdb()->set_scenario("scenarios/nope");
  CHECK(Code(r, req) == grpc::StatusCode::NOT_FOUND);
  req.mutable_csdb()->clear_scenario();

  // A CSDB that is not there.
  req.mutable_csdb()->set_address("127.0.0.1:1");
  std::string message;
  CHECK(Code(r, req, &message) == grpc::StatusCode::UNAVAILABLE);
  CHECK_THAT(message, Catch::Contains("CSDB"));
  req.mutable_csdb()->set_fallback_to_zero_waits(true);
  pb::PlanChargingRouteResponse fallback;
  REQUIRE(r.stub->PlanChargingRoute(DeadlineContext().get(), req, &fallback).ok());
  CHECK(fallback.waits_fallback());
  CHECK(fallback.totals().total_s() == Approx(free_plan.totals().total_s()));
  CHECK(fallback.totals().waiting_s() == 0);
}

// Fills the CSDB: at every station, stops of other cars for ten hours after kDepart (several per
// point, so that many arrivals wait), every 50th station out of order; statistics in scenario
// "stats" (30 % + 2 % per hour of day at every station).
void FillCsdb(csdb::Database& db) {
  std::mt19937_64 rng(3);
  const csdb::TimeMs now = static_cast<csdb::TimeMs>(kDepart * 1000);
  REQUIRE(db.CreateScenario({"stats", false, false}).ok());
  std::string csv(csdb::kStatisticsCsvHeader);
  for (const csdb::Station& st : db.stations()) {
    const uint32_t id = st.id.value();
    const uint32_t points = static_cast<uint32_t>(st.points.size());
    for (int h = 0; h < 24; ++h) csv += absl::StrCat(id, ",*,", h, ",", 0.3 + 0.02 * (h % 12), "\n");
    std::vector<csdb::StopSpec> stops;
    for (uint32_t i = 0; i < points * 4; ++i) {
      stops.push_back({i, st.id, now + static_cast<csdb::TimeMs>(rng() % (10 * csdb::kMsPerHour)) + 1,
                       static_cast<csdb::DurationMs>(20 * csdb::kMsPerMinute + rng() % (40 * csdb::kMsPerMinute))});
    }
    for (const char* scenario : {"default", "stats"}) {
      csdb::AnnounceResult result;
      REQUIRE(db.AnnounceStops(scenario, "others", absl::StrCat("s", id), stops, false, now, &result).ok());
      if (id % 50 == 7 && points > 0) {
        std::vector<csdb::PointUpdate> down;
        for (uint32_t p = 0; p < points; ++p) down.push_back({p, csdb::PointStatus::kOutOfOrder, std::nullopt});
        REQUIRE(db.ReportStatus(scenario, id, down, now).ok());
      }
    }
  }
  size_t rows = 0;
  REQUIRE(db.ImportStatistics("stats", csv, now, &rows).ok());
}

TEST_CASE("Waits from wait profiles equal per-batch EstimateWaits, in one CSDB call", "[router_server][profile]") {
  EVR_REQUIRE_ROUTER_DATASET(path, "germany", "");
  Csdb csdb(path);
  FillCsdb(*csdb.db);
  Router r(path, csdb.address);
  OldCsdb old(csdb.stub.get());
  Planner core(r.data(), StationDistances::Build(r.data(), 1));
  struct Trip {
    LatLon from, to;
    Strategy strategy;
    bool stats;
  };
  const Trip trips[] = {{kHamburg, kMunich, Strategy::kAdaptive, false},
                        {kHamburg, kMunich, Strategy::kAdaptive, true},
                        {kFrankfurt, kHamburg, Strategy::kMinCharge, false},
                        {kMunich, kFrankfurt, Strategy::kFastest, true}};
  double waited = 0;
  for (const Trip& trip : trips) {
    pb::PlanChargingRouteRequest req = PlanReq(trip.from, trip.to, 40, pb::STRATEGY_ADAPTIVE);
    req.set_strategy(static_cast<pb::Strategy>(static_cast<int>(trip.strategy) + 1));
    req.mutable_csdb()->set_enabled(true);
    req.mutable_csdb()->set_now(kDepart);
    req.mutable_csdb()->set_use_statistics(trip.stats);
    if (trip.stats) req.mutable_csdb()->set_scenario("stats");
    pb::PlanChargingRouteResponse resp;
    REQUIRE(r.stub->PlanChargingRoute(DeadlineContext().get(), req, &resp).ok());
    CHECK(resp.stats().csdb_calls() == 1);

    PlanRequest plan_req;
    plan_req.origin = resp.origin().node();
    plan_req.destination = resp.destination().node();
    plan_req.departure_s = kDepart;
    plan_req.vehicle = GenericVehicle(40);
    plan_req.strategy = trip.strategy;
    CsdbOracle::Options o;
    o.scenario = trip.stats ? "scenarios/stats" : "";
    o.use_statistics = trip.stats;
    o.now = kDepart;
    CsdbOracle profiles(csdb.stub.get(), o);
    o.per_batch = true;
    CsdbOracle batched(csdb.stub.get(), o);
    o.per_batch = false;
    CsdbOracle older(old.stub(), o);             // falls back to EstimateWaits by itself
    CsdbOracle small(csdb.small_stub.get(), o);  // so does it when the profiles exceed 4 MB
    const size_t batch = CsdbOracle::kPreferredBatch;
    absl::StatusOr<Plan> a = core.PlanTrip(plan_req, BatchedAs(profiles, batch));
    absl::StatusOr<Plan> b = core.PlanTrip(plan_req, BatchedAs(batched, batch));
    absl::StatusOr<Plan> c = core.PlanTrip(plan_req, BatchedAs(older, batch));
    REQUIRE(a.ok());
    REQUIRE(b.ok());
    REQUIRE(c.ok());
    absl::StatusOr<Plan> d = core.PlanTrip(plan_req, BatchedAs(small, batch));
    REQUIRE(d.ok());
    CHECK(small.failed().ok());
    CHECK(small.using_profiles() == !trip.stats);  // with statistics they are larger than 4 MB
    REQUIRE(a->status == PlanStatus::kOk);
    INFO(profiles.failed());
    CHECK(profiles.failed().ok());
    CHECK(batched.failed().ok());
    CHECK(older.failed().ok());
    CHECK(profiles.using_profiles());
    CHECK_FALSE(batched.using_profiles());
    CHECK_FALSE(older.using_profiles());
    CHECK(profiles.calls() == 1);
    CHECK(batched.calls() == b->stats.oracle_batches);
    CHECK(older.calls() == c->stats.oracle_batches + 1);  // the UNIMPLEMENTED try first
    CHECK(b->stats.oracle_batches > 10);
    // The same questions got the same answers: the same search and plan.
    for (const Plan* other : {&*b, &*c, &*d}) {
      CHECK(other->stats.oracle_queries == a->stats.oracle_queries);
      CHECK(other->stats.expanded == a->stats.expanded);
      CHECK(other->total_s == a->total_s);
      CHECK(other->waiting_s == a->waiting_s);
      REQUIRE(other->stops.size() == a->stops.size());
      for (size_t i = 0; i < a->stops.size(); ++i) {
        CHECK(other->stops[i].station == a->stops[i].station);
        CHECK(other->stops[i].wait_s == a->stops[i].wait_s);
        CHECK(other->stops[i].arrival_s == a->stops[i].arrival_s);
      }
    }
    waited += a->waiting_s;
    // The router server plans with profiles: the same plan.
    CHECK(resp.totals().total_s() == Approx(a->total_s));
    CHECK(resp.totals().waiting_s() == Approx(a->waiting_s));
    REQUIRE(resp.stops_size() == static_cast<int>(a->stops.size()));
  }
  CHECK(waited > 0);  // the filled CSDB does make plans wait
}

TEST_CASE("Wait profiles: questions beyond the window widen it, and CSDB errors keep their meaning",
          "[router_server][profile]") {
  EVR_REQUIRE_ROUTER_DATASET(path, "germany", "");
  Csdb csdb(path);
  FillCsdb(*csdb.db);
  CsdbOracle::Options o;
  o.now = kDepart;
  o.profile_window_s = 3600;
  CsdbOracle oracle(csdb.stub.get(), o);
  o.per_batch = true;
  CsdbOracle batched(csdb.stub.get(), o);
  std::mt19937 rng(8);
  const uint32_t stations = static_cast<uint32_t>(csdb.db->stations().size());
  std::vector<WaitQuery> queries;
  for (int i = 0; i < 3000; ++i) {
    const double at = kDepart - 600 + static_cast<double>(rng() % 40'000) + static_cast<double>(rng() % 1000) / 1000.0;
    queries.push_back({static_cast<uint32_t>(rng() % stations), at});
  }
  // In time order, in batches of 100: the window (one hour) has to grow a few times.
  std::sort(queries.begin(), queries.end(),
            [](const WaitQuery& a, const WaitQuery& b) { return a.arrival_s < b.arrival_s; });
  std::vector<double> got(queries.size()), want(queries.size());
  for (size_t i = 0; i < queries.size(); i += 100) {
    oracle.ExpectedWait(std::span(queries).subspan(i, 100), std::span(got).subspan(i, 100));
    batched.ExpectedWait(std::span(queries).subspan(i, 100), std::span(want).subspan(i, 100));
  }
  REQUIRE(oracle.failed().ok());
  REQUIRE(batched.failed().ok());
  CHECK(oracle.using_profiles());
  CHECK(oracle.calls() >= 5);
  CHECK(oracle.calls() <= 15);
  int waits = 0, unusable = 0;
  for (size_t i = 0; i < queries.size(); ++i) {
    CHECK(got[i] == want[i]);
    if (std::isinf(want[i])) ++unusable;
    if (want[i] > 0 && !std::isinf(want[i])) ++waits;
  }
  CHECK(waits > 100);
  CHECK(unusable > 0);

  // Errors: an unknown scenario, a station the CSDB does not know, arrivals beyond its horizon;
  // after the first failure only zeros, and no more calls.
  const std::vector<WaitQuery> one = {{0, kDepart + 60}};
  std::vector<double> wait(1, -1);
  o.per_batch = false;
  o.scenario = "scenarios/nope";
  CsdbOracle unknown(csdb.stub.get(), o);
  unknown.ExpectedWait(one, wait);
  CHECK(unknown.failed().code() == absl::StatusCode::kNotFound);
  CHECK(wait[0] == 0);
  unknown.ExpectedWait(one, wait);
  CHECK(unknown.calls() == 1);
  o.scenario.clear();
  CsdbOracle far(csdb.stub.get(), o);
  const std::vector<WaitQuery> later = {{0, kDepart + 8 * 86400}};
  far.ExpectedWait(later, wait);
  CHECK(far.failed().code() == absl::StatusCode::kInvalidArgument);
  CsdbOracle beyond(csdb.stub.get(), o);
  const std::vector<WaitQuery> no_such = {{0, kDepart}, {stations + 5, kDepart}};
  std::vector<double> two(2, -1);
  beyond.ExpectedWait(no_such, two);
  CHECK(beyond.failed().code() == absl::StatusCode::kNotFound);
  CHECK_THAT(std::string(beyond.failed().message()), Catch::Contains("station " + std::to_string(stations + 5)));
  CHECK(two[0] == 0);
  CHECK(two[1] == 0);
  CsdbOracle nan(csdb.stub.get(), o);
  const std::vector<WaitQuery> bad = {{0, std::nan("")}};
  nan.ExpectedWait(bad, wait);
  CHECK(nan.failed().code() == absl::StatusCode::kInvalidArgument);
  o.deadline = std::chrono::system_clock::now() + std::chrono::seconds(5);
  auto gone = cpb::Csdb::NewStub(grpc::CreateChannel("127.0.0.1:1", grpc::InsecureChannelCredentials()));
  CsdbOracle unreachable(gone.get(), o);
  unreachable.ExpectedWait(one, wait);
  CHECK(unreachable.failed().code() == absl::StatusCode::kUnavailable);
  CHECK_THAT(std::string(unreachable.failed().message()), Catch::Contains("CSDB"));
}

TEST_CASE("16 concurrent clients get the answers of sequential calls", "[router_server]") {
  EVR_REQUIRE_ROUTER_DATASET(path, "germany", "");
  Router r(path, "", 4);
  const RoadNetworkView& n = r.data().network;
  const std::vector<uint32_t> nodes = RoadNodes(n, 16, 11);
  const auto plan_req = [&](size_t i) {
    pb::PlanChargingRouteRequest req;
    req.mutable_origin()->set_node(nodes[i]);
    req.mutable_destination()->set_node(nodes[(i + 7) % nodes.size()]);
    req.set_departure_time(kDepart);
    req.mutable_vehicle()->set_battery_kwh(25 + static_cast<double>(i));
    req.set_strategy(static_cast<pb::Strategy>(1 + i % 6));
    return req;
  };
  const auto pareto_req = [&](size_t i) {
    pb::ComputeParetoRoutesRequest req;
    req.mutable_origin()->set_node(nodes[i]);
    req.mutable_destination()->set_node(nodes[(i + 3) % nodes.size()]);
    req.mutable_geometry()->set_polyline(true);
    return req;
  };
  // The answers without their timings.
  const auto plan_key = [&](size_t i, std::string* key) {
    pb::PlanChargingRouteResponse resp;
    const grpc::Status s = r.stub->PlanChargingRoute(DeadlineContext().get(), plan_req(i), &resp);
    resp.mutable_stats()->clear_search_ms();
    *key = std::to_string(static_cast<int>(s.error_code())) + resp.SerializeAsString();
  };
  const auto pareto_key = [&](size_t i, std::string* key) {
    pb::ComputeParetoRoutesResponse resp;
    const grpc::Status s = r.stub->ComputeParetoRoutes(DeadlineContext().get(), pareto_req(i), &resp);
    resp.mutable_stats()->clear_search_ms();
    *key = std::to_string(static_cast<int>(s.error_code())) + resp.SerializeAsString();
  };
  std::vector<std::string> want_plan(16), want_pareto(16);
  for (size_t i = 0; i < 16; ++i) {
    plan_key(i, &want_plan[i]);
    pareto_key(i, &want_pareto[i]);
    CHECK(want_plan[i].rfind("0", 0) == 0);
  }
  std::vector<std::string> got_plan(16 * 3), got_pareto(16 * 3);
  std::vector<std::thread> clients;
  for (size_t t = 0; t < 16; ++t) {
    clients.emplace_back([&, t] {
      for (size_t k = 0; k < 3; ++k) {
        const size_t i = (t + k * 5) % 16;
        plan_key(i, &got_plan[t * 3 + k]);
        pareto_key(i, &got_pareto[t * 3 + k]);
      }
    });
  }
  for (std::thread& c : clients) c.join();
  for (size_t t = 0; t < 16; ++t) {
    for (size_t k = 0; k < 3; ++k) {
      const size_t i = (t + k * 5) % 16;
      CHECK(got_plan[t * 3 + k] == want_plan[i]);
      CHECK(got_pareto[t * 3 + k] == want_pareto[i]);
    }
  }
}

}  // namespace
}  // namespace evr::server
