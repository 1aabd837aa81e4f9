#ifndef EVROUTE_ROUTER_SEARCH_ROUTING_DATA_H_
#define EVROUTE_ROUTER_SEARCH_ROUTING_DATA_H_

#include <cstdint>
#include <optional>
#include <vector>

#include "absl/status/statusor.h"
#include "router/base/progress.h"
#include "router/network/road_network.h"
#include "router/search/contraction_hierarchy.h"
#include "router/search/pareto_ch.h"
#include "router/search/station_pairs.h"
#include "router/search/station_table.h"
#include "router/search/station_trees.h"

namespace evr {

// Everything the router searches on, as views into one mapped data set
// (storage/routing_sections.h: LoadRoutingData).
struct RoutingData {
  RoadNetworkView network;
  std::vector<float> level_caps;  // see speed_levels.h; level 0 is free flow
  ChView ch_time, ch_energy;
  std::vector<ParetoChView> pareto_ch;  // one per level
  std::vector<StationTreesView> trees;  // one per level; empty when not prepared
  std::optional<StationTableView> table;
  std::optional<StationPairsView> pairs;  // exact station-to-station sets, when prepared
};

}  // namespace evr

#endif  // EVROUTE_ROUTER_SEARCH_ROUTING_DATA_H_
