#ifndef EVROUTE_ROUTER_SEARCH_REFERENCE_SEARCH_H_
#define EVROUTE_ROUTER_SEARCH_REFERENCE_SEARCH_H_

#include <cstdint>
#include <span>
#include <vector>

#include "router/base/pareto.h"
#include "router/network/metric.h"
#include "router/network/road_network.h"

namespace evr {

// Slow, obviously right searches on the plain network: the yardstick every fast search is tested
// against. Kept in the library (not only in tests) so that benchmarks can compare speed too.

// Plain Dijkstra from `source` over `weights` (one per arc); distances to all nodes.
std::vector<uint64_t> DijkstraDistances(const RoadNetworkView& network, std::span<const uint32_t> weights,
                                        uint32_t source);

// Shortest path source -> target: distance (kInfDistance if unreachable) and its arcs in order.
struct ReferencePath {
  uint64_t distance = kInfDistance;
  std::vector<uint32_t> arcs;
};
ReferencePath DijkstraPath(const RoadNetworkView& network, std::span<const uint32_t> weights, uint32_t source,
                           uint32_t target);

// Complete Pareto set of (time, energy) from source to target over all arcs and all their
// alternatives, by multi-label setting (Martins): labels are settled in lexicographic order, a
// label is dropped when a settled label at its node is no worse in both criteria. Labels with
// energy above `energy_budget_mwh` are dropped. With epsilon > 0 a label is also dropped when
// one at its node is within a factor (1 + epsilon) in both criteria (an epsilon-Pareto set).
// Each returned point carries its path as (arc, alternative) steps.
std::vector<ParetoPath> ReferenceParetoSearch(const RoadNetworkView& network, uint32_t source, uint32_t target,
                                              uint64_t energy_budget_mwh = kInfDistance, double epsilon = 0);

}  // namespace evr

#endif  // EVROUTE_ROUTER_SEARCH_REFERENCE_SEARCH_H_
