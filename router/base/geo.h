#ifndef EVROUTE_ROUTER_BASE_GEO_H_
#define EVROUTE_ROUTER_BASE_GEO_H_

#include <cmath>
#include <cstdint>

namespace evr {

// Coordinates are stored as OSM does: 1e-7 degrees in int32, exact for every OSM node.
inline constexpr double kCoordinateScale = 1e7;
inline constexpr double kEarthRadiusM = 6371008.8;  // mean radius (IUGG)

struct LatLon {
  double lat = 0;
  double lon = 0;
};

struct FixedLatLon {
  int32_t lat = 0;
  int32_t lon = 0;
  auto operator<=>(const FixedLatLon&) const = default;
};

inline FixedLatLon ToFixed(LatLon p) {
  return {static_cast<int32_t>(std::lround(p.lat * kCoordinateScale)),
          static_cast<int32_t>(std::lround(p.lon * kCoordinateScale))};
}
inline LatLon FromFixed(FixedLatLon p) { return {p.lat / kCoordinateScale, p.lon / kCoordinateScale}; }

inline bool IsValidLatLon(LatLon p) {
  return std::isfinite(p.lat) && std::isfinite(p.lon) && p.lat >= -90 && p.lat <= 90 && p.lon >= -180 && p.lon <= 180;
}

// Great-circle distance in metres.
double HaversineM(LatLon a, LatLon b);

// The closest point to `p` on segment a-b, in a local equirectangular projection (exact enough
// for segments of a few km, which is all that snapping needs).
struct SegmentProjection {
  double fraction = 0;  // 0 at a, 1 at b
  LatLon point;
  double distance_m = 0;  // haversine from p to point
};
SegmentProjection ProjectOntoSegment(LatLon p, LatLon a, LatLon b);

}  // namespace evr

#endif  // EVROUTE_ROUTER_BASE_GEO_H_
