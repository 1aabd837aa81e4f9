#include "router/precompute/station_trees_build.h"

#include <algorithm>
#include <atomic>
#include <mutex>
#include <thread>

namespace evr {

StationTreesData BuildStationTrees(const ParetoChView& ch, std::span<const uint32_t> station_nodes,
                                   uint64_t energy_budget_mwh, int threads, const ProgressCallback& progress,
                                   absl::string_view phase) {
  const uint32_t stations = static_cast<uint32_t>(station_nodes.size());
  const uint32_t tree_count = 2 * stations;
  std::vector<SearchTree> trees(tree_count);
  std::atomic<uint32_t> next{0}, done{0};
  std::mutex progress_mutex;
  auto worker = [&] {
    ParetoChQuery query(ch);
    for (uint32_t t = next++; t < tree_count; t = next++) {
      const uint32_t node = station_nodes[t % stations];
      trees[t] =
          t < stations ? query.ForwardTree(node, energy_budget_mwh) : query.BackwardTree(node, energy_budget_mwh);
      if (progress && ++done % 64 == 0) {
        // Read the count under the lock, so that reports from both workers never go backwards.
        std::lock_guard<std::mutex> lock(progress_mutex);
        progress(phase, static_cast<double>(done.load()) / tree_count);
      }
    }
  };
  std::vector<std::thread> pool;
  for (int i = 0; i < std::max(1, threads); ++i) pool.emplace_back(worker);
  for (std::thread& th : pool) th.join();
  Report(progress, phase, 1);

  StationTreesData data;
  data.budget_mwh = {energy_budget_mwh};
  data.first_node.push_back(0);
  data.first_cost.push_back(0);
  for (SearchTree& t : trees) {
    data.node_rank.insert(data.node_rank.end(), t.node_rank.begin(), t.node_rank.end());
    data.first_label.insert(data.first_label.end(), t.first_label.begin(), t.first_label.end());
    data.cost.insert(data.cost.end(), t.cost.begin(), t.cost.end());
    data.parent.insert(data.parent.end(), t.parent.begin(), t.parent.end());
    data.arc.insert(data.arc.end(), t.arc.begin(), t.arc.end());
    data.first_node.push_back(static_cast<uint32_t>(data.node_rank.size()));
    data.first_cost.push_back(static_cast<uint32_t>(data.cost.size()));
    t = SearchTree();  // free as we go
  }
  return data;
}

}  // namespace evr
