// Issue #20 on the CSDB server: every documented limit, string lengths with short errors, the
// time window, the token (constant-time, protected vehicle reads) and stations from a data set
// whose counts nobody checked (items 3, 6, 7, 8, 10, 11), on loopback.
#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>
#include <string>

#include <catch2/catch.hpp>
#include <grpcpp/grpcpp.h>
#include <unistd.h>

#include "csdb/database.h"
#include "proto/csdb.grpc.pb.h"
#include "router/storage/dataset.h"
#include "router/storage/network_io.h"
#include "server/csdb_server.h"
#include "server/csdb_stations.h"
#include "server/input_limits.h"
#include "tests/map_fixtures.h"

namespace evr::server {
namespace {

constexpr double kNow = 1'700'000'000;
constexpr char kToken[] = "s3cret-token";

struct Server {
  csdb::Database db{Stations(), nullptr};
  std::unique_ptr<CsdbServer> server;
  std::unique_ptr<csdbpb::Csdb::Stub> stub;

  static std::vector<csdb::Station> Stations() {
    std::vector<csdb::Station> out(2);
    for (csdb::Station& s : out) s.points.assign(2, csdb::ChargePoint{150});
    return out;
  }
  explicit Server(bool protect_vehicle_reads = false) {
    REQUIRE(db.Restore().ok());
    CsdbServerOptions o{"127.0.0.1:0", kToken, "", ""};
    o.protect_vehicle_reads = protect_vehicle_reads;
    auto started = CsdbServer::Start(&db, o);
    REQUIRE(started.ok());
    server = *std::move(started);
    stub = csdbpb::Csdb::NewStub(
        grpc::CreateChannel("127.0.0.1:" + std::to_string(server->port()), grpc::InsecureChannelCredentials()));
  }
  static std::unique_ptr<grpc::ClientContext> Ctx(bool token = true, int timeout_ms = 10'000) {
    auto ctx = std::make_unique<grpc::ClientContext>();
    ctx->set_deadline(std::chrono::system_clock::now() + std::chrono::milliseconds(timeout_ms));
    if (token) ctx->AddMetadata("authorization", std::string("Bearer ") + kToken);
    return ctx;
  }
};

csdbpb::AnnounceStopsRequest Announce(int stops, const std::string& vehicle = "car", const std::string& trip = "t") {
  csdbpb::AnnounceStopsRequest req;
  req.set_vehicle(vehicle);
  req.set_trip(trip);
  req.set_now(kNow);
  for (int i = 0; i < stops; ++i) {
    csdbpb::PlannedStop* p = req.add_stops();
    p->set_index(static_cast<uint32_t>(i));
    p->set_station("stations/1");
    p->set_arrival_time(kNow + 600 + i);
    p->set_charging_duration(600);
  }
  return req;
}

// An INVALID_ARGUMENT whose message names `what` and stays short whatever the input's size.
void CheckRejected(const grpc::Status& s, const std::string& what) {
  INFO(s.error_message());
  CHECK(s.error_code() == grpc::StatusCode::INVALID_ARGUMENT);
  CHECK(s.error_message().find(what) != std::string::npos);
  CHECK(s.error_message().size() <= 300);
}

TEST_CASE("CSDB limits: every documented batch and window limit holds at its edge", "[limits]") {
  Server f;
  csdbpb::AnnounceStopsResponse announced;
  CHECK(f.stub->AnnounceStops(Server::Ctx().get(), Announce(10'000), &announced).ok());
  CheckRejected(f.stub->AnnounceStops(Server::Ctx().get(), Announce(10'001), &announced), "at most 10000");

  csdbpb::ReportStatusRequest report;  // issue #20 item 7: 100k entries were taken
  report.set_station("stations/0");
  report.set_now(kNow);
  for (int i = 0; i < 10'000; ++i) {
    csdbpb::ChargePointStatus* p = report.add_charge_points();
    p->set_charge_point(static_cast<uint32_t>(i % 2));
    p->set_status("AVAILABLE");
  }
  csdbpb::ReportStatusResponse reported;
  CHECK(f.stub->ReportStatus(Server::Ctx().get(), report, &reported).ok());
  *report.add_charge_points() = report.charge_points(0);
  CheckRejected(f.stub->ReportStatus(Server::Ctx().get(), report, &reported), "at most 10000");
  // The core holds the limit too, for callers other than the service.
  const std::vector<csdb::PointUpdate> updates(10'001, {0, csdb::PointStatus::kAvailable, std::nullopt});
  CHECK(f.db.ReportStatus("default", 0, updates, std::nullopt).status().code() == absl::StatusCode::kInvalidArgument);
  csdbpb::ReportStatusRequest late;  // expected end times: 7 days after now at most
  late.set_station("stations/0");
  late.set_now(kNow);
  late.add_charge_points()->set_status("CHARGING");
  late.mutable_charge_points(0)->set_expected_end_time(kNow + 7 * 86400 + 1);
  CheckRejected(f.stub->ReportStatus(Server::Ctx().get(), late, &reported), "expected end");
  late.mutable_charge_points(0)->set_expected_end_time(kNow + 7 * 86400);
  CHECK(f.stub->ReportStatus(Server::Ctx().get(), late, &reported).ok());

  csdbpb::EstimateWaitsRequest waits;
  waits.set_now(kNow);
  for (int i = 0; i <= 10'000; ++i) {
    csdbpb::WaitQuery* q = waits.add_queries();
    q->set_station("stations/0");
    q->set_arrival_time(kNow + 60);
  }
  csdbpb::EstimateWaitsResponse estimates;
  CheckRejected(f.stub->EstimateWaits(Server::Ctx().get(), waits, &estimates), "at most 10000");
  waits.mutable_queries()->RemoveLast();
  CHECK(f.stub->EstimateWaits(Server::Ctx().get(), waits, &estimates).ok());

  csdbpb::EstimateWaitProfilesRequest profiles;
  profiles.set_now(kNow);
  for (int i = 0; i <= 10'000; ++i) profiles.add_stations("stations/0");
  csdbpb::EstimateWaitProfilesResponse got;
  CheckRejected(f.stub->EstimateWaitProfiles(Server::Ctx().get(), profiles, &got), "at most 10000");
  profiles.clear_stations();
  profiles.set_horizon(7 * 86400 + 1);
  CheckRejected(f.stub->EstimateWaitProfiles(Server::Ctx().get(), profiles, &got), "horizon");
  profiles.set_horizon(7 * 86400);
  CHECK(f.stub->EstimateWaitProfiles(Server::Ctx().get(), profiles, &got).ok());

  csdbpb::ListStationsRequest page;
  csdbpb::ListStationsResponse listed;
  page.set_page_size(10'001);
  CheckRejected(f.stub->ListStations(Server::Ctx().get(), page, &listed), "page_size");
  page.set_page_size(10'000);
  CHECK(f.stub->ListStations(Server::Ctx().get(), page, &listed).ok());

  csdbpb::AnnounceStopsRequest far = Announce(1);
  far.mutable_stops(0)->set_arrival_time(kNow + 7 * 86400 + 1);  // 7 days ahead at most
  CheckRejected(f.stub->AnnounceStops(Server::Ctx().get(), far, &announced), "ahead");
  csdbpb::AnnounceStopsRequest long_charge = Announce(1);
  long_charge.mutable_stops(0)->set_charging_duration(2 * 86400 + 1);  // 2 days at most
  CheckRejected(f.stub->AnnounceStops(Server::Ctx().get(), long_charge, &announced), "charging_duration");

  csdbpb::CreateScenarioRequest create;
  csdbpb::Scenario scenario;
  create.set_scenario_id(std::string(64, 'a'));  // 1..63 of [a-z0-9_-]
  CheckRejected(f.stub->CreateScenario(Server::Ctx().get(), create, &scenario), "1 to 63");
  create.set_scenario_id(std::string(63, 'a'));
  CHECK(f.stub->CreateScenario(Server::Ctx().get(), create, &scenario).ok());
}

TEST_CASE("CSDB limits: long strings are refused and errors quote a short prefix", "[limits]") {
  Server f;
  const std::string huge(1 << 20, 'x');
  csdbpb::AnnounceStopsResponse announced;
  const std::string id_at_limit(kMaxIdBytes, 'v');
  CHECK(f.stub->AnnounceStops(Server::Ctx().get(), Announce(1, id_at_limit, id_at_limit), &announced).ok());
  CheckRejected(f.stub->AnnounceStops(Server::Ctx().get(), Announce(1, id_at_limit + "v"), &announced), "vehicle");
  CheckRejected(f.stub->AnnounceStops(Server::Ctx().get(), Announce(1, "car", huge), &announced), "trip");
  csdbpb::AnnounceStopsRequest station = Announce(1);
  station.mutable_stops(0)->set_station("stations/" + huge);
  CheckRejected(f.stub->AnnounceStops(Server::Ctx().get(), station, &announced), "(1048585 bytes)");
  csdbpb::AnnounceStopsRequest scenario = Announce(1);
  scenario.set_scenario("scenarios/" + huge);
  CheckRejected(f.stub->AnnounceStops(Server::Ctx().get(), scenario, &announced), "scenario");

  csdbpb::CancelStopsRequest cancel;
  cancel.set_vehicle(huge);
  csdbpb::CancelStopsResponse cancelled;
  CheckRejected(f.stub->CancelStops(Server::Ctx().get(), cancel, &cancelled), "vehicle");
  csdbpb::ListVehicleStopsRequest list;
  list.set_vehicle(huge);
  csdbpb::ListVehicleStopsResponse stops;
  CheckRejected(f.stub->ListVehicleStops(Server::Ctx().get(), list, &stops), "vehicle");
  csdbpb::WatchRequest watch;
  watch.set_vehicle(huge);
  csdbpb::WaitChange change;
  auto ctx = Server::Ctx();
  auto reader = f.stub->Watch(ctx.get(), watch);
  CHECK_FALSE(reader->Read(&change));
  CheckRejected(reader->Finish(), "vehicle");

  csdbpb::CreateScenarioRequest create;
  create.set_scenario_id(huge);
  csdbpb::Scenario created;
  CheckRejected(f.stub->CreateScenario(Server::Ctx().get(), create, &created), "scenario_id");
  csdbpb::ReportStatusRequest report;
  report.set_station("stations/0");
  report.add_charge_points()->set_status(huge);
  csdbpb::ReportStatusResponse reported;
  CheckRejected(f.stub->ReportStatus(Server::Ctx().get(), report, &reported), "status");
  csdbpb::ListStationsRequest page;
  page.set_page_token(huge);
  csdbpb::ListStationsResponse listed;
  CheckRejected(f.stub->ListStations(Server::Ctx().get(), page, &listed), "page_token");
  csdbpb::GetStationRequest get;
  get.set_name(huge);
  csdbpb::Station got;
  CheckRejected(f.stub->GetStation(Server::Ctx().get(), get, &got), "station name");
}

TEST_CASE("CSDB limits: times outside 2000..2099 are INVALID_ARGUMENT", "[limits]") {
  Server f;
  csdbpb::AnnounceStopsResponse announced;
  for (double t : {1e308, kMinEpochS - 1, kMaxEpochS, 1e12}) {
    csdbpb::AnnounceStopsRequest now = Announce(1);
    now.set_now(t);
    CheckRejected(f.stub->AnnounceStops(Server::Ctx().get(), now, &announced), "now");
    csdbpb::AnnounceStopsRequest arrival = Announce(1);
    arrival.mutable_stops(0)->set_arrival_time(t);
    CheckRejected(f.stub->AnnounceStops(Server::Ctx().get(), arrival, &announced), "arrival_time");
    csdbpb::EstimateWaitsRequest waits;
    waits.set_now(kNow);
    waits.add_queries()->set_station("stations/0");
    waits.mutable_queries(0)->set_arrival_time(t);
    csdbpb::EstimateWaitsResponse estimates;
    CheckRejected(f.stub->EstimateWaits(Server::Ctx().get(), waits, &estimates), "arrival_time");
  }
  csdbpb::ReportStatusRequest report;
  report.set_station("stations/0");
  report.set_now(kNow);
  csdbpb::ChargePointStatus* p = report.add_charge_points();
  p->set_status("CHARGING");
  p->set_expected_end_time(1e300);
  csdbpb::ReportStatusResponse reported;
  CheckRejected(f.stub->ReportStatus(Server::Ctx().get(), report, &reported), "expected_end_time");
}

TEST_CASE("CSDB limits: the token compares in constant time and may guard vehicle reads", "[limits][token]") {
  CHECK(ConstantTimeEquals("Bearer abc", "Bearer abc"));
  CHECK_FALSE(ConstantTimeEquals("Bearer abc", "Bearer abd"));
  CHECK_FALSE(ConstantTimeEquals("Bearer abc", "Bearer ab"));
  CHECK_FALSE(ConstantTimeEquals("", "x"));
  CHECK(ConstantTimeEquals("", ""));

  for (bool protect : {false, true}) {
    Server f(protect);
    csdbpb::AnnounceStopsResponse announced;
    CHECK(f.stub->AnnounceStops(Server::Ctx(false).get(), Announce(1), &announced).error_code() ==
          grpc::StatusCode::UNAUTHENTICATED);
    csdbpb::ListVehicleStopsRequest list;
    list.set_vehicle("car");
    csdbpb::ListVehicleStopsResponse stops;
    const grpc::StatusCode want = protect ? grpc::StatusCode::UNAUTHENTICATED : grpc::StatusCode::OK;
    CHECK(f.stub->ListVehicleStops(Server::Ctx(false).get(), list, &stops).error_code() == want);
    CHECK(f.stub->ListVehicleStops(Server::Ctx(true).get(), list, &stops).ok());
    // Watch: admitted streams stay open until their deadline.
    for (bool token : {false, true}) {
      csdbpb::WatchRequest watch;
      watch.set_vehicle("car");
      watch.set_now(kNow);
      auto ctx = Server::Ctx(token, 300);
      auto reader = f.stub->Watch(ctx.get(), watch);
      csdbpb::WaitChange change;
      while (reader->Read(&change)) {
      }
      const grpc::StatusCode code = reader->Finish().error_code();
      CHECK(code == (protect && !token ? grpc::StatusCode::UNAUTHENTICATED : grpc::StatusCode::DEADLINE_EXCEEDED));
    }
  }
  csdb::Database db(Server::Stations(), nullptr);
  CsdbServerOptions no_token{"127.0.0.1:0", "", "", ""};
  no_token.protect_vehicle_reads = true;
  CHECK(CsdbServer::Start(&db, no_token).status().code() == absl::StatusCode::kInvalidArgument);
}

// Issue #20 item 3: a data set whose station has 2^31 - 1 points made csdb-server allocate them.
TEST_CASE("CSDB limits: a data set with a station beyond the limits is refused before allocating", "[limits]") {
  RoadNetwork network = testing::RandomNetwork(8, 6, 3);
  REQUIRE(network.station_points.size() == 3);
  const std::string path =
      (std::filesystem::temp_directory_path() / ("evr_csdb_limits_" + std::to_string(getpid()) + ".evr")).string();
  // Without plug sections (a data set from before plugs), whose groups would have to sum to the
  // points patched here: the limits are what this test is about.
  network.station_first_plug.clear();
  network.plug_connectors.clear();
  network.plug_points.clear();
  network.plug_kw.clear();
  const auto load_with = [&](uint32_t points, float kw) {
    network.station_points[1] = points;
    network.station_max_kw[1] = kw;
    DataSetWriter writer;
    AddNetworkSections(network, &writer);
    REQUIRE(writer.Write(path).ok());
    return LoadStationsFromDataSet(path);
  };
  absl::StatusOr<std::vector<csdb::Station>> ok = load_with(kMaxStationPoints, kMaxStationKw);
  REQUIRE(ok.ok());
  CHECK((*ok)[1].points.size() == kMaxStationPoints);
  absl::StatusOr<std::vector<csdb::Station>> huge = load_with(2147483647, 50);
  CHECK(huge.status().code() == absl::StatusCode::kDataLoss);
  CHECK(std::string(huge.status().message()).find("station 1 has 2147483647 charge points") != std::string::npos);
  CHECK(load_with(kMaxStationPoints + 1, 50).status().code() == absl::StatusCode::kDataLoss);
  CHECK(load_with(2, 1e9f).status().code() == absl::StatusCode::kDataLoss);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace evr::server
