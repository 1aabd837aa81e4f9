#ifndef EVROUTE_ROUTER_BASE_INDEXED_HEAP_H_
#define EVROUTE_ROUTER_BASE_INDEXED_HEAP_H_

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace evr {

// A 4-ary min-heap of (key, id) with decrease-key, for ids below a fixed count: each id is in the
// heap at most once, found through a position per id. Against a binary heap with lazy deletion
// (push again, skip stale entries on pop) it keeps the heap as small as the frontier and its
// sift-downs shallow; a quarter of the levels of a binary heap, with the four children of a slot
// in one cache line. The positions take 4 bytes per id, allocated once; Clear() costs the heap's
// size, not the id count, so a query object reuses one heap for many searches.
template <typename Key>
class IndexedMinHeap {
 public:
  explicit IndexedMinHeap(uint32_t id_count = 0) : position_(id_count, 0) {}

  bool empty() const { return heap_.empty(); }
  size_t size() const { return heap_.size(); }
  // The smallest key; the heap must not be empty.
  Key MinKey() const { return heap_.front().first; }
  bool Contains(uint32_t id) const { return position_[id] != 0; }

  // Inserts id with key, or lowers its key if it is in the heap (the key must not be higher).
  void PushOrDecrease(Key key, uint32_t id) {
    const uint32_t at = position_[id];
    if (at == 0) {
      heap_.emplace_back(key, id);
      SiftUp(heap_.size() - 1);
    } else {
      heap_[at - 1].first = key;
      SiftUp(at - 1);
    }
  }

  // Removes and returns the entry with the smallest key; the heap must not be empty.
  std::pair<Key, uint32_t> Pop() {
    const std::pair<Key, uint32_t> top = heap_.front();
    position_[top.second] = 0;
    const std::pair<Key, uint32_t> last = heap_.back();
    heap_.pop_back();
    if (!heap_.empty()) SiftDown(last);
    return top;
  }

  void Clear() {
    for (const auto& [key, id] : heap_) position_[id] = 0;
    heap_.clear();
  }

 private:
  static constexpr size_t kArity = 4;

  // Positions are stored one-based, so that 0 means "not in the heap".
  void Place(size_t slot, std::pair<Key, uint32_t> entry) {
    heap_[slot] = entry;
    position_[entry.second] = static_cast<uint32_t>(slot + 1);
  }
  void SiftUp(size_t slot) {
    const std::pair<Key, uint32_t> entry = heap_[slot];
    while (slot > 0) {
      const size_t parent = (slot - 1) / kArity;
      if (heap_[parent].first <= entry.first) break;
      Place(slot, heap_[parent]);
      slot = parent;
    }
    Place(slot, entry);
  }
  // Moves `entry` down from the root (whose slot is free) to where it belongs.
  void SiftDown(std::pair<Key, uint32_t> entry) {
    size_t slot = 0;
    const size_t n = heap_.size();
    while (true) {
      const size_t first_child = kArity * slot + 1;
      if (first_child >= n) break;
      size_t best = first_child;
      const size_t end = std::min(first_child + kArity, n);
      for (size_t c = first_child + 1; c < end; ++c) {
        if (heap_[c].first < heap_[best].first) best = c;
      }
      if (heap_[best].first >= entry.first) break;
      Place(slot, heap_[best]);
      slot = best;
    }
    Place(slot, entry);
  }

  std::vector<std::pair<Key, uint32_t>> heap_;
  std::vector<uint32_t> position_;  // id -> slot + 1, or 0
};

}  // namespace evr

#endif  // EVROUTE_ROUTER_BASE_INDEXED_HEAP_H_
