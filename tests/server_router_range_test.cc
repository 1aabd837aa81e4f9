// ComputeReachableRange (issue #18 item 5) over gRPC on the Germany skeleton: the nodes it returns
// are those a plain energy Dijkstra per speed level finds within the budget, stops add nodes, the
// outline is a GeoJSON Polygon, and every bad value is INVALID_ARGUMENT naming the field.
#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include <catch2/catch.hpp>
#include <grpcpp/grpcpp.h>

#include "proto/router.grpc.pb.h"
#include "router/network/speed_levels.h"
#include "router/search/reference_search.h"
#include "tests/router_server_fixture.h"

namespace evr::server {
namespace {

namespace pb = ::evr::router::v1;
using testing::DeadlineContext;
using testing::InProcessRouter;

grpc::Status Range(InProcessRouter& r, const pb::ComputeReachableRangeRequest& req,
                   pb::ComputeReachableRangeResponse* resp) {
  return r.stub->ComputeReachableRange(DeadlineContext().get(), req, resp);
}

// From Hamburg with 40 kWh at SOC 0.8, reserve 0.1.
pb::ComputeReachableRangeRequest Hamburg() {
  pb::ComputeReachableRangeRequest req;
  req.mutable_origin()->mutable_location()->set_lat(53.55);
  req.mutable_origin()->mutable_location()->set_lng(9.99);
  req.mutable_vehicle()->set_battery_kwh(40);
  req.mutable_vehicle()->set_initial_soc(0.8);
  req.mutable_vehicle()->set_reserve_soc(0.1);
  return req;
}

TEST_CASE("Range over gRPC: the nodes a plain energy Dijkstra reaches", "[router_server][range]") {
  EVR_REQUIRE_ROUTER_DATASET(path, "germany", "");
  InProcessRouter r(path);
  const RoadNetworkView& net = r.data().network;
  pb::ComputeReachableRangeRequest req = Hamburg();
  req.set_include_nodes(true);
  pb::ComputeReachableRangeResponse resp;
  REQUIRE(Range(r, req, &resp).ok());
  const uint32_t origin = resp.origin().node();
  // The reference: one Dijkstra per level on its own arc energies, the least over the levels.
  const uint64_t budget = static_cast<uint64_t>(std::floor((0.8 - 0.1) * 40 * 1e6));
  std::vector<uint64_t> best(net.node_count(), kInfDistance);
  for (float cap : r.data().level_caps) {
    const LevelNetwork level(net, cap);
    const std::vector<uint32_t> w(level.view().energy_mwh.begin(), level.view().energy_mwh.end());
    const std::vector<uint64_t> d = DijkstraDistances(net, w, origin);
    for (uint32_t v = 0; v < net.node_count(); ++v) best[v] = std::min(best[v], d[v]);
  }
  std::vector<uint32_t> expected;
  for (uint32_t v = 0; v < net.node_count(); ++v) {
    if (best[v] <= budget) expected.push_back(v);
  }
  const std::vector<uint32_t> got(resp.nodes().begin(), resp.nodes().end());
  CHECK(got == expected);
  CHECK(resp.reachable_nodes() == expected.size());
  CHECK(expected.size() > 10);
  CHECK(expected.size() < net.node_count());  // 28 kWh do not cover Germany
  REQUIRE(resp.node_soc_size() == resp.nodes_size());
  for (int i = 0; i < resp.nodes_size(); ++i) {
    CHECK(resp.node_stops(i) == 0);
    CHECK(resp.node_soc(i) == Approx(0.8 - static_cast<double>(best[resp.nodes(i)]) / 40e6).margin(1e-9));
    CHECK(resp.node_soc(i) >= 0.1 - 1e-12);
  }
  CHECK(resp.max_distance_m() > 50'000);
  CHECK_THAT(resp.outline_geojson(), Catch::StartsWith(R"({"type":"Feature","geometry":{"type":"Polygon")"));
  CHECK_THAT(resp.outline_geojson(), Catch::Contains(R"("outline_sectors":72)"));
  CHECK(resp.stats().expanded() > 0);
}

TEST_CASE("Range over gRPC: charging stops reach further", "[router_server][range]") {
  EVR_REQUIRE_ROUTER_DATASET(path, "germany", "");
  InProcessRouter r(path);
  pb::ComputeReachableRangeRequest req = Hamburg();
  uint64_t previous = 0;
  for (uint32_t stops : {0u, 1u, 3u}) {
    INFO("max_charging_stops " << stops);
    req.set_max_charging_stops(stops);
    req.set_include_nodes(true);
    pb::ComputeReachableRangeResponse resp;
    REQUIRE(Range(r, req, &resp).ok());
    CHECK(resp.reachable_nodes() > previous);
    CHECK(*std::max_element(resp.node_stops().begin(), resp.node_stops().end()) == stops);
    CHECK((stops == 0) == (resp.stop_stations() == 0));
    previous = resp.reachable_nodes();
  }
  SECTION("excluding every station is no stop at all") {
    pb::ComputeReachableRangeRequest none = req;
    none.mutable_station_filter()->set_min_power_kw(1e6);
    pb::ComputeReachableRangeResponse resp;
    REQUIRE(Range(r, none, &resp).ok());
    none.set_max_charging_stops(0);
    pb::ComputeReachableRangeResponse direct;
    REQUIRE(Range(r, none, &direct).ok());
    CHECK(resp.reachable_nodes() == direct.reachable_nodes());
    CHECK(resp.stop_stations() == 0);
  }
}

TEST_CASE("Range over gRPC: bad values are refused with the field", "[router_server][range]") {
  EVR_REQUIRE_ROUTER_DATASET(path, "germany", "");
  InProcessRouter r(path);
  struct Bad {
    const char* what;
    void (*set)(pb::ComputeReachableRangeRequest*);
    grpc::StatusCode code;
    const char* message;
  };
  const Bad bad[] = {
      {"NaN SOC", [](pb::ComputeReachableRangeRequest* q) { q->mutable_vehicle()->set_initial_soc(std::nan("")); },
       grpc::StatusCode::INVALID_ARGUMENT, "initial_soc"},
      {"SOC above 1", [](pb::ComputeReachableRangeRequest* q) { q->mutable_vehicle()->set_initial_soc(1.5); },
       grpc::StatusCode::INVALID_ARGUMENT, "initial_soc"},
      {"SOC below 0", [](pb::ComputeReachableRangeRequest* q) { q->mutable_vehicle()->set_initial_soc(-0.1); },
       grpc::StatusCode::INVALID_ARGUMENT, "initial_soc"},
      {"too many stops", [](pb::ComputeReachableRangeRequest* q) { q->set_max_charging_stops(11); },
       grpc::StatusCode::INVALID_ARGUMENT, "max_charging_stops"},
      {"too few sectors", [](pb::ComputeReachableRangeRequest* q) { q->set_outline_sectors(7); },
       grpc::StatusCode::INVALID_ARGUMENT, "outline_sectors"},
      {"too many sectors", [](pb::ComputeReachableRangeRequest* q) { q->set_outline_sectors(721); },
       grpc::StatusCode::INVALID_ARGUMENT, "outline_sectors"},
      {"no battery", [](pb::ComputeReachableRangeRequest* q) { q->mutable_vehicle()->clear_battery_kwh(); },
       grpc::StatusCode::INVALID_ARGUMENT, "battery_kwh"},
      {"NaN aux power",
       [](pb::ComputeReachableRangeRequest* q) { q->mutable_vehicle()->set_aux_power_kw(std::nan("")); },
       grpc::StatusCode::INVALID_ARGUMENT, "aux_power_kw"},
      {"infinite snap distance",
       [](pb::ComputeReachableRangeRequest* q) { q->set_max_snap_distance_m(std::numeric_limits<double>::infinity()); },
       grpc::StatusCode::INVALID_ARGUMENT, "max_snap_distance_m"},
      {"NaN min power",
       [](pb::ComputeReachableRangeRequest* q) { q->mutable_station_filter()->set_min_power_kw(std::nan("")); },
       grpc::StatusCode::INVALID_ARGUMENT, "min_power_kw"},
      {"no origin", [](pb::ComputeReachableRangeRequest* q) { q->clear_origin(); }, grpc::StatusCode::INVALID_ARGUMENT,
       "origin"},
      {"NaN location",
       [](pb::ComputeReachableRangeRequest* q) { q->mutable_origin()->mutable_location()->set_lat(std::nan("")); },
       grpc::StatusCode::INVALID_ARGUMENT, ""},
      {"unknown node", [](pb::ComputeReachableRangeRequest* q) { q->mutable_origin()->set_node(99'999'999); },
       grpc::StatusCode::NOT_FOUND, "node 99999999"},
      {"unknown station",
       [](pb::ComputeReachableRangeRequest* q) { q->mutable_origin()->set_station("stations/99999"); },
       grpc::StatusCode::NOT_FOUND, "stations/99999"},
      {"SOC below the reserve", [](pb::ComputeReachableRangeRequest* q) { q->mutable_vehicle()->set_reserve_soc(0.9); },
       grpc::StatusCode::FAILED_PRECONDITION, "initial_soc"},
      {"SOC below the arrival target",
       [](pb::ComputeReachableRangeRequest* q) { q->mutable_vehicle()->set_min_arrival_soc(0.85); },
       grpc::StatusCode::FAILED_PRECONDITION, "initial_soc"},
  };
  for (const Bad& b : bad) {
    INFO(b.what);
    pb::ComputeReachableRangeRequest req = Hamburg();
    b.set(&req);
    pb::ComputeReachableRangeResponse resp;
    const grpc::Status s = Range(r, req, &resp);
    CHECK(s.error_code() == b.code);
    CHECK_THAT(s.error_message(), Catch::Contains(b.message));
  }
}

}  // namespace
}  // namespace evr::server
