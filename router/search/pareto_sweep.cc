#include "router/search/pareto_sweep.h"

#include <algorithm>
#include <bit>

namespace evr {

ParetoSweep::Graph ParetoSweep::MakeGraph(const RoadNetworkView& n, bool backward, std::vector<PathStep>* steps) {
  const uint32_t nodes = n.node_count();
  Graph g;
  g.first.assign(nodes + 1, 0);
  if (steps != nullptr) steps->resize(n.first_alternative.empty() ? 0 : n.first_alternative.back());
  for (uint32_t u = 0; u < nodes; ++u) {
    for (uint32_t a = n.first_out[u]; a < n.first_out[u + 1]; ++a) {
      const uint32_t at = backward ? n.head[a] : u;
      g.first[at + 1] += n.first_alternative[a + 1] - n.first_alternative[a];
    }
  }
  for (uint32_t v = 0; v < nodes; ++v) g.first[v + 1] += g.first[v];
  g.arcs.resize(g.first[nodes]);
  std::vector<uint32_t> fill(g.first.begin(), g.first.end() - 1);
  for (uint32_t u = 0; u < nodes; ++u) {
    for (uint32_t a = n.first_out[u]; a < n.first_out[u + 1]; ++a) {
      const uint32_t at = backward ? n.head[a] : u, other = backward ? u : n.head[a];
      for (uint32_t k = n.first_alternative[a]; k < n.first_alternative[a + 1]; ++k) {
        g.arcs[fill[at]++] = {other, n.alternative_time_ms[k], n.alternative_energy_mwh[k], k};
        if (steps != nullptr) (*steps)[k] = {a, k};
      }
    }
  }
  return g;
}

ParetoSweep::ParetoSweep(const RoadNetworkView& network) : network_(network) {
  forward_ = MakeGraph(network, false, &steps_);
  min_energy_.assign(network.node_count(), kNone);
  latest_.assign(network.node_count(), kNone);
}

void ParetoSweep::Push(const Entry& e) {
  const int bucket = e.key == last_key_ ? 0 : 64 - std::countl_zero(e.key ^ last_key_);
  buckets_[bucket].push_back(e);
  ++heap_size_;
}

// Keys only grow (label setting), so the least key is found by emptying the lowest non-empty
// bucket into the buckets below, relative to its least key.
bool ParetoSweep::Pop(Entry* e) {
  if (heap_size_ == 0) return false;
  if (buckets_[0].empty()) {
    int b = 1;
    while (buckets_[b].empty()) ++b;
    std::vector<Entry>& from = buckets_[b];
    uint64_t least = from[0].key;
    for (const Entry& x : from) least = std::min(least, x.key);
    last_key_ = least;
    for (const Entry& x : from) {
      buckets_[x.key == least ? 0 : 64 - std::countl_zero(x.key ^ least)].push_back(x);
    }
    from.clear();
  }
  *e = buckets_[0].back();
  buckets_[0].pop_back();
  --heap_size_;
  return true;
}

void ParetoSweep::Run(uint32_t node, uint64_t energy_budget_mwh, bool backward) {
  for (uint32_t v : touched_) {
    min_energy_[v] = kNone;
    latest_[v] = kNone;
  }
  touched_.clear();
  label_key_.clear();
  label_parent_.clear();
  label_arc_.clear();
  label_prev_.clear();
  for (std::vector<Entry>& b : buckets_) b.clear();
  heap_size_ = 0;
  last_key_ = 0;
  const uint64_t budget = std::min<uint64_t>(energy_budget_mwh, kMaxBudgetMwh);
  if (backward && backward_.first.empty()) backward_ = MakeGraph(network_, true, nullptr);
  last_backward_ = backward;
  const Graph& g = graph();

  Push({0, kNone, node});
  Entry e;
  while (Pop(&e)) {
    const uint32_t v = e.parent == kNone ? e.arc : g.arcs[e.arc].other;
    const uint32_t energy = static_cast<uint32_t>(e.key);
    if (energy >= min_energy_[v]) continue;  // a settled label here has no more time and no more energy
    if (latest_[v] == kNone) touched_.push_back(v);
    min_energy_[v] = energy;
    const uint32_t label = static_cast<uint32_t>(label_key_.size());
    label_key_.push_back(e.key);
    label_parent_.push_back(e.parent);
    label_arc_.push_back(e.arc);
    label_prev_.push_back(latest_[v]);
    latest_[v] = label;
    const uint64_t time = e.key >> 32;
    for (uint32_t i = g.first[v]; i < g.first[v + 1]; ++i) {
      const Arc& a = g.arcs[i];
      // 64-bit sums: a corrupt arc near 2^32 must not wrap into a small key (the heap needs keys
      // that only grow); times past 2^32 ms (49 days) are beyond any budget and are dropped.
      const uint64_t w_energy = uint64_t{energy} + a.energy_mwh, w_time = time + a.time_ms;
      if (w_energy > budget || w_energy >= min_energy_[a.other] || w_time > kNone) continue;
      Push({w_time << 32 | w_energy, label, i});
    }
  }
}

std::vector<Cost> ParetoSweep::CostsAt(uint32_t node) const {
  std::vector<Cost> costs;
  for (uint32_t l = latest_[node]; l != kNone; l = label_prev_[l]) {
    costs.push_back({label_key_[l] >> 32, label_key_[l] & 0xffffffffu});
  }
  std::reverse(costs.begin(), costs.end());
  return costs;
}

std::vector<PathStep> ParetoSweep::PathAt(uint32_t node, size_t i) const {
  std::vector<uint32_t> labels;
  for (uint32_t l = latest_[node]; l != kNone; l = label_prev_[l]) labels.push_back(l);
  if (i >= labels.size()) return {};
  std::vector<PathStep> path;
  for (uint32_t l = labels[labels.size() - 1 - i]; label_parent_[l] != kNone; l = label_parent_[l]) {
    path.push_back(steps_[graph().arcs[label_arc_[l]].step]);
  }
  // Forward labels point back towards the start: reverse into driving order. Backward labels
  // point on towards the target, which is already driving order.
  if (!last_backward_) std::reverse(path.begin(), path.end());
  return path;
}

}  // namespace evr
