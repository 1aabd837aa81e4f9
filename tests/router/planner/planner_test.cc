// The charging-route planner on hand-drawn networks (where the right plan is known), random
// networks and the real Germany skeleton: every plan must be feasible and add up.
#include "router/planner/planner.h"

#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <random>

#include <catch2/catch.hpp>

#include "router/base/geo.h"
#include "router/network/speed_levels.h"
#include "router/storage/network_io.h"
#include "tests/map_fixtures.h"
#include "tests/router/planner/plan_compare.h"
#include "tests/routing_fixture.h"

namespace evr {
namespace {

constexpr Strategy kStrategies[] = {Strategy::kAdaptive,   Strategy::kMinCharge, Strategy::kCharge80,
                                    Strategy::kFullCharge, Strategy::kFastest,   Strategy::kEconomic};

using Fixture = testing::PreparedRouting;

std::unique_ptr<Fixture> Prepare(const RoadNetwork& network, const std::vector<float>& caps, const std::string& name,
                                 uint64_t tree_budget_mwh = 100'000'000) {
  std::unique_ptr<Fixture> f = testing::PrepareRouting(network, caps, "planner_" + name, tree_budget_mwh);
  REQUIRE(f != nullptr);
  return f;
}

double FixedDistance2(FixedLatLon a, LatLon b) {
  const FixedLatLon fb = ToFixed(b);
  const double dlat = a.lat - fb.lat, dlon = a.lon - fb.lon;
  return dlat * dlat + dlon * dlon;
}

// The road node (not a station's) nearest to p.
uint32_t NearestNode(const RoadNetworkView& n, LatLon p) {
  std::vector<bool> is_station(n.node_count(), false);
  for (uint32_t s : n.station_node) is_station[s] = true;
  uint32_t best = 0;
  double best_d = 1e300;
  for (uint32_t v = 0; v < n.node_count(); ++v) {
    if (is_station[v]) continue;
    if (const double d = FixedDistance2(n.node_coord[v], p); d < best_d) best_d = d, best = v;
  }
  return best;
}

uint32_t NearestStation(const RoadNetworkView& n, LatLon p) {
  uint32_t best = 0;
  double best_d = 1e300;
  for (uint32_t s = 0; s < n.station_count(); ++s) {
    if (const double d = FixedDistance2(n.station_coord[s], p); d < best_d) best_d = d, best = s;
  }
  return best;
}

// Fixed waits per station, zero elsewhere.
class TableOracle final : public WaitingOracle {
 public:
  explicit TableOracle(std::map<uint32_t, double> waits) : waits_(std::move(waits)) {}
  void ExpectedWait(std::span<const WaitQuery> queries, std::span<double> wait_s) const override {
    for (size_t i = 0; i < queries.size(); ++i) {
      const auto it = waits_.find(queries[i].station);
      wait_s[i] = it == waits_.end() ? 0 : it->second;
    }
  }

