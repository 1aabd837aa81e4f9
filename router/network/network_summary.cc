#include "router/network/network_summary.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_format.h"
#include "absl/strings/string_view.h"

namespace evr {

NetworkFigures ComputeFigures(const RoadNetworkView& n) {
  NetworkFigures f;
  f.nodes = n.node_count();
  f.arcs = n.arc_count();
  f.alternatives = static_cast<uint32_t>(n.alternative_time_ms.size());
  for (uint32_t v = 0; v < f.nodes; ++v) {
    const LatLon p = FromFixed(n.node_coord[v]);
    f.min_corner = {std::min(f.min_corner.lat, p.lat), std::min(f.min_corner.lon, p.lon)};
    f.max_corner = {std::max(f.max_corner.lat, p.lat), std::max(f.max_corner.lon, p.lon)};
    for (uint32_t a = n.first_out[v]; a < n.first_out[v + 1]; ++a) {
      const uint32_t w = n.head[a];
      bool twin = false;
      for (uint32_t b = n.first_out[w]; b < n.first_out[w + 1] && !twin; ++b) {
        twin = n.head[b] == v && n.road_class[b] == n.road_class[a] && std::abs(n.length_m[b] - n.length_m[a]) < 0.01f;
      }
      f.km_by_class[static_cast<size_t>(Index(n.road_class[a]))] +=
          (twin ? 0.5 : 1.0) * static_cast<double>(n.length_m[a]) / 1000.0;
    }
  }
  for (int c = 0; c < kRoadClassCount; ++c) {
    if (static_cast<RoadClass>(c) != RoadClass::kStationAccess) f.km_total += f.km_by_class[static_cast<size_t>(c)];
  }
  f.stations = n.station_count();
  for (uint32_t s = 0; s < f.stations; ++s) {
    f.charge_points += n.station_points[s];
    const float kw = n.station_max_kw[s];
    const size_t bin = kw < 50 ? 0 : kw < 100 ? 1 : kw < 150 ? 2 : kw < 300 ? 3 : 4;
    ++f.stations_by_power[bin];
    f.max_snap_m = std::max(f.max_snap_m, static_cast<double>(n.station_snap_m[s]));
  }
  for (size_t g = 0; g < n.plug_connectors.size(); ++g) {
    const ConnectorMask c = n.plug_connectors[g];
    if (c == kAnyConnector) f.points_by_connector[kConnectorTypeCount] += n.plug_points[g];
    for (int bit = 0; bit < kConnectorTypeCount; ++bit) {
      if ((c & (1 << bit)) != 0) f.points_by_connector[static_cast<size_t>(bit)] += n.plug_points[g];
    }
  }
  return f;
}

std::string FormatFigures(const NetworkFigures& f) {
  std::string out;
  absl::StrAppendFormat(&out, "nodes: %u\narcs: %u\narc alternatives: %u\n", f.nodes, f.arcs, f.alternatives);
  absl::StrAppendFormat(&out, "road km: %.1f\n", f.km_total);
  for (int c = 0; c < kRoadClassCount; ++c) {
    const double km = f.km_by_class[static_cast<size_t>(c)];
    if (km > 0) absl::StrAppendFormat(&out, "road km %s: %.1f\n", RoadClassName(static_cast<RoadClass>(c)), km);
  }
  if (f.nodes > 0) {
    absl::StrAppendFormat(&out, "bounding box: %.5f,%.5f .. %.5f,%.5f\n", f.min_corner.lat, f.min_corner.lon,
                          f.max_corner.lat, f.max_corner.lon);
  }
  absl::StrAppendFormat(&out, "stations: %u\ncharge points: %u\n", f.stations, f.charge_points);
  absl::StrAppendFormat(&out,
                        "station power kW <50: %u\nstation power kW 50-99: %u\nstation power kW 100-149: %u\n"
                        "station power kW 150-299: %u\nstation power kW >=300: %u\n",
                        f.stations_by_power[0], f.stations_by_power[1], f.stations_by_power[2], f.stations_by_power[3],
                        f.stations_by_power[4]);
  if (f.stations > 0) absl::StrAppendFormat(&out, "station max snap m: %.0f\n", f.max_snap_m);
  for (int bit = 0; bit <= kConnectorTypeCount; ++bit) {
    const uint64_t points = f.points_by_connector[static_cast<size_t>(bit)];
    const char* name = bit < kConnectorTypeCount ? ConnectorName(static_cast<Connector>(1 << bit)) : "unknown";
    if (points > 0) absl::StrAppendFormat(&out, "charge points %s: %u\n", name, points);
  }
  return out;
}

}  // namespace evr
