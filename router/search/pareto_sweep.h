#ifndef EVROUTE_ROUTER_SEARCH_PARETO_SWEEP_H_
#define EVROUTE_ROUTER_SEARCH_PARETO_SWEEP_H_

#include <cstdint>
#include <span>
#include <vector>

#include "router/base/pareto.h"
#include "router/network/road_network.h"

namespace evr {

// Exact one-to-all Pareto sets of (time, energy) within an energy budget: a bi-objective
// Dijkstra (BOD, as in Hernandez Ulloa et al.'s BOA* paper) tuned for sweeping from every
// charging station. Labels leave a radix heap in lexicographic (time, energy) order, so a label
// is dominated exactly when its energy is not below the least energy settled at its node: one
// 32-bit number per node, no label lists to scan. Settled labels go to flat arrays and each
// node's labels form a list (latest first), so the labels at a few target nodes are read
// without sorting. Forward sweeps give source -> every node, backward sweeps every node -> target.
//
// Costs are 32-bit here (ms: 49 days; mWh: 4.2 MWh): the budget must be below 2^32 mWh, which
// also bounds every label's time far below 2^32 ms on any road network.
//
// One object per thread; buffers are kept between runs.
class ParetoSweep {
 public:
  // Larger budgets are cut to this (energies are 32-bit here).
  static constexpr uint64_t kMaxBudgetMwh = 0xfffffffe;

  explicit ParetoSweep(const RoadNetworkView& network);

  // Runs from `node` (forward: paths from it; backward: paths to it) with energy <= budget.
  void Run(uint32_t node, uint64_t energy_budget_mwh, bool backward = false);

  // The last run's Pareto set between its start and `node`, sorted by time (empty: unreachable
  // within the budget).
  std::vector<Cost> CostsAt(uint32_t node) const;
  // The (arc, alternative) steps of the i-th point of CostsAt(node), in driving order.
  std::vector<PathStep> PathAt(uint32_t node, size_t i) const;

  uint64_t last_labels() const { return label_key_.size(); }

 private:
  struct Arc {       // one arc alternative of the search graph
    uint32_t other;  // head (forward) or tail (backward)
    uint32_t time_ms, energy_mwh;
    uint32_t step;  // the alternative's index in the network (steps_[step] is its PathStep)
  };
  struct Graph {
    std::vector<uint32_t> first;
    std::vector<Arc> arcs;
  };
  struct Entry {  // a tentative label on the heap: key = time << 32 | energy; 16 bytes
    uint64_t key;
    uint32_t parent;  // settled label index, kNone at the start
    uint32_t arc;     // index into the graph's arcs: the label's node and step; the start node at the start
  };
  static constexpr uint32_t kNone = ~uint32_t{0};

  static Graph MakeGraph(const RoadNetworkView& n, bool backward, std::vector<PathStep>* steps);
  void Push(const Entry& e);
  bool Pop(Entry* e);

  RoadNetworkView network_;   // spans only; the backward graph is made from it on first use
  Graph forward_, backward_;  // backward_ is empty until a backward run (the station pairs never make one)
  std::vector<PathStep> steps_;
  // The last run's direction; a flag rather than a pointer to a member, so that moving a sweep
  // (a vector of them growing) keeps it right.
  bool last_backward_ = false;
  const Graph& graph() const { return last_backward_ ? backward_ : forward_; }
  // Radix heap (Ahuja et al.): bucket b holds keys whose highest bit differing from last_ is b-1.
  std::vector<Entry> buckets_[65];
  uint64_t last_key_ = 0;
  size_t heap_size_ = 0;
  // Settled labels.
  std::vector<uint32_t> min_energy_;  // per node; kNone = nothing settled
  std::vector<uint32_t> latest_;      // per node: its latest settled label, kNone if none
  std::vector<uint32_t> touched_;
  std::vector<uint64_t> label_key_;
  std::vector<uint32_t> label_parent_, label_arc_, label_prev_;  // prev: the node's label before
};

}  // namespace evr

#endif  // EVROUTE_ROUTER_SEARCH_PARETO_SWEEP_H_
