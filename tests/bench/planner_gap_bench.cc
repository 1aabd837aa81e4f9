// evr-bench planner-gap: each strategy's optimality gap against the exhaustive reference
// (tests/router/planner/planner_brute_force.h: <= 3 stops, SOC grid 0.01, every Pareto route), on small random
// networks and, with --dataset, on trips of a real data set restricted to the stations nearest
// the trip's straight line (the planner gets the same stations through station_excluded).
#include <algorithm>
#include <cstdio>
#include <map>
#include <optional>
#include <random>

#include "router/base/geo.h"
#include "router/network/speed_levels.h"
#include "router/planner/planner.h"
#include "router/tools/flags.h"
#include "tests/bench/bench.h"
#include "tests/bench/routing_dataset.h"
#include "tests/map_fixtures.h"
#include "tests/router/planner/planner_brute_force.h"
#include "tests/routing_fixture.h"

namespace evr::bench {
namespace {

constexpr Strategy kStrategies[] = {Strategy::kAdaptive,   Strategy::kMinCharge, Strategy::kCharge80,
                                    Strategy::kFullCharge, Strategy::kFastest,   Strategy::kEconomic};

class StationWaits final : public WaitingOracle {
 public:
  explicit StationWaits(std::vector<double> waits) : waits_(std::move(waits)) {}
  void ExpectedWait(std::span<const WaitQuery> queries, std::span<double> wait_s) const override {
    for (size_t i = 0; i < queries.size(); ++i) wait_s[i] = waits_[queries[i].station];
  }

