#ifndef EVROUTE_ROUTER_BASE_RADIX_HEAP_H_
#define EVROUTE_ROUTER_BASE_RADIX_HEAP_H_

#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace evr {

// A monotone min-priority queue of (64-bit key, value): every pushed key must be at least the
// last popped key (Ahuja, Mehlhorn, Orlin and Tarjan's radix heap). A search whose priorities
// never fall below the one just settled, such as A* with consistent bounds, meets that. Bucket
// b > 0 holds the keys whose highest bit differing from the last popped key is b - 1; bucket 0
// the keys equal to it. A pop takes from bucket 0; when it is empty, the lowest non-empty bucket
// is scanned once for its minimum and its entries fall into lower buckets. Each entry moves at
// most 64 times, all in sequential passes over plain arrays, where a binary heap's pop walks
// log2(size) levels of scattered memory, and an entry left when the search stops (BOA* cut at a
// time cap leaves most of its pushes) costs its push alone.
//
// Entries with equal keys leave in no particular order. Clear() keeps the buckets' memory, so
// one object serves many searches.
template <typename Value>
class RadixHeap {
 public:
  bool empty() const { return size_ == 0; }
  size_t size() const { return size_; }

  void Clear() {
    buckets_[0].clear();
    for (uint64_t m = filled_; m != 0; m &= m - 1) buckets_[1 + static_cast<size_t>(std::countr_zero(m))].clear();
    filled_ = 0;
    size_ = 0;
    last_ = 0;
  }

  // `key` must not be below the last popped key (0 before the first pop).
  void Push(uint64_t key, Value value) {
    const size_t b = Bucket(key);
    buckets_[b].push_back({key, value});
    if (b > 0) filled_ |= uint64_t{1} << (b - 1);
    ++size_;
  }

  // Removes and returns an entry with the least key; the heap must not be empty.
  std::pair<uint64_t, Value> Pop() {
    if (buckets_[0].empty()) Refill();
    const Entry top = buckets_[0].back();
    buckets_[0].pop_back();
    --size_;
    return {top.key, top.value};
  }

 private:
  struct Entry {
    uint64_t key;
    Value value;
  };
  size_t Bucket(uint64_t key) const {
    return key == last_ ? 0 : static_cast<size_t>(64 - std::countl_zero(key ^ last_));
  }

  // Bucket 0 is empty: the lowest non-empty bucket's least key becomes the last key, and that
  // bucket's entries move to the buckets of their bits below it (the minimum's to bucket 0).
  void Refill() {
    const size_t b = 1 + static_cast<size_t>(std::countr_zero(filled_));
    uint64_t least = buckets_[b].front().key;
    for (const Entry& e : buckets_[b]) least = e.key < least ? e.key : least;
    last_ = least;
    filled_ &= ~(uint64_t{1} << (b - 1));
    for (const Entry& e : buckets_[b]) {
      const size_t to = Bucket(e.key);
      buckets_[to].push_back(e);
      if (to > 0) filled_ |= uint64_t{1} << (to - 1);
    }
    buckets_[b].clear();
  }

  std::array<std::vector<Entry>, 65> buckets_;
  uint64_t filled_ = 0;  // bit b - 1: bucket b > 0 holds entries
  size_t size_ = 0;
  uint64_t last_ = 0;
};

}  // namespace evr

#endif  // EVROUTE_ROUTER_BASE_RADIX_HEAP_H_
