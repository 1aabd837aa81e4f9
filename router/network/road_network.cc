#include "router/network/road_network.h"

#include <cmath>
#include <string>

#include "absl/strings/str_cat.h"
#include "absl/strings/string_view.h"

namespace evr {

std::vector<uint32_t> RoadNetworkView::ComputeTails() const {
  std::vector<uint32_t> tails(head.size());
  for (uint32_t v = 0; v + 1 < first_out.size(); ++v) {
    for (uint32_t a = first_out[v]; a < first_out[v + 1]; ++a) tails[a] = v;
  }
  return tails;
}

RoadNetworkView View(const RoadNetwork& n) {
  RoadNetworkView v;
  v.first_out = n.first_out;
  v.node_coord = n.node_coord;
  v.head = n.head;
  v.length_m = n.length_m;
  v.speed_kmh = n.speed_kmh;
  v.road_class = n.road_class;
  v.time_ms = n.time_ms;
  v.energy_mwh = n.energy_mwh;
  v.first_alternative = n.first_alternative;
  v.alternative_speed_kmh = n.alternative_speed_kmh;
  v.alternative_time_ms = n.alternative_time_ms;
  v.alternative_energy_mwh = n.alternative_energy_mwh;
  v.first_geometry = n.first_geometry;
  v.geometry = n.geometry;
  v.station_node = n.station_node;
  v.station_coord = n.station_coord;
  v.station_points = n.station_points;
  v.station_max_kw = n.station_max_kw;
  v.station_snap_m = n.station_snap_m;
  v.station_source_id = {n.station_source_id.offsets, n.station_source_id.chars};
  v.station_name = {n.station_name.offsets, n.station_name.chars};
  v.station_operator = {n.station_operator.offsets, n.station_operator.chars};
  v.station_first_plug = n.station_first_plug;
  v.plug_connectors = n.plug_connectors;
  v.plug_points = n.plug_points;
  v.plug_kw = n.plug_kw;
  return v;
}

std::vector<StationPlug> StationPlugs(const RoadNetworkView& n, uint32_t s) {
  if (!n.has_plugs()) return {{kAnyConnector, n.station_max_kw[s], n.station_points[s]}};
  std::vector<StationPlug> out;
  for (uint32_t g = n.station_first_plug[s]; g < n.station_first_plug[s + 1]; ++g) {
    out.push_back({n.plug_connectors[g], n.plug_kw[g], n.plug_points[g]});
  }
  return out;
}

namespace {

std::string CheckOffsets(absl::string_view name, std::span<const uint32_t> offsets, size_t count, size_t target_size) {
  if (offsets.size() != count + 1) {
    return absl::StrCat(name, " has ", offsets.size(), " entries, expected ", count + 1);
  }
  if (offsets.front() != 0 || offsets.back() != target_size) {
    return absl::StrCat(name, " does not span 0..", target_size);
  }
  for (size_t i = 0; i < count; ++i) {
    if (offsets[i] > offsets[i + 1]) return absl::StrCat(name, " decreases at ", i);
  }
  return "";
}

std::string CheckStrings(absl::string_view name, const StringTableView& t, size_t count) {
  return CheckOffsets(name, t.offsets, count, t.chars.size());
}

// Counts and powers within the limits of road_network.h, before anyone sizes memory by them.
std::string CheckStationLimits(const RoadNetworkView& n) {
  const size_t stations = n.station_node.size();
  if (stations > kMaxStations) return absl::StrCat(stations, " stations; at most ", kMaxStations, " are supported");
  uint64_t total_points = 0;
  for (size_t s = 0; s < stations; ++s) {
    if (n.station_node[s] >= n.node_coord.size()) return absl::StrCat("station ", s, " on missing node");
    if (n.station_points[s] > kMaxStationPoints) {
      return absl::StrCat("station ", s, " has ", n.station_points[s], " charge points (at most ", kMaxStationPoints,
                          " are supported)");
    }
    const double kw = static_cast<double>(n.station_max_kw[s]);
    if (!(kw >= 0 && kw <= kMaxStationKw)) {
      return absl::StrCat("station ", s, " has ", kw, " kW (0..", kMaxStationKw, " are supported)");
    }
    total_points += n.station_points[s];
  }
  if (total_points > kMaxTotalStationPoints) {
    return absl::StrCat(total_points, " charge points in all; at most ", kMaxTotalStationPoints, " are supported");
  }
  return "";
}

// The plug groups, when present: offsets over the groups, the points of each station's groups
// summing to its station_points, powers within the limits and none above the station's.
std::string CheckStationPlugs(const RoadNetworkView& n) {
  if (!n.has_plugs())
    return n.plug_connectors.empty() && n.plug_points.empty() && n.plug_kw.empty()
               ? ""
               : "plug groups without station_first_plug";
  const size_t groups = n.plug_connectors.size();
  if (n.plug_points.size() != groups || n.plug_kw.size() != groups) return "plug arrays differ in size";
  if (std::string e = CheckOffsets("station_first_plug", n.station_first_plug, n.station_node.size(), groups);
      !e.empty()) {
    return e;
  }
  for (size_t s = 0; s < n.station_node.size(); ++s) {
    uint64_t points = 0;
    for (uint32_t g = n.station_first_plug[s]; g < n.station_first_plug[s + 1]; ++g) {
      const double kw = static_cast<double>(n.plug_kw[g]);
      if (!(kw >= 0 && kw <= static_cast<double>(n.station_max_kw[s]))) {
        return absl::StrCat("station ", s, " has a plug group of ", kw, " kW (0..", n.station_max_kw[s], ")");
      }
      points += n.plug_points[g];
    }
    if (points != n.station_points[s]) {
      return absl::StrCat("station ", s, " has ", points, " points in plug groups, ", n.station_points[s], " in all");
    }
  }
  return "";
}

}  // namespace

std::string CheckNetwork(const RoadNetworkView& n) {
  const size_t nodes = n.node_coord.size();
  const size_t arcs = n.head.size();
  if (std::string e = CheckOffsets("first_out", n.first_out, nodes, arcs); !e.empty()) return e;
  for (auto* s : {&n.length_m, &n.speed_kmh}) {
    if (s->size() != arcs) return "a float arc attribute has the wrong size";
  }
  if (n.road_class.size() != arcs || n.time_ms.size() != arcs || n.energy_mwh.size() != arcs) {
    return "an arc attribute has the wrong size";
  }
  const size_t alts = n.alternative_time_ms.size();
  if (std::string e = CheckOffsets("first_alternative", n.first_alternative, arcs, alts); !e.empty()) {
    return e;
  }
  if (n.alternative_energy_mwh.size() != alts || n.alternative_speed_kmh.size() != alts) {
    return "alternative arrays differ in size";
  }
  if (std::string e = CheckOffsets("first_geometry", n.first_geometry, arcs, n.geometry.size()); !e.empty()) {
    return e;
  }
  for (size_t a = 0; a < arcs; ++a) {
    if (n.head[a] >= nodes) return absl::StrCat("arc ", a, " points to node ", n.head[a]);
    if (!(n.length_m[a] >= 0) || !(n.speed_kmh[a] > 0) || n.time_ms[a] == 0 || n.energy_mwh[a] == 0) {
      return absl::StrCat("arc ", a, " has a non-positive length, speed or weight");
    }
    if (Index(n.road_class[a]) >= kRoadClassCount) return absl::StrCat("arc ", a, " has a bad class");
    if (n.first_alternative[a + 1] == n.first_alternative[a]) {
      return absl::StrCat("arc ", a, " has no alternative");
    }
    const uint32_t first = n.first_alternative[a];
    if (n.alternative_time_ms[first] != n.time_ms[a] || n.alternative_energy_mwh[first] != n.energy_mwh[a]) {
      return absl::StrCat("arc ", a, ": alternative 0 differs from the free-flow weights");
    }
  }
  const size_t stations = n.station_node.size();
  if (n.station_coord.size() != stations || n.station_points.size() != stations ||
      n.station_max_kw.size() != stations || n.station_snap_m.size() != stations) {
    return "station arrays differ in size";
  }
  if (std::string e = CheckStationLimits(n); !e.empty()) return e;
  if (std::string e = CheckStationPlugs(n); !e.empty()) return e;
  if (std::string e = CheckStrings("station_source_id", n.station_source_id, stations); !e.empty()) {
    return e;
  }
  if (std::string e = CheckStrings("station_name", n.station_name, stations); !e.empty()) return e;
  if (std::string e = CheckStrings("station_operator", n.station_operator, stations); !e.empty()) {
    return e;
  }
  return "";
}

}  // namespace evr
