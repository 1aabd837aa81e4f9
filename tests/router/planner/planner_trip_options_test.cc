// Issue #18's trip options in the planner core: SOC targets, the stop overhead and the
// consumption extras, each against a hand computation or a slower, obviously right way.
#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <set>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "router/base/geo.h"
#include "router/network/speed_levels.h"
#include "router/planner/planner.h"
#include "tests/map_fixtures.h"
#include "tests/router/planner/plan_compare.h"
#include "tests/routing_fixture.h"

namespace evr {
namespace {

using Fixture = testing::PreparedRouting;

const std::vector<float>& Caps() {
  static const std::vector<float> caps = SpeedLevelCaps(*BuiltinProfile("autobahn"));
  return caps;
}

std::unique_ptr<Fixture> Prepare(const RoadNetwork& network, const std::string& name) {
  std::unique_ptr<Fixture> f = testing::PrepareRouting(network, Caps(), "trip_options_" + name);
  REQUIRE(f != nullptr);
  return f;
}

PlanRequest LineRequest(const RoadNetworkView& n, double battery_kwh, Strategy strategy) {
  PlanRequest req;
  req.origin = testing::RoadNodeNear(n, {49.0, 8.0});
  req.destination = testing::RoadNodeNear(n, {49.0, 9.0});
  req.departure_s = 1000;
  req.vehicle = GenericVehicle(battery_kwh);
  req.strategy = strategy;
  return req;
}

Plan MustPlan(Planner& planner, const PlanRequest& req, const WaitingOracle& oracle = ZeroOracle()) {
  absl::StatusOr<Plan> plan = planner.PlanTrip(req, oracle);
  REQUIRE(plan.ok());
  INFO(plan->reason);
  REQUIRE(plan->status == PlanStatus::kOk);
  return *std::move(plan);
}

TEST_CASE("Trip options: stop_overhead_s adds n_stops x overhead to a fixed plan", "[planner][trip]") {
  // One station (one stop) and two stations 24 km apart with a 6 kWh car (two stops): the stop
  // sequence cannot change, so the overhead must add exactly n x overhead.
  const RoadNetwork one = testing::MotorwayLine({{"b", "", "", {49.001, 8.5}, 2, 50}});
  const RoadNetwork two =
      testing::MotorwayLine({{"first", "", "", {49.0005, 8.33}, 2, 50}, {"second", "", "", {49.0005, 8.66}, 2, 150}});
  for (const auto& [network, battery, stops] : {std::tuple{&one, 9.0, 1}, std::tuple{&two, 6.0, 2}}) {
    auto f = Prepare(*network, "overhead" + std::to_string(stops));
    Planner planner(f->data);
    for (Strategy s : testing::kStrategies) {
      INFO(StrategyName(s) << ", " << stops << " stop(s)");
      PlanRequest req = LineRequest(f->data.network, battery, s);
      const Plan base = MustPlan(planner, req);
      REQUIRE(base.stops.size() == static_cast<size_t>(stops));
      req.stop_overhead_s = 300;
      const Plan with = MustPlan(planner, req);
      REQUIRE(with.stops.size() == base.stops.size());
      CHECK(with.total_s == Approx(base.total_s + stops * 300.0).margin(1e-6));
      CHECK(with.overhead_s == Approx(stops * 300.0));
      CHECK(with.charging_s == Approx(base.charging_s).margin(1e-6));
      for (size_t i = 0; i < with.stops.size(); ++i) {
        const PlanStop& st = with.stops[i];
        CHECK(st.station == base.stops[i].station);
        CHECK(st.overhead_s == 300);
        CHECK(st.departure_s == Approx(st.arrival_s + st.wait_s + 300 + st.charge_s));
        CHECK(with.legs[i + 1].departure_s == Approx(st.departure_s));
        CHECK(st.arrival_s == Approx(base.stops[i].arrival_s + 300.0 * static_cast<double>(i)).margin(1e-6));
      }
    }
  }
  // A direct drive has no stop, so no overhead.
  auto f = Prepare(one, "overhead_direct");
  Planner planner(f->data);
  PlanRequest req = LineRequest(f->data.network, 40, Strategy::kAdaptive);
  const Plan base = MustPlan(planner, req);
  req.stop_overhead_s = 3600;
  const Plan with = MustPlan(planner, req);
  CHECK(with.stops.empty());
  CHECK(with.total_s == base.total_s);
  req.stop_overhead_s = -1;
  CHECK(planner.PlanTrip(req, ZeroOracle()).status().code() == absl::StatusCode::kInvalidArgument);
  req.stop_overhead_s = std::nan("");
  CHECK(planner.PlanTrip(req, ZeroOracle()).status().code() == absl::StatusCode::kInvalidArgument);
}

TEST_CASE("Trip options: min_arrival_soc, min_charger_arrival_soc and end_soc bound the plan", "[planner][trip]") {
  const RoadNetwork network = testing::MotorwayLine({{"b", "", "", {49.001, 8.5}, 2, 50}});
  auto f = Prepare(network, "soc_targets");
  Planner planner(f->data);
  const RoadNetworkView& n = f->data.network;

  SECTION("min_arrival_soc: min charge arrives with exactly that much") {
    // 40 kWh drives A -> C directly (at most ~18.5 kWh at 130 km/h, ~11.8 at 90); arriving with
    // 0.8 forces a stop at B, and min charge then charges just enough: the last leg ends at 0.8
    // (+ the planner's slack).
    PlanRequest req = LineRequest(n, 40, Strategy::kMinCharge);
    CHECK(MustPlan(planner, req).stops.empty());
    req.vehicle.min_arrival_soc = 0.8;
    const Plan plan = MustPlan(planner, req);
    REQUIRE(plan.stops.size() == 1);
    CHECK(plan.legs.back().soc_end == Approx(0.8).margin(1e-6));
    // A target the first leg alone meets keeps the direct drive.
    req.vehicle.min_arrival_soc = 0.5;
    const Plan direct = MustPlan(planner, req);
    CHECK(direct.stops.empty());
    CHECK(direct.legs.back().soc_end >= 0.5);
  }
  SECTION("min_arrival_soc above end_soc cannot be reached: unreachable with the reason") {
    PlanRequest req = LineRequest(n, 40, Strategy::kAdaptive);
    req.vehicle.min_arrival_soc = 0.995;  // a stop charges to 0.99 at most, the trip uses ~0.3
    absl::StatusOr<Plan> plan = planner.PlanTrip(req, ZeroOracle());
    REQUIRE(plan.ok());
    CHECK(plan->status == PlanStatus::kUnreachable);
    CHECK_THAT(plan->reason, Catch::Contains("min_arrival_soc 0.995"));
  }
  SECTION("min_charger_arrival_soc: the stop is reached with at least that much, or not at all") {
    // 9 kWh: A -> B (36.5 km) uses 5.9 kWh at 90 km/h (SOC 1 -> 0.34), 7.4 at 110; one stop
    // at B is needed. 0.3 at B leaves only 90 km/h; 0.5 nothing.
    PlanRequest req = LineRequest(n, 9, Strategy::kAdaptive);
    REQUIRE(MustPlan(planner, req).stops.size() == 1);
    req.vehicle.min_charger_arrival_soc = 0.3;
    const Plan ok = MustPlan(planner, req);
    REQUIRE(ok.stops.size() == 1);
    CHECK(ok.stops[0].soc_in >= 0.3);
    req.vehicle.min_charger_arrival_soc = 0.5;
    absl::StatusOr<Plan> none = planner.PlanTrip(req, ZeroOracle());
    REQUIRE(none.ok());
    CHECK(none->status == PlanStatus::kUnreachable);
    CHECK_THAT(none->reason, Catch::Contains("min_charger_arrival_soc"));
  }
  SECTION("end_soc: no stop charges beyond it; too low a one makes the trip unreachable") {
    PlanRequest req = LineRequest(n, 9, Strategy::kFullCharge);
    req.vehicle.end_soc = 0.8;
    const Plan plan = MustPlan(planner, req);
    REQUIRE(plan.stops.size() == 1);
    CHECK(plan.stops[0].soc_out == Approx(0.8));
    req.vehicle.end_soc = 0.4;  // B -> C needs ~0.67 of 9 kWh
    absl::StatusOr<Plan> none = planner.PlanTrip(req, ZeroOracle());
    REQUIRE(none.ok());
    CHECK(none->status == PlanStatus::kUnreachable);
  }
  SECTION("bad values are InvalidArgument") {
    for (double bad : {-0.1, 1.5, std::nan("")}) {
      PlanRequest req = LineRequest(n, 9, Strategy::kAdaptive);
      req.vehicle.min_arrival_soc = bad;
      CHECK(planner.PlanTrip(req, ZeroOracle()).status().code() == absl::StatusCode::kInvalidArgument);
      req = LineRequest(n, 9, Strategy::kAdaptive);
      req.vehicle.min_charger_arrival_soc = bad;
      CHECK(planner.PlanTrip(req, ZeroOracle()).status().code() == absl::StatusCode::kInvalidArgument);
    }
  }
}

TEST_CASE("Trip options: aux power raises a fixed route's energy by a x T", "[planner][trip]") {
  const RoadNetwork network = testing::MotorwayLine({{"b", "", "", {49.001, 8.5}, 2, 50}});
  auto f = Prepare(network, "aux_direct");
  Planner planner(f->data);
  // The fastest route stays on the Pareto set whatever the extras (nothing is faster), so the
  // fastest strategy's direct drive keeps its route and its energy becomes f E + a T.
  PlanRequest req = LineRequest(f->data.network, 80, Strategy::kFastest);
  const Plan base = MustPlan(planner, req);
  REQUIRE(base.legs.size() == 1);
  const Cost raw = base.legs[0].cost;
  for (const auto& [aux_kw, factor] : {std::pair{2.5, 1.0}, std::pair{0.0, 1.3}, std::pair{6.0, 0.8}}) {
    INFO("aux " << aux_kw << " kW, factor " << factor);
    req.vehicle.aux_power_kw = aux_kw;
    req.vehicle.consumption_factor = factor;
    const Plan plan = MustPlan(planner, req);
    REQUIRE(plan.legs.size() == 1);
    CHECK(plan.legs[0].cost.time_ms == raw.time_ms);
    // By hand: kW x h = kWh, and 1 kWh = 1e6 mWh.
    const double want_mwh =
        factor * static_cast<double>(raw.energy_mwh) + aux_kw * static_cast<double>(raw.time_ms) / 3.6e6 * 1e6;
    CHECK(static_cast<double>(plan.legs[0].cost.energy_mwh) == Approx(want_mwh).margin(0.5));
    CHECK(plan.legs[0].soc_start - plan.legs[0].soc_end == Approx(want_mwh / 1e6 / 80).margin(1e-8));
  }
  for (const auto& [aux_kw, factor] : {std::pair{-1.0, 1.0}, std::pair{std::nan(""), 1.0}, std::pair{0.0, 0.0},
                                       std::pair{0.0, -1.0}, std::pair{0.0, HUGE_VAL}}) {
    req.vehicle.aux_power_kw = aux_kw;
    req.vehicle.consumption_factor = factor;
    CHECK(planner.PlanTrip(req, ZeroOracle()).status().code() == absl::StatusCode::kInvalidArgument);
  }
}

// The network with every arc alternative's energy replaced by factor E + T (with aux_power_kw
// 3.6 kW, a T in ms adds T mWh exactly, so integer sums stay exact), alternatives that became
// dominated on their arc dropped (the network's invariant).
RoadNetwork WithExtrasInArcs(const RoadNetwork& in, uint32_t factor) {
  RoadNetwork out = in;
  out.alternative_speed_kmh.clear();
  out.alternative_time_ms.clear();
  out.alternative_energy_mwh.clear();
  out.first_alternative.assign(1, 0);
  for (uint32_t a = 0; a < in.arc_count(); ++a) {
    EnergyMwh least = ~EnergyMwh{0};
    for (uint32_t i = in.first_alternative[a]; i < in.first_alternative[a + 1]; ++i) {
      const EnergyMwh e = factor * in.alternative_energy_mwh[i] + in.alternative_time_ms[i];
      if (e >= least) continue;
      least = e;
      out.alternative_speed_kmh.push_back(in.alternative_speed_kmh[i]);
      out.alternative_time_ms.push_back(in.alternative_time_ms[i]);
      out.alternative_energy_mwh.push_back(e);
    }
    out.first_alternative.push_back(static_cast<uint32_t>(out.alternative_time_ms.size()));
    out.energy_mwh[a] = factor * in.energy_mwh[a] + in.time_ms[a];
  }
  return out;
}

TEST_CASE("Trip options: consumption extras plan as a network whose arcs carry them", "[planner][trip]") {
  // The slow, obviously right way: bake f E + a T into every arc and prepare that network (its
  // own CHs, trees and Pareto sets), then plan with the plain car. The fast way adjusts the
  // precomputed B(v) sets per request. Both must give the same plans.
  int compared = 0, with_stops = 0;
  for (uint32_t seed = 1; seed <= 3; ++seed) {
    const RoadNetwork network = testing::RandomNetwork(seed, 10, 8);
    for (uint32_t factor : {1u, 2u}) {
      INFO("seed " << seed << ", factor " << factor);
      const std::string name = std::to_string(seed) + "_" + std::to_string(factor);
      auto plain = Prepare(network, "extras_plain" + name);
      auto baked = Prepare(WithExtrasInArcs(network, factor), "extras_baked" + name);
      Planner fast(plain->data), slow(baked->data);
      std::mt19937 rng(seed);
      std::uniform_int_distribution<uint32_t> node(0, network.node_count() - 1);
      std::uniform_real_distribution<double> battery(0.6, 4.0);
      for (int i = 0; i < 15; ++i) {
        PlanRequest req;
        req.origin = node(rng);
        req.destination = node(rng);
        req.vehicle = GenericVehicle(battery(rng));
        for (Strategy s : {Strategy::kAdaptive, Strategy::kMinCharge, Strategy::kEconomic}) {
          INFO("trip " << req.origin << " -> " << req.destination << " " << StrategyName(s));
          req.strategy = s;
          const absl::StatusOr<Plan> want = slow.PlanTrip(req, ZeroOracle());
          PlanRequest with = req;
          with.vehicle.aux_power_kw = 3.6;
          with.vehicle.consumption_factor = factor;
          const absl::StatusOr<Plan> got = fast.PlanTrip(with, ZeroOracle());
          testing::CheckSamePlan(got, want);
          ++compared;
          with_stops += want.ok() && !want->stops.empty();
        }
      }
    }
  }
  CHECK(compared > 0);
  CHECK(with_stops > 10);
}

// The trip's legs and stops are the parts' in order, with the via as a stop between them.
void CheckChained(const Plan& trip, const Plan& first, const Plan& second, const Via& via) {
  REQUIRE(trip.stops.size() == first.stops.size() + 1 + second.stops.size());
  REQUIRE(trip.legs.size() == trip.stops.size() + 1);
  const PlanStop& at = trip.stops[first.stops.size()];
  CHECK(at.via == 0);
  CHECK(at.dwell_s == via.dwell_s);
  CHECK(at.arrival_s == Approx(first.arrival_s));
  CHECK(at.departure_s == Approx(at.arrival_s + at.dwell_s + at.wait_s + at.overhead_s + at.charge_s));
  for (size_t i = 0; i < first.stops.size(); ++i) CHECK(trip.stops[i].station == first.stops[i].station);
  for (size_t i = 0; i < second.stops.size(); ++i) {
    CHECK(trip.stops[first.stops.size() + 1 + i].station == second.stops[i].station);
  }
  CHECK(trip.total_s == Approx(first.total_s + via.dwell_s + second.total_s).margin(1e-6));
  CHECK(trip.total_s ==
        Approx(trip.driving_s + trip.waiting_s + trip.charging_s + trip.overhead_s + trip.dwell_s).margin(1e-6));
  for (size_t i = 0; i + 1 < trip.legs.size(); ++i) {
    CHECK(trip.legs[i].soc_end == Approx(trip.stops[i].soc_in).margin(1e-12));
    CHECK(trip.legs[i + 1].soc_start == Approx(trip.stops[i].soc_out).margin(1e-12));
    CHECK(trip.legs[i + 1].departure_s == Approx(trip.stops[i].departure_s));
  }
}

TEST_CASE("Trip options: a via costs what the two sub-trips cost", "[planner][trip][vias]") {
  int chained = 0, with_stops = 0;
  for (uint32_t seed = 1; seed <= 3; ++seed) {
    const RoadNetwork network = testing::RandomNetwork(seed, 10, 8);
    auto f = Prepare(network, "vias" + std::to_string(seed));
    Planner planner(f->data);
    ParetoRouter router(f->data);
    std::mt19937 rng(seed);
    std::uniform_int_distribution<uint32_t> node(0, network.node_count() - 1);
    std::uniform_real_distribution<double> battery(0.6, 3.0);
    for (int i = 0; i < 20; ++i) {
      PlanRequest req;
      req.origin = node(rng);
      req.destination = node(rng);
      req.departure_s = 5000;
      req.vehicle = GenericVehicle(battery(rng));
      const Via via{node(rng), std::nullopt, 600};
      req.vias = {via};
      INFO("trip " << req.origin << " -> " << via.node << " -> " << req.destination);
      const absl::StatusOr<Plan> trip = planner.PlanTrip(req, ZeroOracle());
      REQUIRE(trip.ok());
      // The slow way: the two sub-trips, the second from where and when the first arrives.
      PlanRequest first_req = req;
      first_req.vias.clear();
      first_req.destination = via.node;
      const absl::StatusOr<Plan> first = planner.PlanTrip(first_req, ZeroOracle());
      REQUIRE(first.ok());
      if (first->status != PlanStatus::kOk) {
        CHECK(trip->status == PlanStatus::kUnreachable);
        continue;
      }
      PlanRequest second_req = first_req;
      second_req.origin = via.node;
      second_req.destination = req.destination;
      second_req.departure_s = first->arrival_s + via.dwell_s;
      if (!first->legs.empty()) second_req.vehicle.initial_soc = std::max(0.0, first->legs.back().soc_end);
      const absl::StatusOr<Plan> second = planner.PlanTrip(second_req, ZeroOracle());
      REQUIRE(second.ok());
      // Unreachable from where the first arrives: the planner may plan the first part again to
      // arrive with more, so the trip is no longer the plain chain.
      if (second->status != PlanStatus::kOk) continue;
      REQUIRE(trip->status == PlanStatus::kOk);
      CheckChained(*trip, *first, *second, via);
      ++chained;
      with_stops += trip->stops.size() > 1;
    }
  }
  CHECK(chained >= 15);  // 20 of the 60 trips here
  CHECK(with_stops > 5);

  // By hand on the line: a big battery and the fastest strategy drive each part's fastest route,
  // so a via costs T(A, via) + dwell + T(via, C), which is at least T(A, C).
  const RoadNetwork line = testing::MotorwayLine({});
  auto f = Prepare(line, "vias_line");
  Planner planner(f->data);
  ParetoRouter router(f->data);
  PlanRequest req = LineRequest(f->data.network, 200, Strategy::kFastest);
  const uint32_t b = testing::RoadNodeNear(f->data.network, {49.0, 8.5});
  req.vias = {{b, std::nullopt, 900}};
  const Plan trip = MustPlan(planner, req);
  const double want = static_cast<double>(router.Routes(req.origin, b).front().cost.time_ms +
                                          router.Routes(b, req.destination).front().cost.time_ms) /
                          1000 +
                      900;
  CHECK(trip.total_s == Approx(want).margin(1e-6));
  CHECK(trip.total_s >= static_cast<double>(router.Routes(req.origin, req.destination).front().cost.time_ms) / 1000);
  REQUIRE(trip.stops.size() == 1);
  CHECK(trip.stops[0].station == PlanStop::kNoStation);
  CHECK(trip.stops[0].charge_s == 0);
}

TEST_CASE("Trip options: a via at a station can serve as the stop", "[planner][trip][vias]") {
  const RoadNetwork network = testing::MotorwayLine({{"b", "", "", {49.001, 8.5}, 2, 50}});
  auto f = Prepare(network, "via_station");
  Planner planner(f->data);
  for (Strategy s : testing::kStrategies) {
    INFO(StrategyName(s));
    PlanRequest req = LineRequest(f->data.network, 9, s);  // one stop needed, B is the only station
    req.vias = {{0, 0, 300}};
    const Plan trip = MustPlan(planner, req);
    REQUIRE(trip.stops.size() == 1);
    const PlanStop& stop = trip.stops[0];
    CHECK(stop.via == 0);
    CHECK(stop.station == 0);
    CHECK(stop.dwell_s == 300);
    CHECK(stop.charge_s > 0);
    CHECK(stop.soc_out > stop.soc_in);
    CHECK(stop.departure_s == Approx(stop.arrival_s + 300 + stop.wait_s + stop.charge_s));
    CHECK(trip.legs.size() == 2);
    CHECK(trip.legs[1].soc_end >= -1e-9);
  }
  PlanRequest bad = LineRequest(f->data.network, 9, Strategy::kAdaptive);
  for (const Via& via :
       {Via{0, 7, 0}, Via{1u << 30, std::nullopt, 0}, Via{0, std::nullopt, -1}, Via{0, std::nullopt, std::nan("")}}) {
    bad.vias = {via};
    CHECK(planner.PlanTrip(bad, ZeroOracle()).status().code() == absl::StatusCode::kInvalidArgument);
  }
}

std::vector<uint32_t> StationsOf(const Plan& plan) {
  std::vector<uint32_t> stations;
  for (const PlanStop& stop : plan.stops) stations.push_back(stop.station);
  std::sort(stations.begin(), stations.end());
  stations.erase(std::unique(stations.begin(), stations.end()), stations.end());
  return stations;
}

TEST_CASE("Trip options: alternatives charge elsewhere, sorted by total time", "[planner][trip][alternatives]") {
  SECTION("by hand: the busy station on the motorway, else the detour") {
    RoadInput in;
    const uint32_t a = in.AddNode({49.0, 8.0}), b = in.AddNode({49.0, 8.5}), c = in.AddNode({49.0, 9.0});
    const uint32_t side = in.AddNode({49.027, 8.5});
    in.AddWay({a, b}, RoadClass::kMotorway, Direction::kBoth, 130);
    in.AddWay({b, c}, RoadClass::kMotorway, Direction::kBoth, 130);
    in.AddWay({b, side}, RoadClass::kPrimary, Direction::kBoth, 80);
    const std::vector<StationInput> stations = {{"busy", "", "", {49.0005, 8.5}, 2, 50},
                                                {"free", "", "", {49.027, 8.5}, 2, 50}};
    absl::StatusOr<RoadNetwork> network =
        BuildNetwork(in, stations, *BuiltinProfile("autobahn"), PaperEnergyModel(), {}, nullptr);
    REQUIRE(network.ok());
    auto f = Prepare(*network, "alternatives_detour");
    Planner planner(f->data);
    PlanRequest req = LineRequest(f->data.network, 9, Strategy::kAdaptive);
    const Plan alone = MustPlan(planner, req);
    req.alternatives = 3;
    const Plan plan = MustPlan(planner, req);
    CHECK(plan.total_s == alone.total_s);  // the main plan does not change
    REQUIRE(plan.stops.size() == 1);
    // Only two stations, each enough alone: one alternative, at the other one.
    REQUIRE(plan.alternatives.size() == 1);
    const Plan& alt = plan.alternatives[0];
    REQUIRE(alt.stops.size() == 1);
    CHECK(alt.stops[0].station != plan.stops[0].station);
    CHECK(alt.total_s > plan.total_s);  // the detour costs time
    PlanRequest without = req;
    without.alternatives = 0;
    without.station_excluded.assign(f->data.network.station_count(), false);
    without.station_excluded[plan.stops[0].station] = true;
    CHECK(alt.total_s == MustPlan(planner, without).total_s);
  }
  SECTION("random networks: distinct station sets, sorted, the first the best single exclusion") {
    int with_alternatives = 0;
    for (uint32_t seed = 1; seed <= 3; ++seed) {
      const RoadNetwork network = testing::RandomNetwork(seed, 10, 8);
      auto f = Prepare(network, "alternatives" + std::to_string(seed));
      Planner planner(f->data);
      std::mt19937 rng(seed);
      std::uniform_int_distribution<uint32_t> node(0, network.node_count() - 1);
      std::uniform_real_distribution<double> battery(0.5, 2.0);
      for (int i = 0; i < 15; ++i) {
        PlanRequest req;
        req.origin = node(rng);
        req.destination = node(rng);
        req.vehicle = GenericVehicle(battery(rng));
        req.alternatives = 3;
        INFO("trip " << req.origin << " -> " << req.destination);
        const absl::StatusOr<Plan> plan = planner.PlanTrip(req, testing::HashOracle());
        REQUIRE(plan.ok());
        if (plan->status != PlanStatus::kOk) continue;
        CHECK(plan->alternatives.size() <= 3);
        std::set<std::vector<uint32_t>> sets = {StationsOf(*plan)};
        for (size_t k = 0; k < plan->alternatives.size(); ++k) {
          CHECK(plan->alternatives[k].status == PlanStatus::kOk);
          CHECK(sets.insert(StationsOf(plan->alternatives[k])).second);
          if (k > 0) CHECK(plan->alternatives[k - 1].total_s <= plan->alternatives[k].total_s);
        }
        // The slow way for the first: every single station of the plan excluded in turn (a
        // station set that shows up twice counts the first time, as in the planner).
        double best = HUGE_VAL;
        std::set<std::vector<uint32_t>> seen = {StationsOf(*plan)};
        for (uint32_t s : StationsOf(*plan)) {
          PlanRequest without = req;
          without.alternatives = 0;
          without.station_excluded.assign(f->data.network.station_count(), false);
          without.station_excluded[s] = true;
          const absl::StatusOr<Plan> other = planner.PlanTrip(without, testing::HashOracle());
          REQUIRE(other.ok());
          if (other->status == PlanStatus::kOk && seen.insert(StationsOf(*other)).second) {
            best = std::min(best, other->total_s);
          }
        }
        if (best == HUGE_VAL) {
          CHECK(plan->alternatives.empty());
        } else {
          REQUIRE(!plan->alternatives.empty());
          CHECK(plan->alternatives[0].total_s <= best);
          ++with_alternatives;
        }
      }
    }
    CHECK(with_alternatives >= 4);  // 5 of the 45 trips here
  }
}

}  // namespace
}  // namespace evr
