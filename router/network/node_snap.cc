#include "router/network/node_snap.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "absl/strings/str_format.h"

namespace evr {
namespace {
constexpr double kMetresPerDegree = 6371008.8 * std::numbers::pi / 180.0;
}

NodeSnapper::NodeSnapper(const RoadNetworkView& network, double cell_km)
    : network_(network), cell_deg_(cell_km * 1000 / kMetresPerDegree), kx_(1) {
  const uint32_t n = network.node_count();
  std::vector<uint8_t> road(n, 0);
  for (uint32_t u = 0; u < n; ++u) {
    for (uint32_t a = network.first_out[u]; a < network.first_out[u + 1]; ++a) {
      if (network.road_class[a] != RoadClass::kStationAccess) road[u] = road[network.head[a]] = 1;
    }
  }
  double lat_sum = 0;
  for (uint32_t v = 0; v < n; ++v) lat_sum += FromFixed(network.node_coord[v]).lat;
  if (n > 0) kx_ = std::cos(lat_sum / n * std::numbers::pi / 180);
  for (uint32_t v = 0; v < n; ++v) {
    if (!road[v]) continue;
    const LatLon p = FromFixed(network.node_coord[v]);
    const int64_t x = CellX(p.lon), y = CellY(p.lat);
    cells_[Key(x, y)].push_back(v);
    if (min_x_ > max_x_) {
      min_x_ = max_x_ = x;
      min_y_ = max_y_ = y;
    }
    min_x_ = std::min(min_x_, x);
    max_x_ = std::max(max_x_, x);
    min_y_ = std::min(min_y_, y);
    max_y_ = std::max(max_y_, y);
  }
}

int64_t NodeSnapper::CellX(double lon) const { return static_cast<int64_t>(std::floor(lon * kx_ / cell_deg_)); }
int64_t NodeSnapper::CellY(double lat) const { return static_cast<int64_t>(std::floor(lat / cell_deg_)); }
uint64_t NodeSnapper::Key(int64_t x, int64_t y) {
  return (static_cast<uint64_t>(x) << 32) ^ static_cast<uint64_t>(static_cast<uint32_t>(y));
}

void NodeSnapper::VisitRing(LatLon p, int64_t cx, int64_t cy, int64_t r, Result& best) const {
  const auto visit = [&](int64_t x, int64_t y) {
    auto it = cells_.find(Key(x, y));
    if (it == cells_.end()) return;
    for (uint32_t v : it->second) {
      const double d = HaversineM(p, FromFixed(network_.node_coord[v]));
      if (d < best.distance_m || (d == best.distance_m && v < best.node)) best = {v, d};
    }
  };
  const int64_t x_lo = std::max(cx - r, min_x_), x_hi = std::min(cx + r, max_x_);
  for (int64_t y = std::max(cy - r, min_y_); y <= std::min(cy + r, max_y_); ++y) {
    if (y == cy - r || y == cy + r) {  // the ring's top or bottom row
      for (int64_t x = x_lo; x <= x_hi; ++x) visit(x, y);
    } else {  // its two side cells
      if (cx - r >= min_x_ && cx - r <= max_x_) visit(cx - r, y);
      if (r > 0 && cx + r >= min_x_ && cx + r <= max_x_) visit(cx + r, y);
    }
  }
}

absl::StatusOr<NodeSnapper::Result> NodeSnapper::Snap(LatLon p, double max_distance_m,
                                                      const Interrupt* interrupt) const {
  if (!IsValidLatLon(p)) {
    return absl::InvalidArgumentError(
        absl::StrFormat("coordinate (%g, %g) is not a valid latitude/longitude", p.lat, p.lon));
  }
  const int64_t cx = CellX(p.lon), cy = CellY(p.lat);
  // A cell's east-west extent on the ground shrinks with cos(latitude); at a latitude other than
  // the network's mean it can be narrower than cell_deg_ suggests.
  const double cell_m = cell_deg_ * kMetresPerDegree * std::min(1.0, std::cos(p.lat * std::numbers::pi / 180) / kx_);
  Result best{0, INFINITY};
  // Rings of cells outwards; a node in ring r is at least (r - 1) cells away, so stop once that
  // exceeds the best distance found or the limit. Rings that miss the grid's box hold no node:
  // the first that meets it is the point's Chebyshev distance to the box, and the last is the
  // one that encloses it, so a far point or a huge limit costs no more than the box's cells.
  const int64_t first = std::max<int64_t>({0, min_x_ - cx, cx - max_x_, min_y_ - cy, cy - max_y_});
  const int64_t last = std::max({cx - min_x_, max_x_ - cx, cy - min_y_, max_y_ - cy});
  for (int64_t r = first; r <= last; ++r) {
    const double ring_min_m = static_cast<double>(std::max<int64_t>(0, r - 1)) * cell_m;
    if (ring_min_m > std::min(best.distance_m, max_distance_m)) break;
    if (interrupt != nullptr) {
      if (absl::Status s = interrupt->Check(); !s.ok()) return s;
    }
    VisitRing(p, cx, cy, r, best);
  }
  if (!(best.distance_m <= max_distance_m)) {
    return absl::NotFoundError(
        absl::StrFormat("no road within %.1f km of (%.6f, %.6f)", max_distance_m / 1000, p.lat, p.lon));
  }
  return best;
}

}  // namespace evr
