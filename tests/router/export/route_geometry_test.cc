// Route geometry: tracing PathSteps to nodes, cumulative costs and coordinates; encoded polylines
// against Google's published example and by round trip; the GeoJSON feature.
#include "router/export/route_geometry.h"

#include <random>

#include <catch2/catch.hpp>

namespace evr {
namespace {

// Three nodes in a row, a -> b -> c, with arc a->b bending through one interior point and arc
// b->c having two speed alternatives:
//
//      p
//     / .
//    a   b --- c
RoadNetwork Line() {
  RoadNetwork n;
  n.node_coord = {ToFixed({49.0, 8.0}), ToFixed({49.0, 8.2}), ToFixed({49.0, 8.3})};
  n.first_out = {0, 1, 2, 2};
  n.head = {1, 2};
  n.length_m = {16000, 7300};
  n.speed_kmh = {100, 130};
  n.road_class = {RoadClass::kPrimary, RoadClass::kMotorway};
  n.time_ms = {576000, 202154};
  n.energy_mwh = {2500000, 1900000};
  n.first_alternative = {0, 1, 3};
  n.alternative_speed_kmh = {100, 130, 110};
  n.alternative_time_ms = {576000, 202154, 238909};
  n.alternative_energy_mwh = {2500000, 1900000, 1500000};
  n.first_geometry = {0, 1, 1};
  n.geometry = {ToFixed({49.05, 8.1})};
  return n;
}

TEST_CASE("TraceRoute: nodes, interior points, length and cumulative costs", "[geometry]") {
  const RoadNetwork n = Line();
  const RoadNetworkView v = View(n);
  const std::vector<PathStep> steps = {{0, 0}, {1, 2}};  // b->c at its slower alternative
  absl::StatusOr<RouteTrace> t = TraceRoute(v, 0, steps);
  REQUIRE(t.ok());
  CHECK(t->nodes == std::vector<uint32_t>{0, 1, 2});
  REQUIRE(t->points.size() == 4);
  CHECK(t->points[1].lat == Approx(49.05));
  CHECK(t->points[1].lon == Approx(8.1));
  CHECK(t->points[3].lon == Approx(8.3));
  CHECK(t->length_m == Approx(23300));
  REQUIRE(t->node_time_s.size() == 3);
  CHECK(t->node_time_s[0] == 0);
  CHECK(t->node_time_s[1] == Approx(576.0));
  CHECK(t->node_time_s[2] == Approx(576.0 + 238.909));
  CHECK(t->node_energy_kwh[2] == Approx(2.5 + 1.5));

  absl::StatusOr<RouteTrace> empty = TraceRoute(v, 2, {});
  REQUIRE(empty.ok());
  CHECK(empty->nodes == std::vector<uint32_t>{2});
  CHECK(empty->length_m == 0);
}

TEST_CASE("TraceRoute: steps that are not a path are refused", "[geometry]") {
  const RoadNetwork n = Line();
  const RoadNetworkView v = View(n);
  CHECK_FALSE(TraceRoute(v, 1, std::vector<PathStep>{{0, 0}}).ok());  // arc 0 leaves node 0
  CHECK_FALSE(TraceRoute(v, 0, std::vector<PathStep>{{0, 1}}).ok());  // alternative of arc 1
  CHECK_FALSE(TraceRoute(v, 0, std::vector<PathStep>{{7, 0}}).ok());
  CHECK_FALSE(TraceRoute(v, 9, {}).ok());
}

TEST_CASE("EncodePolyline: Google's documented example at precision 5", "[geometry]") {
  const std::vector<LatLon> points = {{38.5, -120.2}, {40.7, -120.95}, {43.252, -126.453}};
  CHECK(EncodePolyline(points, 5) == "_p~iF~ps|U_ulLnnqC_mqNvxq`@");
  absl::StatusOr<std::vector<LatLon>> back = DecodePolyline("_p~iF~ps|U_ulLnnqC_mqNvxq`@", 5);
  REQUIRE(back.ok());
  REQUIRE(back->size() == 3);
  CHECK(back->at(2).lat == Approx(43.252));
  CHECK(back->at(2).lon == Approx(-126.453));
  // Google's single-value example: -179.9832104 encodes as "`~oia@".
  CHECK(EncodePolyline(std::vector<LatLon>{{-179.9832104, 0}}, 5) == "`~oia@?");
}

TEST_CASE("EncodePolyline: precision 6 round trip keeps 1e-6 degrees without drift", "[geometry]") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<> lat(47, 55), lon(5, 15), step(-0.01, 0.01);
  std::vector<LatLon> points = {{lat(rng), lon(rng)}};
  for (int i = 0; i < 5000; ++i) points.push_back({points.back().lat + step(rng), points.back().lon + step(rng)});
  const std::string enc = EncodePolyline(points, 6);
  absl::StatusOr<std::vector<LatLon>> back = DecodePolyline(enc, 6);
  REQUIRE(back.ok());
  REQUIRE(back->size() == points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    CHECK(std::abs(back->at(i).lat - points[i].lat) <= 0.5e-6 + 1e-12);
    CHECK(std::abs(back->at(i).lon - points[i].lon) <= 0.5e-6 + 1e-12);
  }
  // Precision 5 of the same points is a different (shorter) string.
  CHECK(EncodePolyline(points, 5).size() < enc.size());
  CHECK(EncodePolyline({}, 6).empty());
}

TEST_CASE("DecodePolyline: truncated or foreign strings are refused", "[geometry]") {
  CHECK_FALSE(DecodePolyline("_p~iF~ps|U_", 5).ok());  // a latitude without its longitude
  CHECK_FALSE(DecodePolyline("_p~iF", 5).ok());
  CHECK_FALSE(DecodePolyline("ab\x01", 5).ok());
  CHECK(DecodePolyline("", 5).ok());
}

TEST_CASE("LineStringFeature: lon/lat order and properties", "[geometry]") {
  const std::vector<LatLon> points = {{49.0, 8.5}, {49.1, 8.6}};
  const std::vector<std::pair<std::string, double>> props = {{"duration_s", 12.5}, {"bad", std::nan("")}};
  const std::string f = LineStringFeature(points, props);
  CHECK(f.find(R"("coordinates":[[8.5000000,49.0000000],[8.6000000,49.1000000]])") != std::string::npos);
  CHECK(f.find(R"("duration_s":12.5)") != std::string::npos);
  CHECK(f.find(R"("bad":null)") != std::string::npos);
  CHECK(f.rfind(R"({"type":"Feature")", 0) == 0);
}

TEST_CASE("PolygonFeature: one ring in lon/lat order, as RFC 7946 nests it", "[geometry]") {
  const std::vector<LatLon> ring = {{49.0, 8.0}, {49.0, 8.1}, {49.1, 8.0}, {49.0, 8.0}};
  const std::vector<std::pair<std::string, double>> props = {{"reachable_nodes", 3}};
  const std::string f = PolygonFeature(ring, props);
  CHECK(f == R"({"type":"Feature","geometry":{"type":"Polygon","coordinates":[[[8.0000000,49.0000000],)"
             R"([8.1000000,49.0000000],[8.0000000,49.1000000],[8.0000000,49.0000000]]]},)"
             R"("properties":{"reachable_nodes":3}})");
}

}  // namespace
}  // namespace evr