 private:
  std::vector<double> waits_;
};

struct Gaps {
  std::map<Strategy, std::vector<double>> gap;
  std::map<Strategy, int> unreachable;  // the reference reached it, the strategy did not
  int instances = 0, with_stops = 0;
  double brute_s = 0;
};

void Compare(const RoutingData& data, Planner& planner, ParetoRouter& router, PlanRequest req,
             const WaitingOracle& oracle, const std::vector<uint32_t>& candidates, Gaps* gaps) {
  Stopwatch w;
  const testing::BruteForceResult best = testing::BruteForcePlan(data, router, req, oracle, candidates, 3, 0.01);
  gaps->brute_s += w.Seconds();
  if (!best.reachable || best.total_s <= 0) return;
  ++gaps->instances;
  gaps->with_stops += best.stations.empty() ? 0 : 1;
  for (Strategy s : kStrategies) {
    req.strategy = s;
    const absl::StatusOr<Plan> plan = planner.PlanTrip(req, oracle);
    if (!plan.ok() || plan->status != PlanStatus::kOk) {
      ++gaps->unreachable[s];
      continue;
    }
    gaps->gap[s].push_back(std::max(0.0, (plan->total_s - best.total_s) / best.total_s));
  }
}

void Report(const std::string& where, const Gaps& gaps) {
  Figure("gap instances " + where, gaps.instances, "");
  Figure("gap instances with stops " + where, gaps.with_stops, "");
  Figure("gap brute force mean " + where, gaps.brute_s * 1000 / std::max(1, gaps.instances), "ms");
  for (Strategy s : kStrategies) {
    const auto it = gaps.gap.find(s);
    const std::string name = std::string(StrategyName(s)) + " " + where;
    if (it == gaps.gap.end() || it->second.empty()) continue;
    const std::vector<double>& g = it->second;
    const double optimal = static_cast<double>(std::count_if(g.begin(), g.end(), [](double x) { return x < 1e-6; }));
    Figure("gap median " + name, Percentile(g, 50) * 100, "%");
    Figure("gap p90 " + name, Percentile(g, 90) * 100, "%");
    Figure("gap max " + name, Percentile(g, 100) * 100, "%");
    Figure("gap optimal share " + name, optimal / static_cast<double>(g.size()) * 100, "%");
    const auto u = gaps.unreachable.find(s);
    Figure("gap missed " + name, u == gaps.unreachable.end() ? 0 : u->second, "");
  }
}

int BenchPlannerGap(const std::vector<std::string>& args) {
  int instances = 200, stations = 8, trips = 50;
  double min_km = 250, max_km = 350;
  std::string path;
  Flags flags("evr-bench planner-gap", BenchUsage("planner-gap"));
  flags.Value("--instances", "N", "random instances (default 200)", IntIn(&instances, 0, 10'000'000));
  flags.Value("--stations", "N", "stations per random network (default 8)", IntIn(&stations, 1, 10'000));
  flags.String("--dataset", "FILE", &path, "also trips of this data set");
  flags.Value("--trips", "N", "data set trips (default 50)", IntIn(&trips, 0, 10'000'000));
  flags.Value("--min-km", "KM", "shortest trip (default 250)", NumberIn(&min_km, 0, 1e5));
  flags.Value("--max-km", "KM", "longest trip (default 350)", NumberIn(&max_km, 0, 1e5));
  if (std::optional<int> rc = flags.Parse(args)) return *rc;
  {
    Gaps gaps;
    std::mt19937 rng(1);
    for (uint32_t seed = 1; gaps.instances < instances && seed <= 1000; ++seed) {
      const RoadNetwork network = testing::RandomNetwork(seed, 10, stations);
      auto f = testing::PrepareRouting(network, SpeedLevelCaps(*BuiltinProfile("autobahn")),
                                       "gap_bench" + std::to_string(seed));
      if (!f) return 1;
      const RoadNetworkView& n = f->data.network;
      std::vector<uint32_t> all(n.station_count());
      for (uint32_t s = 0; s < n.station_count(); ++s) all[s] = s;
      std::uniform_int_distribution<uint32_t> node(0, n.node_count() - 1);
      std::uniform_real_distribution<double> battery(0.3, 1.5), wait(0, 1800), soc(0.3, 1.0);
      std::vector<double> waits(n.station_count());
      for (double& x : waits) x = rng() % 2 == 0 ? 0 : wait(rng);
      const StationWaits oracle(waits);
      Planner planner(f->data);
      ParetoRouter router(f->data);
      for (int i = 0; i < 10; ++i) {
        PlanRequest req;
        req.origin = node(rng);
        req.destination = node(rng);
        req.vehicle = GenericVehicle(battery(rng));
        req.vehicle.initial_soc = soc(rng);
        Compare(f->data, planner, router, req, oracle, all, &gaps);
      }
    }
    Report("random", gaps);
  }
  if (path.empty()) return 0;
  const std::unique_ptr<LoadedRouting> loaded = OpenRouting(path, "planner-gap");
  if (!loaded) return 1;
  const RoutingData& data = loaded->data;
  const RoadNetworkView& n = data.network;
  Planner planner(data);
  ParetoRouter router(data);
  std::mt19937 rng(3);
  std::uniform_int_distribution<uint32_t> node(0, n.node_count() - 1);
  std::uniform_real_distribution<double> battery(25, 40), wait(0, 1800);
  std::vector<double> waits(n.station_count());
  for (double& x : waits) x = rng() % 2 == 0 ? 0 : wait(rng);
  const StationWaits oracle(waits);
  Gaps gaps;
  for (int guard = 0; gaps.instances < trips && guard < trips * 20000; ++guard) {
    const uint32_t s = node(rng), t = node(rng);
    const LatLon a = FromFixed(n.node_coord[s]), b = FromFixed(n.node_coord[t]);
    const double km = HaversineM(a, b) / 1000;
    if (km < min_km || km > max_km) continue;
    // The `stations` stations closest to the straight line between the trip's ends.
    std::vector<std::pair<double, uint32_t>> near;
    for (uint32_t st = 0; st < n.station_count(); ++st) {
      near.emplace_back(ProjectOntoSegment(FromFixed(n.station_coord[st]), a, b).distance_m, st);
    }
    const size_t keep = std::min(near.size(), static_cast<size_t>(stations));
    std::partial_sort(near.begin(), near.begin() + static_cast<std::ptrdiff_t>(keep), near.end());
    near.resize(keep);
    PlanRequest req;
    req.origin = s;
    req.destination = t;
    req.vehicle = GenericVehicle(battery(rng));
    req.station_excluded.assign(n.station_count(), true);
    std::vector<uint32_t> candidates;
    for (const auto& [d, st] : near) {
      req.station_excluded[st] = false;
      candidates.push_back(st);
    }
    Compare(data, planner, router, req, oracle, candidates, &gaps);
  }
  Report("dataset", gaps);
  return 0;
}

EVR_BENCH("planner-gap", "[--instances N] [--stations N] [--dataset FILE [--trips N] [--min-km KM] [--max-km KM]]",
          BenchPlannerGap);

}  // namespace
}  // namespace evr::bench
