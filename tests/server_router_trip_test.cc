// Issue #18's trip options over gRPC: each new field reaches the planner and changes the plan as
// it should, every bad value is INVALID_ARGUMENT naming the field, and targets the battery cannot
// meet are FAILED_PRECONDITION with the reason.
#include <cmath>
#include <limits>
#include <string>

#include <catch2/catch.hpp>
#include <grpcpp/grpcpp.h>

#include "proto/router.grpc.pb.h"
#include "tests/router_server_fixture.h"

namespace evr::server {
namespace {

namespace pb = ::evr::router::v1;
using testing::DeadlineContext;
using testing::InProcessRouter;

grpc::Status Plan(InProcessRouter& r, const pb::PlanChargingRouteRequest& req, pb::PlanChargingRouteResponse* resp) {
  return r.stub->PlanChargingRoute(DeadlineContext().get(), req, resp);
}

TEST_CASE("Trip options: bad values are INVALID_ARGUMENT naming the field", "[router_server][trip]") {
  EVR_REQUIRE_ROUTER_DATASET(path, "germany", "");
  InProcessRouter r(path);
  const double nan = std::nan(""), inf = std::numeric_limits<double>::infinity();
  struct Bad {
    const char* field;
    void (*set)(pb::PlanChargingRouteRequest*, double);
    std::vector<double> values;
  };
  const Bad bad[] = {
      {"min_arrival_soc",
       [](pb::PlanChargingRouteRequest* q, double x) { q->mutable_vehicle()->set_min_arrival_soc(x); },
       {nan, inf, -0.1, 1.01}},
      {"min_charger_arrival_soc",
       [](pb::PlanChargingRouteRequest* q, double x) { q->mutable_vehicle()->set_min_charger_arrival_soc(x); },
       {nan, inf, -0.1, 1.01}},
      {"aux_power_kw",
       [](pb::PlanChargingRouteRequest* q, double x) { q->mutable_vehicle()->set_aux_power_kw(x); },
       {nan, inf, -1, 101}},
      {"consumption_factor",
       [](pb::PlanChargingRouteRequest* q, double x) { q->mutable_vehicle()->set_consumption_factor(x); },
       {nan, inf, -1, 0, 11}},
      {"stop_overhead_s",
       [](pb::PlanChargingRouteRequest* q, double x) { q->set_stop_overhead_s(x); },
       {nan, inf, -1, 86'401}},
      {"end_soc",
       [](pb::PlanChargingRouteRequest* q, double x) { q->mutable_vehicle()->set_end_soc(x); },
       {nan, -0.5, 1.0}},
  };
  for (const Bad& b : bad) {
    for (double x : b.values) {
      INFO(b.field << " = " << x);
      pb::PlanChargingRouteRequest req = testing::HamburgMunichWithoutWaits();
      b.set(&req, x);
      pb::PlanChargingRouteResponse resp;
      const grpc::Status s = Plan(r, req, &resp);
      CHECK(s.error_code() == grpc::StatusCode::INVALID_ARGUMENT);
      CHECK_THAT(s.error_message(), Catch::Contains(b.field));
    }
  }
}

TEST_CASE("Trip options: each field changes the plan as it should", "[router_server][trip]") {
  EVR_REQUIRE_ROUTER_DATASET(path, "germany", "");
  InProcessRouter r(path);
  pb::PlanChargingRouteRequest base_req = testing::HamburgMunichWithoutWaits();
  base_req.set_strategy(pb::STRATEGY_FASTEST);
  pb::PlanChargingRouteResponse base;
  REQUIRE(Plan(r, base_req, &base).ok());
  REQUIRE(base.stops_size() > 0);
  CHECK(base.totals().overhead_s() == 0);

  SECTION("defaults restated give the same plan") {
    pb::PlanChargingRouteRequest req = base_req;
    req.mutable_vehicle()->set_min_arrival_soc(0);
    req.mutable_vehicle()->set_min_charger_arrival_soc(0);
    req.mutable_vehicle()->set_aux_power_kw(0);
    req.mutable_vehicle()->set_consumption_factor(1);
    req.set_stop_overhead_s(0);
    pb::PlanChargingRouteResponse resp;
    REQUIRE(Plan(r, req, &resp).ok());
    CHECK(resp.totals().total_s() == base.totals().total_s());
    CHECK(resp.totals().energy_kwh() == base.totals().energy_kwh());
    CHECK(resp.stops_size() == base.stops_size());
  }
  SECTION("stop_overhead_s shows on every stop and in the totals") {
    pb::PlanChargingRouteRequest req = base_req;
    req.set_stop_overhead_s(120);
    pb::PlanChargingRouteResponse resp;
    REQUIRE(Plan(r, req, &resp).ok());
    REQUIRE(resp.stops_size() > 0);
    CHECK(resp.totals().overhead_s() == Approx(120.0 * resp.stops_size()));
    for (const pb::Stop& s : resp.stops()) {
      CHECK(s.overhead_s() == 120);
      CHECK(s.departure_time() == Approx(s.arrival_time() + s.expected_wait_s() + 120 + s.charge_s()));
    }
    CHECK(resp.totals().total_s() == Approx(resp.totals().driving_s() + resp.totals().waiting_s() +
                                            resp.totals().charging_s() + resp.totals().overhead_s()));
  }
  SECTION("aux power: each leg is a B(v) Pareto route whose energy grew by a x T") {
    pb::PlanChargingRouteRequest req = base_req;
    req.mutable_vehicle()->set_aux_power_kw(3);
    req.mutable_geometry()->set_nodes(true);
    pb::PlanChargingRouteResponse resp;
    REQUIRE(Plan(r, req, &resp).ok());
    for (const pb::Leg& leg : resp.legs()) {
      const pb::Route& route = leg.route();
      if (route.nodes_size() < 2) continue;  // an empty leg before an origin stop
      CHECK(leg.soc_start() - leg.soc_end() == Approx(route.energy_kwh() / 40).margin(1e-9));
      CHECK(route.node_energy_kwh(route.node_energy_kwh_size() - 1) == Approx(route.energy_kwh()).margin(1e-3));
      // The plain Pareto set between the leg's ends holds its route, with a x T less energy.
      pb::ComputeParetoRoutesRequest pareto;
      pareto.mutable_origin()->set_node(route.nodes(0));
      pareto.mutable_destination()->set_node(route.nodes(route.nodes_size() - 1));
      pb::ComputeParetoRoutesResponse routes;
      REQUIRE(r.stub->ComputeParetoRoutes(DeadlineContext().get(), pareto, &routes).ok());
      bool found = false;
      for (const pb::Route& plain : routes.routes()) {
        found |= plain.duration_s() == route.duration_s() &&
                 std::abs(plain.energy_kwh() + 3 * plain.duration_s() / 3600 - route.energy_kwh()) < 1e-5;
      }
      CHECK(found);
    }
  }
  SECTION("min_arrival_soc holds at the destination; above end_soc it is FAILED_PRECONDITION") {
    pb::PlanChargingRouteRequest req = base_req;
    req.mutable_vehicle()->set_min_arrival_soc(0.5);
    pb::PlanChargingRouteResponse resp;
    REQUIRE(Plan(r, req, &resp).ok());
    CHECK(resp.legs(resp.legs_size() - 1).soc_end() >= 0.5);
    req.mutable_vehicle()->set_min_arrival_soc(0.995);
    const grpc::Status s = Plan(r, req, &resp);
    CHECK(s.error_code() == grpc::StatusCode::FAILED_PRECONDITION);
    CHECK_THAT(s.error_message(), Catch::Contains("min_arrival_soc 0.995"));
  }
  SECTION("min_charger_arrival_soc holds at every stop") {
    pb::PlanChargingRouteRequest req = base_req;
    req.mutable_vehicle()->set_min_charger_arrival_soc(0.2);
    pb::PlanChargingRouteResponse resp;
    REQUIRE(Plan(r, req, &resp).ok());
    for (const pb::Stop& s : resp.stops()) CHECK(s.soc_in() >= 0.2);
  }
}

TEST_CASE("Trip options: vias are visited in order and shown as stops", "[router_server][trip][vias]") {
  EVR_REQUIRE_ROUTER_DATASET(path, "germany", "");
  InProcessRouter r(path);
  pb::PlanChargingRouteRequest req = testing::HamburgMunichWithoutWaits();
  pb::Via* berlin = req.add_vias();
  berlin->mutable_point()->mutable_location()->set_lat(52.52);
  berlin->mutable_point()->mutable_location()->set_lng(13.40);
  berlin->set_dwell_s(1800);
  req.set_max_snap_distance_m(30'000);  // the skeleton has no road within the default 5 km of Berlin's centre
  pb::PlanChargingRouteResponse resp;
  const grpc::Status s = Plan(r, req, &resp);
  INFO(s.error_message());
  REQUIRE(s.ok());
  REQUIRE(resp.vias_size() == 1);
  REQUIRE(resp.legs_size() == resp.stops_size() + 1);
  int via_stops = 0;
  for (int i = 0; i < resp.stops_size(); ++i) {
    const pb::Stop& stop = resp.stops(i);
    CHECK(stop.arrival_time() == Approx(resp.legs(i).arrival_time()));
    CHECK(resp.legs(i + 1).departure_time() == Approx(stop.departure_time()));
    if (!stop.has_via()) continue;
    ++via_stops;
    CHECK(stop.via() == 0);
    CHECK(stop.dwell_s() == 1800);
    CHECK(resp.legs(i).route().nodes_size() == 0);  // no geometry asked
  }
  CHECK(via_stops == 1);
  CHECK(resp.totals().dwell_s() == 1800);
  // Berlin is off the Hamburg -> Munich line: the detour costs time.
  pb::PlanChargingRouteResponse direct;
  REQUIRE(Plan(r, testing::HamburgMunichWithoutWaits(), &direct).ok());
  CHECK(resp.totals().total_s() > direct.totals().total_s() + 1800);

  SECTION("bad vias are INVALID_ARGUMENT") {
    pb::PlanChargingRouteRequest bad = req;
    bad.mutable_vias(0)->set_dwell_s(std::nan(""));
    CHECK(Plan(r, bad, &resp).error_code() == grpc::StatusCode::INVALID_ARGUMENT);
    bad = req;
    bad.mutable_vias(0)->set_dwell_s(-1);
    CHECK(Plan(r, bad, &resp).error_code() == grpc::StatusCode::INVALID_ARGUMENT);
    bad = req;
    bad.mutable_vias(0)->clear_point();
    const grpc::Status missing = Plan(r, bad, &resp);
    CHECK(missing.error_code() == grpc::StatusCode::INVALID_ARGUMENT);
    CHECK_THAT(missing.error_message(), Catch::Contains("vias[0]"));
    bad = req;
    for (int i = 0; i < 25; ++i) *bad.add_vias() = req.vias(0);
    const grpc::Status many = Plan(r, bad, &resp);
    CHECK(many.error_code() == grpc::StatusCode::INVALID_ARGUMENT);
    CHECK_THAT(many.error_message(), Catch::Contains("at most 25"));
  }
}

}  // namespace
}  // namespace evr::server
