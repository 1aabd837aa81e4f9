#include "router/search/pareto_sweep.h"

#include <random>

#include <catch2/catch.hpp>

#include "router/import/profile.h"
#include "router/network/speed_levels.h"
#include "router/search/reference_search.h"
#include "tests/map_fixtures.h"

namespace evr {
namespace {

// Sweeps from `sources` random nodes, forward and backward, and checks every node's set (or a
// sample of `targets` nodes) against the reference one-to-one search, paths re-summed.
void CheckAgainstReference(const RoadNetworkView& n, int sources, int targets, uint32_t seed, uint64_t budget) {
  ParetoSweep sweep(n);
  const std::vector<uint32_t> tails = n.ComputeTails();
  std::mt19937 rng(seed);
  std::uniform_int_distribution<uint32_t> node(0, n.node_count() - 1);
  size_t points = 0;
  for (int i = 0; i < sources; ++i) {
    const uint32_t s = node(rng);
    for (const bool backward : {false, true}) {
      sweep.Run(s, budget, backward);
      for (int j = 0; j < targets; ++j) {
        const uint32_t t = targets >= static_cast<int>(n.node_count()) ? static_cast<uint32_t>(j) : node(rng);
        if (t >= n.node_count()) break;
        const uint32_t from = backward ? t : s, to = backward ? s : t;
        INFO("sweep " << i << (backward ? " backward" : " forward") << ": " << from << " -> " << to << ", budget "
                      << budget);
        const std::vector<Cost> got = sweep.CostsAt(t);
        REQUIRE(got == testing::PathCosts(ReferenceParetoSearch(n, from, to, budget)));
        for (size_t k = 0; k < got.size(); ++k) {
          REQUIRE(testing::ResumPath(n, tails, sweep.PathAt(t, k), from, to) == got[k]);
        }
        points += got.size();
      }
    }
  }
  CHECK(points > 0);
}

TEST_CASE("Pareto sweep: every node's set is the reference set on random networks", "[sweep]") {
  for (uint32_t seed = 1; seed <= 4; ++seed) {
    const RoadNetwork n = testing::RandomNetwork(seed, 10);
    CheckAgainstReference(View(n), 4, static_cast<int>(n.node_count()), seed, kInfDistance);
  }
}

TEST_CASE("Pareto sweep: energy budgets cut the sets exactly like the reference", "[sweep]") {
  const RoadNetwork n = testing::RandomNetwork(9, 16);
  for (uint64_t budget : {uint64_t{0}, uint64_t{400'000}, uint64_t{1'500'000}, uint64_t{5'000'000}}) {
    CheckAgainstReference(View(n), 6, 80, 90 + static_cast<uint32_t>(budget / 100'000), budget);
  }
}

TEST_CASE("Pareto sweep: the start's own set is one empty path; reruns forget the last run", "[sweep]") {
  const RoadNetwork n = testing::RandomNetwork(5, 10);
  ParetoSweep sweep(View(n));
  sweep.Run(7, kInfDistance);
  REQUIRE(sweep.CostsAt(7) == std::vector<Cost>{{0, 0}});
  CHECK(sweep.PathAt(7, 0).empty());
  CHECK(sweep.PathAt(7, 1).empty());  // past the end
  const uint64_t labels = sweep.last_labels();
  sweep.Run(7, 0);  // nothing but the start fits a zero budget
  CHECK(sweep.last_labels() == 1);
  for (uint32_t v = 0; v < n.node_count(); ++v) CHECK(sweep.CostsAt(v).empty() == (v != 7));
  sweep.Run(7, kInfDistance);
  CHECK(sweep.last_labels() == labels);
}

TEST_CASE("Pareto sweep: the reference sets on the real maps, per speed level", "[sweep][real]") {
  testing::ForEachRealMap([](const testing::RealMap& map, const RoadNetwork& n) {
    for (float cap : SpeedLevelCaps(*BuiltinProfile(map.profile))) {
      const LevelNetwork level(View(n), cap);
      INFO(map.name << " cap " << cap);
      CheckAgainstReference(level.view(), 2, 40, 17, 30'000'000);
    }
  });
}

}  // namespace
}  // namespace evr
