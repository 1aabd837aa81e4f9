#ifndef EVROUTE_ROUTER_BUILD_WORK_GRAPH_H_
#define EVROUTE_ROUTER_BUILD_WORK_GRAPH_H_

#include <cstdint>
#include <string>
#include <vector>

#include "router/base/geo.h"
#include "router/import/road_input.h"
#include "router/network/road_class.h"

namespace evr::internal {

// The mutable graph the network builder works on between import and the final CSR network.
// Arcs are directed; their geometry is a list of interior node indices (the compressed nodes
// stay in `coords`), so that splitting and compressing never copy coordinates.
struct WorkArc {
  uint32_t tail = 0;
  uint32_t head = 0;
  double length_m = 0;
  float speed_kmh = 0;
  RoadClass road_class = RoadClass::kPrimary;
  uint32_t geometry_first = 0;  // into WorkGraph::geometry
  uint32_t geometry_count = 0;
};

struct WorkGraph {
  std::vector<LatLon> coords;
  std::vector<WorkArc> arcs;
  std::vector<uint32_t> geometry;

  uint32_t AddNode(LatLon p) {
    coords.push_back(p);
    return static_cast<uint32_t>(coords.size() - 1);
  }
};

struct AttachedStation {
  uint32_t node = 0;  // station node in the work graph
  size_t input_index = 0;
  double snap_m = 0;
};

struct AttachResult {
  std::vector<AttachedStation> attached;
  int64_t left_out = 0;
  std::vector<std::string> left_out_examples;  // first few, with their distance to the road
};

// Every consecutive node pair of every way becomes one arc per direction; declared way lengths
// are spread over the segments in proportion to their haversine lengths.
WorkGraph MakeSegments(const RoadInput& input);

// Drops every node and arc outside the largest strongly connected component.
// Returns the number of components (over nodes that have any arc).
int64_t KeepLargestScc(WorkGraph* graph, uint32_t* kept_nodes);

// Merges arcs through nodes of degree two (one way in and out, or both ways to exactly two
// neighbours) when class and speed agree; the merged-away nodes become geometry.
void CompressChains(WorkGraph* graph);

// Snaps each station to the closest point on the network within max_snap_m, splitting the arc
// (and its reverse twin) there, and joins a new station node to it by an access leg both ways.
AttachResult AttachStations(const std::vector<StationInput>& stations, double max_snap_m, double detour_factor,
                            double access_speed_kmh, WorkGraph* graph);

}  // namespace evr::internal

#endif  // EVROUTE_ROUTER_BUILD_WORK_GRAPH_H_
