#include "server/router_range.h"

#include <algorithm>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "router/base/geo.h"
#include "router/export/route_geometry.h"

namespace evr::server {

absl::Status CheckRangeRequest(const routerpb::ComputeReachableRangeRequest& req) {
  if (req.max_charging_stops() > kMaxRangeStops) {
    return absl::InvalidArgumentError(
        absl::StrCat("max_charging_stops must be at most ", kMaxRangeStops, ", got ", req.max_charging_stops()));
  }
  const uint32_t sectors = req.outline_sectors();
  if (sectors != 0 && (sectors < kMinOutlineSectors || sectors > kMaxOutlineSectors)) {
    return absl::InvalidArgumentError(absl::StrCat("outline_sectors must be in [", kMinOutlineSectors, ", ",
                                                   kMaxOutlineSectors, "] (0: ", kDefaultOutlineSectors, "), got ",
                                                   sectors));
  }
  return absl::OkStatus();
}

void FillRangeResponse(const RoadNetworkView& network, const RangeResult& range, uint32_t origin,
                       const routerpb::ComputeReachableRangeRequest& req,
                       routerpb::ComputeReachableRangeResponse* resp) {
  resp->set_reachable_nodes(range.reached_nodes);
  resp->set_reachable_stations(range.reached_stations);
  resp->set_stop_stations(range.stop_stations);
  const LatLon from = FromFixed(network.node_coord[origin]);
  double max_m = 0;
  for (uint32_t v = 0; v < network.node_count(); ++v) {
    if (range.stops[v] == kNotReached) continue;
    max_m = std::max(max_m, HaversineM(from, FromFixed(network.node_coord[v])));
    if (!req.include_nodes()) continue;
    if (static_cast<uint32_t>(resp->nodes_size()) == kMaxRangeNodes) {
      resp->set_nodes_truncated(true);
      continue;
    }
    resp->add_nodes(v);
    resp->add_node_soc(range.arrival_soc[v]);
    resp->add_node_stops(range.stops[v]);
  }
  const uint32_t sectors = req.outline_sectors() == 0 ? kDefaultOutlineSectors : req.outline_sectors();
  const std::vector<LatLon> ring = RangeOutline(network, range.stops, origin, sectors);
  const std::vector<std::pair<std::string, double>> props = {{"reachable_nodes", range.reached_nodes},
                                                             {"max_charging_stops", req.max_charging_stops()},
                                                             {"outline_sectors", sectors},
                                                             {"max_distance_m", max_m}};
  resp->set_outline_geojson(PolygonFeature(ring, props));
  resp->set_max_distance_m(max_m);
  resp->mutable_stats()->set_expanded(range.settled);
}

}  // namespace evr::server
