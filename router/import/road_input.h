#ifndef EVROUTE_ROUTER_IMPORT_ROAD_INPUT_H_
#define EVROUTE_ROUTER_IMPORT_ROAD_INPUT_H_

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "router/base/connectors.h"
#include "router/base/geo.h"
#include "router/import/import_issues.h"
#include "router/network/road_class.h"

namespace evr {

enum class Direction : uint8_t { kBoth, kForward, kBackward };

// What every road importer (OSM, GraphML) produces: nodes and polylines over them, already
// filtered by the profile and with a speed per way. The network builder takes it from here.
struct RoadInput {
  struct Way {
    uint32_t first_node = 0;  // index into way_nodes
    uint32_t node_count = 0;  // >= 2
    RoadClass road_class = RoadClass::kPrimary;
    Direction direction = Direction::kBoth;
    float speed_kmh = 0;
    // Length of the whole way when the source states it (GraphML "length"/"distance"); NaN means
    // sum the haversine lengths of its segments.
    double length_m = std::numeric_limits<double>::quiet_NaN();
  };

  std::vector<LatLon> node_coords;
  std::vector<uint32_t> way_nodes;
  std::vector<Way> ways;

  // Per-import statistics for the summary.
  int64_t ways_read = 0;     // ways (or GraphML edges) seen in the source
  int64_t ways_skipped = 0;  // filtered out by the profile or unusable
  ImportIssues issues;

  uint32_t AddNode(LatLon p) {
    node_coords.push_back(p);
    return static_cast<uint32_t>(node_coords.size() - 1);
  }
  void AddWay(const std::vector<uint32_t>& nodes, RoadClass c, Direction d, float speed_kmh,
              double length_m = std::numeric_limits<double>::quiet_NaN()) {
    Way w;
    w.first_node = static_cast<uint32_t>(way_nodes.size());
    w.node_count = static_cast<uint32_t>(nodes.size());
    w.road_class = c;
    w.direction = d;
    w.speed_kmh = speed_kmh;
    w.length_m = length_m;
    way_nodes.insert(way_nodes.end(), nodes.begin(), nodes.end());
    ways.push_back(w);
  }
};

// Charge points of one kind at a station: their connectors (kAnyConnector: unknown) and power.
struct ChargePointInput {
  ConnectorMask connectors = kAnyConnector;
  double kw = 0;
  uint32_t count = 1;
};

// A charging station as read from a source, before it is attached to the network.
struct StationInput {
  std::string source_id;  // e.g. "bnetza:1234" (row), "osm:n5678", or the id column of our CSV
  std::string name;
  std::string operator_name;
  LatLon position;
  uint32_t points = 1;
  double max_kw = 0;
  // Its points by kind, `points` in all when the source tells them; empty: every point takes any
  // connector at max_kw (the paper's model), as for a source without connector data.
  std::vector<ChargePointInput> plugs{};
};

}  // namespace evr

#endif  // EVROUTE_ROUTER_IMPORT_ROAD_INPUT_H_
