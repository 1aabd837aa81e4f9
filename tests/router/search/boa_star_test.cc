#include "router/search/boa_star.h"

#include <functional>
#include <queue>
#include <random>
#include <utility>
#include <vector>

#include <catch2/catch.hpp>

#include "router/import/profile.h"
#include "router/network/speed_levels.h"
#include "router/search/reference_search.h"
#include "tests/map_fixtures.h"

namespace evr {
namespace {

// Least time (or energy) from `source` to every node over each arc's cheapest alternative: the
// bounds a backward search takes, by a plain Dijkstra.
std::vector<uint64_t> FromSource(const RoadNetworkView& n, uint32_t source, bool energy) {
  std::vector<uint64_t> d(n.node_count(), kInfDistance);
  using Item = std::pair<uint64_t, uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  d[source] = 0;
  queue.emplace(0, source);
  while (!queue.empty()) {
    const auto [du, u] = queue.top();
    queue.pop();
    if (du > d[u]) continue;
    for (uint32_t a = n.first_out[u]; a < n.first_out[u + 1]; ++a) {
      uint64_t w = kInfDistance;
      for (uint32_t k = n.first_alternative[a]; k < n.first_alternative[a + 1]; ++k) {
        w = std::min<uint64_t>(w, energy ? n.alternative_energy_mwh[k] : n.alternative_time_ms[k]);
      }
      if (du + w < d[n.head[a]]) queue.emplace(d[n.head[a]] = du + w, n.head[a]);
    }
  }
  return d;
}

// BOA* against the plain multi-label search on `pairs` random pairs: the same costs, and every
// path re-sums to its cost from source to target; backward (bounds from the source, exact or
// all zero) the same.
void CheckAgainstReference(const RoadNetworkView& n, int pairs, uint32_t seed, uint64_t budget = kInfDistance,
                           bool conflicting = false) {
  BoaStarSearch search(n);
  const std::vector<uint32_t> tails = n.ComputeTails();
  std::mt19937 rng(seed);
  std::uniform_int_distribution<uint32_t> node(0, n.node_count() - 1);
  size_t points = 0;
  for (int i = 0; i < pairs; ++i) {
    const uint32_t s = node(rng), t = node(rng);
    INFO("pair " << i << ": " << s << " -> " << t << ", budget " << budget);
    const std::vector<ParetoPath> got = search.Run(s, t, budget);
    REQUIRE(testing::PathCosts(got) == testing::PathCosts(ReferenceParetoSearch(n, s, t, budget)));
    for (const ParetoPath& p : got) REQUIRE(testing::ResumPath(n, tails, p.steps, s, t) == p.cost);
    const std::vector<uint64_t> zero(n.node_count(), 0);
    const std::vector<uint64_t> time = FromSource(n, s, false), energy = FromSource(n, s, true);
    for (const bool exact : {true, false}) {
      INFO("backward, " << (exact ? "exact" : "zero") << " bounds");
      const std::vector<ParetoPath> back = exact ? search.RunBackwardWithBounds(s, t, budget, time, energy)
                                                 : search.RunBackwardWithBounds(s, t, budget, zero, zero);
      REQUIRE(testing::PathCosts(back) == testing::PathCosts(got));
      for (const ParetoPath& p : back) REQUIRE(testing::ResumPath(n, tails, p.steps, s, t) == p.cost);
    }
    points += got.size();
  }
  if (conflicting) CHECK(points > static_cast<size_t>(pairs));  // more than one point per pair
}

TEST_CASE("BOA*: exactly the reference Pareto sets on random networks", "[boa]") {
  for (uint32_t seed = 1; seed <= 6; ++seed) {
    const RoadNetwork n = testing::RandomNetwork(seed, seed % 2 ? 10 : 16);
    CheckAgainstReference(View(n), 60, seed, kInfDistance, /*conflicting=*/true);
  }
}

TEST_CASE("BOA*: an energy budget cuts the sets exactly like the reference", "[boa]") {
  const RoadNetwork n = testing::RandomNetwork(7, 14);
  for (uint64_t budget : {uint64_t{0}, uint64_t{500'000}, uint64_t{2'000'000}, uint64_t{6'000'000}}) {
    CheckAgainstReference(View(n), 60, 70 + static_cast<uint32_t>(budget / 100'000), budget);
  }
}

// Times past 2^32 ms do not fit the packed open list a budget allows: the search starts again
// with wide entries and still gives the reference's sets.
TEST_CASE("BOA*: paths longer than 2^32 ms under a budget", "[boa]") {
  RoadNetwork n = testing::RandomNetwork(5, 8);
  for (TimeMs& t : n.alternative_time_ms) t = t / 2 + (TimeMs{1} << 31);
  CheckAgainstReference(View(n), 30, 51, 5'000'000);
}

// A time cap keeps exactly the part of the set within it, forward (zero bounds) and backward
// (exact bounds from the source), at caps on, just below and between the set's own times.
TEST_CASE("BOA*: a time cap cuts the set at that time exactly", "[boa]") {
  const RoadNetwork n = testing::RandomNetwork(9, 14);
  const RoadNetworkView v = View(n);
  BoaStarSearch search(v);
  std::mt19937 rng(91);
  std::uniform_int_distribution<uint32_t> node(0, v.node_count() - 1);
  const std::vector<uint64_t> zero(v.node_count(), 0);
  size_t cut = 0;
  for (int i = 0; i < 40; ++i) {
    const uint32_t s = node(rng), t = node(rng);
    const std::vector<Cost> full = testing::PathCosts(search.Run(s, t, 4'000'000));
    const std::vector<uint64_t> time = FromSource(v, s, false), energy = FromSource(v, s, true);
    std::vector<uint64_t> caps = {0};
    for (const Cost& c : full) caps.insert(caps.end(), {c.time_ms - 1, c.time_ms, c.time_ms + 1});
    for (const uint64_t cap : caps) {
      INFO("pair " << s << " -> " << t << ", cap " << cap << " ms");
      std::vector<Cost> want;
      for (const Cost& c : full) {
        if (c.time_ms <= cap) want.push_back(c);
      }
      cut += full.size() - want.size();
      CHECK(testing::PathCosts(search.RunWithBounds(s, t, 4'000'000, zero, zero, cap)) == want);
      CHECK(testing::PathCosts(search.RunBackwardWithBounds(s, t, 4'000'000, time, energy, cap)) == want);
    }
  }
  CHECK(cut > 0);  // some caps did cut
}

// A cap that falls as paths are found (as the planner's label of a leg makes it): the search gives
// the set's paths in order of time up to the last cap, forward and backward. The callback sees
// each path once, in order, and nothing past a cap it gave.
TEST_CASE("BOA*: a cap tightened by the paths found cuts the set there", "[boa]") {
  const RoadNetwork n = testing::RandomNetwork(10, 14);
  const RoadNetworkView v = View(n);
  BoaStarSearch search(v);
  std::mt19937 rng(92);
  std::uniform_int_distribution<uint32_t> node(0, v.node_count() - 1);
  const std::vector<uint64_t> zero(v.node_count(), 0);
  size_t cut = 0;
  for (int i = 0; i < 40; ++i) {
    const uint32_t s = node(rng), t = node(rng);
    const std::vector<Cost> full = testing::PathCosts(search.Run(s, t, 4'000'000));
    const std::vector<uint64_t> time = FromSource(v, s, false), energy = FromSource(v, s, true);
    // A made-up use whose worth of a path grows with time and falls with energy: the least of
    // time + energy / slope over the paths seen.
    for (const uint64_t slope : {uint64_t{1}, uint64_t{20}, uint64_t{400}}) {
      for (const bool backward : {false, true}) {
        INFO("pair " << s << " -> " << t << ", slope " << slope << (backward ? ", backward" : ""));
        std::vector<Cost> seen;
        uint64_t cap = kInfDistance;
        const TimeCapUpdate tighten = [&](const Cost& c) {
          CHECK(c.time_ms <= cap);
          if (!seen.empty()) CHECK(seen.back().time_ms < c.time_ms);
          seen.push_back(c);
          return cap = std::min(cap, c.time_ms + c.energy_mwh / slope);
        };
        const std::vector<Cost> got = testing::PathCosts(
            backward ? search.RunBackwardWithBounds(s, t, 4'000'000, time, energy, kInfDistance, tighten)
                     : search.RunWithBounds(s, t, 4'000'000, zero, zero, kInfDistance, tighten));
        std::vector<Cost> want;
        for (const Cost& c : full) {
          if (c.time_ms <= cap) want.push_back(c);
        }
        CHECK(got == want);
        CHECK(seen == got);
        cut += full.size() - got.size();
      }
    }
  }
  CHECK(cut > 0);  // some caps did cut
}

TEST_CASE("BOA*: source = target and unreachable targets", "[boa]") {
  const RoadNetwork n = testing::RandomNetwork(3, 10);
  BoaStarSearch search(View(n));
  const std::vector<ParetoPath> self = search.Run(5, 5);
  REQUIRE(self.size() == 1);
  CHECK(self[0].cost == Cost{0, 0});
  CHECK(self[0].steps.empty());
  // A node with no way in: a fresh node is not in the network, so look for one with no in-arcs.
  std::vector<int> in_degree(n.node_count(), 0);
  for (uint32_t h : n.head) ++in_degree[h];
  for (uint32_t v = 0; v < n.node_count(); ++v) {
    if (in_degree[v] == 0 && v != 0) {
      CHECK(search.Run(0, v).empty());
      CHECK(testing::PathCosts(ReferenceParetoSearch(View(n), 0, v)).empty());
    }
  }
}

// Per speed level, as the router searches real maps (speed_levels.h explains why).
TEST_CASE("BOA*: the reference Pareto set on the real maps, per speed level", "[boa][real]") {
  testing::ForEachRealMap([](const testing::RealMap& map, const RoadNetwork& n) {
    for (float cap : SpeedLevelCaps(*BuiltinProfile(map.profile))) {
      const LevelNetwork level(View(n), cap);
      INFO(map.name << " cap " << cap);
      CheckAgainstReference(level.view(), 40, 13);
    }
  });
}

}  // namespace
}  // namespace evr
