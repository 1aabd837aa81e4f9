#include "router/base/geo.h"

#include <algorithm>
#include <numbers>

namespace evr {
namespace {
constexpr double kDegToRad = std::numbers::pi / 180.0;
}

double HaversineM(LatLon a, LatLon b) {
  const double dlat = (b.lat - a.lat) * kDegToRad;
  const double dlon = (b.lon - a.lon) * kDegToRad;
  const double s = std::sin(dlat / 2) * std::sin(dlat / 2) +
                   std::cos(a.lat * kDegToRad) * std::cos(b.lat * kDegToRad) * std::sin(dlon / 2) * std::sin(dlon / 2);
  return 2 * kEarthRadiusM * std::asin(std::min(1.0, std::sqrt(s)));
}

SegmentProjection ProjectOntoSegment(LatLon p, LatLon a, LatLon b) {
  const double kx = std::cos(p.lat * kDegToRad);
  const double ax = (a.lon - p.lon) * kx, ay = a.lat - p.lat;
  const double bx = (b.lon - p.lon) * kx, by = b.lat - p.lat;
  const double dx = bx - ax, dy = by - ay;
  const double len2 = dx * dx + dy * dy;
  double t = 0;
  if (len2 > 0) t = std::clamp(-(ax * dx + ay * dy) / len2, 0.0, 1.0);
  SegmentProjection result;
  result.fraction = t;
  result.point = {a.lat + t * (b.lat - a.lat), a.lon + t * (b.lon - a.lon)};
  result.distance_m = HaversineM(p, result.point);
  return result;
}

}  // namespace evr
