#ifndef EVROUTE_ROUTER_PRECOMPUTE_STATION_TABLE_BUILD_H_
#define EVROUTE_ROUTER_PRECOMPUTE_STATION_TABLE_BUILD_H_

#include <span>

#include "router/base/progress.h"
#include "router/search/station_table.h"
#include "router/search/station_trees.h"

namespace evr {

// One tree set per speed level (the levels' trees must share the station order).
StationTableData BuildStationTable(std::span<const StationTreesView> levels, int threads,
                                   const ProgressCallback& progress = {});

}  // namespace evr

#endif  // EVROUTE_ROUTER_PRECOMPUTE_STATION_TABLE_BUILD_H_
