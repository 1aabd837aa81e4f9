#ifndef EVROUTE_ROUTER_PRECOMPUTE_STATION_TREES_BUILD_H_
#define EVROUTE_ROUTER_PRECOMPUTE_STATION_TREES_BUILD_H_

#include <cstdint>
#include <span>

#include "absl/strings/string_view.h"
#include "router/base/progress.h"
#include "router/search/pareto_ch.h"
#include "router/search/station_trees.h"

namespace evr {

// Builds all trees with `threads` workers (each with its own query object).
StationTreesData BuildStationTrees(const ParetoChView& ch, std::span<const uint32_t> station_nodes,
                                   uint64_t energy_budget_mwh, int threads, const ProgressCallback& progress = {},
                                   absl::string_view phase = "station trees");

}  // namespace evr

#endif  // EVROUTE_ROUTER_PRECOMPUTE_STATION_TREES_BUILD_H_
