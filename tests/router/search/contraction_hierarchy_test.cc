#include "router/search/contraction_hierarchy.h"

#include <random>

#include <catch2/catch.hpp>

#include "router/precompute/ch_build.h"
#include "router/search/reference_search.h"
#include "router/storage/routing_sections.h"
#include "tests/map_fixtures.h"

namespace evr {
namespace {

ChData BuildFor(const RoadNetworkView& n, std::span<const uint32_t> weights, const ChBuildOptions& options) {
  const std::vector<uint32_t> tails = n.ComputeTails();
  return BuildContractionHierarchy(n.node_count(), tails, n.head, weights, options);
}

// CH distances and unpacked paths against Dijkstra for `pairs` random pairs.
void CheckAgainstDijkstra(const RoadNetworkView& n, Metric metric, int pairs, uint32_t seed,
                          const ChBuildOptions& options = {}) {
  const std::vector<uint32_t> weights = ArcWeights(n, metric);
  const ChData ch = BuildFor(n, weights, options);
  REQUIRE(CheckCh(View(ch)).empty());
  ContractionHierarchyQuery query(View(ch));
  const std::vector<uint32_t> tails = n.ComputeTails();
  std::mt19937 rng(seed);
  std::uniform_int_distribution<uint32_t> node(0, n.node_count() - 1);
  for (int i = 0; i < pairs; ++i) {
    const uint32_t s = node(rng), t = node(rng);
    const ReferencePath want = DijkstraPath(n, weights, s, t);
    const uint64_t got = query.Distance(s, t);
    INFO(MetricName(metric) << " pair " << i << ": " << s << " -> " << t);
    REQUIRE(got == want.distance);
    if (got == kInfDistance) continue;
    const std::vector<uint32_t> arcs = query.PathArcs();
    uint64_t sum = 0;
    uint32_t at = s;
    for (uint32_t a : arcs) {
      REQUIRE(tails[a] == at);
      at = n.head[a];
      sum += weights[a];
    }
    REQUIRE(at == t);
    REQUIRE(sum == got);
  }
  // One-to-many and many-to-one agree with one-to-all Dijkstra.
  const uint32_t s = node(rng);
  std::vector<uint32_t> targets;
  for (int i = 0; i < 50; ++i) targets.push_back(node(rng));
  const std::vector<uint64_t> all = DijkstraDistances(n, weights, s);
  const std::vector<uint64_t> many = query.OneToMany(s, targets);
  for (size_t i = 0; i < targets.size(); ++i) REQUIRE(many[i] == all[targets[i]]);
  const std::vector<uint64_t> back = query.ManyToOne(targets, s);
  for (size_t i = 0; i < targets.size(); ++i) {
    REQUIRE(back[i] == DijkstraDistances(n, weights, targets[i])[s]);
  }
  // Buckets of the targets: from and to any node, as Dijkstra (targets may repeat).
  const ChBuckets toward = query.MakeBuckets(targets, true), from = query.MakeBuckets(targets, false);
  std::vector<uint64_t> out(targets.size());
  for (int k = 0; k < 5; ++k) {
    const uint32_t v = node(rng);
    INFO("buckets, node " << v);
    query.ScanBuckets(v, toward, out);
    const std::vector<uint64_t> from_v = DijkstraDistances(n, weights, v);
    for (size_t i = 0; i < targets.size(); ++i) REQUIRE(out[i] == from_v[targets[i]]);
    query.ScanBuckets(v, from, out);
    for (size_t i = 0; i < targets.size(); ++i) REQUIRE(out[i] == DijkstraDistances(n, weights, targets[i])[v]);
  }
  // The PHAST sweeps give every node's distance from / to one node.
  for (int k = 0; k < 3; ++k) {
    const uint32_t one = node(rng);
    REQUIRE(query.OneToAll(one) == DijkstraDistances(n, weights, one));
    const std::vector<uint64_t> to = query.AllToOne(one);
    for (int i = 0; i < 30; ++i) {
      const uint32_t v = node(rng);
      REQUIRE(to[v] == DijkstraDistances(n, weights, v)[one]);
    }
  }
}

TEST_CASE("CH: distances and paths equal Dijkstra on random networks", "[ch]") {
  for (uint32_t seed = 1; seed <= 30; ++seed) {
    const RoadNetwork n = testing::RandomNetwork(seed, 8 + static_cast<int>(seed % 5));
    CheckAgainstDijkstra(View(n), Metric::kTime, 60, seed);
    CheckAgainstDijkstra(View(n), Metric::kEnergy, 60, seed + 100);
  }
}

TEST_CASE("CH: exact whatever the witness limit and with every priority refresh deferred", "[ch]") {
  // Settle limits of 1 leave most witnesses unfound (more shortcuts, same distances); an eager
  // limit of 0 defers every neighbour's refresh to the queue's top.
  ChBuildOptions options;
  options.witness_settle_limit = 1;
  options.priority_settle_limit = 1;
  options.eager_update_pairs = 0;
  for (uint32_t seed = 1; seed <= 10; ++seed) {
    const RoadNetwork n = testing::RandomNetwork(seed, 9);
    CheckAgainstDijkstra(View(n), Metric::kTime, 40, seed, options);
  }
}

// A grid of two-way roads with `stations` charging stations at one point, which the network
// build hangs on one road node: a star.
RoadNetwork ColocatedStations(int stations) {
  const Profile profile = *BuiltinProfile("autobahn");
  RoadInput in;
  constexpr uint32_t kSide = 6;
  for (uint32_t y = 0; y < kSide; ++y) {
    for (uint32_t x = 0; x < kSide; ++x) in.AddNode({49.0 + 0.01 * y, 8.0 + 0.015 * x});
  }
  for (uint32_t u = 0; u < kSide * kSide; ++u) {
    if (u % kSide + 1 < kSide) in.AddWay({u, u + 1}, RoadClass::kPrimary, Direction::kBoth, 100);
    if (u + kSide < kSide * kSide) in.AddWay({u, u + kSide}, RoadClass::kPrimary, Direction::kBoth, 80);
  }
  std::vector<StationInput> inputs;
  for (int i = 0; i < stations; ++i) inputs.push_back({"s" + std::to_string(i), "", "", {49.021, 8.031}, 2, 50});
  const PaperEnergyModel energy;
  absl::StatusOr<RoadNetwork> n = BuildNetwork(in, inputs, profile, energy, {}, nullptr);
  REQUIRE(n.ok());
  return *std::move(n);
}

TEST_CASE("CH: many co-located stations, every one attached and all distances exact", "[ch]") {
  constexpr int kStations = 400;
  const RoadNetwork n = ColocatedStations(kStations);
  REQUIRE(n.station_count() == kStations);
  // Every station has its own node with one access arc to the same road node, and one back.
  const uint32_t road = n.head[n.first_out[n.station_node[0]]];
  for (uint32_t s = 0; s < n.station_count(); ++s) {
    const uint32_t v = n.station_node[s];
    REQUIRE(n.first_out[v + 1] - n.first_out[v] == 1);
    REQUIRE(n.head[n.first_out[v]] == road);
  }
  // Random pairs are mostly stations: station to station through the star, and to the grid.
  CheckAgainstDijkstra(View(n), Metric::kTime, 300, 3);
  CheckAgainstDijkstra(View(n), Metric::kEnergy, 100, 4);
}

TEST_CASE("CH: a hand-drawn graph with a shortcut and a parallel arc", "[ch]") {
  //        1
  //  a --------> b        a -> b is 1, b -> c is 1, a -> c is 5 and 3 (parallel),
  //   \         /         so a -> c is 2 via b
  //    5,3 -> c <-1
  RoadNetwork n;
  n.node_coord.resize(3);
  n.first_out = {0, 3, 4, 4};
  n.head = {1, 2, 2, 2};
  const std::vector<uint32_t> weights = {1, 5, 3, 1};
  const std::vector<uint32_t> tails = {0, 0, 0, 1};
  const ChData ch = BuildContractionHierarchy(3, tails, n.head, weights);
  ContractionHierarchyQuery q(View(ch));
  CHECK(q.Distance(0, 2) == 2);
  CHECK(q.PathArcs() == std::vector<uint32_t>{0, 3});
  CHECK(q.Distance(2, 0) == kInfDistance);
  CHECK(q.Distance(1, 1) == 0);
  CHECK(q.PathArcs().empty());
}

TEST_CASE("CH: distances and paths equal Dijkstra on the real maps", "[ch][real]") {
  for (const testing::RealMap& map : testing::kRealMaps) {
    DYNAMIC_SECTION(map.name) {
      const std::optional<RoadNetwork> n = testing::LoadRealMap(map);
      if (!n) {
        WARN("skipped: " << map.file << " not found under EVR_DATA_DIR");
        continue;
      }
      CheckAgainstDijkstra(View(*n), Metric::kTime, 1000, 7);
      CheckAgainstDijkstra(View(*n), Metric::kEnergy, 1000, 8);
    }
  }
}

}  // namespace
}  // namespace evr