 private:
  std::map<uint32_t, double> waits_;
};

// Every constraint a plan must meet, checked independently of the planner's bookkeeping.
void CheckFeasible(const RoutingData& data, ParetoRouter& router, const PlanRequest& req, const WaitingOracle& oracle,
                   const Plan& plan) {
  REQUIRE(plan.status == PlanStatus::kOk);
  REQUIRE(plan.legs.size() == plan.stops.size() + 1);
  const ChargingModel model = *ChargingModel::Create(req.vehicle);
  const double cap = req.vehicle.battery_kwh, reserve = req.vehicle.reserve_soc;
  const double eps = 1e-6;
  const uint32_t origin = req.origin_station ? data.network.station_node[*req.origin_station] : req.origin;
  CHECK(plan.legs.front().from_node == origin);
  CHECK(plan.legs.back().to_node == req.destination);
  CHECK(plan.legs.front().departure_s == Approx(req.departure_s));
  CHECK(plan.legs.front().soc_start == Approx(req.vehicle.initial_soc));
  double driving = 0, waiting = 0, charging = 0;
  for (size_t i = 0; i < plan.legs.size(); ++i) {
    const PlanLeg& leg = plan.legs[i];
    INFO("leg " << i);
    // The leg is one of the Pareto routes between its ends, and its energy is that route's.
    bool found = leg.from_node == leg.to_node && leg.cost == Cost{};  // the empty leg before an origin stop
    for (const ParetoRoute& r : router.Routes(leg.from_node, leg.to_node))
      found |= r.cost == leg.cost && r.level == leg.level;
    CHECK(found);
    CHECK(leg.soc_start <= 1 + eps);
    CHECK(leg.soc_end >= reserve - eps);
    CHECK(leg.soc_start - leg.soc_end == Approx(static_cast<double>(leg.cost.energy_mwh) / 1e6 / cap).margin(1e-9));
    CHECK(leg.arrival_s - leg.departure_s == Approx(static_cast<double>(leg.cost.time_ms) / 1000).margin(1e-6));
    driving += static_cast<double>(leg.cost.time_ms) / 1000;
    if (i + 1 < plan.legs.size()) {
      const PlanStop& stop = plan.stops[i];
      const PlanLeg& next = plan.legs[i + 1];
      REQUIRE(stop.station < data.network.station_count());
      CHECK(leg.to_node == data.network.station_node[stop.station]);
      CHECK(next.from_node == leg.to_node);
      CHECK(stop.arrival_s == Approx(leg.arrival_s));
      CHECK(stop.soc_in == Approx(leg.soc_end).margin(1e-12));
      CHECK(stop.soc_out == Approx(next.soc_start).margin(1e-12));
      CHECK(stop.soc_out >= stop.soc_in - eps);
      CHECK(stop.soc_out <= std::max(stop.soc_in, req.vehicle.end_soc) + eps);
      CHECK(stop.charge_s ==
            Approx(model.SecondsToCharge(stop.soc_in, stop.soc_out, data.network.station_max_kw[stop.station]))
                .margin(1e-6));
      const WaitQuery q{stop.station, stop.arrival_s};
      double want_wait = -1;
      oracle.ExpectedWait({&q, 1}, {&want_wait, 1});
      CHECK(stop.wait_s == Approx(want_wait));
      CHECK(stop.departure_s == Approx(stop.arrival_s + stop.wait_s + stop.charge_s));
      CHECK(next.departure_s == Approx(stop.departure_s));
      waiting += stop.wait_s;
      charging += stop.charge_s;
    }
  }
  CHECK(plan.driving_s == Approx(driving));
  CHECK(plan.waiting_s == Approx(waiting).margin(1e-6));
  CHECK(plan.charging_s == Approx(charging).margin(1e-6));
  CHECK(plan.total_s == Approx(driving + waiting + charging));
  CHECK(plan.arrival_s == Approx(req.departure_s + plan.total_s));
}

// A straight motorway west to east at latitude 49, from lon 8.0 (A) to lon 9.0 (C, ~73 km), with
// a midpoint B at 8.5, and stations placed by the caller.
RoadNetwork Line(const std::vector<StationInput>& stations, std::vector<std::pair<double, double>> spurs = {}) {
  RoadInput in;
  const uint32_t a = in.AddNode({49.0, 8.0}), b = in.AddNode({49.0, 8.5}), c = in.AddNode({49.0, 9.0});
  in.AddWay({a, b}, RoadClass::kMotorway, Direction::kBoth, 130);
  in.AddWay({b, c}, RoadClass::kMotorway, Direction::kBoth, 130);
  for (const auto& [lat, lon] : spurs) {  // a side road from B
    const uint32_t s = in.AddNode({lat, lon});
    in.AddWay({b, s}, RoadClass::kPrimary, Direction::kBoth, 80);
  }
  const Profile profile = *BuiltinProfile("autobahn");
  absl::StatusOr<RoadNetwork> n = BuildNetwork(in, stations, profile, PaperEnergyModel(), {}, nullptr);
  REQUIRE(n.ok());
  return *std::move(n);
}

PlanRequest Request(const RoadNetworkView& n, double battery_kwh, Strategy strategy = Strategy::kAdaptive) {
  PlanRequest req;
  req.origin = NearestNode(n, {49.0, 8.0});
  req.destination = NearestNode(n, {49.0, 9.0});
  req.departure_s = 1000;
  req.vehicle = GenericVehicle(battery_kwh);
  req.strategy = strategy;
  return req;
}

const std::vector<float>& Caps() {
  static const std::vector<float> caps = SpeedLevelCaps(*BuiltinProfile("autobahn"));
  return caps;
}

TEST_CASE("Planner: a direct drive when the battery suffices", "[planner]") {
  const RoadNetwork network = Line({{"b", "", "", {49.001, 8.5}, 2, 50}});
  auto f = Prepare(network, Caps(), "direct");
  Planner planner(f->data);
  ParetoRouter router(f->data);
  for (Strategy s : kStrategies) {
    INFO(StrategyName(s));
    const PlanRequest req = Request(f->data.network, 40, s);
    absl::StatusOr<Plan> plan = planner.PlanTrip(req, ZeroOracle());
    REQUIRE(plan.ok());
    CheckFeasible(f->data, router, req, ZeroOracle(), *plan);
    CHECK(plan->stops.empty());
    const std::vector<ParetoRoute> routes = router.Routes(req.origin, req.destination);
    REQUIRE(routes.size() > 1);  // the speed levels trade time for energy
    CHECK(plan->legs[0].cost == (s == Strategy::kEconomic ? routes.back().cost : routes.front().cost));
  }
}

TEST_CASE("Planner: a trip that needs one stop", "[planner]") {
  const RoadNetwork network = Line({{"b", "", "", {49.001, 8.5}, 2, 50}});
  auto f = Prepare(network, Caps(), "one_stop");
  Planner planner(f->data);
  ParetoRouter router(f->data);
  for (Strategy s : kStrategies) {
    INFO(StrategyName(s));
    const PlanRequest req = Request(f->data.network, 9, s);  // ~73 km need ~12 kWh at 130 km/h
    absl::StatusOr<Plan> plan = planner.PlanTrip(req, ZeroOracle());
    REQUIRE(plan.ok());
    REQUIRE(plan->status == PlanStatus::kOk);
    CheckFeasible(f->data, router, req, ZeroOracle(), *plan);
    REQUIRE(plan->stops.size() == 1);
    CHECK(plan->stops[0].charge_s > 0);
    if (s == Strategy::kFullCharge) CHECK(plan->stops[0].soc_out == Approx(req.vehicle.end_soc));
    if (s == Strategy::kCharge80) CHECK(plan->stops[0].soc_out >= 0.8 - 1e-9);
    if (s == Strategy::kMinCharge) CHECK(plan->legs[1].soc_end == Approx(0).margin(1e-6));
  }
  // Min charge charges least; full charge most.
  // A larger battery that starts half full, so that "just enough" stays below SOC 0.8.
  auto charge = [&](Strategy s) {
    PlanRequest req = Request(f->data.network, 14, s);
    req.vehicle.initial_soc = 0.5;
    absl::StatusOr<Plan> plan = planner.PlanTrip(req, ZeroOracle());
    REQUIRE(plan.ok());
    CheckFeasible(f->data, router, req, ZeroOracle(), *plan);
    REQUIRE(plan->stops.size() == 1);
    return plan->charging_s;
  };
  CHECK(charge(Strategy::kMinCharge) < charge(Strategy::kCharge80));
  CHECK(charge(Strategy::kCharge80) < charge(Strategy::kFullCharge));
}

TEST_CASE("Planner: an empty car on a station's own node charges there", "[planner]") {
  // Its budget is 0 mWh, which still reaches the station it stands on (a zero-cost edge).
  const RoadNetwork network = Line({{"b", "", "", {49.001, 8.5}, 2, 50}});
  auto f = Prepare(network, Caps(), "empty_at_station");
  Planner planner(f->data);
  ParetoRouter router(f->data);
  PlanRequest req = Request(f->data.network, 20);
  req.origin = f->data.network.station_node[0];
  req.vehicle.initial_soc = 0;
  absl::StatusOr<Plan> plan = planner.PlanTrip(req, ZeroOracle());
  REQUIRE(plan.ok());
  INFO(plan->reason);
  REQUIRE(plan->status == PlanStatus::kOk);
  CheckFeasible(f->data, router, req, ZeroOracle(), *plan);
  REQUIRE(plan->stops.size() == 1);
  CHECK(plan->stops[0].station == 0);
  CHECK(plan->stops[0].charge_s > 0);
}

TEST_CASE("Planner: a slower route that saves charging time wins (brute force over one stop)", "[planner]") {
  // At a 22 kW station the energy 130 km/h costs over 110 km/h takes longer to charge than the
  // time it saves, so the last leg should not be the fastest route.
  const RoadNetwork network = Line({{"slow", "", "", {49.001, 8.5}, 2, 22}});
  auto f = Prepare(network, Caps(), "slower_wins");
  Planner planner(f->data);
  ParetoRouter router(f->data);
  for (Strategy s : {Strategy::kAdaptive, Strategy::kMinCharge}) {
    INFO(StrategyName(s));
    PlanRequest req = Request(f->data.network, 14, s);
    req.vehicle.initial_soc = 0.5;
    absl::StatusOr<Plan> plan = planner.PlanTrip(req, ZeroOracle());
    REQUIRE(plan.ok());
    CheckFeasible(f->data, router, req, ZeroOracle(), *plan);
    REQUIRE(plan->stops.size() == 1);
    const ChargingModel model = *ChargingModel::Create(req.vehicle);
    const uint32_t station = plan->stops[0].station;
    const uint32_t station_node = f->data.network.station_node[station];
    const double kw = f->data.network.station_max_kw[station];
    const double cap = req.vehicle.battery_kwh;
    // Brute force: every pair of Pareto routes, charging just enough for the second.
    auto total = [&](const Cost& first, const Cost& second) {
      const double soc = req.vehicle.initial_soc - static_cast<double>(first.energy_mwh) / 1e6 / cap;
      const double need = static_cast<double>(second.energy_mwh) / 1e6 / cap;
      if (soc < 0 || need > req.vehicle.end_soc) return 1e300;
      return static_cast<double>(first.time_ms + second.time_ms) / 1000 +
             model.SecondsToCharge(soc, std::max(soc, need), kw);
    };
    const std::vector<ParetoRoute> first = router.Routes(req.origin, station_node);
    const std::vector<ParetoRoute> second = router.Routes(station_node, req.destination);
    double best = 1e300, best_given_first = 1e300;
    for (const ParetoRoute& a : first) {
      for (const ParetoRoute& b : second) {
        best = std::min(best, total(a.cost, b.cost));
        if (a.cost == plan->legs[0].cost) best_given_first = std::min(best_given_first, total(a.cost, b.cost));
      }
    }
    CHECK(plan->total_s >= best - 1e-3);
    CHECK(plan->total_s == Approx(best_given_first).margin(1e-3));
    CHECK(plan->legs[1].cost != second.front().cost);
  }
}

TEST_CASE("Planner: a detour to a station without a queue beats a busy one", "[planner]") {
  // "busy" sits on the motorway at B; "free" at the end of a 3 km side road from B.
  const RoadNetwork network =
      Line({{"busy", "", "", {49.0005, 8.5}, 2, 50}, {"free", "", "", {49.027, 8.5}, 2, 50}}, {{49.027, 8.5}});
  auto f = Prepare(network, Caps(), "detour");
  const uint32_t busy = NearestStation(f->data.network, {49.0005, 8.5});
  const uint32_t quiet = NearestStation(f->data.network, {49.027, 8.5});
  REQUIRE(busy != quiet);
  Planner planner(f->data);
  ParetoRouter router(f->data);
  const PlanRequest req = Request(f->data.network, 9);
  // Without queues the station on the motorway wins; with an hour's queue there, the detour.
  absl::StatusOr<Plan> zero = planner.PlanTrip(req, ZeroOracle());
  REQUIRE(zero.ok());
  CheckFeasible(f->data, router, req, ZeroOracle(), *zero);
  REQUIRE(zero->stops.size() == 1);
  CHECK(zero->stops[0].station == busy);
  const TableOracle oracle({{busy, 3600.0}});
  absl::StatusOr<Plan> queued = planner.PlanTrip(req, oracle);
  REQUIRE(queued.ok());
  CheckFeasible(f->data, router, req, oracle, *queued);
  REQUIRE(queued->stops.size() == 1);
  CHECK(queued->stops[0].station == quiet);
  CHECK(queued->waiting_s == 0);
  CHECK(queued->total_s < zero->total_s + 3600);
  CHECK(queued->stats.oracle_queries > 0);
}

TEST_CASE("Planner: adaptive keeps charging only while the next station is slower", "[planner]") {
  // A -- first (lon 8.33) -- second (lon 8.66) -- C: with 6 kWh each ~24 km hop fits, two do not,
  // so both stations are needed.
  for (const bool fast_first : {true, false}) {
    INFO((fast_first ? "150 kW then 22 kW" : "22 kW then 150 kW"));
    const double first_kw = fast_first ? 150 : 22, second_kw = fast_first ? 22 : 150;
    const RoadNetwork network =
        Line({{"first", "", "", {49.0005, 8.33}, 2, first_kw}, {"second", "", "", {49.0005, 8.66}, 2, second_kw}});
    auto f = Prepare(network, Caps(), fast_first ? "fast_first" : "slow_first");
    const uint32_t first = NearestStation(f->data.network, {49.0005, 8.33});
    Planner planner(f->data);
    ParetoRouter router(f->data);
    const PlanRequest req = Request(f->data.network, 6);
    absl::StatusOr<Plan> plan = planner.PlanTrip(req, ZeroOracle());
    REQUIRE(plan.ok());
    CheckFeasible(f->data, router, req, ZeroOracle(), *plan);
    REQUIRE(plan->stops.size() == 2);
    REQUIRE(plan->stops[0].station == first);
    if (fast_first) {
      // Charging at 150 kW goes on until the CV taper falls to 22 kW: 1 - 0.2 * 22 / 150.
      CHECK(plan->stops[0].soc_out == Approx(1 - 0.2 * 22.0 / 150.0).margin(1e-6));
    } else {
      // The next station is faster: charge just enough to get there.
      CHECK(plan->legs[1].soc_end == Approx(0).margin(1e-6));
    }
  }
}

TEST_CASE("Planner: unreachable trips say why and end", "[planner]") {
  SECTION("no station in range") {
    const RoadNetwork network = Line({});
    auto f = Prepare(network, Caps(), "no_station");
    Planner planner(f->data);
    absl::StatusOr<Plan> plan = planner.PlanTrip(Request(f->data.network, 5), ZeroOracle());
    REQUIRE(plan.ok());
    CHECK(plan->status == PlanStatus::kUnreachable);
    CHECK_THAT(plan->reason, Catch::Contains("no charging station within range"));
    CHECK(plan->legs.empty());
  }
  SECTION("a gap the battery cannot bridge") {
    // A station 15 km from A; from there 58 km to C need ~10 kWh, more than a 5 kWh battery.
    const RoadNetwork network = Line({{"near", "", "", {49.0005, 8.2}, 2, 50}});
    auto f = Prepare(network, Caps(), "gap");
    Planner planner(f->data);
    absl::StatusOr<Plan> plan = planner.PlanTrip(Request(f->data.network, 5), ZeroOracle());
    REQUIRE(plan.ok());
    CHECK(plan->status == PlanStatus::kUnreachable);
    CHECK_THAT(plan->reason, Catch::Contains("no sequence of charging stops"));
    CHECK(plan->stats.expanded == 2);  // the origin and the one station
  }
  SECTION("bad input is an error, not a plan") {
    const RoadNetwork network = Line({});
    auto f = Prepare(network, Caps(), "bad");
    Planner planner(f->data);
    PlanRequest req = Request(f->data.network, 5);
    req.destination = f->data.network.node_count();
    CHECK(absl::IsInvalidArgument(planner.PlanTrip(req, ZeroOracle()).status()));
    req = Request(f->data.network, -1);
    CHECK(absl::IsInvalidArgument(planner.PlanTrip(req, ZeroOracle()).status()));
  }
}

using testing::HashOracle;

TEST_CASE("Planner: every plan is feasible on random networks", "[planner]") {
  int ok = 0, with_stops = 0;
  for (uint32_t seed = 1; seed <= 4; ++seed) {
    const RoadNetwork network = testing::RandomNetwork(seed, 10, 8);
    std::vector<float> caps = SpeedLevelCaps(*BuiltinProfile("autobahn"));
    auto f = Prepare(network, caps, "random" + std::to_string(seed));
    Planner planner(f->data);
    ParetoRouter router(f->data);
    std::mt19937 rng(seed);
    std::uniform_int_distribution<uint32_t> node(0, f->data.network.node_count() - 1);
    std::uniform_real_distribution<double> battery(0.4, 3.0);
    const HashOracle oracle;
    for (int i = 0; i < 25; ++i) {
      PlanRequest req;
      req.origin = node(rng);
      req.destination = node(rng);
      req.departure_s = 3600.0 * (i % 24);
      req.vehicle = GenericVehicle(battery(rng));
      req.vehicle.reserve_soc = i % 3 == 0 ? 0.1 : 0.0;
      req.vehicle.initial_soc = i % 2 == 0 ? 1.0 : 0.6;
      req.with_paths = i % 5 == 0;
      req.lazy = i % 4 != 1;  // the eager evaluation too
      for (Strategy s : kStrategies) {
        req.strategy = s;
        INFO("seed " << seed << " trip " << i << " " << StrategyName(s));
        absl::StatusOr<Plan> plan = planner.PlanTrip(req, oracle);
        REQUIRE(plan.ok());
        if (req.origin == req.destination) {
          CHECK(plan->status == PlanStatus::kOk);
          CHECK(plan->legs.empty());
          CHECK(plan->total_s == 0);
          continue;
        }
        if (plan->status != PlanStatus::kOk) {
          CHECK(!plan->reason.empty());
          continue;
        }
        CheckFeasible(f->data, router, req, oracle, *plan);
        ++ok;
        with_stops += plan->stops.empty() ? 0 : 1;
        if (req.with_paths) {
          for (const PlanLeg& leg : plan->legs) CHECK((leg.from_node == leg.to_node || !leg.steps.empty()));
        }
      }
    }
  }
  CHECK(ok > 100);
  CHECK(with_stops > 20);
}

TEST_CASE("Planner: lazy evaluation finds plans as good as the eager one", "[planner]") {
  // Without waits every estimate (least time and least energy together) is a lower bound of the
  // exact edge weight, so lazy A* must end with the same cost as evaluating every edge exactly.
  int compared = 0, fewer = 0;
  for (uint32_t seed = 11; seed <= 13; ++seed) {
    const RoadNetwork network = testing::RandomNetwork(seed, 10, 10);
    auto f = Prepare(network, Caps(), "lazy" + std::to_string(seed));
    Planner planner(f->data);
    std::mt19937 rng(seed);
    std::uniform_int_distribution<uint32_t> node(0, f->data.network.node_count() - 1);
    std::uniform_real_distribution<double> battery(0.4, 2.0);
    for (int i = 0; i < 30; ++i) {
      PlanRequest req;
      req.origin = node(rng);
      req.destination = node(rng);
      req.vehicle = GenericVehicle(battery(rng));
      for (Strategy s : kStrategies) {
        req.strategy = s;
        INFO("seed " << seed << " trip " << i << " " << StrategyName(s));
        req.lazy = true;
        const absl::StatusOr<Plan> lazy = planner.PlanTrip(req, ZeroOracle());
        req.lazy = false;
        const absl::StatusOr<Plan> eager = planner.PlanTrip(req, ZeroOracle());
        REQUIRE(lazy.ok());
        REQUIRE(eager.ok());
        REQUIRE(lazy->status == eager->status);
        if (lazy->status != PlanStatus::kOk) continue;
        CHECK(lazy->total_s == Approx(eager->total_s).epsilon(1e-9).margin(1e-6));
        ++compared;
        fewer += lazy->stats.exact_evaluations < eager->stats.exact_evaluations ? 1 : 0;
      }
    }
  }
  CHECK(compared > 100);
  CHECK(fewer > 0);
}

// An oracle that asks for batches of lazy edges, as a remote one does; it counts its calls.
template <typename Base>
class Batching final : public WaitingOracle {
 public:
  explicit Batching(size_t batch) : batch_(batch) {}
  void ExpectedWait(std::span<const WaitQuery> queries, std::span<double> wait_s) const override {
    ++calls_;
    base_.ExpectedWait(queries, wait_s);
  }
  size_t PreferredBatch() const override { return batch_; }
  uint64_t calls() const { return calls_; }

