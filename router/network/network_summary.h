#ifndef EVROUTE_ROUTER_NETWORK_NETWORK_SUMMARY_H_
#define EVROUTE_ROUTER_NETWORK_NETWORK_SUMMARY_H_

#include <array>
#include <cstdint>
#include <string>

#include "router/network/road_class.h"
#include "router/network/road_network.h"

namespace evr {

struct NetworkFigures {
  uint32_t nodes = 0;
  uint32_t arcs = 0;
  uint32_t alternatives = 0;
  // Road length: a two-way road (an arc with a reverse twin) counts once.
  std::array<double, kRoadClassCount> km_by_class{};
  double km_total = 0;  // without station access legs
  uint32_t stations = 0;
  uint64_t charge_points = 0;
  std::array<uint32_t, 5> stations_by_power{};  // <50, 50-99, 100-149, 150-299, >=300 kW
  double max_snap_m = 0;
  // Charge points with each connector (a point with several counts for each; "any": unknown),
  // by Connector bit and then unknown; all zero without plug sections.
  std::array<uint64_t, kConnectorTypeCount + 1> points_by_connector{};
  LatLon min_corner{90, 180};
  LatLon max_corner{-90, -180};
};

NetworkFigures ComputeFigures(const RoadNetworkView& network);

// Human-readable lines "key: value", one figure a line (the prepare and verify summary).
std::string FormatFigures(const NetworkFigures& figures);

}  // namespace evr

#endif  // EVROUTE_ROUTER_NETWORK_NETWORK_SUMMARY_H_
