#include "router/search/station_pairs.h"

#include <filesystem>
#include <random>

#include <catch2/catch.hpp>

#include "router/import/profile.h"
#include "router/network/speed_levels.h"
#include "router/search/pareto_router.h"
#include "router/storage/routing_sections.h"
#include "tests/map_fixtures.h"
#include "tests/routing_fixture.h"
#include "tests/test_data.h"

namespace evr {
namespace {

// Every station pair: the pairs' sets equal the trees' and the reference's (costs and levels),
// and the paths from pairs re-sum to their costs between the two stations' nodes.
void CheckPairs(const RoadNetwork& network, const std::vector<float>& caps, uint64_t budget, const std::string& name,
                int max_pairs) {
  auto with_pairs = testing::PrepareRouting(network, caps, name + "_pairs", budget, budget);
  auto with_trees = testing::PrepareRouting(network, caps, name + "_trees", budget, 0);
  REQUIRE(with_pairs);
  REQUIRE(with_trees);
  REQUIRE(with_pairs->data.pairs.has_value());
  REQUIRE(!with_trees->data.pairs.has_value());
  ParetoRouter pairs_router(with_pairs->data), trees_router(with_trees->data);
  CHECK(pairs_router.station_sets_budget() == budget);
  const RoadNetworkView n = View(network);
  std::vector<LevelNetwork> levels;
  for (float cap : caps) levels.emplace_back(n, cap);
  const std::vector<uint32_t> tails = n.ComputeTails();
  std::mt19937 rng(5);
  std::uniform_int_distribution<uint32_t> station(0, n.station_count() - 1);
  size_t points = 0;
  for (int i = 0; i < max_pairs; ++i) {
    const uint32_t a = station(rng), b = station(rng);
    INFO(name << ": stations " << a << " -> " << b);
    const std::vector<ParetoRoute> got = pairs_router.StationRoutes(a, b, /*with_paths=*/true);
    REQUIRE(testing::CostsAndLevels(got) == testing::CostsAndLevels(trees_router.StationRoutes(a, b)));
    if (a != b) {
      REQUIRE(testing::CostsAndLevels(got) ==
              testing::CostsAndLevels(ReferenceParetoRoutes(levels, n.station_node[a], n.station_node[b], budget)));
    }
    for (const ParetoRoute& r : got) {
      REQUIRE(testing::ResumPath(n, tails, r.steps, n.station_node[a], n.station_node[b]) == r.cost);
    }
    points += got.size();
  }
  CHECK(points > 0);
}

TEST_CASE("Station pairs: the trees' and the reference's sets, with paths, on random networks", "[pairs]") {
  for (uint32_t seed = 1; seed <= 4; ++seed) {
    const RoadNetwork n = testing::RandomNetwork(seed, 12, 10);
    CheckPairs(n, {0, 110, 90}, seed % 2 == 0 ? 2'000'000 : 6'000'000, "random" + std::to_string(seed), 100);
  }
}

TEST_CASE("Station pairs: the trees' and the reference's sets on the real maps", "[pairs][real]") {
  testing::ForEachRealMap([](const testing::RealMap& map, const RoadNetwork& n) {
    if (n.station_count() == 0) return;
    CheckPairs(n, SpeedLevelCaps(*BuiltinProfile(map.profile)), 30'000'000, "pairs_real", 60);
  });
}

TEST_CASE("Station pairs: encoding round trip at the extremes of the varints", "[pairs]") {
  std::mt19937_64 rng(3);
  StationPairsData d;
  d.first_pair = {0, 3, 3};  // station 0 has three targets, station 1 none
  d.pair_target = {1, 4, 7};
  d.first_byte = {0};
  d.budget_mwh = {123};
  std::vector<std::vector<PairPoint>> sets;
  for (int pair = 0; pair < 3; ++pair) {
    std::vector<PairPoint> set;
    uint64_t t = rng() % (uint64_t{1} << 40), e = uint64_t{1} << 33;
    for (int i = 0; i < 50 * pair; ++i) {
      t += 1 + rng() % (pair == 2 ? (uint64_t{1} << 30) : 1000);
      e -= 1 + rng() % 1000;
      set.push_back({{t, e}, static_cast<uint32_t>(rng() % 4)});
    }
    EncodePairPoints(set, &d.bytes);
    d.first_byte.push_back(d.bytes.size());
    sets.push_back(set);
  }
  const StationPairsView v = View(d);
  CHECK(v.budget() == 123);
  for (size_t pair = 0; pair < 3; ++pair) CHECK(v.Lookup(0, d.pair_target[pair]) == sets[pair]);
  CHECK(v.Lookup(0, 2).empty());
  CHECK(v.Lookup(1, 0).empty());
  CHECK(v.Lookup(9, 0).empty());  // no such station
}

TEST_CASE("Station pairs: a data set with a bad target is refused, naming the pairs", "[pairs]") {
  const RoadNetwork network = testing::RandomNetwork(2, 8, 4);
  StationPairsData d;
  d.first_pair = {0, 1, 1, 1, 1};
  d.pair_target = {9};  // not a station
  d.first_byte = {0, 0};
  d.budget_mwh = {1};
  const testing::ScopedTempPath file("evr_pairs_bad.evr");
  const std::string& path = file.path();
  DataSetWriter writer;
  AddNetworkSections(network, &writer);
  writer.Add("network.speed_levels", std::vector<float>{0});
  AddStationPairsSections(d, &writer);
  REQUIRE(writer.Write(path).ok());
  absl::StatusOr<DataSet> ds = DataSet::Open(path);
  REQUIRE(ds.ok());
  const absl::StatusOr<StationPairsView> pairs = StationPairsFromDataSet(*ds, network.station_count());
  REQUIRE(!pairs.ok());
  CHECK(pairs.status().code() == absl::StatusCode::kDataLoss);
  CHECK(std::string(pairs.status().message()).find("station pairs") != std::string::npos);
  d.pair_target = {1};
  DataSetWriter good;
  AddNetworkSections(network, &good);
  AddStationPairsSections(d, &good);
  REQUIRE(good.Write(path).ok());
  absl::StatusOr<DataSet> ok = DataSet::Open(path);
  REQUIRE(ok.ok());
  CHECK(StationPairsFromDataSet(*ok, network.station_count()).ok());
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace evr