 private:
  Base base_;
  size_t batch_;
  mutable uint64_t calls_ = 0;
};

TEST_CASE("Planner: batched lazy evaluation keeps plans optimal and feasible with fewer oracle calls", "[planner]") {
  int compared = 0, fewer_calls = 0, more_evaluations = 0;
  uint64_t calls_one = 0, calls_many = 0;
  for (uint32_t seed = 21; seed <= 23; ++seed) {
    const RoadNetwork network = testing::RandomNetwork(seed, 10, 10);
    auto f = Prepare(network, Caps(), "batch" + std::to_string(seed));
    Planner planner(f->data);
    ParetoRouter router(f->data);
    std::mt19937 rng(seed);
    std::uniform_int_distribution<uint32_t> node(0, f->data.network.node_count() - 1);
    std::uniform_real_distribution<double> battery(0.4, 2.0);
    for (int i = 0; i < 30; ++i) {
      PlanRequest req;
      req.origin = node(rng);
      req.destination = node(rng);
      req.departure_s = 1800.0 * i;
      req.vehicle = GenericVehicle(battery(rng));
      for (Strategy s : kStrategies) {
        req.strategy = s;
        INFO("seed " << seed << " trip " << i << " " << StrategyName(s));
        // Without waits the batched search must reach the eager (exact) optimum.
        req.lazy = false;
        const absl::StatusOr<Plan> eager = planner.PlanTrip(req, ZeroOracle());
        req.lazy = true;
        const Batching<ZeroOracle> zero16(16);
        const absl::StatusOr<Plan> batched = planner.PlanTrip(req, zero16);
        REQUIRE(eager.ok());
        REQUIRE(batched.ok());
        REQUIRE(batched->status == eager->status);
        if (eager->status != PlanStatus::kOk) continue;
        CHECK(batched->total_s == Approx(eager->total_s).epsilon(1e-9).margin(1e-6));
        ++compared;
        // With waits: still feasible, and no more oracle calls than one edge per call.
        const Batching<HashOracle> one(1), many(16);
        const absl::StatusOr<Plan> p1 = planner.PlanTrip(req, one);
        const absl::StatusOr<Plan> p16 = planner.PlanTrip(req, many);
        REQUIRE(p1.ok());
        REQUIRE(p16.ok());
        REQUIRE(p16->status == PlanStatus::kOk);
        CHECK(many.calls() == p16->stats.oracle_batches);
        // Not per plan: with waits the estimates are no lower bounds, so a batched search may
        // take another path and, rarely, one call more.
        calls_one += one.calls();
        calls_many += many.calls();
        fewer_calls += many.calls() < one.calls() ? 1 : 0;
        CheckFeasible(f->data, router, req, many, *p16);
        more_evaluations += p16->stats.exact_evaluations > p1->stats.exact_evaluations ? 1 : 0;
      }
    }
  }
  CHECK(compared > 100);
  CHECK(fewer_calls > 20);
  CHECK(more_evaluations > 0);
  WARN("oracle calls: " << calls_one << " one edge per call, " << calls_many << " 16 per call");
  CHECK(calls_many < calls_one);
}

TEST_CASE("Planner: 300-500 km trips on the Germany skeleton are feasible for each strategy", "[planner][real]") {
  EVR_REQUIRE_DATA_FILE(roads, "roads/de-etisplus-impact-graph.graphml");
  (void)roads;
  EVR_REQUIRE_DATA_FILE(register_csv, "charging/bnetza-ladesaeulenregister-2022-01-01.csv");
  (void)register_csv;
  const testing::RealMap& map = testing::kRealMaps[4];
  const std::optional<RoadNetwork> network = testing::LoadRealMap(map);
  REQUIRE(network.has_value());
  REQUIRE(network->station_count() > 100);
  auto f = Prepare(*network, SpeedLevelCaps(*BuiltinProfile(map.profile)), "germany");
  const RoadNetworkView& n = f->data.network;
  Planner planner(f->data);
  ParetoRouter router(f->data);
  std::mt19937 rng(42);
  std::uniform_int_distribution<uint32_t> node(0, n.node_count() - 1);
  std::vector<bool> is_station(n.node_count(), false);
  for (uint32_t s : n.station_node) is_station[s] = true;
  auto coord = [&](uint32_t v) {
    return LatLon{n.node_coord[v].lat / kCoordinateScale, n.node_coord[v].lon / kCoordinateScale};
  };
  int trips = 0, stops = 0;
  while (trips < 20) {
    const uint32_t a = node(rng), b = node(rng);
    if (is_station[a] || is_station[b]) continue;
    const double km = HaversineM(coord(a), coord(b)) / 1000;
    if (km < 300 || km > 500) continue;
    ++trips;
    for (Strategy s : kStrategies) {
      PlanRequest req;
      req.origin = a;
      req.destination = b;
      req.departure_s = 8 * 3600;
      req.vehicle = GenericVehicle(30);
      req.strategy = s;
      INFO("trip " << a << " -> " << b << " (" << km << " km) " << StrategyName(s));
      absl::StatusOr<Plan> plan = planner.PlanTrip(req, ZeroOracle());
      REQUIRE(plan.ok());
      INFO(plan->reason);
      CheckFeasible(f->data, router, req, ZeroOracle(), *plan);
      CHECK(!plan->stops.empty());  // 300 km straight line is beyond 30 kWh
      stops += static_cast<int>(plan->stops.size());
    }
  }
  CHECK(stops > 0);
}

TEST_CASE("Planner: plans on Heidelberg with a small battery are feasible for each strategy", "[planner][real]") {
  EVR_REQUIRE_DATA_FILE(pbf, "osm/heidelberg-ors.osm.pbf");
  (void)pbf;
  const testing::RealMap& map = testing::kRealMaps[1];
  const std::optional<RoadNetwork> network = testing::LoadRealMap(map);
  REQUIRE(network.has_value());
  if (network->station_count() == 0) {
    WARN("skipped: no stations (BNetzA register missing)");
    return;
  }
  auto f = Prepare(*network, SpeedLevelCaps(*BuiltinProfile(map.profile)), "heidelberg");
  Planner planner(f->data);
  ParetoRouter router(f->data);
  std::mt19937 rng(7);
  std::uniform_int_distribution<uint32_t> node(0, f->data.network.node_count() - 1);
  int ok = 0, with_stops = 0;
  for (int i = 0; i < 20; ++i) {
    PlanRequest req;
    req.origin = node(rng);
    req.destination = node(rng);
    req.vehicle = GenericVehicle(1.5);  // a few km of range, so that stops are needed
    for (Strategy s : kStrategies) {
      req.strategy = s;
      INFO("trip " << req.origin << " -> " << req.destination << " " << StrategyName(s));
      absl::StatusOr<Plan> plan = planner.PlanTrip(req, HashOracle());
      REQUIRE(plan.ok());
      if (req.origin == req.destination) continue;
      if (plan->status != PlanStatus::kOk) {
        CHECK(!plan->reason.empty());
        continue;
      }
      CheckFeasible(f->data, router, req, HashOracle(), *plan);
      ++ok;
      with_stops += plan->stops.empty() ? 0 : 1;
    }
  }
  CHECK(ok > 0);
  CHECK(with_stops > 0);
}

}  // namespace
}  // namespace evr

