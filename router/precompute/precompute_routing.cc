#include "router/precompute/precompute_routing.h"

#include <atomic>
#include <chrono>
#include <functional>
#include <thread>

#include "absl/strings/str_cat.h"
#include "router/network/metric.h"
#include "router/network/speed_levels.h"
#include "router/precompute/ch_build.h"
#include "router/precompute/pareto_ch_build.h"
#include "router/precompute/station_table_build.h"
#include "router/precompute/station_trees_build.h"
#include "router/storage/network_io.h"
#include "router/storage/routing_sections.h"

namespace evr {
namespace {

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

void PrecomputeRouting(const RoadNetworkView& network, const std::vector<float>& level_caps,
                       const RoutingPrecomputeOptions& options, DataSetWriter* writer, RoutingPrecomputeStats* stats,
                       const ProgressCallback& progress) {
  RoutingPrecomputeStats local;
  RoutingPrecomputeStats& st = stats ? *stats : local;
  writer->Add("network.speed_levels", level_caps);
  const std::vector<uint32_t> tails = network.ComputeTails();

  // The contractions are independent and single-threaded each, so they run side by side on
  // `threads` workers: the two metrics' CHs, then the levels' Pareto CHs. Only the job that
  // comes first reports progress, so that the display stays one phase at a time.
  auto run_parallel = [&](size_t jobs, const std::function<void(size_t, const ProgressCallback&)>& job) {
    std::atomic<size_t> next{0};
    auto worker = [&](bool reports) {
      for (size_t i = next++; i < jobs; i = next++) job(i, reports && i == 0 ? progress : ProgressCallback());
    };
    std::vector<std::thread> pool;
    for (int t = 1; t < std::min<int>(options.threads, static_cast<int>(jobs)); ++t) pool.emplace_back(worker, false);
    worker(true);
    for (std::thread& th : pool) th.join();
  };

  const Metric metrics[] = {Metric::kTime, Metric::kEnergy};
  ChData chs[2];
  run_parallel(2, [&](size_t i, const ProgressCallback& report) {
    const std::vector<uint32_t> weights = ArcWeights(network, metrics[i]);
    chs[i] = BuildContractionHierarchy(network.node_count(), tails, network.head, weights, {},
                                       i == 0 ? &st.ch_time : &st.ch_energy, report,
                                       absl::StrCat("contraction (", MetricName(metrics[i]), ")"));
  });
  for (size_t i = 0; i < 2; ++i) AddChSections(chs[i], absl::StrCat("ch.", MetricName(metrics[i])), writer);

  std::vector<ParetoChData> pchs(level_caps.size());
  st.pareto_ch.assign(level_caps.size(), {});
  run_parallel(level_caps.size(), [&](size_t level, const ProgressCallback& report) {
    const LevelNetwork level_network(network, level_caps[level]);
    pchs[level] = BuildParetoCh(level_network.view(), options.pareto_ch, &st.pareto_ch[level], report);
  });

  bool cores = false;
  for (const ParetoChData& pch : pchs) cores |= View(pch).core_first_rank() < View(pch).node_count();
  st.tree_budget_mwh = options.tree_budget_mwh.value_or(cores ? kCoreTreeBudgetMwh : kFullTreeBudgetMwh);
  std::vector<StationTreesData> trees;
  for (size_t level = 0; level < level_caps.size(); ++level) {
    AddParetoChSections(pchs[level], absl::StrCat("pch.", level), writer);
    if (!options.trees) continue;
    const auto start = std::chrono::steady_clock::now();
    trees.push_back(BuildStationTrees(View(pchs[level]), network.station_node, st.tree_budget_mwh, options.threads,
                                      progress, absl::StrCat("station trees (level ", level, ")")));
    st.trees_seconds += SecondsSince(start);
    st.tree_labels += trees.back().cost.size();
    AddStationTreesSections(trees.back(), absl::StrCat("trees.", level), writer);
  }
  if (options.trees && options.table) {
    const auto start = std::chrono::steady_clock::now();
    std::vector<StationTreesView> views;
    for (const StationTreesData& t : trees) views.push_back(View(t));
    const StationTableData table = BuildStationTable(views, options.threads, progress);
    st.table_seconds = SecondsSince(start);
    st.table_pairs = table.pair_target.size();
    st.table_bytes =
        table.bytes.size() + table.pair_target.size() * 4 + table.first_byte.size() * 8 + table.first_pair.size() * 4;
    AddStationTableSections(table, writer);
  }
  if (options.pair_budget_mwh > 0) {
    const StationPairsData pairs =
        BuildStationPairs(network, level_caps, options.pair_budget_mwh, options.threads, &st.pairs, progress);
    st.pairs_count = pairs.pair_target.size();
    st.pairs_bytes =
        pairs.bytes.size() + pairs.pair_target.size() * 4 + pairs.first_byte.size() * 8 + pairs.first_pair.size() * 4;
    AddStationPairsSections(pairs, writer);
  }
}

}  // namespace evr
