#ifndef EVROUTE_ROUTER_SEARCH_BOA_STAR_H_
#define EVROUTE_ROUTER_SEARCH_BOA_STAR_H_

#include <algorithm>
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "absl/status/status.h"
#include "router/base/interrupt.h"
#include "router/base/pareto.h"
#include "router/base/radix_heap.h"
#include "router/network/metric.h"
#include "router/network/road_network.h"

namespace evr {

// Exact node -> node Pareto sets of (time, energy) by bi-objective A* (BOA*, Hernandez Ulloa et
// al., ICAPS 2020), with no preprocessing: two plain backward Dijkstras from the target give
// per-node lower bounds on the time and on the energy still to come; labels leave the open list
// in lexicographic order of (time, energy) + bounds, so a label is dominated exactly when its
// energy is not below the least energy settled at its node (one number per node, O(1)), and
// pruned when its energy plus the bound cannot beat the least energy found at the target or
// exceeds the budget. Same answer as ReferenceParetoSearch, on far fewer labels when source and
// target are close relative to the network.
//
// Called with each path's cost as the search finds it (in order of time); returns the most time
// a further path may take to be of use to the caller (kInfDistance: any). The search stops short
// of slower ones: for a caller that keeps one path by a cost that grows with its time, such as
// the planner's label of a leg. Empty: every path.
using TimeCapUpdate = std::function<uint64_t(const Cost&)>;

// One object per thread; it keeps its buffers between queries.
class BoaStarSearch {
 public:
  explicit BoaStarSearch(const RoadNetworkView& network);

  // Every Pareto-optimal path source -> target with energy <= budget, sorted by time, each with
  // its (arc, alternative) steps.
  std::vector<ParetoPath> Run(uint32_t source, uint32_t target, uint64_t energy_budget_mwh = kInfDistance);

  // The same with lower bounds given per node (time ms and energy mWh still to `target`, e.g.
  // from the CHs' one-to-all sweeps; kInfDistance where the target cannot be reached). They must
  // be consistent (bound(u) <= arc + bound(v) for every arc alternative), as exact distances on
  // each arc's least time and least energy are.
  // With `max_time_ms`, only the set's paths of at most that time (its fastest part): BOA* settles
  // labels in order of time plus bound, so it stops short of the rest without changing the part.
  std::vector<ParetoPath> RunWithBounds(uint32_t source, uint32_t target, uint64_t energy_budget_mwh,
                                        std::span<const uint64_t> time_bound, std::span<const uint64_t> energy_bound,
                                        uint64_t max_time_ms = kInfDistance, const TimeCapUpdate& tighten = {});

  // The same set by BOA* on the reversed arcs, from the target towards the source, with lower
  // bounds on the time and energy from `source` to every node (e.g. the CHs' OneToAll): for many
  // queries sharing one source, whose bounds then serve them all. Same bound requirements.
  std::vector<ParetoPath> RunBackwardWithBounds(uint32_t source, uint32_t target, uint64_t energy_budget_mwh,
                                                std::span<const uint64_t> time_from_source,
                                                std::span<const uint64_t> energy_from_source,
                                                uint64_t max_time_ms = kInfDistance, const TimeCapUpdate& tighten = {});

  // Polled every kInterruptPollSteps pops; once it reports a stop, Run returns nothing and
  // interrupted() says why until the next run. nullptr (the default): never stops.
  void set_interrupt(const Interrupt* interrupt) { interrupt_ = interrupt; }
  const absl::Status& interrupted() const { return interrupted_; }

  // Labels settled by the last Run (for benchmarks).
  uint64_t last_settled() const { return settled_; }

