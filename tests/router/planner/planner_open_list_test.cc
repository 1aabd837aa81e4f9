// The planner's open list (batches of estimates and bounds behind one main-heap entry each)
// against a plain multiset of every entry, and the planner's deferred estimates against
// estimates weighed at once: the same plans, bit for bit.
#include "router/planner/planner_open_list.h"

#include <random>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include <catch2/catch.hpp>

#include "router/network/speed_levels.h"
#include "router/planner/planner.h"
#include "tests/map_fixtures.h"
#include "tests/router/planner/plan_compare.h"
#include "tests/routing_fixture.h"

namespace evr {
namespace {

using Kind = PlannerOpenList::Kind;

// (key, node, parent, slot rank, bound time): the order the open list promises, with the slot
// rank standing for where an entry lives (0 alone exact, 1 alone estimate, 2 estimate batch,
// 3 bound batch) and the bound time to check that each pop carries its own bound.
using Ref = std::tuple<double, uint32_t, uint32_t, int, uint64_t>;

TEST_CASE("PlannerOpenList pops in the order of one heap holding every entry", "[planner]") {
  for (uint32_t seed = 1; seed <= 20; ++seed) {
    std::mt19937 rng(seed);
    // Few distinct keys and nodes, so that ties in key and in (key, node) are common.
    std::uniform_int_distribution<int> key(0, 30), node(0, 9), action(0, 9), batch_size(1, 12);
    constexpr uint32_t kParents = 12;
    PlannerOpenList open;
    open.Reset(kParents);
    std::multiset<Ref> ref;
    std::vector<size_t> left_in_batch(kParents, 0);
    uint64_t next_bound = 1;
    int pops = 0;
    for (int step = 0; step < 400; ++step) {
      const int a = action(rng);
      if (a <= 2) {
        const double k = key(rng);
        const uint32_t v = static_cast<uint32_t>(node(rng));
        open.PushExact(k, v);
        ref.insert({k, v, PlannerOpenList::kNoParent, 0, 0});
      } else if (a == 3) {
        const double k = key(rng);
        const uint32_t v = static_cast<uint32_t>(node(rng)), p = static_cast<uint32_t>(node(rng));
        open.PushEstimate(k, v, p);
        ref.insert({k, v, p, 1, 0});
      } else if (a <= 5) {
        // A new batch for a parent whose last batch is used up (as the planner: one per expansion).
        const uint32_t p = static_cast<uint32_t>(rng() % kParents);
        if (left_in_batch[p] != 0) continue;
        const bool bounds = a == 5;
        std::vector<PlannerOpenList::Member> members;
        std::set<uint32_t> heads;  // one member per head, as one edge per head
        for (int i = batch_size(rng); i > 0; --i) {
          const uint32_t v = static_cast<uint32_t>(node(rng));
          if (!heads.insert(v).second) continue;
          const double k = key(rng);
          members.push_back({k, v, {next_bound, 0}, 0});
          ref.insert({k, v, p, bounds ? 3 : 2, bounds ? next_bound : 0});
          ++next_bound;
        }
        left_in_batch[p] = members.size();
        open.AddBatch(p, bounds, &members);
        CHECK(members.empty());
      } else {
        REQUIRE(open.empty() == ref.empty());
        if (ref.empty()) continue;
        const Ref want = *ref.begin();
        ref.erase(ref.begin());
        const auto [k, v, p, slot, bound] = want;
        CHECK(open.top_node() == v);
        const PlannerOpenList::Entry got = open.Pop();
        ++pops;
        CHECK(got.key == k);
        CHECK(got.node == v);
        CHECK(got.parent == p);
        CHECK(got.kind == (slot == 0 ? Kind::kExact : slot == 3 ? Kind::kBound : Kind::kEstimate));
        if (slot == 3) CHECK(got.bound.time_ms == bound);
        if (slot >= 2) --left_in_batch[p];
      }
    }
    while (!ref.empty()) {
      REQUIRE(!open.empty());
      const Ref want = *ref.begin();
      ref.erase(ref.begin());
      const PlannerOpenList::Entry got = open.Pop();
      CHECK(std::tie(got.key, got.node, got.parent) ==
            std::tie(std::get<0>(want), std::get<1>(want), std::get<2>(want)));
    }
    CHECK(open.empty());
    CHECK(pops > 50);
  }
}

using testing::CheckSamePlan;
using testing::HashOracle;
using testing::kStrategies;
using testing::RandomTrip;

// Plans with deferred estimates and with estimates weighed at once, for random trips; returns
// how many were compared and how many of those stop to charge. Deferring must also weigh fewer
// routes with the charging model.
std::pair<int, int> CompareDeferral(const RoutingData& data, uint32_t seed, int trips, double min_kwh, double max_kwh) {
  Planner planner(data);
  std::mt19937 rng(seed);
  const ZeroOracle zero;
  const HashOracle hash;
  int compared = 0, with_stops = 0;
  uint64_t weighed_deferred = 0, weighed_at_once = 0;
  for (int i = 0; i < trips; ++i) {
    PlanRequest req = RandomTrip(rng, data.network.node_count(), min_kwh, max_kwh);
    for (Strategy s : kStrategies) {
      for (const WaitingOracle* oracle :
           {static_cast<const WaitingOracle*>(&zero), static_cast<const WaitingOracle*>(&hash)}) {
        req.strategy = s;
        INFO("seed " << seed << " trip " << i << " " << StrategyName(s) << (oracle == &zero ? " zero" : " hash"));
        req.defer_estimates = true;
        const absl::StatusOr<Plan> deferred = planner.PlanTrip(req, *oracle);
        req.defer_estimates = false;
        const absl::StatusOr<Plan> at_once = planner.PlanTrip(req, *oracle);
        CheckSamePlan(deferred, at_once);
        if (!deferred.ok() || deferred->status != PlanStatus::kOk) continue;
        ++compared;
        with_stops += deferred->stops.empty() ? 0 : 1;
        weighed_deferred += deferred->stats.routes_considered;
        weighed_at_once += at_once->stats.routes_considered;
      }
    }
  }
  CHECK(weighed_deferred < weighed_at_once);
  return {compared, with_stops};
}

TEST_CASE("Planner: deferred estimates give the same plans on random networks", "[planner]") {
  int compared = 0, with_stops = 0;
  for (uint32_t seed = 31; seed <= 34; ++seed) {
    const RoadNetwork network = testing::RandomNetwork(seed, 10, 10);
    auto f = testing::PrepareRouting(network, SpeedLevelCaps(*BuiltinProfile("autobahn")),
                                     "planner_defer" + std::to_string(seed), 100'000'000);
    REQUIRE(f != nullptr);
    const auto [c, s] = CompareDeferral(f->data, seed, 25, 0.4, 2.0);
    compared += c;
    with_stops += s;
  }
  CHECK(compared > 200);
  CHECK(with_stops > 50);
}

TEST_CASE("Planner: deferred estimates give the same plans on the Germany skeleton", "[planner][real]") {
  EVR_REQUIRE_DATA_FILE(roads, "roads/de-etisplus-impact-graph.graphml");
  (void)roads;
  EVR_REQUIRE_DATA_FILE(register_csv, "charging/bnetza-ladesaeulenregister-2022-01-01.csv");
  (void)register_csv;
  const testing::RealMap& map = testing::kRealMaps[4];
  const std::optional<RoadNetwork> network = testing::LoadRealMap(map);
  REQUIRE(network.has_value());
  auto f = testing::PrepareRouting(*network, SpeedLevelCaps(*BuiltinProfile(map.profile)), "planner_defer_germany",
                                   100'000'000);
  REQUIRE(f != nullptr);
  const auto [compared, with_stops] = CompareDeferral(f->data, 5, 8, 20, 40);
  CHECK(compared > 60);
  CHECK(with_stops > 30);
}

}  // namespace
}  // namespace evr
