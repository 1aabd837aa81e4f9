#include "router/search/pareto_ch.h"

#include <random>

#include <catch2/catch.hpp>

#include "router/network/speed_levels.h"
#include "router/precompute/pareto_ch_build.h"
#include "router/search/reference_search.h"
#include "router/storage/routing_sections.h"
#include "tests/map_fixtures.h"

namespace evr {
namespace {

std::vector<Cost> Costs(const std::vector<ParetoPath>& paths) {
  std::vector<Cost> c;
  for (const ParetoPath& p : paths) c.push_back(p.cost);
  return c;
}

using testing::ResumPath;

void CheckAgainstReference(const RoadNetworkView& n, int pairs, uint32_t seed, uint64_t budget = kInfDistance) {
  ParetoChBuildStats stats;
  const ParetoChData ch = BuildParetoCh(n, {}, &stats);
  REQUIRE(CheckParetoCh(View(ch)).empty());
  ParetoChQuery query(View(ch));
  const std::vector<uint32_t> tails = n.ComputeTails();
  std::mt19937 rng(seed);
  std::uniform_int_distribution<uint32_t> node(0, n.node_count() - 1);
  size_t points = 0;
  for (int i = 0; i < pairs; ++i) {
    const uint32_t s = node(rng), t = node(rng);
    INFO("pair " << i << ": " << s << " -> " << t << ", core " << stats.core_nodes);
    const std::vector<ParetoPath> want = ReferenceParetoSearch(n, s, t, budget);
    const std::vector<Cost> got = query.Run(s, t, budget);
    REQUIRE(got == Costs(want));
    points += got.size();
    for (size_t k = 0; k < got.size(); ++k) REQUIRE(ResumPath(n, tails, query.Path(k), s, t) == got[k]);
    for (const ParetoPath& p : want) REQUIRE(ResumPath(n, tails, p.steps, s, t) == p.cost);
    // The same answer from the two search trees and their sumset.
    const SearchTree forward = query.ForwardTree(s, budget);
    const SearchTree backward = query.BackwardTree(t, budget);
    std::vector<std::pair<uint32_t, uint32_t>> origins;
    REQUIRE(CombineTrees(View(forward), View(backward), budget, &origins) == got);
    for (size_t k = 0; k < origins.size(); ++k) {
      std::vector<PathStep> steps = UnpackTreePath(View(ch), View(forward), origins[k].first, true);
      const std::vector<PathStep> back = UnpackTreePath(View(ch), View(backward), origins[k].second, false);
      steps.insert(steps.end(), back.begin(), back.end());
      REQUIRE(ResumPath(n, tails, steps, s, t) == got[k]);
    }
  }
  CHECK(points > static_cast<size_t>(pairs));  // the criteria conflict: more than one point per pair
}

TEST_CASE("Pareto CH: exactly the reference Pareto sets on random networks", "[pareto]") {
  for (uint32_t seed = 1; seed <= 25; ++seed) {
    const RoadNetwork n = testing::RandomNetwork(seed, 7 + static_cast<int>(seed % 4));
    CheckAgainstReference(View(n), 30, seed);
  }
}

TEST_CASE("Pareto CH: an energy budget cuts the sets exactly like the reference", "[pareto]") {
  for (uint32_t seed = 40; seed <= 45; ++seed) {
    const RoadNetwork n = testing::RandomNetwork(seed, 9);
    CheckAgainstReference(View(n), 30, seed, /*budget=*/1'500'000);  // 1.5 kWh
  }
}

TEST_CASE("Pareto CH: a forced core still answers exactly", "[pareto]") {
  const RoadNetwork n = testing::RandomNetwork(77, 10);
  ParetoChBuildOptions options;
  options.min_core_fraction = 0.3;  // 30 % of the nodes stay uncontracted
  ParetoChBuildStats stats;
  const ParetoChData ch = BuildParetoCh(View(n), options, &stats);
  CHECK(stats.core_nodes >= 25);
  CHECK(stats.core_arcs > 0);
  ParetoChQuery query(View(ch));
  std::mt19937 rng(3);
  std::uniform_int_distribution<uint32_t> node(0, n.node_count() - 1);
  for (int i = 0; i < 50; ++i) {
    const uint32_t s = node(rng), t = node(rng);
    REQUIRE(query.Run(s, t) == Costs(ReferenceParetoSearch(View(n), s, t)));
  }
}

TEST_CASE("Pareto CH: epsilon-Pareto sets cover every exact point within 1 + epsilon", "[pareto]") {
  const RoadNetwork n = testing::RandomNetwork(5, 11);
  const ParetoChData ch = BuildParetoCh(View(n));
  ParetoChQuery query(View(ch));
  std::mt19937 rng(9);
  std::uniform_int_distribution<uint32_t> node(0, n.node_count() - 1);
  for (double epsilon : {0.01, 0.05, 0.2}) {
    size_t exact_points = 0, approx_points = 0;
    for (int i = 0; i < 40; ++i) {
      const uint32_t s = node(rng), t = node(rng);
      const std::vector<Cost> exact = Costs(ReferenceParetoSearch(View(n), s, t));
      for (const std::vector<Cost>& approx : {query.Run(s, t, kInfDistance, epsilon),
                                              Costs(ReferenceParetoSearch(View(n), s, t, kInfDistance, epsilon))}) {
        for (const Cost& e : exact) {
          bool covered = false;
          for (const Cost& a : approx) covered = covered || Covers(a, e, epsilon);
          REQUIRE(covered);
        }
      }
      exact_points += exact.size();
      approx_points += query.Run(s, t, kInfDistance, epsilon).size();
    }
    INFO("epsilon " << epsilon);
    CHECK(approx_points < exact_points);  // the option does drop points
  }
}

// On the real maps the Pareto CH runs per speed level (speed_levels.h): with per-arc speed
// choice the exact Pareto sets of the Autobahn skeleton explode (every speed mix lies on one
// line), so that mode is tested on the random networks above and the maps per level.
TEST_CASE("Pareto CH: the reference Pareto set on the real maps, per speed level", "[pareto][real]") {
  for (const testing::RealMap& map : testing::kRealMaps) {
    DYNAMIC_SECTION(map.name) {
      const std::optional<RoadNetwork> n = testing::LoadRealMap(map);
      if (!n) {
        WARN("skipped: " << map.file << " not found under EVR_DATA_DIR");
        continue;
      }
      for (float cap : SpeedLevelCaps(*BuiltinProfile(map.profile))) {
        const LevelNetwork level(View(*n), cap);
        const ParetoChData ch = BuildParetoCh(level.view());
        ParetoChQuery query(View(ch));
        std::mt19937 rng(11);
        std::uniform_int_distribution<uint32_t> node(0, n->node_count() - 1);
        const std::vector<uint32_t> tails = View(*n).ComputeTails();
        for (int i = 0; i < 200; ++i) {
          const uint32_t s = node(rng), t = node(rng);
          INFO(map.name << " cap " << cap << " pair " << i << ": " << s << " -> " << t);
          const std::vector<Cost> got = query.Run(s, t);
          REQUIRE(got == Costs(ReferenceParetoSearch(level.view(), s, t)));
          for (size_t k = 0; k < got.size(); ++k)
            REQUIRE(ResumPath(level.view(), tails, query.Path(k), s, t) == got[k]);
        }
      }
    }
  }
}

}  // namespace
}  // namespace evr
