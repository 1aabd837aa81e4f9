#ifndef EVROUTE_ROUTER_SEARCH_STATION_TREES_H_
#define EVROUTE_ROUTER_SEARCH_STATION_TREES_H_

#include <cstdint>
#include <span>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "router/base/progress.h"
#include "router/search/pareto_ch.h"

namespace evr {

// The paper's shortest-path trees: for every charging station the forward and the backward
// Pareto CH search space with all label sets, bounded by an energy budget. Tree t < S is the
// forward tree of station t, tree S + t its backward tree. Stored concatenated: each tree's
// first_label offsets and parents are local to the tree, so a tree is a SearchTreeView in place.
struct StationTreesData {
  std::vector<uint32_t> first_node;  // tree count + 1, into node_rank
  std::vector<uint32_t> first_cost;  // tree count + 1, into cost/parent/arc
  std::vector<uint32_t> node_rank;
  std::vector<uint32_t> first_label;  // per tree node_count + 1 local offsets, concatenated
  std::vector<Cost> cost;
  std::vector<uint32_t> parent, arc;
  std::vector<uint64_t> budget_mwh;  // one value
};

struct StationTreesView {
  std::span<const uint32_t> first_node, first_cost, node_rank, first_label;
  std::span<const Cost> cost;
  std::span<const uint32_t> parent, arc;
  std::span<const uint64_t> budget_mwh;

  uint32_t station_count() const { return first_node.empty() ? 0 : static_cast<uint32_t>((first_node.size() - 1) / 2); }
  uint64_t budget() const { return budget_mwh.empty() ? 0 : budget_mwh[0]; }
  SearchTreeView Tree(uint32_t t) const;
  SearchTreeView Forward(uint32_t station) const { return Tree(station); }
  SearchTreeView Backward(uint32_t station) const { return Tree(station_count() + station); }
};

StationTreesView View(const StationTreesData& trees);
}  // namespace evr

#endif  // EVROUTE_ROUTER_SEARCH_STATION_TREES_H_
