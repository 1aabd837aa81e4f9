#include "router/export/route_geometry.h"

#include <cmath>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "router/export/network_export.h"

namespace evr {
namespace {

double Scale(int precision) { return std::pow(10.0, precision); }

void EncodeValue(int64_t value, std::string* out) {
  // Zig-zag sign folding, then 5-bit chunks from the low end with a continuation bit (0x20),
  // each offset by 63 into printable ASCII.
  uint64_t v = value < 0 ? ~(static_cast<uint64_t>(value) << 1) : static_cast<uint64_t>(value) << 1;
  while (v >= 0x20) {
    out->push_back(static_cast<char>((0x20 | (v & 0x1f)) + 63));
    v >>= 5;
  }
  out->push_back(static_cast<char>(v + 63));
}

}  // namespace

absl::StatusOr<RouteTrace> TraceRoute(const RoadNetworkView& network, uint32_t source,
                                      std::span<const PathStep> steps) {
  if (source >= network.node_count()) {
    return absl::InvalidArgumentError(absl::StrCat("source node ", source, " is not in the network"));
  }
  RouteTrace t;
  t.nodes.reserve(steps.size() + 1);
  t.nodes.push_back(source);
  t.node_time_s.push_back(0);
  t.node_energy_kwh.push_back(0);
  t.points.push_back(FromFixed(network.node_coord[source]));
  uint32_t at = source;
  uint64_t time_ms = 0, energy_mwh = 0;
  for (size_t i = 0; i < steps.size(); ++i) {
    const PathStep& s = steps[i];
    if (s.arc >= network.arc_count() || network.first_out[at] > s.arc || s.arc >= network.first_out[at + 1]) {
      return absl::InvalidArgumentError(absl::StrCat("step ", i, ": arc ", s.arc, " does not leave node ", at));
    }
    if (s.alternative < network.first_alternative[s.arc] || s.alternative >= network.first_alternative[s.arc + 1]) {
      return absl::InvalidArgumentError(
          absl::StrCat("step ", i, ": alternative ", s.alternative, " does not belong to arc ", s.arc));
    }
    for (uint32_t g = network.first_geometry[s.arc]; g < network.first_geometry[s.arc + 1]; ++g) {
      t.points.push_back(FromFixed(network.geometry[g]));
    }
    at = network.head[s.arc];
    t.points.push_back(FromFixed(network.node_coord[at]));
    time_ms += network.alternative_time_ms[s.alternative];
    energy_mwh += network.alternative_energy_mwh[s.alternative];
    t.length_m += static_cast<double>(network.length_m[s.arc]);
    t.nodes.push_back(at);
    t.node_time_s.push_back(static_cast<double>(time_ms) / 1000.0);
    t.node_energy_kwh.push_back(static_cast<double>(energy_mwh) / 1e6);
  }
  return t;
}

std::string EncodePolyline(std::span<const LatLon> points, int precision) {
  const double scale = Scale(precision);
  std::string out;
  out.reserve(points.size() * 8);
  int64_t prev_lat = 0, prev_lon = 0;
  for (const LatLon& p : points) {
    const int64_t lat = std::llround(p.lat * scale), lon = std::llround(p.lon * scale);
    EncodeValue(lat - prev_lat, &out);
    EncodeValue(lon - prev_lon, &out);
    prev_lat = lat;
    prev_lon = lon;
  }
  return out;
}

absl::StatusOr<std::vector<LatLon>> DecodePolyline(absl::string_view encoded, int precision) {
  const double scale = Scale(precision);
  std::vector<LatLon> points;
  size_t i = 0;
  int64_t value[2] = {0, 0};
  const auto next = [&](int64_t* delta) -> bool {
    uint64_t result = 0;
    int shift = 0;
    while (true) {
      if (i >= encoded.size() || shift > 60) return false;
      const int c = static_cast<unsigned char>(encoded[i++]) - 63;
      if (c < 0 || c > 63) return false;
      result |= static_cast<uint64_t>(c & 0x1f) << shift;
      shift += 5;
      if (c < 0x20) break;
    }
    *delta = (result & 1) != 0 ? static_cast<int64_t>(~(result >> 1)) : static_cast<int64_t>(result >> 1);
    return true;
  };
  while (i < encoded.size()) {
    for (int k = 0; k < 2; ++k) {
      int64_t delta = 0;
      if (!next(&delta)) {
        return absl::InvalidArgumentError(absl::StrCat("malformed polyline at character ", i));
      }
      value[k] += delta;
    }
    points.push_back({static_cast<double>(value[0]) / scale, static_cast<double>(value[1]) / scale});
  }
  return points;
}

namespace {

std::string Feature(absl::string_view type, absl::string_view open, absl::string_view close,
                    std::span<const LatLon> points, std::span<const std::pair<std::string, double>> properties) {
  std::string out = absl::StrCat(R"({"type":"Feature","geometry":{"type":")", type, R"(","coordinates":)", open);
  for (size_t i = 0; i < points.size(); ++i) {
    absl::StrAppendFormat(&out, "%s[%.7f,%.7f]", i == 0 ? "" : ",", points[i].lon, points[i].lat);
  }
  absl::StrAppend(&out, close, R"(},"properties":{)");
  for (size_t i = 0; i < properties.size(); ++i) {
    const double v = properties[i].second;
    // JSON has no NaN or infinity.
    absl::StrAppend(&out, i == 0 ? "" : ",", JsonString(properties[i].first), ":",
                    std::isfinite(v) ? absl::StrFormat("%.12g", v) : std::string("null"));
  }
  out += "}}";
  return out;
}

}  // namespace

std::string LineStringFeature(std::span<const LatLon> points,
                              std::span<const std::pair<std::string, double>> properties) {
  return Feature("LineString", "[", "]", points, properties);
}

std::string PolygonFeature(std::span<const LatLon> ring, std::span<const std::pair<std::string, double>> properties) {
  return Feature("Polygon", "[[", "]]", ring, properties);
}

}  // namespace evr
