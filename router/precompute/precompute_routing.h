#ifndef EVROUTE_ROUTER_PRECOMPUTE_PRECOMPUTE_ROUTING_H_
#define EVROUTE_ROUTER_PRECOMPUTE_PRECOMPUTE_ROUTING_H_

#include <cstdint>
#include <vector>

#include "router/base/progress.h"
#include "router/network/road_network.h"
#include "router/precompute/ch_build.h"
#include "router/precompute/pareto_ch_build.h"
#include "router/precompute/station_pairs_build.h"
#include "router/storage/dataset.h"

namespace evr {

struct RoutingPrecomputeOptions {
  uint64_t tree_budget_mwh = 100'000'000;  // 100 kWh: the largest battery considered
  int threads = 2;
  bool trees = true;
  bool table = true;
  // Exact station-to-station sets by one Pareto sweep per station (station_pairs.h) within this
  // budget; 0: none.
  uint64_t pair_budget_mwh = 0;
  ParetoChBuildOptions pareto_ch;
};

struct RoutingPrecomputeStats {
  ChBuildStats ch_time, ch_energy;
  std::vector<ParetoChBuildStats> pareto_ch;
  double trees_seconds = 0;
  uint64_t tree_labels = 0;
  double table_seconds = 0;
  uint64_t table_pairs = 0;
  uint64_t table_bytes = 0;
  StationPairsStats pairs;
  uint64_t pairs_count = 0, pairs_bytes = 0;
};

// Builds the CHs, the Pareto CH of every speed level, the station trees, the station table and pairs,
// and adds their sections to `writer` (it copies them, so nothing here outlives the call).
void PrecomputeRouting(const RoadNetworkView& network, const std::vector<float>& level_caps,
                       const RoutingPrecomputeOptions& options, DataSetWriter* writer, RoutingPrecomputeStats* stats,
                       const ProgressCallback& progress = {});

}  // namespace evr

#endif  // EVROUTE_ROUTER_PRECOMPUTE_PRECOMPUTE_ROUTING_H_
