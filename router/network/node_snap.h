#ifndef EVROUTE_ROUTER_NETWORK_NODE_SNAP_H_
#define EVROUTE_ROUTER_NETWORK_NODE_SNAP_H_

#include <cstdint>
#include <vector>

#include "absl/container/flat_hash_map.h"
#include "absl/status/statusor.h"
#include "router/base/geo.h"
#include "router/base/interrupt.h"
#include "router/network/road_network.h"

namespace evr {

// Finds the road node nearest to a coordinate (for trips given as lat/lon). Station nodes and
// nodes reached only by station access legs are never returned: a trip starts on the road.
// Immutable after construction; safe to share between threads.
class NodeSnapper {
 public:
  explicit NodeSnapper(const RoadNetworkView& network, double cell_km = 2.0);

  struct Result {
    uint32_t node = 0;
    double distance_m = 0;
  };
  // NotFound naming the distance searched when no road node lies within max_distance_m;
  // InvalidArgument for a coordinate that is NaN or out of range; the interrupt's status when it
  // fires (polled once per ring of cells). The work is bounded by the cells of the network's
  // bounding box, whatever the point and the distance: rings outside it are skipped.
  absl::StatusOr<Result> Snap(LatLon p, double max_distance_m, const Interrupt* interrupt = nullptr) const;

 private:
  int64_t CellX(double lon) const;
  int64_t CellY(double lat) const;
  static uint64_t Key(int64_t x, int64_t y);
  // The nodes of the cells of ring r around (cx, cy) that lie inside the grid's bounding box.
  void VisitRing(LatLon p, int64_t cx, int64_t cy, int64_t r, Result& best) const;

  RoadNetworkView network_;  // a copy of the spans: callers often pass View(network), a temporary
  double cell_deg_;
  double kx_;  // cos(mean latitude): cells are square on the ground
  absl::flat_hash_map<uint64_t, std::vector<uint32_t>> cells_;
  int64_t min_x_ = 0, max_x_ = -1, min_y_ = 0, max_y_ = -1;  // the non-empty cells' box; empty: none
};

}  // namespace evr

#endif  // EVROUTE_ROUTER_NETWORK_NODE_SNAP_H_
