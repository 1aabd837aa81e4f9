// Issue #20 on the router server: every limit of server/input_limits.h through a real server on
// loopback (port 0) over a network drawn in code, and the CSDB allow-list (items 2, 6, 7, 8, 12).
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <memory>
#include <string>

#include <catch2/catch.hpp>
#include <grpcpp/grpcpp.h>
#include <unistd.h>

#include "csdb/database.h"
#include "proto/router.grpc.pb.h"
#include "router/precompute/precompute_routing.h"
#include "router/storage/dataset.h"
#include "router/storage/network_io.h"
#include "server/csdb_server.h"
#include "server/csdb_stations.h"
#include "server/input_limits.h"
#include "server/router_server.h"
#include "tests/map_fixtures.h"
#include "tests/router_server_fixture.h"

namespace evr::server {
namespace {

namespace pb = ::evr::router::v1;
constexpr double kDepart = 1'700'000'000;
constexpr uint32_t kDestination = 40;  // a node of the network below (it has ~90)

std::string DataSetFile() {
  return (std::filesystem::temp_directory_path() / ("evr_router_limits_" + std::to_string(getpid()) + ".evr")).string();
}

// A small network with stations, prepared as evr-prepare would, in a file removed at exit.
const std::string& DataSetPath() {
  static const std::string path = [] {
    const std::string p = DataSetFile();
    const RoadNetwork network = testing::RandomNetwork(5, 10, 6);
    DataSetWriter writer;
    AddNetworkSections(network, &writer);
    RoutingPrecomputeOptions options;
    options.table = false;
    PrecomputeRouting(View(network), {0}, options, &writer, nullptr);
    REQUIRE(writer.Write(p).ok());
    return p;
  }();
  return path;
}
struct RemoveDataSet {
  ~RemoveDataSet() { std::filesystem::remove(DataSetFile()); }
} remove_data_set;

using testing::DeadlineContext;

// The router on the small network above, with one worker.
struct Router : testing::InProcessRouter {
  explicit Router(const std::string& csdb = "", std::vector<std::string> allow = {})
      : InProcessRouter(DataSetPath(), csdb, /*threads=*/1, std::move(allow)) {}
};

struct Csdb {
  std::unique_ptr<csdb::Database> db;
  std::unique_ptr<CsdbServer> server;
  Csdb() {
    absl::StatusOr<std::vector<csdb::Station>> stations = LoadStationsFromDataSet(DataSetPath());
    REQUIRE(stations.ok());
    db = std::make_unique<csdb::Database>(*std::move(stations), nullptr);
    REQUIRE(db->Restore().ok());
    auto started = CsdbServer::Start(db.get(), {"127.0.0.1:0", "", "", ""});
    REQUIRE(started.ok());
    server = *std::move(started);
  }
  std::string address() const { return "127.0.0.1:" + std::to_string(server->port()); }
};

// A plan between two nodes of the network that needs no charging.
pb::PlanChargingRouteRequest Plan() {
  pb::PlanChargingRouteRequest req;
  req.mutable_origin()->set_node(0);
  req.mutable_destination()->set_node(kDestination);
  req.set_departure_time(kDepart);
  req.mutable_vehicle()->set_battery_kwh(60);
  return req;
}

grpc::Status Call(Router& r, const pb::PlanChargingRouteRequest& req) {
  pb::PlanChargingRouteResponse resp;
  return r.stub->PlanChargingRoute(DeadlineContext(20'000).get(), req, &resp);
}

grpc::Status Call(Router& r, const pb::ComputeParetoRoutesRequest& req, int timeout_ms = 20'000) {
  pb::ComputeParetoRoutesResponse resp;
  return r.stub->ComputeParetoRoutes(DeadlineContext(timeout_ms).get(), req, &resp);
}

// An INVALID_ARGUMENT whose message names `field` and is short whatever the input's size.
void CheckRejected(const grpc::Status& s, const std::string& field) {
  INFO(s.error_message());
  CHECK(s.error_code() == grpc::StatusCode::INVALID_ARGUMENT);
  CHECK(s.error_message().find(field) != std::string::npos);
  CHECK(s.error_message().size() <= 300);
}

TEST_CASE("Router limits: max_snap_distance_m is capped at 100 km, infinity and NaN are refused", "[limits]") {
  Router r;
  pb::ComputeParetoRoutesRequest req;
  req.mutable_origin()->mutable_location()->set_lat(0);  // ~5,400 km from the network
  req.mutable_origin()->mutable_location()->set_lng(0);
  req.mutable_destination()->set_node(3);
  for (double bad : {1e308, std::numeric_limits<double>::infinity(), std::nan(""), -1.0, kMaxSnapDistanceM + 0.001}) {
    req.set_max_snap_distance_m(bad);
    CheckRejected(Call(r, req), "max_snap_distance_m");
    pb::PlanChargingRouteRequest plan = Plan();
    *plan.mutable_origin() = req.origin();
    plan.set_max_snap_distance_m(bad);
    CheckRejected(Call(r, plan), "max_snap_distance_m");
  }
  // At the limit: searched, nothing found, well within a short deadline.
  req.set_max_snap_distance_m(kMaxSnapDistanceM);
  const auto start = std::chrono::steady_clock::now();
  CHECK(Call(r, req, 2000).error_code() == grpc::StatusCode::NOT_FOUND);
  CHECK(std::chrono::steady_clock::now() - start < std::chrono::seconds(2));
  req.mutable_origin()->mutable_location()->set_lat(49.05);  // inside the network
  req.mutable_origin()->mutable_location()->set_lng(8.07);
  CHECK(Call(r, req).ok());
}

TEST_CASE("Router limits: times and powers out of range are INVALID_ARGUMENT", "[limits]") {
  Router r;
  REQUIRE(Call(r, Plan()).ok());
  for (double t : {1e308, -1.0, kMinEpochS - 1, kMaxEpochS, std::nan("")}) {
    pb::PlanChargingRouteRequest req = Plan();
    req.set_departure_time(t);
    CheckRejected(Call(r, req), "departure_time");
  }
  pb::PlanChargingRouteRequest now = Plan();
  now.set_departure_time(0);  // now
  CHECK(Call(r, now).ok());
  for (double kw : {1e-300, 0.5, kMaxChargeKw * 1.01, std::numeric_limits<double>::infinity()}) {
    pb::PlanChargingRouteRequest req = Plan();
    req.mutable_vehicle()->set_max_charge_kw(kw);
    CheckRejected(Call(r, req), "max_charge_kw");
  }
  pb::PlanChargingRouteRequest capped = Plan();
  capped.mutable_vehicle()->set_max_charge_kw(kMinChargeKw);
  CHECK(Call(r, capped).ok());
  for (double kwh : {1e300, kMaxBatteryKwh + 1}) {
    pb::PlanChargingRouteRequest req = Plan();
    req.mutable_vehicle()->set_battery_kwh(kwh);
    CheckRejected(Call(r, req), "battery_kwh");
  }
  pb::PlanChargingRouteRequest csdb_now = Plan();
  csdb_now.mutable_csdb()->set_enabled(true);
  csdb_now.mutable_csdb()->set_fallback_to_zero_waits(true);
  csdb_now.mutable_csdb()->set_now(1e308);
  CheckRejected(Call(r, csdb_now), "csdb.now");
}

TEST_CASE("Router limits: long strings are refused and errors quote a short prefix", "[limits]") {
  Router r;
  const std::string huge(1 << 20, 'x');
  pb::PlanChargingRouteRequest preset = Plan();
  preset.mutable_vehicle()->set_preset(huge);
  CheckRejected(Call(r, preset), "vehicle.preset");
  pb::PlanChargingRouteRequest station = Plan();
  station.mutable_origin()->set_station("stations/" + huge);
  const grpc::Status s = Call(r, station);
  CheckRejected(s, "stations/xxxx");
  CHECK(s.error_message().find("(1048585 bytes)") != std::string::npos);
  pb::PlanChargingRouteRequest excluded = Plan();
  excluded.mutable_station_filter()->add_exclude_stations("stations/" + huge);
  CheckRejected(Call(r, excluded), "station_filter");
  pb::PlanChargingRouteRequest scenario = Plan();
  scenario.mutable_csdb()->set_enabled(true);
  scenario.mutable_csdb()->set_fallback_to_zero_waits(true);
  scenario.mutable_csdb()->set_scenario(huge);
  CheckRejected(Call(r, scenario), "csdb.scenario");
  // Documented: at most 10,000 excluded stations.
  pb::PlanChargingRouteRequest many = Plan();
  for (size_t i = 0; i <= kMaxExcludedStations; ++i) many.mutable_station_filter()->add_exclude_stations("stations/0");
  CheckRejected(Call(r, many), "exclude_stations");
  many.mutable_station_filter()->mutable_exclude_stations()->RemoveLast();
  CHECK(Call(r, many).ok());
}

TEST_CASE("Router limits: only the configured CSDB and the allow-list are dialled", "[limits]") {
  Csdb configured, allowed;
  Router r(configured.address(), {allowed.address()});
  pb::PlanChargingRouteRequest req = Plan();
  req.mutable_csdb()->set_enabled(true);
  CHECK(Call(r, req).ok());  // the server's --csdb
  for (const std::string& ok : {configured.address(), allowed.address()}) {
    req.mutable_csdb()->set_address(ok);
    CHECK(Call(r, req).ok());
  }
  // Loopback only, as every test here: a closed port, another loopback address, the allowed
  // server under another name. Refused before any dial, with one message for all.
  std::string message;
  for (const std::string& refused : {std::string("127.0.0.1:1"), "127.0.0.2:" + std::to_string(allowed.server->port()),
                                     "[::1]:" + std::to_string(allowed.server->port()), std::string("localhost:1")}) {
    req.mutable_csdb()->set_address(refused);
    req.mutable_csdb()->set_fallback_to_zero_waits(true);  // refusal is not a CSDB outage
    const grpc::Status s = Call(r, req);
    INFO(refused << ": " << s.error_message());
    CHECK(s.error_code() == grpc::StatusCode::PERMISSION_DENIED);
    if (message.empty()) message = s.error_message();
    CHECK(s.error_message() == message);
    CHECK(s.error_message().find(refused) == std::string::npos);
  }
}

}  // namespace
}  // namespace evr::server
