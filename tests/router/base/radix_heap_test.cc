#include "router/base/radix_heap.h"

#include <algorithm>
#include <cstdint>
#include <functional>
#include <queue>
#include <random>
#include <utility>
#include <vector>

#include <catch2/catch.hpp>

namespace evr {
namespace {

// Against std::priority_queue on a monotone workload like a search's: each push at or above the
// last popped key, some equal to it, some far above (every bucket in use), interleaved with pops.
TEST_CASE("RadixHeap: pops the keys of a binary heap in order", "[radix_heap]") {
  for (uint32_t seed = 1; seed <= 20; ++seed) {
    std::mt19937_64 rng(seed);
    RadixHeap<uint32_t> heap;
    using Item = std::pair<uint64_t, uint32_t>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> want;
    std::vector<uint64_t> value_key;  // each value's key, to check the pairs stay together
    uint64_t last = 0;
    for (int step = 0; step < 5000; ++step) {
      if (want.empty() || rng() % 3 != 0) {
        // Gaps of every magnitude (a quarter of them 0), never past the largest key.
        const auto shift = static_cast<int>(rng() % 64);
        const uint64_t gap = rng() % 4 == 0 ? 0 : std::min(~uint64_t{0} - last, rng() >> shift);
        const uint64_t key = last + gap;
        const auto value = static_cast<uint32_t>(value_key.size());
        value_key.push_back(key);
        heap.Push(key, value);
        want.emplace(key, value);
      } else {
        const auto [key, value] = heap.Pop();
        REQUIRE(key == want.top().first);  // equal keys may leave in another order
        REQUIRE(value_key[value] == key);
        want.pop();
        last = key;
      }
      REQUIRE(heap.size() == want.size());
    }
    while (!want.empty()) {
      REQUIRE(heap.Pop().first == want.top().first);
      want.pop();
    }
    CHECK(heap.empty());
  }
}

TEST_CASE("RadixHeap: Clear starts again from key 0", "[radix_heap]") {
  RadixHeap<int> heap;
  heap.Push(1000, 1);
  heap.Push(5, 2);
  CHECK(heap.Pop() == std::pair<uint64_t, int>{5, 2});
  heap.Clear();
  CHECK(heap.empty());
  heap.Push(3, 3);  // below the last popped key before the Clear
  heap.Push(uint64_t{1} << 63, 4);
  CHECK(heap.Pop() == std::pair<uint64_t, int>{3, 3});
  CHECK(heap.Pop() == std::pair<uint64_t, int>{uint64_t{1} << 63, 4});
  CHECK(heap.empty());
}

}  // namespace
}  // namespace evr