namespace evr {
namespace {

TEST_CASE("Planner: a trip that starts at a station may charge there first or drive on", "[planner]") {
  // Stations at A (where the car stands) and at B; A -> C needs ~12 kWh, A -> B ~6 kWh.
  const RoadNetwork network = Line({{"a", "", "", {49.001, 8.0}, 2, 50}, {"b", "", "", {49.001, 8.5}, 2, 50}});
  auto f = Prepare(network, Caps(), "origin_station");
  const RoadNetworkView& n = f->data.network;
  const uint32_t a = NearestStation(n, {49.001, 8.0}), b = NearestStation(n, {49.001, 8.5});
  Planner planner(f->data);
  ParetoRouter router(f->data);
  auto plan_from_a = [&](double soc, const WaitingOracle& oracle) {
    PlanRequest req = Request(n, 14);
    req.origin = 0;  // ignored: the station's node is used
    req.origin_station = a;
    req.vehicle.initial_soc = soc;
    absl::StatusOr<Plan> plan = planner.PlanTrip(req, oracle);
    REQUIRE(plan.ok());
    CheckFeasible(f->data, router, req, oracle, *plan);
    return *plan;
  };
  {
    // Too little to reach B: it must charge where it stands, right away, after A's wait.
    const TableOracle oracle({{a, 600.0}});
    const Plan plan = plan_from_a(0.1, oracle);
    REQUIRE(!plan.stops.empty());
    CHECK(plan.stops[0].station == a);
    CHECK(plan.stops[0].arrival_s == Approx(1000));
    CHECK(plan.stops[0].wait_s == Approx(600));
    CHECK(plan.legs[0].from_node == plan.legs[0].to_node);
    CHECK(plan.legs[0].cost == Cost{});
  }
  {
    // Enough to reach B, and A has an hour's queue: it drives on and charges at B.
    const TableOracle oracle({{a, 3600.0}});
    const Plan plan = plan_from_a(0.6, oracle);
    REQUIRE(plan.stops.size() == 1);
    CHECK(plan.stops[0].station == b);
    CHECK(plan.legs[0].from_node == n.station_node[a]);
    CHECK(plan.legs[0].from_node != plan.legs[0].to_node);
  }
  {
    // Full: no stop at all.
    const Plan plan = plan_from_a(1.0, ZeroOracle());
    CHECK(plan.stops.empty());
    CHECK(plan.legs.size() == 1);
  }
  PlanRequest bad = Request(n, 14);
  bad.origin_station = n.station_count();
  CHECK(planner.PlanTrip(bad, ZeroOracle()).status().code() == absl::StatusCode::kInvalidArgument);
}

TEST_CASE("Planner: excluded stations are never used", "[planner]") {
  const RoadNetwork network = Line({{"slow", "", "", {49.001, 8.5}, 2, 22}, {"fast", "", "", {48.999, 8.5}, 2, 150}});
  auto f = Prepare(network, Caps(), "excluded");
  const RoadNetworkView& n = f->data.network;
  const uint32_t slow = NearestStation(n, {49.001, 8.5}), fast = NearestStation(n, {48.999, 8.5});
  REQUIRE(slow != fast);
  Planner planner(f->data);
  ParetoRouter router(f->data);
  PlanRequest req = Request(n, 9);
  absl::StatusOr<Plan> plan = planner.PlanTrip(req, ZeroOracle());
  REQUIRE(plan.ok());
  REQUIRE(plan->stops.size() == 1);
  CHECK(plan->stops[0].station == fast);  // 150 kW charges faster than 22 kW
  req.station_excluded.assign(n.station_count(), false);
  req.station_excluded[fast] = true;
  plan = planner.PlanTrip(req, ZeroOracle());
  REQUIRE(plan.ok());
  CheckFeasible(f->data, router, req, ZeroOracle(), *plan);
  REQUIRE(plan->stops.size() == 1);
  CHECK(plan->stops[0].station == slow);
  req.station_excluded[slow] = true;
  plan = planner.PlanTrip(req, ZeroOracle());
  REQUIRE(plan.ok());
  CHECK(plan->status == PlanStatus::kUnreachable);
  CHECK(!plan->reason.empty());
  req.station_excluded.resize(1);
  CHECK(planner.PlanTrip(req, ZeroOracle()).status().code() == absl::StatusCode::kInvalidArgument);
}

// Stops the search at the given poll.
class CountingInterrupt final : public Interrupt {
 public:
  explicit CountingInterrupt(int allowed) : allowed_(allowed) {}
  absl::Status Check() const override {
    return polls_++ < allowed_ ? absl::OkStatus() : absl::DeadlineExceededError("test deadline");
  }
  int polls() const { return polls_; }

