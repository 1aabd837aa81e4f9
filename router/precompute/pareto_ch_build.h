#ifndef EVROUTE_ROUTER_PRECOMPUTE_PARETO_CH_BUILD_H_
#define EVROUTE_ROUTER_PRECOMPUTE_PARETO_CH_BUILD_H_

#include <cstdint>

#include "router/base/progress.h"
#include "router/network/road_network.h"
#include "router/search/pareto_ch.h"

namespace evr {

struct ParetoChBuildOptions {
  uint32_t witness_label_limit = 2000;  // labels settled per witness search
  // Contraction stops when the cheapest node would add more shortcut labels than this, or when
  // this share of nodes is left (the paper kept 0.01 %) ...
  uint32_t max_shortcut_labels = 400;
  double min_core_fraction = 0.0001;
  // ... or when the remaining graph averages more arc labels (in + out) per node than this: at the
  // dense top every witness search grows with the degree, and contraction time with its square.
  double max_core_average_degree = 40;
};

struct ParetoChBuildStats {
  uint64_t shortcut_labels = 0;
  uint64_t core_nodes = 0;
  uint64_t core_arcs = 0;
  uint64_t up_arcs = 0;
  uint64_t down_arcs = 0;
  double seconds = 0;
};

ParetoChData BuildParetoCh(const RoadNetworkView& network, const ParetoChBuildOptions& options = {},
                           ParetoChBuildStats* stats = nullptr, const ProgressCallback& progress = {});

}  // namespace evr

#endif  // EVROUTE_ROUTER_PRECOMPUTE_PARETO_CH_BUILD_H_
