// A leg's search cut at the label of the best route found so far (when the oracle answers
// locally, see WaitingOracle::AnswersLocally) gives the plans of the uncut search: the same
// stops, charging and times, bit for bit, under every strategy, with waits that do not grow with
// the arrival (HashOracle) as well as none, on one speed level and on three.
#include <memory>
#include <random>
#include <span>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "router/import/profile.h"
#include "router/network/speed_levels.h"
#include "router/planner/planner.h"
#include "tests/map_fixtures.h"
#include "tests/router/planner/plan_compare.h"
#include "tests/routing_fixture.h"
#include "tests/test_data.h"

namespace evr {
namespace {

// Another oracle's waits, answering locally or not as told.
class Locality final : public WaitingOracle {
 public:
  Locality(const WaitingOracle& inner, bool local) : inner_(inner), local_(local) {}
  void ExpectedWait(std::span<const WaitQuery> queries, std::span<double> wait_s) const override {
    inner_.ExpectedWait(queries, wait_s);
  }
  size_t PreferredBatch() const override { return inner_.PreferredBatch(); }
  bool AnswersLocally() const override { return local_; }

 private:
  const WaitingOracle& inner_;
  const bool local_;
};

// Random trips under every strategy and both oracles, cut and uncut; returns how many of the
// plans stop to charge. Fails unless some searches were cut by a route's label (only with the
// local oracle).
int CompareCutPlans(const RoutingData& data, uint32_t seed, int trips, double min_kwh, double max_kwh) {
  Planner planner(data), uncut_planner(data);
  for (Planner* p : {&planner, &uncut_planner}) {
    p->set_node_pair_search(ParetoRouter::NodePairSearch::kBoaStar);  // the search the cut stops
  }
  uncut_planner.set_cut_leg_searches(false);
  std::mt19937 rng(seed);
  const ZeroOracle zero;
  const testing::HashOracle hash;
  int with_stops = 0;
  uint64_t cut_searches = 0;
  for (int i = 0; i < trips; ++i) {
    PlanRequest req = testing::RandomTrip(rng, data.network.node_count(), min_kwh, max_kwh);
    req.with_paths = i % 2 == 0;
    for (Strategy s : testing::kStrategies) {
      for (const WaitingOracle* inner :
           {static_cast<const WaitingOracle*>(&zero), static_cast<const WaitingOracle*>(&hash)}) {
        req.strategy = s;
        INFO("seed " << seed << " trip " << i << " " << StrategyName(s) << (inner == &zero ? " zero" : " hash"));
        // Cut by the routes' labels (a local oracle), cut by the least extra only (a remote one),
        // and not cut at all.
        const Locality local(*inner, true), remote(*inner, false);
        const absl::StatusOr<Plan> uncut = uncut_planner.PlanTrip(req, local);
        const absl::StatusOr<Plan> by_labels = planner.PlanTrip(req, local);
        const absl::StatusOr<Plan> by_extra = planner.PlanTrip(req, remote);
        testing::CheckSamePlan(by_labels, uncut);
        testing::CheckSamePlan(by_extra, uncut);
        CHECK(uncut->stats.cut_evaluations == 0);
        CHECK(by_extra->stats.cut_evaluations == 0);
        cut_searches += by_labels->stats.cut_evaluations;
        with_stops += uncut->stops.empty() ? 0 : 1;
      }
    }
  }
  CHECK(cut_searches > 0);
  return with_stops;
}

// Station pairs for the station legs and trees far smaller than the batteries, as on the
// generated country: the origin's and destination's legs come from BOA*, which the cut stops.
std::unique_ptr<testing::PreparedRouting> SmallTrees(const RoadNetwork& network, const std::vector<float>& caps,
                                                     const std::string& name) {
  auto prepared = testing::PrepareRouting(network, caps, name, 300'000, 100'000'000);
  REQUIRE(prepared != nullptr);
  return prepared;
}

TEST_CASE("Planner: legs cut at the best label give the plans of uncut legs on random networks", "[planner][cut]") {
  int with_stops = 0;
  for (uint32_t seed = 61; seed <= 63; ++seed) {
    const RoadNetwork network = testing::RandomNetwork(seed, 10, 10);
    // Three levels: a cut set by one level's route that another's dominates makes them search again.
    for (const std::vector<float>& caps : {std::vector<float>{0}, std::vector<float>{0, 110, 90}}) {
      INFO(caps.size() << " speed levels");
      auto prepared =
          SmallTrees(network, caps, "planner_cut" + std::to_string(seed) + "_" + std::to_string(caps.size()));
      with_stops += CompareCutPlans(prepared->data, seed, 12, 0.4, 2.0);
    }
  }
  CHECK(with_stops > 50);
}

TEST_CASE("Planner: legs cut at the best label give the plans of uncut legs on the Germany skeleton",
          "[planner][cut][real]") {
  const testing::RealMap& map = testing::kRealMaps[4];
  const std::optional<RoadNetwork> network = testing::LoadRealMap(map);
  if (!network) {
    WARN("skipped: " << map.file << " not found under EVR_DATA_DIR");
    return;
  }
  auto prepared = SmallTrees(*network, SpeedLevelCaps(*BuiltinProfile(map.profile)), "planner_cut_germany");
  CHECK(CompareCutPlans(prepared->data, 7, 4, 20, 40) > 20);
}

}  // namespace
}  // namespace evr
