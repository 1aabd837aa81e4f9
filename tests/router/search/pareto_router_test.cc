#include "router/search/pareto_router.h"

#include <random>

#include <catch2/catch.hpp>

#include "router/import/profile.h"
#include "router/network/speed_levels.h"
#include "tests/map_fixtures.h"
#include "tests/routing_fixture.h"

namespace evr {
namespace {

// Node-to-node routes by BOA* (with the CHs' bounds) and by the Pareto CH are the reference's,
// levels included, and BOA*'s paths drive their costs.
void CheckNodePairs(const RoadNetwork& network, const std::vector<float>& caps, const std::string& name, int pairs,
                    uint64_t budget) {
  auto f = testing::PrepareRouting(network, caps, name, 0);
  REQUIRE(f);
  ParetoRouter boa(f->data), ch(f->data);
  boa.set_node_pair_search(ParetoRouter::NodePairSearch::kBoaStar);
  ch.set_node_pair_search(ParetoRouter::NodePairSearch::kParetoCh);
  CHECK(boa.UsesBoaStar());
  CHECK(!ch.UsesBoaStar());
  const RoadNetworkView n = View(network);
  std::vector<LevelNetwork> levels;
  for (float cap : caps) levels.emplace_back(n, cap);
  const std::vector<uint32_t> tails = n.ComputeTails();
  std::mt19937 rng(8);
  std::uniform_int_distribution<uint32_t> node(0, n.node_count() - 1);
  size_t points = 0;
  uint32_t s = 0, t = 0;
  for (int i = 0; i < pairs; ++i) {
    // Every third pair keeps the target of the one before, every fourth the source: the cached
    // bounds must fit them.
    if (i % 4 != 3) s = node(rng);
    if (i % 3 != 2) t = node(rng);
    INFO(name << ": " << s << " -> " << t << ", budget " << budget);
    const std::vector<ParetoRoute> got = boa.Routes(s, t, budget, 0, /*with_paths=*/true);
    const auto want = testing::CostsAndLevels(ReferenceParetoRoutes(levels, s, t, budget));
    REQUIRE(testing::CostsAndLevels(got) == want);
    REQUIRE(testing::CostsAndLevels(ch.Routes(s, t, budget)) == want);
    // Backward from the target, bounds from the source (kept for the next pairs from it).
    REQUIRE(testing::CostsAndLevels(boa.RoutesFromSource(s, t, budget)) == want);
    REQUIRE(testing::CostsAndLevels(ch.RoutesFromSource(s, t, budget)) == want);
    for (const ParetoRoute& r : got) REQUIRE(testing::ResumPath(n, tails, r.steps, s, t) == r.cost);
    points += got.size();
  }
  CHECK(points > 0);
}

TEST_CASE("Pareto router: BOA* and the Pareto CH give the reference sets on random networks", "[router]") {
  for (uint32_t seed = 1; seed <= 4; ++seed) {
    const RoadNetwork n = testing::RandomNetwork(seed, 12, 4);
    CheckNodePairs(n, {0, 110, 90}, "router_random" + std::to_string(seed), 60,
                   seed % 2 == 0 ? 3'000'000 : kInfDistance);
  }
}

TEST_CASE("Pareto router: BOA* and the Pareto CH give the reference sets on the real maps", "[router][real]") {
  testing::ForEachRealMap([](const testing::RealMap& map, const RoadNetwork& n) {
    CheckNodePairs(n, SpeedLevelCaps(*BuiltinProfile(map.profile)), "router_real", 30, 40'000'000);
  });
}

TEST_CASE("Pareto router: an interrupt stops BOA* with its status", "[router]") {
  const RoadNetwork n = testing::RandomNetwork(3, 40, 2);  // thousands of labels corner to corner
  auto f = testing::PrepareRouting(n, {0, 110, 90}, "router_interrupt", 0);
  REQUIRE(f);
  ParetoRouter router(f->data);
  router.set_node_pair_search(ParetoRouter::NodePairSearch::kBoaStar);
  DeadlineInterrupt past(std::chrono::steady_clock::now() - std::chrono::seconds(1));
  router.set_interrupt(&past);
  // Long enough to pass a poll: the far corners of the grid.
  const std::vector<ParetoRoute> routes = router.Routes(0, n.node_count() - 1);
  CHECK(routes.empty());
  CHECK(router.interrupted().code() == absl::StatusCode::kDeadlineExceeded);
  router.set_interrupt(nullptr);
  CHECK(!router.Routes(0, n.node_count() - 1).empty());
  CHECK(router.interrupted().ok());
}

}  // namespace
}  // namespace evr
