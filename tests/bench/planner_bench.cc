// evr-bench planner: plan latency for random long trips, per strategy, with no and with a
// synthetic waiting oracle.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/str_split.h"
#include "router/planner/planner.h"
#include "router/search/routing_data.h"
#include "router/storage/dataset.h"
#include "router/tools/flags.h"
#include "tests/bench/bench.h"
#include "tests/bench/routing_dataset.h"

namespace evr::bench {
namespace {

// Waits that vary by station and hour, so that the oracle changes decisions: up to 40 min at the
// busiest stations in the afternoon, 0 at night.
class SyntheticOracle final : public WaitingOracle {
 public:
  void ExpectedWait(std::span<const WaitQuery> queries, std::span<double> wait_s) const override {
    for (size_t i = 0; i < queries.size(); ++i) {
      const double hour = std::fmod(queries[i].arrival_s / 3600.0, 24.0);
      const double busy = std::max(0.0, std::sin((hour - 8) / 12 * 3.14159265));
      wait_s[i] = 2400.0 * busy * static_cast<double>((queries[i].station * 2654435761u) % 100) / 100.0;
    }
  }
  bool AnswersLocally() const override { return true; }
};

int BenchPlanner(const std::vector<std::string>& args) {
  std::string path, strategy_list, dump_path;
  int trips = 200;
  int only_trip = -1;
  double min_km = 450, max_km = 550;
  Flags flags("evr-bench planner", BenchUsage("planner"));
  flags.String("--dataset", "FILE", &path, "the data set (required)");
  flags.Value("--trips", "N", "trips (default 200)", IntIn(&trips, 0, 10'000'000));
  flags.Value("--min-km", "KM", "shortest trip (default 450)", NumberIn(&min_km, 0, 1e5));
  flags.Value("--max-km", "KM", "longest trip (default 550)", NumberIn(&max_km, 0, 1e5));
  // --strategies a,b: only these (default all six). --dump FILE: one line per plan (stations, times),
  // so that a change meant to keep plans identical can be checked with diff.
  flags.String("--strategies", "S,..", &strategy_list, "only these strategies (default all six)");
  flags.String("--dump", "FILE", &dump_path, "one line per plan, for diff");
  // --trip I: plan only the I-th of the drawn trips (the same draw as without it), e.g. to profile
  // the slowest one, which the run names on stderr.
  flags.Value("--trip", "I", "plan only trip I of the draw (default all)", IntIn(&only_trip, 0, 10'000'000));
  if (std::optional<int> rc = flags.Parse(args)) return *rc;
  std::vector<Strategy> strategies;
  for (Strategy s : {Strategy::kAdaptive, Strategy::kMinCharge, Strategy::kCharge80, Strategy::kFullCharge,
                     Strategy::kFastest, Strategy::kEconomic}) {
    if (strategy_list.empty()) {
      strategies.push_back(s);
      continue;
    }
    for (absl::string_view name : absl::StrSplit(strategy_list, ',')) {
      if (name == StrategyName(s)) strategies.push_back(s);
    }
  }
  if (strategies.empty()) {
    std::fprintf(stderr,
                 "evr-bench planner: --strategies %s names none of adaptive, min-charge, charge-80, "
                 "full-charge, fastest, economic\n",
                 strategy_list.c_str());
    return 2;
  }
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> dump(nullptr, std::fclose);
  if (!dump_path.empty()) {
    dump.reset(std::fopen(dump_path.c_str(), "w"));
    if (!dump) {
      std::fprintf(stderr, "evr-bench planner: cannot write --dump %s\n", dump_path.c_str());
      return 1;
    }
  }
  const std::unique_ptr<LoadedRouting> loaded = OpenRouting(path, "planner");
  if (!loaded) return path.empty() ? 2 : 1;
  const RoutingData* data = &loaded->data;
  const RoadNetworkView& n = data->network;
  // Trip ends: random node pairs whose straight-line distance is in [min_km, max_km]; batteries
  // uniform 20-40 kWh as in the paper.
  std::mt19937 rng(7);
  std::uniform_int_distribution<uint32_t> node(0, n.node_count() - 1);
  std::uniform_real_distribution<double> battery(20, 40), start(0, 86400);
  std::vector<PlanRequest> requests;
  for (int guard = 0; static_cast<int>(requests.size()) < trips && guard < trips * 10000; ++guard) {
    const uint32_t s = node(rng), t = node(rng);
    const double km = HaversineM(FromFixed(n.node_coord[s]), FromFixed(n.node_coord[t])) / 1000;
    if (km < min_km || km > max_km) continue;
    PlanRequest r;
    r.origin = s;
    r.destination = t;
    r.departure_s = start(rng);
    r.vehicle = GenericVehicle(battery(rng));
    requests.push_back(r);
  }
  if (requests.empty()) {
    std::fprintf(stderr, "evr-bench planner: no node pairs %.0f-%.0f km apart\n", min_km, max_km);
    return 1;
  }
  Figure("planner trips", static_cast<double>(requests.size()), "");
  Planner planner(*data);
  const ZeroOracle zero;
  const SyntheticOracle synthetic;
  for (const auto& [oracle_name, oracle] :
       {std::pair<const char*, const WaitingOracle*>{"zero", &zero}, {"synthetic", &synthetic}}) {
    for (Strategy strategy : strategies) {
      std::vector<double> ms, cpu_ms;
      std::vector<std::pair<double, size_t>> by_time;  // (ms, trip), for the slowest on stderr
      double evaluations = 0, cut = 0, expanded = 0, considered = 0, total_h = 0;
      int reachable = 0;
      for (size_t i = 0; i < requests.size(); ++i) {
        if (only_trip >= 0 && i != static_cast<size_t>(only_trip)) continue;
        PlanRequest r = requests[i];
        r.strategy = strategy;
        Stopwatch w;
        ThreadCpuStopwatch cpu;
        absl::StatusOr<Plan> plan = planner.PlanTrip(r, *oracle);
        cpu_ms.push_back(cpu.Seconds() * 1000);
        ms.push_back(w.Seconds() * 1000);
        by_time.emplace_back(ms.back(), i);
        if (dump) {
          std::fprintf(dump.get(), "%s %s %zu", StrategyName(strategy), oracle_name, i);
          if (plan.ok() && plan->status == PlanStatus::kOk) {
            for (const PlanStop& stop : plan->stops) {
              std::fprintf(dump.get(), " %u:%.3f:%.6f", stop.station, stop.charge_s, stop.soc_out);
            }
            std::fprintf(dump.get(), " total %.6f\n", plan->total_s);
          } else {
            std::fprintf(dump.get(), " %s\n", plan.ok() ? "unreachable" : "error");
          }
        }
        if (!plan.ok() || plan->status != PlanStatus::kOk) continue;
        ++reachable;
        evaluations += static_cast<double>(plan->stats.exact_evaluations);
        cut += static_cast<double>(plan->stats.cut_evaluations);
        expanded += static_cast<double>(plan->stats.expanded);
        considered += static_cast<double>(plan->stats.routes_considered);
        total_h += plan->total_s / 3600;
      }
      const std::string name = std::string(StrategyName(strategy)) + " " + oracle_name;
      std::sort(by_time.rbegin(), by_time.rend());
      for (size_t k = 0; k < std::min<size_t>(3, by_time.size()); ++k) {
        std::fprintf(stderr, "slowest %s: trip %zu, %.1f ms\n", name.c_str(), by_time[k].second, by_time[k].first);
      }
      if (strategy == Strategy::kAdaptive && std::string(oracle_name) == "zero") {
        Figure("plan median", Percentile(ms, 50), "ms");
        Figure("plan p99", Percentile(ms, 99), "ms");
        Figure("plan cpu median", Percentile(cpu_ms, 50), "ms");
        Figure("plan cpu p99", Percentile(cpu_ms, 99), "ms");
      }
      Figure("plan median " + name, Percentile(ms, 50), "ms");
      Figure("plan p99 " + name, Percentile(ms, 99), "ms");
      Figure("plan cpu median " + name, Percentile(cpu_ms, 50), "ms");
      Figure("plan cpu p99 " + name, Percentile(cpu_ms, 99), "ms");
      Figure("plan reachable " + name, reachable, "");
      Figure("plan exact evaluations mean " + name, evaluations / std::max(1, reachable), "");
      Figure("plan cut evaluations mean " + name, cut / std::max(1, reachable), "");
      Figure("plan expanded mean " + name, expanded / std::max(1, reachable), "");
      Figure("plan routes considered mean " + name, considered / std::max(1, reachable), "");
      Figure("plan total time mean " + name, total_h / std::max(1, reachable), "h");
    }
  }
  return 0;
}

EVR_BENCH("planner",
          "--dataset FILE [--trips N] [--min-km KM] [--max-km KM] [--strategies S,..] [--dump FILE] [--trip I]",
          BenchPlanner);

}  // namespace
}  // namespace evr::bench
