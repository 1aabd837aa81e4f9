// The HTTP layer's pieces without a socket: the gRPC -> HTTP status table, JSON error bodies
// (escaped, parseable), request body parsing, metrics in the text format, and the map's network
// simplification. The servers end to end are http_api_test.py's.
#include <cmath>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <catch2/catch.hpp>
#include <google/protobuf/struct.pb.h>
#include <google/protobuf/util/json_util.h>

#include "proto/router.pb.h"
#include "router/network/road_network.h"
#include "server/http_server.h"
#include "server/metrics.h"
#include "server/router_http.h"
#include "tests/map_fixtures.h"

namespace evr::server {
namespace {

google::protobuf::Struct ParseObject(const std::string& json) {
  google::protobuf::Struct s;
  REQUIRE(google::protobuf::util::JsonStringToMessage(json, &s).ok());
  return s;
}

// The flat [lat, lng, lat, lng, ...] array of NetworkJson.
std::vector<double> Lines(const std::string& json) {
  const google::protobuf::Struct s = ParseObject(json);
  std::vector<double> out;
  for (const auto& v : s.fields().at("lines").list_value().values()) out.push_back(v.number_value());
  return out;
}

TEST_CASE("gRPC codes map to the issue's HTTP statuses", "[http]") {
  CHECK(HttpStatusOf(grpc::StatusCode::OK) == 200);
  CHECK(HttpStatusOf(grpc::StatusCode::INVALID_ARGUMENT) == 400);
  CHECK(HttpStatusOf(grpc::StatusCode::UNAUTHENTICATED) == 401);
  CHECK(HttpStatusOf(grpc::StatusCode::NOT_FOUND) == 404);
  CHECK(HttpStatusOf(grpc::StatusCode::ALREADY_EXISTS) == 409);
  CHECK(HttpStatusOf(grpc::StatusCode::FAILED_PRECONDITION) == 422);
  CHECK(HttpStatusOf(grpc::StatusCode::UNAVAILABLE) == 503);
  CHECK(HttpStatusOf(grpc::StatusCode::DEADLINE_EXCEEDED) == 504);
  CHECK(HttpStatusOf(grpc::StatusCode::INTERNAL) == 500);
}

TEST_CASE("error bodies are JSON with the code's name and the message escaped", "[http]") {
  const HttpResponse r = ErrorResponse(grpc::Status(grpc::StatusCode::NOT_FOUND, "no \"x\"\\\n\x01 here"));
  CHECK(r.status == 404);
  CHECK(r.content_type == "application/json");
  const google::protobuf::Struct s = ParseObject(r.body);
  CHECK(s.fields().at("code").string_value() == "NOT_FOUND");
  CHECK(s.fields().at("message").string_value() == "no \"x\"\\\n\x01 here");
}

TEST_CASE("error bodies stay valid UTF-8 when the message quotes bytes that are not", "[http]") {
  const HttpResponse r = ErrorResponse(400, "INVALID_ARGUMENT", "got \xff\xfe and Gr\xc3\xbc\xc3\x9f, cut \xe2\x82");
  CHECK(ParseObject(r.body).fields().at("message").string_value() ==
        "got \xef\xbf\xbd\xef\xbf\xbd and Gr\xc3\xbc\xc3\x9f, cut \xef\xbf\xbd\xef\xbf\xbd");
}

TEST_CASE("request bodies: protobuf JSON, empty is the empty message, unknown fields fail", "[http]") {
  routerpb::PlanChargingRouteRequest req;
  REQUIRE(ParseJsonBody(R"({"origin": {"station": "stations/3"}, "vehicle": {"batteryKwh": 40}})", &req).ok());
  CHECK(req.origin().station() == "stations/3");
  CHECK(req.vehicle().battery_kwh() == 40);
  routerpb::PlanChargingRouteRequest empty;
  CHECK(ParseJsonBody("  \n", &empty).ok());
  const absl::Status misspelt = ParseJsonBody(R"({"orign": {}})", &req);
  CHECK(misspelt.code() == absl::StatusCode::kInvalidArgument);
  CHECK_THAT(std::string(misspelt.message()), Catch::Contains("PlanChargingRouteRequest"));
  CHECK(ParseJsonBody("{\"origin\": ", &req).code() == absl::StatusCode::kInvalidArgument);
  CHECK(ParseJsonBody("[1, 2]", &req).code() == absl::StatusCode::kInvalidArgument);
}

TEST_CASE("responses use the proto field names", "[http]") {
  routerpb::PlanTotals t;
  t.set_total_s(60);
  const HttpResponse r = JsonResponse(t);
  CHECK(r.status == 200);
  CHECK(ParseObject(r.body).fields().at("total_s").number_value() == 60);
}

TEST_CASE("metrics: requests, latency and gauges in the text format", "[http][metrics]") {
  Metrics m("router");
  m.RecordRequest("POST", "/v1/plan", 200, 0.003);
  m.RecordRequest("POST", "/v1/plan", 200, 0.2);
  m.RecordRequest("POST", "/v1/plan", 400, 0.0001);
  m.Gauge("evr_dataset_stations", "stations").Set(7);
  m.RecordGrpc("PlanChargingRoute", "NOT_FOUND", 0.001);
  m.AddGrpcInFlight(2);
  const std::string text = m.Scrape();
  CHECK_THAT(text, Catch::Contains("# TYPE evr_http_requests_total counter"));
  CHECK_THAT(
      text, Catch::Contains(R"(evr_http_requests_total{code="200",method="POST",path="/v1/plan",service="router"} 2)"));
  CHECK_THAT(
      text, Catch::Contains(R"(evr_http_requests_total{code="400",method="POST",path="/v1/plan",service="router"} 1)"));
  CHECK_THAT(text, Catch::Contains(
                       R"(evr_http_request_duration_seconds_count{method="POST",path="/v1/plan",service="router"} 3)"));
  CHECK_THAT(
      text,
      Catch::Contains(
          R"(evr_http_request_duration_seconds_bucket{method="POST",path="/v1/plan",service="router",le="0.005"} 2)"));
  CHECK_THAT(text, Catch::Contains("evr_dataset_stations 7"));
  CHECK_THAT(text, Catch::Contains(
                       R"(evr_grpc_requests_total{code="NOT_FOUND",method="PlanChargingRoute",service="router"} 1)"));
  CHECK_THAT(text, Catch::Contains(R"(evr_grpc_requests_in_flight{service="router"} 2)"));
  CHECK_THAT(text, Catch::Contains(R"(evr_http_requests_in_flight{service="router"} 0)"));
}

TEST_CASE("metrics: histograms of a server's own, and gauges that go away", "[http][metrics]") {
  Metrics m("csdb");
  prometheus::Histogram& h = m.Histogram("evr_csdb_store_commit_duration_seconds", "commits", {0.001, 0.01});
  h.Observe(0.0005);
  h.Observe(0.005);
  m.Gauge("evr_csdb_planned_stops", "stops", {{"scenario", "a"}}).Set(3);
  m.Gauge("evr_csdb_planned_stops", "stops", {{"scenario", "b"}}).Set(4);
  std::string text = m.Scrape();
  CHECK_THAT(text, Catch::Contains("# TYPE evr_csdb_store_commit_duration_seconds histogram"));
  CHECK_THAT(text, Catch::Contains(R"(evr_csdb_store_commit_duration_seconds_bucket{le="0.001"} 1)"));
  CHECK_THAT(text, Catch::Contains(R"(evr_csdb_store_commit_duration_seconds_bucket{le="+Inf"} 2)"));
  CHECK_THAT(text, Catch::Contains("evr_csdb_store_commit_duration_seconds_count 2"));
  CHECK_THAT(text, Catch::Contains(R"(evr_csdb_planned_stops{scenario="a"} 3)"));
  m.RemoveGauge("evr_csdb_planned_stops", {{"scenario", "a"}});
  m.RemoveGauge("evr_csdb_planned_stops", {{"scenario", "never"}});  // unknown: nothing happens
  m.RemoveGauge("evr_unknown", {});
  text = m.Scrape();
  CHECK_THAT(text, !Catch::Contains(R"(scenario="a")"));
  CHECK_THAT(text, Catch::Contains(R"(evr_csdb_planned_stops{scenario="b"} 4)"));
}

TEST_CASE("the map's network: fewer segments at lower zooms, each drawn once", "[http][network]") {
  const RoadNetwork network = testing::RandomNetwork(7, 20);
  const RoadNetworkView net = View(network);
  const std::vector<double> fine = Lines(NetworkJson(net, 18));
  const std::vector<double> mid = Lines(NetworkJson(net, 12));
  const std::vector<double> coarse = Lines(NetworkJson(net, 6));
  REQUIRE(fine.size() % 4 == 0);
  // At zoom 18 a cell is ~0.5 m: every straight road between two grid nodes is a segment of its
  // own, and the two directions of a road are one. Shaped arcs (parallel roads) add their points.
  using Segment = std::pair<std::pair<double, double>, std::pair<double, double>>;
  const auto round7 = [](double x) { return std::round(x * 1e7) / 1e7; };
  const auto segment = [&](double a, double b, double c, double d) {
    const std::pair<double, double> p{round7(a), round7(b)}, q{round7(c), round7(d)};
    return p < q ? Segment{p, q} : Segment{q, p};
  };
  std::set<Segment> drawn;
  for (size_t i = 0; i < fine.size(); i += 4) {
    CHECK(drawn.insert(segment(fine[i], fine[i + 1], fine[i + 2], fine[i + 3])).second);  // once each
  }
  size_t straight = 0, shape_points = 0;
  for (uint32_t u = 0; u < net.node_count(); ++u) {
    for (uint32_t a = net.first_out[u]; a < net.first_out[u + 1]; ++a) {
      shape_points += net.first_geometry[a + 1] - net.first_geometry[a];
      if (net.first_geometry[a + 1] > net.first_geometry[a]) continue;
      const LatLon p = FromFixed(net.node_coord[u]), q = FromFixed(net.node_coord[net.head[a]]);
      CHECK(drawn.count(segment(p.lat, p.lon, q.lat, q.lon)) == 1);
      ++straight;
    }
  }
  CHECK(drawn.size() <= straight + 2 * shape_points);
  CHECK(mid.size() <= fine.size());
  CHECK(coarse.size() < mid.size());
  for (size_t i = 0; i < fine.size(); i += 2) {
    CHECK(fine[i] > 48.9);  // lat, lng pairs in the fixture's area
    CHECK(fine[i + 1] > 7.9);
  }
}

}  // namespace
}  // namespace evr::server
