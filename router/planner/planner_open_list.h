#ifndef EVROUTE_ROUTER_PLANNER_PLANNER_OPEN_LIST_H_
#define EVROUTE_ROUTER_PLANNER_PLANNER_OPEN_LIST_H_

#include <algorithm>
#include <cstdint>
#include <functional>
#include <queue>
#include <tuple>
#include <vector>

#include "router/base/pareto.h"

namespace evr {

// The planner's A* open list (internal to planner.cc). Entries, popped least first by
// (key, node, parent, kind):
//   kExact:    a label of `node` (parent kNoParent);
//   kEstimate: the lazy estimate of the edge parent -> node, to be evaluated on its Pareto set;
//   kBound:    a lower bound on such an estimate's key that skipped the charging model, to be
//              weighed into a kEstimate when it comes to the top (the key can only grow).
// An expansion adds hundreds of estimates or bounds at once and most never reach the top, so each
// expansion's batch waits sorted on its own and only its least entry is on the main heap. The
// pops come in the same order as if every entry were on the main heap, for a fraction of the work.
class PlannerOpenList {
 public:
  static constexpr uint32_t kNoParent = ~uint32_t{0};
  enum class Kind : uint8_t { kExact, kEstimate, kBound };
  struct Entry {
    double key = 0;
    uint32_t node = 0;
    uint32_t parent = kNoParent;
    Kind kind = Kind::kExact;
    Cost bound;        // kBound only: the edge's least time and least energy,
    double limit = 0;  // and the head's label when the bound was made
  };
  // One member of an expansion's batch.
  struct Member {
    double key;
    uint32_t node;
    Cost bound;
    double limit;
  };

  // Empty, for a search whose parents are numbered below `nodes`.
  void Reset(uint32_t nodes) {
    heap_ = {};
    batches_.resize(nodes);
    for (Batch& b : batches_) {
      b.members.clear();
      b.order.clear();
      b.next = 0;
    }
  }
  bool empty() const { return heap_.empty(); }
  void PushExact(double key, uint32_t node) { heap_.push({key, node, kNoParent, Slot::kExact}); }
  void PushEstimate(double key, uint32_t node, uint32_t parent) { heap_.push({key, node, parent, Slot::kEstimate}); }
  // `members` (left empty) become `parent`'s batch of estimates or of bounds. A parent has one
  // batch at a time: it is expanded once.
  void AddBatch(uint32_t parent, bool bounds, std::vector<Member>* members) {
    if (members->empty()) return;
    Batch& b = batches_[parent];
    b.members.swap(*members);
    members->clear();
    b.next = 0;
    b.order.clear();
    for (uint32_t i = 0; i < b.members.size(); ++i) b.order.push_back({b.members[i].key, b.members[i].node, i});
    std::sort(b.order.begin(), b.order.end());
    heap_.push({b.order[0].key, b.order[0].node, parent, bounds ? Slot::kBoundBatch : Slot::kEstimateBatch});
  }
  uint32_t top_node() const { return heap_.top().node; }
  Kind top_kind() const { return KindOf(heap_.top().slot); }
  // Removes and returns the least entry.
  Entry Pop() {
    const Top t = heap_.top();
    heap_.pop();
    Entry e{t.key, t.node, t.parent, KindOf(t.slot), {}, 0};
    if (t.slot == Slot::kEstimateBatch || t.slot == Slot::kBoundBatch) {
      Batch& b = batches_[t.parent];
      const Member& m = b.members[b.order[b.next++].index];
      e.bound = m.bound;
      e.limit = m.limit;
      if (b.next < b.order.size()) heap_.push({b.order[b.next].key, b.order[b.next].node, t.parent, t.slot});
    }
    return e;
  }

 private:
  // Where an entry lives: alone on the main heap, or standing for the top of a batch. Part of the
  // order only between entries equal in key, node and parent, which are entries of one edge.
  enum class Slot : uint8_t { kExact, kEstimate, kEstimateBatch, kBoundBatch };
  static Kind KindOf(Slot s) {
    return s == Slot::kExact ? Kind::kExact : s == Slot::kBoundBatch ? Kind::kBound : Kind::kEstimate;
  }
  struct Top {
    double key;
    uint32_t node;
    uint32_t parent;
    Slot slot;
    bool operator>(const Top& o) const {
      return std::tie(key, node, parent, slot) > std::tie(o.key, o.node, o.parent, o.slot);
    }
  };
  std::priority_queue<Top, std::vector<Top>, std::greater<>> heap_;
  // Sorting (key, node, index) triples rather than whole members moves a third of the bytes.
  struct Order {
    double key;
    uint32_t node;
    uint32_t index;  // into members
    bool operator<(const Order& o) const { return std::tie(key, node) < std::tie(o.key, o.node); }
  };
  struct Batch {
    std::vector<Member> members;
    std::vector<Order> order;  // sorted
    size_t next = 0;           // order[0, next) is popped
  };
  std::vector<Batch> batches_;
};

}  // namespace evr

#endif  // EVROUTE_ROUTER_PLANNER_PLANNER_OPEN_LIST_H_
