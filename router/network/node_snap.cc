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
    cells_[Key(CellX(p.lon), CellY(p.lat))].push_back(v);
  }
}

int64_t NodeSnapper::CellX(double lon) const { return static_cast<int64_t>(std::floor(lon * kx_ / cell_deg_)); }
int64_t NodeSnapper::CellY(double lat) const { return static_cast<int64_t>(std::floor(lat / cell_deg_)); }
uint64_t NodeSnapper::Key(int64_t x, int64_t y) {
  return (static_cast<uint64_t>(x) << 32) ^ static_cast<uint64_t>(static_cast<uint32_t>(y));
}

absl::StatusOr<NodeSnapper::Result> NodeSnapper::Snap(LatLon p, double max_distance_m) const {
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
  // exceeds the best distance found or the limit.
  for (int64_t r = 0;; ++r) {
    const double ring_min_m = static_cast<double>(std::max<int64_t>(0, r - 1)) * cell_m;
    if (ring_min_m > std::min(best.distance_m, max_distance_m) || r > 4096) break;
    for (int64_t dy = -r; dy <= r; ++dy) {
      for (int64_t dx = -r; dx <= r; ++dx) {
        if (std::max(std::abs(dx), std::abs(dy)) != r) continue;
        auto it = cells_.find(Key(cx + dx, cy + dy));
        if (it == cells_.end()) continue;
        for (uint32_t v : it->second) {
          const double d = HaversineM(p, FromFixed(network_.node_coord[v]));
          if (d < best.distance_m || (d == best.distance_m && v < best.node)) best = {v, d};
        }
      }
    }
  }
  if (!(best.distance_m <= max_distance_m)) {
    return absl::NotFoundError(
        absl::StrFormat("no road within %.1f km of (%.6f, %.6f)", max_distance_m / 1000, p.lat, p.lon));
  }
  return best;
}

}  // namespace evr
