#ifndef EVROUTE_ROUTER_PRECOMPUTE_CH_BUILD_H_
#define EVROUTE_ROUTER_PRECOMPUTE_CH_BUILD_H_

#include <cstdint>
#include <span>

#include "absl/strings/string_view.h"
#include "router/base/progress.h"
#include "router/search/contraction_hierarchy.h"

namespace evr {

struct ChBuildOptions {
  uint32_t witness_settle_limit = 500;  // nodes settled per witness search before giving up
  // The same while only estimating a node's priority: a cheaper search that misses a witness
  // overestimates the shortcuts, which only changes the order, never a distance.
  uint32_t priority_settle_limit = 20;
  // A contracted node's neighbours get their priority refreshed at once when they have at most
  // this many (in arc, out arc) pairs, else when they reach the top of the queue: keeps a star
  // (many co-located stations on one road node) near-linear.
  uint64_t eager_update_pairs = 10'000;
};

struct ChBuildStats {
  uint64_t shortcuts = 0;
  uint64_t up_arcs = 0;
  uint64_t down_arcs = 0;
  double seconds = 0;
};

// Builds a CH over the arcs (tails[i] -> heads[i], weights[i]); arc ids in the result refer to
// these indices. Parallel arcs and self-loops are allowed.
ChData BuildContractionHierarchy(uint32_t node_count, std::span<const uint32_t> tails, std::span<const uint32_t> heads,
                                 std::span<const uint32_t> weights, const ChBuildOptions& options = {},
                                 ChBuildStats* stats = nullptr, const ProgressCallback& progress = {},
                                 absl::string_view phase = "contraction");

}  // namespace evr

#endif  // EVROUTE_ROUTER_PRECOMPUTE_CH_BUILD_H_