 private:
  struct Label {
    Cost cost;
    uint32_t node;
    uint32_t parent;  // label index, kNone at the source
    PathStep step;
  };
  // Open lists, popped in lexicographic (f time, f energy) order. Packed: both in one 64-bit key
  // in a radix heap (f never falls along a path with consistent bounds, so the keys are
  // monotone), when the budget keeps the energy below 2^32 mWh; a time past 2^32 ms (49 days)
  // makes the search start again with the wide list, a binary heap of both values. The radix
  // heap pays off once a time cap stops searches with most of their pushes never popped (the
  // planner's legs: a fleet day's router CPU 22.5 -> 16.0 s against a binary heap, docs/synth.md
  // session 9), and costs ~2 % on the Germany skeleton's small BOA* queries.
  struct Popped {
    uint64_t f_time, f_energy;
    uint32_t label;
  };
  class PackedOpen {
   public:
    static bool Fits(uint64_t t, uint64_t e) { return ((t | e) >> 32) == 0; }
    void Clear() { heap_.Clear(); }
    bool empty() const { return heap_.empty(); }
    void Push(uint64_t t, uint64_t e, uint32_t label) { heap_.Push(t << 32 | e, label); }
    Popped Pop() {
      const auto [key, label] = heap_.Pop();
      return {key >> 32, key & 0xffffffff, label};
    }

   private:
    RadixHeap<uint32_t> heap_;
  };
  class WideOpen {
   public:
    static bool Fits(uint64_t, uint64_t) { return true; }
    void Clear() { heap_.clear(); }
    bool empty() const { return heap_.empty(); }
    void Push(uint64_t t, uint64_t e, uint32_t label) {
      heap_.push_back({t, e, label});
      std::push_heap(heap_.begin(), heap_.end());
    }
    Popped Pop() {
      std::pop_heap(heap_.begin(), heap_.end());
      const Entry top = heap_.back();
      heap_.pop_back();
      return {top.f_time, top.f_energy, top.label};
    }

   private:
    struct Entry {
      uint64_t f_time, f_energy;
      uint32_t label;
      // std::push_heap makes a max-heap, so "less" means popped later.
      bool operator<(const Entry& o) const { return f_time != o.f_time ? f_time > o.f_time : f_energy > o.f_energy; }
    };
    std::vector<Entry> heap_;
  };
  static constexpr uint32_t kNone = ~uint32_t{0};

  // From `start` to `goal` on the arcs (on the reversed arcs when kBackward), with bounds to the
  // goal: packed entries when the budget allows, wide ones otherwise or after an overflow.
  template <bool kBackward>
  std::vector<ParetoPath> Search(uint32_t start, uint32_t goal, uint64_t energy_budget_mwh,
                                 std::span<const uint64_t> h_time, std::span<const uint64_t> h_energy,
                                 uint64_t max_time_ms, const TimeCapUpdate& tighten);
  // One search with entries of type OpenT; false when a key did not fit OpenT.
  template <bool kBackward, typename OpenT>
  bool SearchWith(uint32_t start, uint32_t goal, uint64_t energy_budget_mwh, std::span<const uint64_t> h_time,
                  std::span<const uint64_t> h_energy, uint64_t max_time_ms, const TimeCapUpdate& tighten, OpenT& open,
                  std::vector<uint32_t>* found);
  // Backward Dijkstra from `target` on the least time (or energy) over each arc's alternatives,
  // settling only nodes within `limit` and, for time, only nodes whose energy bound fits the
  // budget: a node the bounds leave at infinity cannot be on a path within the budget.
  void LowerBounds(uint32_t target, bool energy, uint64_t limit, std::vector<uint64_t>* bound);

  RoadNetworkView network_;                            // spans only: a copy, so that a temporary view may be passed
  std::vector<uint32_t> first_in_, in_tail_, in_arc_;  // reverse adjacency
  std::vector<uint32_t> min_time_, min_energy_arc_;    // per arc, over its alternatives
  std::vector<uint64_t> h_time_, h_energy_;
  std::vector<uint64_t> settled_energy_;  // least energy settled per node
  std::vector<uint32_t> touched_;         // nodes whose settled_energy_ is set
  std::vector<Label> labels_;
  WideOpen wide_open_;
  PackedOpen packed_open_;
  uint64_t settled_ = 0;
  const Interrupt* interrupt_ = nullptr;
  absl::Status interrupted_;
};

}  // namespace evr

#endif  // EVROUTE_ROUTER_SEARCH_BOA_STAR_H_
