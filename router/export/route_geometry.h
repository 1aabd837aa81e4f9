#ifndef EVROUTE_ROUTER_EXPORT_ROUTE_GEOMETRY_H_
#define EVROUTE_ROUTER_EXPORT_ROUTE_GEOMETRY_H_

#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "router/base/geo.h"
#include "router/base/pareto.h"
#include "router/network/road_network.h"

namespace evr {

// What a route looks like on the map, from the arcs and alternatives a search returned: the
// network nodes driven through, with the time and energy spent up to each, and the polyline
// (nodes plus each arc's interior geometry) with its length.
struct RouteTrace {
  std::vector<uint32_t> nodes;          // source, then the head of every step
  std::vector<double> node_time_s;      // from the start, per node (same size as nodes)
  std::vector<double> node_energy_kwh;  // likewise
  std::vector<LatLon> points;           // nodes and interior geometry, tail to head
  double length_m = 0;
};

// The steps must form a path starting at `source` (each arc's tail is the previous head);
// InvalidArgument names the first step that does not (or an arc/alternative out of range).
// An empty path gives the source alone.
absl::StatusOr<RouteTrace> TraceRoute(const RoadNetworkView& network, uint32_t source, std::span<const PathStep> steps);

// Google's encoded polyline format with 10^precision units per degree (5 is Google's own, 6 is
// OSRM's and our API's). Each coordinate is rounded to its unit before the deltas are taken, so
// rounding errors do not accumulate along a long route.
std::string EncodePolyline(std::span<const LatLon> points, int precision);
// The inverse; InvalidArgument for a truncated or malformed string.
absl::StatusOr<std::vector<LatLon>> DecodePolyline(absl::string_view encoded, int precision);

// A GeoJSON (RFC 7946) Feature with a LineString geometry ([lon, lat], 7 decimals: the data
// set's resolution) and the given numeric properties, in order.
std::string LineStringFeature(std::span<const LatLon> points,
                              std::span<const std::pair<std::string, double>> properties);

// The same with a Polygon of one ring (closed: the first point repeated at the end; RFC 7946 wants
// the exterior ring counterclockwise), e.g. a reachable range's outline.
std::string PolygonFeature(std::span<const LatLon> ring, std::span<const std::pair<std::string, double>> properties);

}  // namespace evr

#endif  // EVROUTE_ROUTER_EXPORT_ROUTE_GEOMETRY_H_
