#include "router/search/reference_search.h"

#include <algorithm>
#include <functional>
#include <queue>
#include <tuple>

namespace evr {
namespace {

using QueueItem = std::pair<uint64_t, uint32_t>;
using MinQueue = std::priority_queue<QueueItem, std::vector<QueueItem>, std::greater<>>;

void RunDijkstra(const RoadNetworkView& n, std::span<const uint32_t> weights, uint32_t source,
                 std::vector<uint64_t>* dist, std::vector<uint32_t>* parent_arc, uint32_t stop_at) {
  dist->assign(n.node_count(), kInfDistance);
  if (parent_arc) parent_arc->assign(n.node_count(), ~uint32_t{0});
  MinQueue queue;
  (*dist)[source] = 0;
  queue.emplace(0, source);
  while (!queue.empty()) {
    const auto [d, u] = queue.top();
    queue.pop();
    if (d > (*dist)[u]) continue;
    if (u == stop_at) return;
    for (uint32_t a = n.first_out[u]; a < n.first_out[u + 1]; ++a) {
      const uint64_t nd = d + weights[a];
      const uint32_t v = n.head[a];
      if (nd < (*dist)[v]) {
        (*dist)[v] = nd;
        if (parent_arc) (*parent_arc)[v] = a;
        queue.emplace(nd, v);
      }
    }
  }
}

}  // namespace

std::vector<uint64_t> DijkstraDistances(const RoadNetworkView& network, std::span<const uint32_t> weights,
                                        uint32_t source) {
  std::vector<uint64_t> dist;
  RunDijkstra(network, weights, source, &dist, nullptr, ~uint32_t{0});
  return dist;
}

ReferencePath DijkstraPath(const RoadNetworkView& network, std::span<const uint32_t> weights, uint32_t source,
                           uint32_t target) {
  std::vector<uint64_t> dist;
  std::vector<uint32_t> parent;
  RunDijkstra(network, weights, source, &dist, &parent, target);
  ReferencePath path;
  path.distance = dist[target];
  if (path.distance == kInfDistance) return path;
  const std::vector<uint32_t> tails = network.ComputeTails();
  for (uint32_t v = target; v != source; v = tails[parent[v]]) path.arcs.push_back(parent[v]);
  std::reverse(path.arcs.begin(), path.arcs.end());
  return path;
}

std::vector<ParetoPath> ReferenceParetoSearch(const RoadNetworkView& n, uint32_t source, uint32_t target,
                                              uint64_t energy_budget_mwh, double epsilon) {
  struct Label {
    Cost cost;
    uint32_t node;
    uint32_t parent;  // label index, ~0 for the source
    PathStep step;
  };
  std::vector<Label> labels;
  // Labels leave the queue in lexicographic (time, energy) order, so every label settled at a
  // node before has no more time; a new one is dominated exactly when its energy is not below
  // the least energy settled there. One number per node is all the Pareto set test needs.
  std::vector<uint64_t> min_energy(n.node_count(), kInfDistance);
  using Item = std::tuple<uint64_t, uint64_t, uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  labels.push_back({{0, 0}, source, ~uint32_t{0}, {}});
  queue.emplace(0, 0, 0);
  // Only labels at the target are compared with slack (1 + epsilon): pruning elsewhere stays
  // exact, so every exact Pareto point is covered within (1 + epsilon), not (1 + epsilon)^k.
  auto covered_at_target = [&](uint64_t energy) {
    return min_energy[target] != kInfDistance &&
           static_cast<double>(min_energy[target]) <= (1 + epsilon) * static_cast<double>(energy);
  };
  std::vector<uint32_t> result;
  while (!queue.empty()) {
    const auto [t, e, index] = queue.top();
    queue.pop();
    const uint32_t v = labels[index].node;
    if (e >= min_energy[v] || covered_at_target(e)) continue;
    min_energy[v] = e;
    if (v == target) {
      result.push_back(index);
      continue;
    }
    for (uint32_t a = n.first_out[v]; a < n.first_out[v + 1]; ++a) {
      const uint32_t w = n.head[a];
      for (uint32_t k = n.first_alternative[a]; k < n.first_alternative[a + 1]; ++k) {
        const Cost c{t + n.alternative_time_ms[k], e + n.alternative_energy_mwh[k]};
        if (c.energy_mwh > energy_budget_mwh || c.energy_mwh >= min_energy[w] || covered_at_target(c.energy_mwh)) {
          continue;
        }
        labels.push_back({c, w, index, {a, k}});
        queue.emplace(c.time_ms, c.energy_mwh, static_cast<uint32_t>(labels.size() - 1));
      }
    }
  }
  std::vector<ParetoPath> paths;
  for (uint32_t index : result) {
    ParetoPath p;
    p.cost = labels[index].cost;
    for (uint32_t i = index; labels[i].parent != ~uint32_t{0}; i = labels[i].parent) p.steps.push_back(labels[i].step);
    std::reverse(p.steps.begin(), p.steps.end());
    paths.push_back(std::move(p));
  }
  return paths;
}

}  // namespace evr
