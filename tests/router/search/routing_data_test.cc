// The precomputed routing data (CHs, Pareto CH per speed level, station trees, station table)
// written to a data set, loaded back, and checked against the plain reference searches.
#include "router/search/routing_data.h"

#include <filesystem>
#include <random>

#include <catch2/catch.hpp>

#include "router/network/speed_levels.h"
#include "router/precompute/precompute_routing.h"
#include "router/search/pareto_router.h"
#include "router/search/reference_search.h"
#include "router/storage/network_io.h"
#include "router/storage/routing_sections.h"
#include "tests/map_fixtures.h"
#include "tests/test_data.h"

namespace evr {
namespace {

// A tree drawn by hand: (node rank, [(time, energy)]).
SearchTree Tree(const std::vector<std::pair<uint32_t, std::vector<Cost>>>& nodes) {
  SearchTree t;
  t.first_label.push_back(0);
  for (const auto& [rank, costs] : nodes) {
    t.node_rank.push_back(rank);
    for (const Cost& c : costs) {
      t.cost.push_back(c);
      t.parent.push_back(kNoParetoArc);
      t.arc.push_back(kNoParetoArc);
    }
    t.first_label.push_back(static_cast<uint32_t>(t.cost.size()));
  }
  return t;
}

TEST_CASE("Routing data: the paper's shortest-path tree example (Fig. 1)", "[trees]") {
  // (a) The graph of Fig. 1a, labels (time, energy): the search from A finds exactly the
  // figure's label sets at C and D.
  //        (1,2)      (3,4)
  //    A ------> B ---------> D          A->C (4,1), A->E (5,2), B->C (1,3), C->D (1,2)
  RoadNetwork n;
  enum { A, B, C, D, E };
  n.node_coord.resize(5);
  const std::vector<std::tuple<uint32_t, uint32_t, uint32_t, uint32_t>> arcs = {
      {A, B, 1, 2}, {A, C, 4, 1}, {A, E, 5, 2}, {B, C, 1, 3}, {B, D, 3, 4}, {C, D, 1, 2}};
  n.first_out = {0, 3, 5, 6, 6, 6};
  n.first_alternative.push_back(0);
  for (const auto& [u, v, t, e] : arcs) {
    n.head.push_back(v);
    n.alternative_time_ms.push_back(t);
    n.alternative_energy_mwh.push_back(e);
    n.first_alternative.push_back(static_cast<uint32_t>(n.head.size()));
  }
  auto costs = [&](uint32_t target) {
    std::vector<Cost> c;
    for (const ParetoPath& p : ReferenceParetoSearch(View(n), A, target)) c.push_back(p.cost);
    return c;
  };
  CHECK(costs(B) == std::vector<Cost>{{1, 2}});
  CHECK(costs(C) == std::vector<Cost>{{2, 5}, {4, 1}});
  CHECK(costs(D) == std::vector<Cost>{{3, 7}, {4, 6}, {5, 3}});
  CHECK(costs(E) == std::vector<Cost>{{5, 2}});

  // (b), (c) The forward tree of A and the backward tree of G meet at D and E; the sumsets,
  // merged and filtered, give the figure's result.
  const SearchTree forward = Tree({{D, {{3, 7}, {4, 6}, {5, 3}}}, {E, {{5, 2}}}, {B, {{1, 2}}}});
  const SearchTree backward = Tree({{D, {{1, 6}, {3, 5}}}, {E, {{3, 4}}}, {7, {{0, 0}}}});
  SearchTree sorted_forward = Tree({{B, {{1, 2}}}, {D, {{3, 7}, {4, 6}, {5, 3}}}, {E, {{5, 2}}}});
  std::vector<std::pair<uint32_t, uint32_t>> origins;
  const std::vector<Cost> result = CombineTrees(View(sorted_forward), View(backward), kInfDistance, &origins);
  CHECK(result == std::vector<Cost>{{4, 13}, {5, 12}, {6, 9}, {8, 6}});
  // (8, 6) comes from E: A's (5, 2) and F's (3, 4); (8, 8) via D is dominated by it.
  CHECK(sorted_forward.cost[origins[3].first] == Cost{5, 2});
  CHECK(backward.cost[origins[3].second] == Cost{3, 4});
  CHECK(CombineTrees(View(sorted_forward), View(backward), 12, nullptr) == std::vector<Cost>{{5, 12}, {6, 9}, {8, 6}});
  (void)forward;
}

std::string TempPath(const std::string& name) { return testing::TempPath("evr_routing_test_" + name); }

std::vector<Cost> CostsOf(const std::vector<ParetoRoute>& routes) {
  std::vector<Cost> c;
  for (const ParetoRoute& r : routes) c.push_back(r.cost);
  return c;
}

// Precompute, write, load, and compare every query path with the reference for `pairs` pairs.
void CheckRoutingData(const RoadNetwork& network, const std::vector<float>& caps, uint64_t budget, int pairs,
                      const std::string& name) {
  const std::string path = TempPath(name + ".evr");
  {
    DataSetWriter writer;
    AddNetworkSections(network, &writer);
    RoutingPrecomputeOptions options;
    options.tree_budget_mwh = budget;
    options.pair_budget_mwh = 0;  // the trees answer station pairs here (station_pairs_test has the pairs)
    PrecomputeRouting(View(network), caps, options, &writer, nullptr);
    REQUIRE(writer.Write(path).ok());
  }
  absl::StatusOr<DataSet> ds = DataSet::Open(path);
  REQUIRE(ds.ok());
  absl::StatusOr<RoutingData> data = LoadRoutingData(*ds);
  REQUIRE(data.ok());
  REQUIRE(data->trees.size() == caps.size());
  REQUIRE(data->table.has_value());
  const RoadNetworkView& n = data->network;
  std::vector<LevelNetwork> levels;
  for (float cap : caps) levels.emplace_back(n, cap);
  ParetoRouter router(*data);
  const std::vector<uint32_t> tails = n.ComputeTails();
  std::mt19937 rng(5);
  std::uniform_int_distribution<uint32_t> station(0, n.station_count() - 1);
  std::uniform_int_distribution<uint32_t> node(0, n.node_count() - 1);
  for (int i = 0; i < pairs; ++i) {
    // Station to station: trees and table.
    const uint32_t a = station(rng), b = station(rng);
    const uint32_t s = n.station_node[a], t = n.station_node[b];
    INFO(name << " stations " << a << " -> " << b);
    const std::vector<ParetoRoute> want = ReferenceParetoRoutes(levels, s, t, budget);
    const std::vector<ParetoRoute> trees = router.StationRoutes(a, b, true);
    REQUIRE(CostsOf(trees) == CostsOf(want));
    for (const ParetoRoute& r : trees) REQUIRE(testing::ResumPath(n, tails, r.steps, s, t) == r.cost);
    if (a != b) {
      std::vector<std::tuple<Cost, uint32_t>> points;
      for (const ParetoRoute& r : want) points.emplace_back(r.cost, r.level);
      REQUIRE(data->table->Lookup(a, b) == RoundForTable(points));
    }
    // Any two nodes: Pareto CH + core, with paths.
    const uint32_t u = node(rng), v = node(rng);
    INFO(name << " nodes " << u << " -> " << v);
    const std::vector<ParetoRoute> routes = router.Routes(u, v, budget, 0, true);
    REQUIRE(CostsOf(routes) == CostsOf(ReferenceParetoRoutes(levels, u, v, budget)));
    for (const ParetoRoute& r : routes) REQUIRE(testing::ResumPath(n, tails, r.steps, u, v) == r.cost);
    // One end's trees against a station's (a planner's origin and destination edges), also cut
    // at a smaller budget than the trees were made for.
    const std::vector<SearchTree> from_u = router.ForwardTrees(u, budget), to_v = router.BackwardTrees(v, budget);
    for (const uint64_t cut : {budget, budget / 3}) {
      INFO("budget " << cut);
      REQUIRE(CostsOf(router.RoutesFromTrees(from_u, b, cut)) == CostsOf(ReferenceParetoRoutes(levels, u, t, cut)));
      REQUIRE(CostsOf(router.RoutesToTrees(a, to_v, cut)) == CostsOf(ReferenceParetoRoutes(levels, s, v, cut)));
    }
  }
  std::filesystem::remove(path);
}

TEST_CASE("Routing data: trees, table and Pareto CH equal the reference on random networks", "[trees]") {
  for (uint32_t seed = 1; seed <= 8; ++seed) {
    const RoadNetwork n = testing::RandomNetwork(seed, 9, 12);
    REQUIRE(n.station_count() > 2);
    CheckRoutingData(n, {0, 110, 90}, seed % 2 == 0 ? 2'000'000 : kInfDistance, 40, "random" + std::to_string(seed));
  }
}

TEST_CASE("Routing data: trees, table and Pareto CH equal the reference on the real maps", "[trees][real]") {
  for (const testing::RealMap& map : testing::kRealMaps) {
    DYNAMIC_SECTION(map.name) {
      const std::optional<RoadNetwork> n = testing::LoadRealMap(map);
      if (!n || n->station_count() < 2) {
        WARN("skipped: " << map.file << " (or its stations) not found under EVR_DATA_DIR");
        continue;
      }
      CheckRoutingData(*n, SpeedLevelCaps(*BuiltinProfile(map.profile)), 40'000'000, 200, map.name);
    }
  }
}

}  // namespace
}  // namespace evr
