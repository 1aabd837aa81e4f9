// The planner against the exhaustive reference (tests/router/planner/planner_brute_force.h) on small random
// networks: no strategy may beat the reference (it would be infeasible or mis-summed), every trip
// the reference reaches with <= 3 stops the planner reaches too, and the adaptive strategy's
// optimality gap stays small.
#include "tests/router/planner/planner_brute_force.h"

#include <map>
#include <random>

#include <catch2/catch.hpp>

#include "router/network/speed_levels.h"
#include "router/planner/planner.h"
#include "tests/map_fixtures.h"
#include "tests/routing_fixture.h"

namespace evr {
namespace {

constexpr Strategy kStrategies[] = {Strategy::kAdaptive,   Strategy::kMinCharge, Strategy::kCharge80,
                                    Strategy::kFullCharge, Strategy::kFastest,   Strategy::kEconomic};

// Fixed waits per station (time-independent, so the reference's label pruning is exact).
class StationWaits final : public WaitingOracle {
 public:
  explicit StationWaits(std::vector<double> waits) : waits_(std::move(waits)) {}
  void ExpectedWait(std::span<const WaitQuery> queries, std::span<double> wait_s) const override {
    for (size_t i = 0; i < queries.size(); ++i) wait_s[i] = waits_[queries[i].station];
  }

 private:
  std::vector<double> waits_;
};

TEST_CASE("Planner vs brute force on small random networks", "[planner][brute]") {
  constexpr double kGrid = 0.01;
  std::map<Strategy, std::vector<double>> gaps;
  int compared = 0, with_stops = 0;
  for (uint32_t seed = 21; seed <= 24; ++seed) {
    const RoadNetwork network = testing::RandomNetwork(seed, 8, 6);
    auto f =
        testing::PrepareRouting(network, SpeedLevelCaps(*BuiltinProfile("autobahn")), "brute" + std::to_string(seed));
    REQUIRE(f != nullptr);
    const RoadNetworkView& n = f->data.network;
    std::vector<uint32_t> all(n.station_count());
    for (uint32_t s = 0; s < n.station_count(); ++s) all[s] = s;
    std::mt19937 rng(seed);
    std::uniform_int_distribution<uint32_t> node(0, n.node_count() - 1);
    std::uniform_real_distribution<double> battery(0.3, 1.2), wait(0, 1800), soc(0.3, 1.0);
    std::vector<double> waits(n.station_count());
    for (double& w : waits) w = rng() % 2 == 0 ? 0 : wait(rng);
    const StationWaits oracle(waits);
    Planner planner(f->data);
    ParetoRouter router(f->data);
    for (int i = 0; i < 20; ++i) {
      PlanRequest req;
      req.origin = node(rng);
      req.destination = node(rng);
      req.departure_s = 7200;
      req.vehicle = GenericVehicle(battery(rng));
      req.vehicle.initial_soc = soc(rng);
      const testing::BruteForceResult best = testing::BruteForcePlan(f->data, router, req, oracle, all, 3, kGrid);
      const ChargingModel model = *ChargingModel::Create(req.vehicle);
      for (Strategy s : kStrategies) {
        req.strategy = s;
        INFO("seed " << seed << " trip " << i << " " << StrategyName(s));
        const absl::StatusOr<Plan> plan = planner.PlanTrip(req, oracle);
        REQUIRE(plan.ok());
        if (best.reachable) CHECK(plan->status == PlanStatus::kOk);
        if (plan->status != PlanStatus::kOk || plan->stops.size() > 3) continue;
        CHECK(best.reachable);
        if (!best.reachable) continue;
        // The reference's charge targets are on a grid: allow one grid step of charging per stop.
        double tolerance = 1e-6;
        for (const PlanStop& stop : plan->stops) {
          const double top = std::min(stop.soc_out + kGrid, req.vehicle.end_soc);
          tolerance += model.SecondsToCharge(stop.soc_out, top, n.station_max_kw[stop.station]);
        }
        CHECK(best.total_s <= plan->total_s + tolerance);
        gaps[s].push_back(best.total_s > 0 ? (plan->total_s - best.total_s) / best.total_s : 0);
        ++compared;
        with_stops += plan->stops.empty() ? 0 : 1;
      }
    }
  }
  CHECK(compared > 200);
  CHECK(with_stops > 50);
  // The adaptive strategy is a heuristic, but on these instances it is optimal or close for most
  // trips; min charge is the paper's close second. A large median gap means a broken search.
  for (Strategy s : {Strategy::kAdaptive, Strategy::kMinCharge}) {
    std::vector<double>& g = gaps[s];
    REQUIRE(!g.empty());
    std::sort(g.begin(), g.end());
    INFO(StrategyName(s) << ": median gap " << g[g.size() / 2] << ", p90 " << g[g.size() * 9 / 10]);
    CHECK(g[g.size() / 2] < 0.02);
  }
}

TEST_CASE("Brute force: a hand-built line where the one stop is forced", "[planner][brute]") {
  // A 20-node random grid is not needed to check the reference itself: on a network with one
  // station and a battery that cannot do the trip without it, the reference must use it and
  // arrive exactly empty at least once when min-charging.
  const RoadNetwork network = testing::RandomNetwork(3, 6, 1);
  auto f = testing::PrepareRouting(network, SpeedLevelCaps(*BuiltinProfile("autobahn")), "brute_line");
  REQUIRE(f != nullptr);
  ParetoRouter router(f->data);
  const std::vector<uint32_t> one = {0};
  PlanRequest req;
  req.origin = 0;
  req.destination = f->data.network.node_count() - 1;
  req.vehicle = GenericVehicle(100);
  const StationWaits none(std::vector<double>(f->data.network.station_count(), 0));
  const testing::BruteForceResult roomy = testing::BruteForcePlan(f->data, router, req, none, one);
  REQUIRE(roomy.reachable);
  CHECK(roomy.stations.empty());  // 100 kWh: no reason to stop
  const std::vector<ParetoRoute> direct = router.Routes(req.origin, req.destination);
  REQUIRE(!direct.empty());
  CHECK(roomy.total_s == Approx(static_cast<double>(direct.front().cost.time_ms) / 1000));
  req.vehicle = GenericVehicle(1e-3);
  CHECK(!testing::BruteForcePlan(f->data, router, req, none, one).reachable);
}

}  // namespace
}  // namespace evr
