// evr-bench sweep: one-to-all Pareto sweeps (router/search/pareto_sweep.h) from random stations,
// within an energy budget: what precomputing every station's Pareto sets would cost, checked
// against the reference search on some station pairs.
#include <cstdio>
#include <optional>
#include <random>

#include "router/network/speed_levels.h"
#include "router/search/pareto_sweep.h"
#include "router/search/reference_search.h"
#include "router/tools/flags.h"
#include "tests/bench/bench.h"
#include "tests/bench/routing_dataset.h"

namespace evr::bench {
namespace {

int BenchSweep(const std::vector<std::string>& args) {
  std::string path;
  int sources = 20, checks = 5;
  uint32_t level = 0;
  double budget_kwh = 40;
  Flags flags("evr-bench sweep", BenchUsage("sweep"));
  flags.String("--dataset", "FILE", &path, "the data set (required)");
  flags.Value("--sources", "N", "sweeps from random stations (default 20)", IntIn(&sources, 1, 1'000'000));
  flags.Value("--budget-kwh", "KWH", "energy budget (default 40)", NumberIn(&budget_kwh, 0, 4000));
  flags.Value("--level", "L", "speed level (default 0)", IntIn(&level, 0, 3));
  flags.Value("--check", "N", "sets compared with the reference search (default 5)", IntIn(&checks, 0, 1'000'000));
  if (std::optional<int> rc = flags.Parse(args)) return *rc;
  std::unique_ptr<LoadedRouting> loaded = OpenRouting(path, "sweep");
  if (!loaded) return path.empty() ? 2 : 1;
  const RoadNetworkView& n = loaded->data.network;
  const uint64_t budget = static_cast<uint64_t>(budget_kwh * 1e6);
  if (n.station_count() < 2 || level >= loaded->data.level_caps.size()) {
    std::fprintf(stderr, "evr-bench sweep: needs stations and an existing --level\n");
    return 2;
  }
  const LevelNetwork net(n, loaded->data.level_caps[level]);
  Stopwatch build;
  ParetoSweep sweep(net.view());
  Figure("sweep graph build", build.Seconds() * 1000, "ms");
  std::mt19937 rng(1);
  std::uniform_int_distribution<uint32_t> station(0, n.station_count() - 1);
  std::vector<double> ms, labels, reached, points;
  int checked = 0, unlike = 0;
  double check_ms = 0;
  for (int i = 0; i < sources; ++i) {
    const uint32_t a = station(rng);
    Stopwatch w;
    sweep.Run(n.station_node[a], budget);
    ms.push_back(w.Seconds() * 1000);
    labels.push_back(static_cast<double>(sweep.last_labels()));
    std::vector<uint32_t> hit;
    double p = 0;
    for (uint32_t b = 0; b < n.station_count(); ++b) {
      const size_t k = b == a ? 0 : sweep.CostsAt(n.station_node[b]).size();
      if (k > 0) hit.push_back(b);
      p += static_cast<double>(k);
    }
    reached.push_back(static_cast<double>(hit.size()));
    points.push_back(hit.empty() ? 0 : p / static_cast<double>(hit.size()));
    if (checked < checks && !hit.empty()) {
      const uint32_t b = hit[std::uniform_int_distribution<size_t>(0, hit.size() - 1)(rng)];
      Stopwatch r;
      std::vector<Cost> want;
      for (const ParetoPath& ref : ReferenceParetoSearch(net.view(), n.station_node[a], n.station_node[b], budget)) {
        want.push_back(ref.cost);
      }
      check_ms += r.Seconds() * 1000;
      unlike += want == sweep.CostsAt(n.station_node[b]) ? 0 : 1;
      ++checked;
    }
    std::fprintf(stderr, "\rsweep %d/%d", i + 1, sources);
  }
  std::fprintf(stderr, "\n");
  double total_labels = 0, total_ms = 0;
  for (size_t i = 0; i < ms.size(); ++i) total_labels += labels[i], total_ms += ms[i];
  Figure("sweep budget", static_cast<double>(budget) / 1e6, "kWh");
  Figure("sweep median", Percentile(ms, 50), "ms");
  Figure("sweep p99", Percentile(ms, 99), "ms");
  Figure("sweep labels mean", total_labels / static_cast<double>(ms.size()), "");
  Figure("sweep labels per second", total_labels / (total_ms / 1000), "");
  Figure("sweep stations reached mean", Percentile(reached, 50), "");
  Figure("sweep points per reached station median", Percentile(points, 50), "");
  Figure("sweep all stations, one thread (estimate)", Percentile(ms, 50) * n.station_count() / 1000, "s");
  Figure("sweep sets checked against the reference", checked, "");
  Figure("sweep sets unlike the reference", unlike, "");
  if (checked > 0) Figure("reference one-to-one mean", check_ms / checked, "ms");
  Figure("sweep peak rss", PeakRssBytes() / 1e6, "MB");
  return unlike == 0 ? 0 : 1;
}

EVR_BENCH("sweep", "--dataset FILE [--sources N] [--budget-kwh KWH] [--level L] [--check N]", BenchSweep);

}  // namespace
}  // namespace evr::bench
