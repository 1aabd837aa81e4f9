#include "router/search/boa_star.h"

#include <algorithm>
#include <functional>
#include <queue>
#include <utility>

namespace evr {

BoaStarSearch::BoaStarSearch(const RoadNetworkView& network) : network_(network) {
  const uint32_t n = network.node_count(), m = network.arc_count();
  first_in_.assign(n + 1, 0);
  for (uint32_t a = 0; a < m; ++a) ++first_in_[network.head[a] + 1];
  for (uint32_t v = 0; v < n; ++v) first_in_[v + 1] += first_in_[v];
  in_tail_.resize(m);
  in_arc_.resize(m);
  std::vector<uint32_t> fill(first_in_.begin(), first_in_.end() - 1);
  min_time_.resize(m);
  min_energy_arc_.resize(m);
  for (uint32_t u = 0; u < n; ++u) {
    for (uint32_t a = network.first_out[u]; a < network.first_out[u + 1]; ++a) {
      const uint32_t slot = fill[network.head[a]]++;
      in_tail_[slot] = u;
      in_arc_[slot] = a;
      uint32_t t = ~uint32_t{0}, e = ~uint32_t{0};
      for (uint32_t k = network.first_alternative[a]; k < network.first_alternative[a + 1]; ++k) {
        t = std::min(t, network.alternative_time_ms[k]);
        e = std::min(e, network.alternative_energy_mwh[k]);
      }
      min_time_[a] = t;
      min_energy_arc_[a] = e;
    }
  }
  settled_energy_.assign(n, kInfDistance);
}

void BoaStarSearch::LowerBounds(uint32_t target, bool energy, uint64_t limit, std::vector<uint64_t>* bound) {
  const std::vector<uint32_t>& weight = energy ? min_energy_arc_ : min_time_;
  bound->assign(network_.node_count(), kInfDistance);
  using Item = std::pair<uint64_t, uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  (*bound)[target] = 0;
  queue.emplace(0, target);
  while (!queue.empty()) {
    const auto [d, v] = queue.top();
    queue.pop();
    if (d > (*bound)[v]) continue;
    for (uint32_t i = first_in_[v]; i < first_in_[v + 1]; ++i) {
      const uint64_t nd = d + weight[in_arc_[i]];
      if (nd > limit || (!energy && h_energy_[in_tail_[i]] == kInfDistance)) continue;
      if (nd < (*bound)[in_tail_[i]]) {
        (*bound)[in_tail_[i]] = nd;
        queue.emplace(nd, in_tail_[i]);
      }
    }
  }
}

std::vector<ParetoPath> BoaStarSearch::Run(uint32_t source, uint32_t target, uint64_t energy_budget_mwh) {
  LowerBounds(target, true, energy_budget_mwh, &h_energy_);
  LowerBounds(target, false, kInfDistance, &h_time_);
  return Search<false>(source, target, energy_budget_mwh, h_time_, h_energy_, kInfDistance, {});
}

std::vector<ParetoPath> BoaStarSearch::RunWithBounds(uint32_t source, uint32_t target, uint64_t energy_budget_mwh,
                                                     std::span<const uint64_t> time_bound,
                                                     std::span<const uint64_t> energy_bound, uint64_t max_time_ms,
                                                     const TimeCapUpdate& tighten) {
  return Search<false>(source, target, energy_budget_mwh, time_bound, energy_bound, max_time_ms, tighten);
}

std::vector<ParetoPath> BoaStarSearch::RunBackwardWithBounds(uint32_t source, uint32_t target,
                                                             uint64_t energy_budget_mwh,
                                                             std::span<const uint64_t> time_from_source,
                                                             std::span<const uint64_t> energy_from_source,
                                                             uint64_t max_time_ms, const TimeCapUpdate& tighten) {
  return Search<true>(target, source, energy_budget_mwh, time_from_source, energy_from_source, max_time_ms, tighten);
}

template <bool kBackward>
std::vector<ParetoPath> BoaStarSearch::Search(uint32_t start, uint32_t goal, uint64_t energy_budget_mwh,
                                              std::span<const uint64_t> h_time, std::span<const uint64_t> h_energy,
                                              uint64_t max_time_ms, const TimeCapUpdate& tighten) {
  std::vector<uint32_t> found;
  const bool packed =
      PackedOpen::Fits(0, energy_budget_mwh) && SearchWith<kBackward>(start, goal, energy_budget_mwh, h_time, h_energy,
                                                                      max_time_ms, tighten, packed_open_, &found);
  if (!packed) {
    SearchWith<kBackward>(start, goal, energy_budget_mwh, h_time, h_energy, max_time_ms, tighten, wide_open_, &found);
  }
  if (!interrupted_.ok()) return {};
  std::vector<ParetoPath> paths;
  for (uint32_t index : found) {
    ParetoPath p;
    p.cost = labels_[index].cost;
    for (uint32_t i = index; labels_[i].parent != kNone; i = labels_[i].parent) p.steps.push_back(labels_[i].step);
    // Forward, the chain runs from the target back to the source; backward it already runs from
    // the source (the goal) to the target, each label's step being the arc out of its node.
    if (!kBackward) std::reverse(p.steps.begin(), p.steps.end());
    paths.push_back(std::move(p));
  }
  return paths;
}

template <bool kBackward, typename OpenT>
bool BoaStarSearch::SearchWith(uint32_t start, uint32_t goal, uint64_t energy_budget_mwh,
                               std::span<const uint64_t> h_time, std::span<const uint64_t> h_energy,
                               uint64_t max_time_ms, const TimeCapUpdate& tighten, OpenT& open,
                               std::vector<uint32_t>* found) {
  for (uint32_t v : touched_) settled_energy_[v] = kInfDistance;  // not O(n) per query
  touched_.clear();
  labels_.clear();
  open.Clear();
  found->clear();
  settled_ = 0;
  interrupted_ = absl::OkStatus();
  if (h_time[start] == kInfDistance || h_time[start] > max_time_ms || h_energy[start] > energy_budget_mwh) return true;
  if (!OpenT::Fits(h_time[start], h_energy[start])) return false;

  // With consistent bounds, f = g + h never decreases along a path, so labels leave the heap in
  // lexicographic f order and every label settled at a node before has no more time there.
  labels_.push_back({{0, 0}, start, kNone, {}});
  open.Push(h_time[start], h_energy[start], 0);
  const RoadNetworkView& n = network_;
  uint32_t until_poll = kInterruptPollSteps;
  while (!open.empty()) {
    if (interrupt_ != nullptr && --until_poll == 0) {
      until_poll = kInterruptPollSteps;
      interrupted_ = interrupt_->Check();
      if (!interrupted_.ok()) return true;
    }
    const Popped top = open.Pop();
    // Entries leave in order of f time: past a cap that tightened after they were pushed, so is
    // every entry left.
    if (top.f_time > max_time_ms) break;
    const Label label = labels_[top.label];
    const uint32_t v = label.node;
    const uint64_t e = label.cost.energy_mwh;
    if (e >= settled_energy_[v] || top.f_energy >= settled_energy_[goal]) continue;
    if (settled_energy_[v] == kInfDistance) touched_.push_back(v);
    settled_energy_[v] = e;
    ++settled_;
    if (v == goal) {
      found->push_back(top.label);
      if (tighten) max_time_ms = std::min(max_time_ms, tighten(label.cost));
      continue;
    }
    const uint32_t first = kBackward ? first_in_[v] : n.first_out[v];
    const uint32_t last = kBackward ? first_in_[v + 1] : n.first_out[v + 1];
    for (uint32_t i = first; i < last; ++i) {
      const uint32_t a = kBackward ? in_arc_[i] : i;
      const uint32_t w = kBackward ? in_tail_[i] : n.head[a];
      if (h_time[w] == kInfDistance || h_energy[w] == kInfDistance) continue;
      for (uint32_t k = n.first_alternative[a]; k < n.first_alternative[a + 1]; ++k) {
        const Cost c{label.cost.time_ms + n.alternative_time_ms[k], e + n.alternative_energy_mwh[k]};
        const uint64_t f_energy = c.energy_mwh + h_energy[w];
        if (c.energy_mwh >= settled_energy_[w] || f_energy >= settled_energy_[goal] || f_energy > energy_budget_mwh) {
          continue;
        }
        const uint64_t f_time = c.time_ms + h_time[w];
        // A label's time at the goal is at least f_time: past the cap it can only give paths
        // beyond it, and every label it could have dominated there is past the cap too.
        if (f_time > max_time_ms) continue;
        if (!OpenT::Fits(f_time, f_energy)) return false;
        labels_.push_back({c, w, top.label, {a, k}});
        open.Push(f_time, f_energy, static_cast<uint32_t>(labels_.size() - 1));
      }
    }
  }
  return true;
}

}  // namespace evr
