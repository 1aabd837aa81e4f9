#ifndef EVROUTE_ROUTER_NETWORK_METRIC_H_
#define EVROUTE_ROUTER_NETWORK_METRIC_H_

#include <cstdint>
#include <vector>

#include "router/network/road_network.h"

namespace evr {

// The two single criteria. Time takes each arc's fastest alternative, energy its most economic
// one, so that a single-criterion optimum is also a corner of the bi-criteria Pareto front.
enum class Metric : uint8_t { kTime, kEnergy };

inline const char* MetricName(Metric m) { return m == Metric::kTime ? "time" : "energy"; }

// One weight per arc under the metric (ms or mWh).
std::vector<uint32_t> ArcWeights(const RoadNetworkView& network, Metric metric);

// The alternative of `arc` that is best under the metric.
uint32_t BestAlternative(const RoadNetworkView& network, uint32_t arc, Metric metric);

inline constexpr uint32_t kInfWeight = ~uint32_t{0};
inline constexpr uint64_t kInfDistance = ~uint64_t{0};

}  // namespace evr

#endif  // EVROUTE_ROUTER_NETWORK_METRIC_H_
