// evr-bench routing: preprocessing and query figures of the routing core on a prepared data set.
#include <cstdio>
#include <optional>
#include <random>

#include "router/base/geo.h"
#include "router/network/speed_levels.h"
#include "router/precompute/pareto_ch_build.h"
#include "router/precompute/precompute_routing.h"
#include "router/search/boa_star.h"
#include "router/search/contraction_hierarchy.h"
#include "router/search/pareto_ch.h"
#include "router/search/pareto_router.h"
#include "router/search/reference_search.h"
#include "router/search/routing_data.h"
#include "router/storage/dataset.h"
#include "router/tools/flags.h"
#include "tests/bench/bench.h"
#include "tests/bench/routing_dataset.h"

namespace evr::bench {
namespace {

// The same Pareto set: costs equal point by point (levels may differ on ties between levels).
bool SameCosts(const std::vector<ParetoRoute>& a, const std::vector<ParetoRoute>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    if (a[i].cost != b[i].cost) return false;
  }
  return true;
}

void QueryFigures(const std::string& name, const std::vector<double>& micros) {
  Figure(name + " median", Percentile(micros, 50), "us");
  Figure(name + " p99", Percentile(micros, 99), "us");
}

void PreprocessingFigures(const RoutingData& data, int threads) {
  DataSetWriter scratch;  // sections are built and dropped: only the time and memory count
  RoutingPrecomputeOptions options;
  options.threads = threads;
  // As the data set was made: its trees' budget, and pairs only if it has them.
  if (!data.trees.empty()) options.tree_budget_mwh = data.trees[0].budget();
  options.pair_budget_mwh = data.pairs.has_value() ? data.pairs->budget() : 0;
  RoutingPrecomputeStats stats;
  Stopwatch watch;
  PrecomputeRouting(data.network, data.level_caps, options, &scratch, &stats);
  Figure("ch build time (time metric)", stats.ch_time.seconds * 1000, "ms");
  Figure("ch build time (energy metric)", stats.ch_energy.seconds * 1000, "ms");
  Figure("ch shortcuts (time metric)", static_cast<double>(stats.ch_time.shortcuts), "");
  double pch_seconds = 0;
  uint64_t core = 0, labels = 0;
  for (const ParetoChBuildStats& p : stats.pareto_ch) {
    pch_seconds += p.seconds;
    core = std::max(core, p.core_nodes);
    labels += p.shortcut_labels;
  }
  Figure("pareto ch build time (all levels)", pch_seconds * 1000, "ms");
  Figure("pareto ch shortcut labels (all levels)", static_cast<double>(labels), "");
  Figure("pareto ch core nodes (largest level)", static_cast<double>(core), "");
  Figure("station trees build time", stats.trees_seconds * 1000, "ms");
  Figure("station tree labels", static_cast<double>(stats.tree_labels), "");
  Figure("station table build time", stats.table_seconds * 1000, "ms");
  Figure("preprocessing total time", watch.Seconds() * 1000, "ms");
  Figure("preprocessing peak rss", PeakRssBytes() / 1e6, "MB");
}

// Exact node-to-node sets with no budget between random nodes min_km..max_km apart (straight
// line): the router's choice (BOA* or the Pareto CH) against the reference, each set compared.
void NodePairFigures(const RoutingData& data, int count, double min_km, double max_km) {
  const RoadNetworkView& n = data.network;
  std::vector<LevelNetwork> levels;
  for (float cap : data.level_caps) levels.emplace_back(n, cap);
  ParetoRouter router(data);
  std::mt19937 rng(7);
  std::uniform_int_distribution<uint32_t> node(0, n.node_count() - 1);
  std::vector<double> router_ms, reference_ms, sizes;
  int unlike = 0;
  for (int i = 0, tries = 0; i < count && tries < 1000 * count; ++tries) {
    const uint32_t s = node(rng), t = node(rng);
    const double km = HaversineM(FromFixed(n.node_coord[s]), FromFixed(n.node_coord[t])) / 1000;
    if (km < min_km || km > max_km) continue;
    ++i;
    Stopwatch w1;
    const std::vector<ParetoRoute> got = router.Routes(s, t);
    router_ms.push_back(w1.Seconds() * 1000);
    Stopwatch w2;
    const std::vector<ParetoRoute> want = ReferenceParetoRoutes(levels, s, t);
    reference_ms.push_back(w2.Seconds() * 1000);
    unlike += SameCosts(got, want) ? 0 : 1;
    sizes.push_back(static_cast<double>(want.size()));
    std::fprintf(stderr, "\rnode pair %d/%d: %.0f km, %zu routes, router %.0f ms, reference %.0f ms", i, count, km,
                 want.size(), router_ms.back(), reference_ms.back());
  }
  std::fprintf(stderr, "\n");
  if (router_ms.empty()) return;
  Figure("pareto node pairs", static_cast<double>(router_ms.size()), "");
  Figure(router.UsesBoaStar() ? "pareto node pair router (boa*) median" : "pareto node pair router (ch) median",
         Percentile(router_ms, 50), "ms");
  Figure("pareto node pair router p99", Percentile(router_ms, 99), "ms");
  Figure("pareto node pair reference median", Percentile(reference_ms, 50), "ms");
  Figure("pareto node pair reference p99", Percentile(reference_ms, 99), "ms");
  Figure("pareto node pair speedup vs reference (medians)", Percentile(reference_ms, 50) / Percentile(router_ms, 50),
         "x");
  Figure("pareto node pair set size median", Percentile(sizes, 50), "");
  Figure("pareto node pair sets unlike the reference", unlike, "");
}

int BenchRouting(const std::vector<std::string>& args) {
  std::string path, preprocess = "yes";
  int pairs = 1000, pareto_pairs = 200, threads = 2, node_pairs = 0;
  double min_km = 200, max_km = 400;
  Flags flags("evr-bench routing", BenchUsage("routing"));
  flags.String("--dataset", "FILE", &path, "the data set (required)");
  flags.Value("--pairs", "N", "one-to-one queries (default 1000)", IntIn(&pairs, 0, 100'000'000));
  flags.Value("--pareto-pairs", "N", "Pareto queries (default 200)", IntIn(&pareto_pairs, 0, 100'000'000));
  flags.Value("--threads", "N", "preprocessing threads (default 2)", IntIn(&threads, 1, 1024));
  flags.Value("--preprocess", "yes|no", "time the preprocessing too (default yes)", OneOf(&preprocess, {"yes", "no"}));
  flags.Value("--node-pairs", "N", "exact node-to-node queries with no budget, router against reference (default 0)",
              IntIn(&node_pairs, 0, 100'000));
  flags.Value("--min-km", "KM", "node pairs at least this far apart (default 200)", NumberIn(&min_km, 0, 1e5));
  flags.Value("--max-km", "KM", "and at most (default 400)", NumberIn(&max_km, 0, 1e5));
  if (std::optional<int> rc = flags.Parse(args)) return *rc;
  const std::unique_ptr<LoadedRouting> loaded = OpenRouting(path, "routing");
  if (!loaded) return path.empty() ? 2 : 1;
  const RoutingData* data = &loaded->data;
  const RoadNetworkView& n = data->network;
  Figure("nodes", n.node_count(), "");
  Figure("arcs", n.arc_count(), "");
  Figure("stations", n.station_count(), "");
  Figure("speed levels", static_cast<double>(data->level_caps.size()), "");
  if (preprocess == "yes") PreprocessingFigures(*data, threads);

  std::mt19937 rng(1);
  std::uniform_int_distribution<uint32_t> node(0, n.node_count() - 1);
  {
    ContractionHierarchyQuery query(data->ch_time);
    std::vector<double> micros;
    const std::vector<uint32_t> weights = ArcWeights(n, Metric::kTime);
    std::vector<double> dijkstra_micros;
    double settled = 0;
    for (int i = 0; i < pairs; ++i) {
      const uint32_t s = node(rng), t = node(rng);
      Stopwatch w;
      query.Distance(s, t);
      micros.push_back(w.Seconds() * 1e6);
      settled += static_cast<double>(query.last_settled());
      if (i < 100) {
        Stopwatch d;
        DijkstraPath(n, weights, s, t);
        dijkstra_micros.push_back(d.Seconds() * 1e6);
      }
    }
    QueryFigures("ch query", micros);
    Figure("ch query settled nodes mean", settled / std::max(1, pairs), "");
    Figure("dijkstra query median", Percentile(dijkstra_micros, 50), "us");
  }

  if (node_pairs > 0) NodePairFigures(*data, node_pairs, min_km, max_km);

  // Pareto queries between random stations: plain reference, Pareto CH + core, trees, table.
  if (n.station_count() < 2) return 0;
  const uint64_t budget = data->trees.empty() ? 100'000'000 : data->trees[0].budget();
  std::vector<LevelNetwork> levels;
  for (float cap : data->level_caps) levels.emplace_back(n, cap);
  ParetoRouter router(*data);
  std::vector<BoaStarSearch> boa;
  for (const LevelNetwork& level : levels) boa.emplace_back(level.view());
  std::uniform_int_distribution<uint32_t> station(0, n.station_count() - 1);
  std::vector<double> reference_us, pch_us, boa_us, trees_us, table_us, sizes;
  int boa_mismatches = 0;
  for (int i = 0; i < pareto_pairs; ++i) {
    const uint32_t a = station(rng), b = station(rng);
    const uint32_t s = n.station_node[a], t = n.station_node[b];
    Stopwatch w1;
    const std::vector<ParetoRoute> reference = ReferenceParetoRoutes(levels, s, t, budget);
    reference_us.push_back(w1.Seconds() * 1e6);
    Stopwatch w2;
    router.Routes(s, t, budget);
    pch_us.push_back(w2.Seconds() * 1e6);
    Stopwatch w5;
    std::vector<ParetoRoute> per_level;
    for (uint32_t level = 0; level < boa.size(); ++level) {
      for (ParetoPath& p : boa[level].Run(s, t, budget)) per_level.push_back({p.cost, level, {}});
    }
    const std::vector<ParetoRoute> boa_routes = MergeLevels(std::move(per_level));
    boa_us.push_back(w5.Seconds() * 1e6);
    boa_mismatches += SameCosts(boa_routes, reference) ? 0 : 1;
    if (!data->trees.empty()) {
      Stopwatch w3;
      router.StationRoutes(a, b);
      trees_us.push_back(w3.Seconds() * 1e6);
    }
    if (data->table) {
      Stopwatch w4;
      data->table->Lookup(a, b);
      table_us.push_back(w4.Seconds() * 1e6);
    }
    sizes.push_back(static_cast<double>(reference.size()));
  }
  QueryFigures("pareto reference query", reference_us);
  QueryFigures("pareto ch+core query", pch_us);
  QueryFigures("pareto boa* query", boa_us);
  Figure("pareto boa* speedup vs reference", Percentile(reference_us, 50) / Percentile(boa_us, 50), "x");
  Figure("pareto boa* sets unlike the reference", boa_mismatches, "");
  Figure(
      "pareto set size mean",
      [&] {
        double s = 0;
        for (double x : sizes) s += x;
        return s / static_cast<double>(sizes.size());
      }(),
      "");
  Figure("pareto set size max", Percentile(sizes, 100), "");
  Figure("pareto ch speedup vs reference", Percentile(reference_us, 50) / Percentile(pch_us, 50), "x");
  if (!trees_us.empty()) {
    QueryFigures("pareto trees query", trees_us);
    Figure("pareto trees speedup vs reference", Percentile(reference_us, 50) / Percentile(trees_us, 50), "x");
  }
  if (data->table) {
    QueryFigures("pareto table query", table_us);
    Figure("pareto table speedup vs reference", Percentile(reference_us, 50) / Percentile(table_us, 50), "x");
    const StationTableView& t = *data->table;
    const double bytes = static_cast<double>(t.bytes.size() + t.pair_target.size() * 4 + t.first_byte.size() * 8 +
                                             t.first_pair.size() * 4);
    Figure("pareto table pairs", static_cast<double>(t.pair_count()), "");
    Figure("pareto table bytes", bytes, "B");
    Figure("pareto table bytes per pair", bytes / static_cast<double>(std::max<uint64_t>(1, t.pair_count())), "B");
  }
  return 0;
}

EVR_BENCH("routing", "--dataset FILE [--pairs N] [--pareto-pairs N] [--threads N] [--preprocess yes|no]", BenchRouting);

}  // namespace
}  // namespace evr::bench
