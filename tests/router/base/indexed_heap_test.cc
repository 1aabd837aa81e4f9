#include "router/base/indexed_heap.h"

#include <cstdint>
#include <map>
#include <random>

#include <catch2/catch.hpp>

namespace evr {
namespace {

// The obviously right heap: the current key of every id in the heap, the minimum by scanning.
struct ReferenceHeap {
  std::map<uint32_t, uint64_t> key;
  uint64_t MinKey() const {
    uint64_t m = ~uint64_t{0};
    for (const auto& [id, k] : key) m = std::min(m, k);
    return m;
  }
};

TEST_CASE("IndexedMinHeap: pushes, decreases and pops as a scan of the current keys", "[heap]") {
  std::mt19937 rng(7);  // 32-bit draws
  auto draw = [&rng](uint32_t below) { return static_cast<uint32_t>(rng() % below); };
  for (int round = 0; round < 50; ++round) {
    const uint32_t ids = 1 + draw(200);
    IndexedMinHeap<uint64_t> heap(ids);
    ReferenceHeap ref;
    for (int op = 0; op < 2000; ++op) {
      const uint32_t id = draw(ids);
      if (draw(3) != 0) {
        // Push a new id, or lower a present one (the only change decrease-key allows).
        auto it = ref.key.find(id);
        const uint64_t key = it == ref.key.end() ? draw(1000) : it->second - std::min<uint64_t>(it->second, draw(50));
        heap.PushOrDecrease(key, id);
        ref.key[id] = key;
      } else if (!ref.key.empty()) {
        REQUIRE(heap.MinKey() == ref.MinKey());
        const auto [key, popped] = heap.Pop();
        REQUIRE(key == ref.MinKey());
        REQUIRE(ref.key.at(popped) == key);
        ref.key.erase(popped);
        REQUIRE_FALSE(heap.Contains(popped));
      }
      REQUIRE(heap.size() == ref.key.size());
      REQUIRE(heap.Contains(id) == (ref.key.count(id) == 1));
    }
    heap.Clear();
    REQUIRE(heap.empty());
    for (uint32_t id = 0; id < ids; ++id) REQUIRE_FALSE(heap.Contains(id));
    // A cleared heap is as new: a push after it is found again.
    heap.PushOrDecrease(5, ids - 1);
    REQUIRE(heap.Pop() == std::pair<uint64_t, uint32_t>{5, ids - 1});
  }
}

}  // namespace
}  // namespace evr
