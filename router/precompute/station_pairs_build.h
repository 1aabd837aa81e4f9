#ifndef EVROUTE_ROUTER_PRECOMPUTE_STATION_PAIRS_BUILD_H_
#define EVROUTE_ROUTER_PRECOMPUTE_STATION_PAIRS_BUILD_H_

#include <cstdint>
#include <span>

#include "router/base/progress.h"
#include "router/network/road_network.h"
#include "router/search/station_pairs.h"

namespace evr {

struct StationPairsStats {
  uint64_t labels = 0;  // settled by all sweeps
  uint64_t points = 0;  // stored, over all pairs
  double seconds = 0;
};

// One forward Pareto sweep per station and speed level (`level_caps`, see speed_levels.h) within
// `energy_budget_mwh`, its sets at the other stations merged over the levels. Stations are split
// over `threads` workers, each with one sweep object per level (memory: about 100 bytes per
// label of the largest sweep, per thread).
StationPairsData BuildStationPairs(const RoadNetworkView& network, std::span<const float> level_caps,
                                   uint64_t energy_budget_mwh, int threads, StationPairsStats* stats = nullptr,
                                   const ProgressCallback& progress = {});

}  // namespace evr

#endif  // EVROUTE_ROUTER_PRECOMPUTE_STATION_PAIRS_BUILD_H_
