#ifndef EVROUTE_ROUTER_PRECOMPUTE_PRECOMPUTE_ROUTING_H_
#define EVROUTE_ROUTER_PRECOMPUTE_PRECOMPUTE_ROUTING_H_

#include <cstdint>
#include <optional>
#include <vector>

#include "router/base/progress.h"
#include "router/network/road_network.h"
#include "router/precompute/ch_build.h"
#include "router/precompute/pareto_ch_build.h"
#include "router/precompute/station_pairs_build.h"
#include "router/storage/dataset.h"

namespace evr {

// The station trees' default budgets (RoutingPrecomputeOptions::tree_budget_mwh unset).
constexpr uint64_t kFullTreeBudgetMwh = 100'000'000;  // 100 kWh: the largest battery considered
constexpr uint64_t kCoreTreeBudgetMwh = 20'000'000;

struct RoutingPrecomputeOptions {
  // Unset: kFullTreeBudgetMwh when every level's Pareto CH contracted fully, else
  // kCoreTreeBudgetMwh. With a core the trees grow with its dense label sets (40 kWh trees of the
  // generated country did not finish in hours); the station pairs then answer station legs and
  // BOA* the ends' longer legs.
  std::optional<uint64_t> tree_budget_mwh;
  int threads = 2;
  bool trees = true;
  bool table = true;
  // Exact station-to-station sets by one Pareto sweep per station (station_pairs.h) within this
  // budget; 0: none. 40 kWh: the fleet's largest battery.
  uint64_t pair_budget_mwh = 40'000'000;
  ParetoChBuildOptions pareto_ch;
};

struct RoutingPrecomputeStats {
  ChBuildStats ch_time, ch_energy;
  std::vector<ParetoChBuildStats> pareto_ch;
  uint64_t tree_budget_mwh = 0;  // what the trees were built with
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