 private:
  int allowed_;
  mutable int polls_ = 0;
};

TEST_CASE("Planner: an interrupt stops the search with its status", "[planner]") {
  const RoadNetwork network = testing::RandomNetwork(5, 10, 8);
  auto f = Prepare(network, Caps(), "interrupt");
  Planner planner(f->data);
  std::mt19937 rng(5);
  std::uniform_int_distribution<uint32_t> node(0, f->data.network.node_count() - 1);
  int stopped = 0, same = 0;
  std::uniform_real_distribution<double> battery(0.4, 1.0);
  for (int i = 0; i < 150; ++i) {
    PlanRequest req;
    req.origin = node(rng);
    req.destination = node(rng);
    req.vehicle = GenericVehicle(battery(rng));
    const absl::StatusOr<Plan> free_run = planner.PlanTrip(req, ZeroOracle());
    REQUIRE(free_run.ok());
    if (free_run->status != PlanStatus::kOk || free_run->stops.empty()) continue;
    const CountingInterrupt never(1 << 30);
    req.interrupt = &never;
    const absl::StatusOr<Plan> polled = planner.PlanTrip(req, ZeroOracle());
    REQUIRE(polled.ok());
    CHECK(never.polls() > 0);
    CHECK(polled->total_s == free_run->total_s);
    same += polled->total_s == free_run->total_s;
    const CountingInterrupt at_once(0);
    req.interrupt = &at_once;
    const absl::StatusOr<Plan> cut = planner.PlanTrip(req, ZeroOracle());
    CHECK(cut.status().code() == absl::StatusCode::kDeadlineExceeded);
    stopped += cut.status().code() == absl::StatusCode::kDeadlineExceeded;
  }
  CHECK(stopped > 5);
  CHECK(same == stopped);
}

}  // namespace
}  // namespace evr
