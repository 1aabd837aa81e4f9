#ifndef EVROUTE_ROUTER_NETWORK_ROAD_NETWORK_H_
#define EVROUTE_ROUTER_NETWORK_ROAD_NETWORK_H_

#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "absl/strings/string_view.h"
#include "router/base/connectors.h"
#include "router/base/geo.h"
#include "router/network/road_class.h"

namespace evr {

// Arc weights are integers so that sums in searches are exact and dominance tests never see
// rounding: milliseconds and milliwatt-hours (uint32 holds 49 days and 4.2 MWh).
using TimeMs = uint32_t;
using EnergyMwh = uint32_t;

// Strings of one kind (station names, source ids) packed as offsets + characters.
struct StringTable {
  std::vector<uint32_t> offsets = {0};  // size = count + 1
  std::vector<char> chars;

  void Add(absl::string_view s) {
    chars.insert(chars.end(), s.begin(), s.end());
    offsets.push_back(static_cast<uint32_t>(chars.size()));
  }
  size_t size() const { return offsets.size() - 1; }
};

struct StringTableView {
  std::span<const uint32_t> offsets;
  std::span<const char> chars;

  size_t size() const { return offsets.empty() ? 0 : offsets.size() - 1; }
  absl::string_view operator[](size_t i) const { return {chars.data() + offsets[i], offsets[i + 1] - offsets[i]}; }
};

// The prepared road network, RoutingKit's layout: CSR adjacency (`first_out` has node_count + 1
// entries, arcs sorted by tail) and one vector per attribute. Parallel arcs are allowed. Each arc
// has one or more (time, energy) alternatives, the first at free-flow speed; further ones are the
// profile's lower speed choices that are not dominated.
struct RoadNetwork {
  // Nodes.
  std::vector<uint32_t> first_out;
  std::vector<FixedLatLon> node_coord;
  // Arcs.
  std::vector<uint32_t> head;
  std::vector<float> length_m;
  std::vector<float> speed_kmh;  // free flow
  std::vector<RoadClass> road_class;
  std::vector<TimeMs> time_ms;              // at free-flow speed (= alternative 0)
  std::vector<EnergyMwh> energy_mwh;        // at free-flow speed (= alternative 0)
  std::vector<uint32_t> first_alternative;  // arc_count + 1
  std::vector<float> alternative_speed_kmh;
  std::vector<TimeMs> alternative_time_ms;
  std::vector<EnergyMwh> alternative_energy_mwh;
  std::vector<uint32_t> first_geometry;  // arc_count + 1; interior points of each arc, tail to head
  std::vector<FixedLatLon> geometry;
  // Charging stations, each on a node of its own joined to the road by an access leg.
  std::vector<uint32_t> station_node;
  std::vector<FixedLatLon> station_coord;
  std::vector<uint32_t> station_points;
  std::vector<float> station_max_kw;
  std::vector<float> station_snap_m;  // straight-line distance to the road
  StringTable station_source_id;
  StringTable station_name;
  StringTable station_operator;
  // Each station's charge points by kind (issue #18 "Plugs"): station s has the groups
  // station_first_plug[s] .. [s + 1], each plug_points[g] points with connectors
  // plug_connectors[g] (kAnyConnector: unknown) at plug_kw[g] kW; their points sum to
  // station_points[s]. All empty in a data set written before them: every point then takes any
  // connector at station_max_kw (StationPlugs gives that view).
  std::vector<uint32_t> station_first_plug;
  std::vector<ConnectorMask> plug_connectors;
  std::vector<uint32_t> plug_points;
  std::vector<float> plug_kw;

  uint32_t node_count() const { return static_cast<uint32_t>(node_coord.size()); }
  uint32_t arc_count() const { return static_cast<uint32_t>(head.size()); }
  uint32_t station_count() const { return static_cast<uint32_t>(station_node.size()); }
};

// Read-only view of a network, over vectors or over a mapped data set file. Every algorithm takes
// this, so that it runs the same on a freshly built network and on a loaded one.
struct RoadNetworkView {
  std::span<const uint32_t> first_out;
  std::span<const FixedLatLon> node_coord;
  std::span<const uint32_t> head;
  std::span<const float> length_m;
  std::span<const float> speed_kmh;
  std::span<const RoadClass> road_class;
  std::span<const TimeMs> time_ms;
  std::span<const EnergyMwh> energy_mwh;
  std::span<const uint32_t> first_alternative;
  std::span<const float> alternative_speed_kmh;
  std::span<const TimeMs> alternative_time_ms;
  std::span<const EnergyMwh> alternative_energy_mwh;
  std::span<const uint32_t> first_geometry;
  std::span<const FixedLatLon> geometry;
  std::span<const uint32_t> station_node;
  std::span<const FixedLatLon> station_coord;
  std::span<const uint32_t> station_points;
  std::span<const float> station_max_kw;
  std::span<const float> station_snap_m;
  StringTableView station_source_id;
  StringTableView station_name;
  StringTableView station_operator;
  std::span<const uint32_t> station_first_plug{};  // empty: no plug sections (see RoadNetwork)
  std::span<const ConnectorMask> plug_connectors{};
  std::span<const uint32_t> plug_points{};
  std::span<const float> plug_kw{};

  uint32_t node_count() const { return static_cast<uint32_t>(node_coord.size()); }
  uint32_t arc_count() const { return static_cast<uint32_t>(head.size()); }
  uint32_t station_count() const { return static_cast<uint32_t>(station_node.size()); }
  bool has_plugs() const { return !station_first_plug.empty(); }
  // Tail of every arc (RoutingKit's invert of first_out).
  std::vector<uint32_t> ComputeTails() const;
};

RoadNetworkView View(const RoadNetwork& network);

// One group of a station's charge points (see RoadNetwork::station_first_plug).
struct StationPlug {
  ConnectorMask connectors = kAnyConnector;
  float kw = 0;
  uint32_t points = 0;
};
// Station s's groups; without plug sections one group: all its points, any connector, max kW.
std::vector<StationPlug> StationPlugs(const RoadNetworkView& network, uint32_t s);

// What stations may be (README "Limits"). The importers reject more with a message, and
// CheckNetwork refuses a data set that holds more, because the CSDB keeps state per charge point:
// no reader may allocate in proportion to a count nobody checked. The largest site in the German
// register has 167 points and its fastest charger 350 kW; the megawatt charging standard tops out
// at 3.75 MW.
inline constexpr uint32_t kMaxStations = 1'000'000;
inline constexpr uint32_t kMaxStationPoints = 1'000;  // importers give at least 1; a data set may hold 0
inline constexpr uint64_t kMaxTotalStationPoints = 5'000'000;
inline constexpr double kMaxStationKw = 4'000;

// Checks the invariants every consumer relies on (sizes, monotone offsets, ids in range, weights
// positive, the station limits above); returns the first violation as a message, or empty.
std::string CheckNetwork(const RoadNetworkView& network);

}  // namespace evr

#endif  // EVROUTE_ROUTER_NETWORK_ROAD_NETWORK_H_
