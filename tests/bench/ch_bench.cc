// evr-bench ch: the single-criterion CH alone, built here on the data set's network (time
// metric) and queried between random nodes: build time, shortcuts, query median / p99 and
// settled nodes, checked against Dijkstra on some pairs. For side-by-side runs with other CH
// libraries on the same graph (evr-prepare --export-dimacs).
#include <cstdio>
#include <optional>
#include <random>

#include "router/network/metric.h"
#include "router/precompute/ch_build.h"
#include "router/search/contraction_hierarchy.h"
#include "router/search/reference_search.h"
#include "router/tools/flags.h"
#include "tests/bench/bench.h"
#include "tests/bench/routing_dataset.h"

namespace evr::bench {
namespace {

int BenchCh(const std::vector<std::string>& args) {
  std::string path;
  int queries = 10000, checks = 20;
  Flags flags("evr-bench ch", BenchUsage("ch"));
  flags.String("--dataset", "FILE", &path, "the data set (required)");
  flags.Value("--queries", "N", "random queries (default 10000)", IntIn(&queries, 1, 100'000'000));
  flags.Value("--check", "N", "queries compared with Dijkstra (default 20)", IntIn(&checks, 0, 1'000'000));
  if (std::optional<int> rc = flags.Parse(args)) return *rc;
  std::unique_ptr<LoadedRouting> loaded = OpenRouting(path, "ch");
  if (!loaded) return path.empty() ? 2 : 1;
  const RoadNetworkView& n = loaded->data.network;
  const std::vector<uint32_t> weights = ArcWeights(n, Metric::kTime);
  const std::vector<uint32_t> tails = n.ComputeTails();
  ChBuildStats stats;
  Stopwatch build;
  const ChData ch = BuildContractionHierarchy(n.node_count(), tails, n.head, weights, {}, &stats);
  Figure("ch build time", build.Seconds(), "s");
  Figure("ch shortcuts", static_cast<double>(stats.shortcuts), "");
  Figure("ch upward arcs", static_cast<double>(stats.up_arcs), "");
  ContractionHierarchyQuery query(View(ch));
  std::mt19937 rng(1);
  std::uniform_int_distribution<uint32_t> node(0, n.node_count() - 1);
  std::vector<double> micros;
  double settled = 0;
  uint64_t distance_sum = 0;  // of the reachable pairs: equal sums for equal distances elsewhere
  int wrong = 0;
  for (int i = 0; i < queries; ++i) {
    const uint32_t s = node(rng), t = node(rng);
    Stopwatch w;
    const uint64_t d = query.Distance(s, t);
    micros.push_back(w.Seconds() * 1e6);
    settled += static_cast<double>(query.last_settled());
    if (d != kInfDistance) distance_sum += d;
    if (i < checks) wrong += DijkstraPath(n, weights, s, t).distance == d ? 0 : 1;
  }
  Figure("ch query median", Percentile(micros, 50), "us");
  Figure("ch query p99", Percentile(micros, 99), "us");
  Figure("ch query settled nodes mean", settled / std::max(1, queries), "");
  std::printf("ch query distance sum: %llu\n", static_cast<unsigned long long>(distance_sum));  // all digits
  Figure("ch queries unlike dijkstra", wrong, "");
  return wrong == 0 ? 0 : 1;
}

EVR_BENCH("ch", "--dataset FILE [--queries N] [--check N]", BenchCh);

}  // namespace
}  // namespace evr::bench
