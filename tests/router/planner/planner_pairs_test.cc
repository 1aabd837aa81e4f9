// Plans from a data set with station pairs (exact station-to-station sets by sweeps) are the
// plans from station trees alone: the same stops, charging and times, bit for bit.
#include <memory>
#include <random>
#include <string>

#include <catch2/catch.hpp>

#include "router/base/interrupt.h"
#include "router/import/profile.h"
#include "router/network/speed_levels.h"
#include "router/planner/planner.h"
#include "tests/map_fixtures.h"
#include "tests/router/planner/plan_compare.h"
#include "tests/routing_fixture.h"
#include "tests/test_data.h"

namespace evr {
namespace {

// Random trips under every strategy and both oracles; returns how many plans stop to charge.
int ComparePlans(const RoutingData& with_pairs, const RoutingData& trees_only, uint32_t seed, int trips, double min_kwh,
                 double max_kwh) {
  Planner pairs_planner(with_pairs), trees_planner(trees_only);
  std::mt19937 rng(seed);
  const ZeroOracle zero;
  const testing::HashOracle hash;
  const std::vector<uint32_t> tails = with_pairs.network.ComputeTails();
  int with_stops = 0;
  for (int i = 0; i < trips; ++i) {
    PlanRequest req = testing::RandomTrip(rng, with_pairs.network.node_count(), min_kwh, max_kwh);
    req.with_paths = i % 2 == 0;
    for (Strategy s : testing::kStrategies) {
      for (const WaitingOracle* oracle :
           {static_cast<const WaitingOracle*>(&zero), static_cast<const WaitingOracle*>(&hash)}) {
        req.strategy = s;
        INFO("seed " << seed << " trip " << i << " " << StrategyName(s) << (oracle == &zero ? " zero" : " hash"));
        const absl::StatusOr<Plan> a = pairs_planner.PlanTrip(req, *oracle);
        const absl::StatusOr<Plan> b = trees_planner.PlanTrip(req, *oracle);
        testing::CheckSamePlan(a, b);
        // Equal-cost paths may differ between the searches; each must drive its leg at its cost.
        if (req.with_paths) {
          for (const PlanLeg& leg : a->legs) {
            REQUIRE(testing::ResumPath(with_pairs.network, tails, leg.steps, leg.from_node, leg.to_node) == leg.cost);
          }
        }
        with_stops += a->stops.empty() ? 0 : 1;
      }
    }
  }
  return with_stops;
}

// On random networks seeds first..last: plans with station pairs (100 kWh) and trees of
// `tree_budget_mwh` against plans with 100 kWh trees alone; returns how many plans stop to charge.
int ComparePairsOnRandomNetworks(uint32_t first, uint32_t last, uint64_t tree_budget_mwh) {
  int with_stops = 0;
  for (uint32_t seed = first; seed <= last; ++seed) {
    const RoadNetwork network = testing::RandomNetwork(seed, 10, 10);
    const std::vector<float> caps = SpeedLevelCaps(*BuiltinProfile("autobahn"));
    auto pairs =
        testing::PrepareRouting(network, caps, "planner_pairs" + std::to_string(seed), tree_budget_mwh, 100'000'000);
    auto trees = testing::PrepareRouting(network, caps, "planner_trees" + std::to_string(seed), 100'000'000);
    REQUIRE(pairs != nullptr);
    REQUIRE(trees != nullptr);
    with_stops += ComparePlans(pairs->data, trees->data, seed, 20, 0.4, 2.0);
  }
  return with_stops;
}

TEST_CASE("Planner: station pairs give the plans of station trees on random networks", "[planner][pairs]") {
  CHECK(ComparePairsOnRandomNetworks(41, 43, 100'000'000) > 50);
}

// As on the generated country: pairs for the station legs and trees far smaller than the
// batteries, so most of the ends' legs come from searches (BOA*, backward out of the origin
// where a core makes it the node-pair search). The plans are those of full trees.
TEST_CASE("Planner: small trees with station pairs give the plans of full trees", "[planner][pairs]") {
  CHECK(ComparePairsOnRandomNetworks(45, 46, 300'000) > 30);
}

TEST_CASE("Planner: station pairs give the plans of station trees on the Germany skeleton", "[planner][pairs][real]") {
  EVR_REQUIRE_DATA_FILE(register_csv, "charging/bnetza-ladesaeulenregister-2022-01-01.csv");
  (void)register_csv;
  const testing::RealMap& map = testing::kRealMaps[4];
  const std::optional<RoadNetwork> network = testing::LoadRealMap(map);
  if (!network) {
    WARN("skipped: " << map.file << " not found under EVR_DATA_DIR");
    return;
  }
  const std::vector<float> caps = SpeedLevelCaps(*BuiltinProfile(map.profile));
  auto pairs = testing::PrepareRouting(*network, caps, "planner_pairs_germany", 100'000'000, 100'000'000);
  auto trees = testing::PrepareRouting(*network, caps, "planner_trees_germany", 100'000'000);
  REQUIRE(pairs != nullptr);
  REQUIRE(trees != nullptr);
  CHECK(ComparePlans(pairs->data, trees->data, 6, 6, 20, 40) > 30);
}

// Stops after a given number of polls: a deadline that passes at every possible point of a plan.
class CountdownInterrupt final : public Interrupt {
 public:
  explicit CountdownInterrupt(int checks) : left_(checks) {}
  absl::Status Check() const override {
    return --left_ < 0 ? absl::DeadlineExceededError("countdown") : absl::OkStatus();
  }

 private:
  mutable int left_;
};

TEST_CASE("Planner: a deadline while the legs' paths are found fails the plan, never drops a path",
          "[planner][pairs]") {
  const RoadNetwork network = testing::RandomNetwork(44, 30, 12);
  auto pairs = testing::PrepareRouting(network, {0, 110, 90}, "planner_pairs_deadline", 100'000'000, 100'000'000);
  REQUIRE(pairs != nullptr);
  Planner planner(pairs->data);
  const std::vector<uint32_t> tails = pairs->data.network.ComputeTails();
  std::mt19937 rng(9);
  std::uniform_int_distribution<uint32_t> node(0, pairs->data.network.node_count() - 1);
  int stopped = 0, finished = 0;
  for (int trip = 0; trip < 6; ++trip) {
    PlanRequest req;
    req.origin = node(rng);
    req.destination = node(rng);
    req.vehicle = GenericVehicle(1.0);
    req.with_paths = true;
    for (int checks = 0; checks < 60; ++checks) {
      INFO("trip " << trip << ", deadline after " << checks << " polls");
      const CountdownInterrupt interrupt(checks);
      req.interrupt = &interrupt;
      const absl::StatusOr<Plan> plan = planner.PlanTrip(req, ZeroOracle());
      if (!plan.ok()) {
        CHECK(plan.status().code() == absl::StatusCode::kDeadlineExceeded);
        ++stopped;
        continue;
      }
      ++finished;
      for (const PlanLeg& leg : plan->legs) {
        REQUIRE(testing::ResumPath(pairs->data.network, tails, leg.steps, leg.from_node, leg.to_node) == leg.cost);
      }
    }
  }
  CHECK(stopped > 0);
  CHECK(finished > 0);
}

}  // namespace
}  // namespace evr
