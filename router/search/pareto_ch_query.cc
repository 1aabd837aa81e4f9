// Bi-criteria CH queries: upward + core Martins search, search trees and their sumset combination.
#include <algorithm>
#include <functional>
#include <tuple>

#include "absl/strings/str_cat.h"
#include "router/network/metric.h"
#include "router/search/pareto_ch.h"

namespace evr {
namespace {

void UnpackInto(const ParetoChView& ch, uint32_t arc, std::vector<PathStep>* out) {
  std::vector<uint32_t> stack = {arc};
  while (!stack.empty()) {
    const uint32_t a = stack.back();
    stack.pop_back();
    if (ch.unpack_second[a] == kNoParetoArc) {
      out->push_back({ch.unpack_first[a], ch.unpack_alternative[a]});
    } else {
      stack.push_back(ch.unpack_second[a]);
      stack.push_back(ch.unpack_first[a]);
    }
  }
}

// A Pareto front sorted by time (energy strictly falling). Insert returns false when `c` is
// covered within (1 + epsilon) by a point already there.
template <typename Item, typename CostOf>
bool FrontCovers(const std::vector<Item>& front, const Cost& c, double epsilon, CostOf cost_of) {
  const double f = 1 + epsilon;
  // Points with time <= f * c.time form a prefix; its last point has the least energy.
  auto it = std::upper_bound(front.begin(), front.end(), f * static_cast<double>(c.time_ms),
                             [&](double t, const Item& x) { return t < static_cast<double>(cost_of(x).time_ms); });
  if (it == front.begin()) return false;
  return static_cast<double>(cost_of(*(it - 1)).energy_mwh) <= f * static_cast<double>(c.energy_mwh);
}

template <typename Item, typename CostOf>
void FrontInsert(std::vector<Item>* front, Item item, CostOf cost_of) {
  const Cost c = cost_of(item);
  auto it =
      std::lower_bound(front->begin(), front->end(), c, [&](const Item& x, const Cost& y) { return cost_of(x) < y; });
  auto end = it;
  while (end != front->end() && cost_of(*end).energy_mwh >= c.energy_mwh) ++end;
  it = front->erase(it, end);
  front->insert(it, std::move(item));
}

}  // namespace

ParetoChView View(const ParetoChData& ch) {
  ParetoChView v;
  v.rank = ch.rank;
  v.order = ch.order;
  v.core_begin = ch.core_begin;
  v.first_up = ch.first_up;
  v.up_head = ch.up_head;
  v.up_time = ch.up_time;
  v.up_energy = ch.up_energy;
  v.up_arc = ch.up_arc;
  v.first_down = ch.first_down;
  v.down_tail = ch.down_tail;
  v.down_time = ch.down_time;
  v.down_energy = ch.down_energy;
  v.down_arc = ch.down_arc;
  v.first_core = ch.first_core;
  v.core_head = ch.core_head;
  v.core_time = ch.core_time;
  v.core_energy = ch.core_energy;
  v.core_arc = ch.core_arc;
  v.unpack_first = ch.unpack_first;
  v.unpack_second = ch.unpack_second;
  v.unpack_alternative = ch.unpack_alternative;
  return v;
}

ParetoChQuery::ParetoChQuery(const ParetoChView& ch)
    : ch_(ch),
      settled_(ch.node_count()),
      min_energy_(ch.node_count(), kInfDistance),
      tree_index_of_rank_(ch.node_count(), ~uint32_t{0}) {}

void ParetoChQuery::Search(uint32_t rank, bool forward, uint64_t budget, double epsilon, const SearchTree* meet) {
  for (uint32_t r : touched_) {
    settled_[r].clear();
    min_energy_[r] = kInfDistance;
  }
  touched_.clear();
  labels_.clear();
  results_.clear();
  using Item = std::tuple<uint64_t, uint64_t, uint32_t>;
  std::vector<Item> heap;
  labels_.push_back({{0, 0}, rank, kNoParetoArc, kNoParetoArc});
  heap.emplace_back(0, 0, 0);
  const uint32_t core = ch_.core_first_rank();
  auto result_cost = [](const Result& r) { return r.cost; };
  auto pruned = [&](const Cost& c) { return meet != nullptr && FrontCovers(results_, c, epsilon, result_cost); };
  uint32_t until_poll = kInterruptPollSteps;
  while (!heap.empty()) {
    if (interrupt_ != nullptr && --until_poll == 0) {
      until_poll = kInterruptPollSteps;
      interrupted_ = interrupt_->Check();
      if (!interrupted_.ok()) return;
    }
    std::pop_heap(heap.begin(), heap.end(), std::greater<>());
    const auto [t, e, index] = heap.back();
    heap.pop_back();
    const uint32_t r = labels_[index].rank;
    if (e >= min_energy_[r] || pruned({t, e})) continue;
    if (min_energy_[r] == kInfDistance) touched_.push_back(r);
    min_energy_[r] = e;
    settled_[r].push_back(index);
    ++labels_settled_;
    if (meet != nullptr && tree_index_of_rank_[r] != ~uint32_t{0}) {
      const uint32_t node = tree_index_of_rank_[r];
      for (uint32_t b = meet->first_label[node]; b < meet->first_label[node + 1]; ++b) {
        const Cost c = Cost{t, e} + meet->cost[b];
        if (c.energy_mwh <= budget && !FrontCovers(results_, c, epsilon, result_cost)) {
          FrontInsert(&results_, Result{c, index, b}, result_cost);
        }
      }
    }
    // The bindings by copy: clang 14 (the fuzz build's) cannot capture structured bindings.
    auto relax = [&, time0 = t, energy0 = e, from = index](
                     std::span<const uint32_t> first, std::span<const uint32_t> other, std::span<const uint32_t> time,
                     std::span<const uint32_t> energy, std::span<const uint32_t> arc) {
      for (uint32_t i = first[r]; i < first[r + 1]; ++i) {
        const Cost c{time0 + time[i], energy0 + energy[i]};
        if (c.energy_mwh > budget || c.energy_mwh >= min_energy_[other[i]] || pruned(c)) continue;
        labels_.push_back({c, other[i], from, arc[i]});
        heap.emplace_back(c.time_ms, c.energy_mwh, static_cast<uint32_t>(labels_.size() - 1));
        std::push_heap(heap.begin(), heap.end(), std::greater<>());
      }
    };
    if (forward) {
      relax(ch_.first_up, ch_.up_head, ch_.up_time, ch_.up_energy, ch_.up_arc);
      if (r >= core) relax(ch_.first_core, ch_.core_head, ch_.core_time, ch_.core_energy, ch_.core_arc);
    } else {
      relax(ch_.first_down, ch_.down_tail, ch_.down_time, ch_.down_energy, ch_.down_arc);
    }
  }
}

SearchTree ParetoChQuery::CollectTree() const {
  SearchTree tree;
  std::vector<uint32_t> ranks = touched_;
  std::sort(ranks.begin(), ranks.end());
  std::vector<uint32_t> tree_label(labels_.size(), kNoParetoArc);
  tree.first_label.push_back(0);
  for (uint32_t r : ranks) {
    tree.node_rank.push_back(r);
    for (uint32_t index : settled_[r]) {
      tree_label[index] = static_cast<uint32_t>(tree.cost.size());
      tree.cost.push_back(labels_[index].cost);
      tree.parent.push_back(labels_[index].parent);  // remapped below, once all are numbered
      tree.arc.push_back(labels_[index].arc);
    }
    tree.first_label.push_back(static_cast<uint32_t>(tree.cost.size()));
  }
  for (uint32_t& p : tree.parent) {
    if (p != kNoParetoArc) p = tree_label[p];
  }
  return tree;
}

SearchTree ParetoChQuery::ForwardTree(uint32_t source, uint64_t energy_budget_mwh) {
  interrupted_ = absl::OkStatus();
  Search(ch_.rank[source], true, energy_budget_mwh, 0, nullptr);
  return CollectTree();
}

SearchTree ParetoChQuery::BackwardTree(uint32_t target, uint64_t energy_budget_mwh) {
  interrupted_ = absl::OkStatus();
  Search(ch_.rank[target], false, energy_budget_mwh, 0, nullptr);
  return CollectTree();
}

std::vector<Cost> ParetoChQuery::Run(uint32_t source, uint32_t target, uint64_t energy_budget_mwh, double epsilon) {
  labels_settled_ = 0;
  interrupted_ = absl::OkStatus();
  backward_tree_ = BackwardTree(target, energy_budget_mwh);
  if (!interrupted_.ok()) return {};
  for (size_t i = 0; i < backward_tree_.node_rank.size(); ++i) {
    tree_index_of_rank_[backward_tree_.node_rank[i]] = static_cast<uint32_t>(i);
  }
  Search(ch_.rank[source], true, energy_budget_mwh, epsilon, &backward_tree_);
  for (uint32_t r : backward_tree_.node_rank) tree_index_of_rank_[r] = ~uint32_t{0};
  if (!interrupted_.ok()) {
    results_.clear();
    return {};
  }
  std::vector<Cost> costs;
  for (const Result& r : results_) costs.push_back(r.cost);
  return costs;
}

std::vector<PathStep> ParetoChQuery::Path(size_t i) const {
  std::vector<uint32_t> arcs;
  for (uint32_t l = results_[i].forward_label; labels_[l].parent != kNoParetoArc; l = labels_[l].parent) {
    arcs.push_back(labels_[l].arc);
  }
  std::vector<PathStep> steps;
  for (auto it = arcs.rbegin(); it != arcs.rend(); ++it) UnpackInto(ch_, *it, &steps);
  std::vector<PathStep> back = UnpackTreePath(ch_, View(backward_tree_), results_[i].backward_label, false);
  steps.insert(steps.end(), back.begin(), back.end());
  return steps;
}

std::vector<PathStep> UnpackTreePath(const ParetoChView& ch, const SearchTreeView& tree, uint32_t label, bool forward) {
  std::vector<uint32_t> arcs;
  for (uint32_t l = label; tree.parent[l] != kNoParetoArc; l = tree.parent[l]) arcs.push_back(tree.arc[l]);
  if (forward) std::reverse(arcs.begin(), arcs.end());
  std::vector<PathStep> steps;
  for (uint32_t a : arcs) UnpackInto(ch, a, &steps);
  return steps;
}

std::vector<Cost> CombineTrees(const SearchTreeView& forward, const SearchTreeView& backward,
                               uint64_t energy_budget_mwh, std::vector<std::pair<uint32_t, uint32_t>>* origins) {
  struct Sum {
    Cost cost;
    uint32_t f, b;
  };
  // A planner combines trees thousands of times per plan: keep the buffer per thread.
  thread_local std::vector<Sum> sums;
  sums.clear();
  size_t i = 0, j = 0;
  while (i < forward.node_rank.size() && j < backward.node_rank.size()) {
    if (forward.node_rank[i] < backward.node_rank[j]) {
      ++i;
    } else if (forward.node_rank[i] > backward.node_rank[j]) {
      ++j;
    } else {
      for (uint32_t f = forward.first_label[i]; f < forward.first_label[i + 1]; ++f) {
        for (uint32_t b = backward.first_label[j]; b < backward.first_label[j + 1]; ++b) {
          const Cost c = forward.cost[f] + backward.cost[b];
          if (c.energy_mwh <= energy_budget_mwh) sums.push_back({c, f, b});
        }
      }
      ++i;
      ++j;
    }
  }
  std::sort(sums.begin(), sums.end(), [](const Sum& a, const Sum& b) { return a.cost < b.cost; });
  std::vector<Cost> result;
  if (origins) origins->clear();
  for (const Sum& s : sums) {
    if (!result.empty() && s.cost.energy_mwh >= result.back().energy_mwh) continue;
    result.push_back(s.cost);
    if (origins) origins->emplace_back(s.f, s.b);
  }
  return result;
}

}  // namespace evr
