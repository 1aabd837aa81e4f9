// The connector filter over gRPC (issue #18 "Plugs"): AnnounceStops and EstimateWaits /
// EstimateWaitProfiles with a connectors bitmask, GetStation's point connectors, bad bits.
#ifdef EVR_CSDB_SERVICE
#include <catch2/catch.hpp>
#include <grpcpp/grpcpp.h>

#include "csdb/plugs.h"
#include "proto/csdb.grpc.pb.h"
#include "server/csdb_server.h"

namespace evr::server {
namespace {

constexpr double kNow = 1'700'000'000;  // seconds; every call brings it
constexpr char kToken[] = "s3cret";
constexpr uint32_t kCcs = 2, kChademo = 4;

// stations/0: two CCS points at 150 kW and one CHAdeMO point at 50 kW.
std::vector<csdb::Station> Stations() {
  csdb::Station s;
  s.name = "S0";
  s.points = csdb::PointsOfGroups({{kCcs, 150, 2}, {kChademo, 50, 1}});
  return {s};
}

struct Fixture {
  csdb::Database db{Stations(), nullptr};
  std::unique_ptr<CsdbServer> server;
  std::unique_ptr<csdbpb::Csdb::Stub> stub;

  Fixture() {
    REQUIRE(db.Restore().ok());
    auto started = CsdbServer::Start(&db, {"127.0.0.1:0", kToken, "", ""});
    REQUIRE(started.ok());
    server = *std::move(started);
    stub = csdbpb::Csdb::NewStub(
        grpc::CreateChannel("127.0.0.1:" + std::to_string(server->port()), grpc::InsecureChannelCredentials()));
  }
  static std::unique_ptr<grpc::ClientContext> Ctx(bool write = false) {
    auto ctx = std::make_unique<grpc::ClientContext>();
    ctx->set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
    if (write) ctx->AddMetadata("authorization", std::string("Bearer ") + kToken);
    return ctx;
  }
  grpc::Status Announce(const std::string& vehicle, uint32_t connectors, double arrival, double duration) {
    csdbpb::AnnounceStopsRequest req;
    req.set_vehicle(vehicle);
    req.set_trip("trip");
    req.set_now(kNow);
    req.set_connectors(connectors);
    auto* stop = req.add_stops();
    stop->set_station("stations/0");
    stop->set_arrival_time(arrival);
    stop->set_charging_duration(duration);
    csdbpb::AnnounceStopsResponse resp;
    return stub->AnnounceStops(Ctx(true).get(), req, &resp);
  }
  grpc::Status Waits(uint32_t connectors, double arrival, csdbpb::EstimateWaitsResponse* resp) {
    csdbpb::EstimateWaitsRequest req;
    req.set_now(kNow);
    req.set_connectors(connectors);
    auto* q = req.add_queries();
    q->set_station("stations/0");
    q->set_arrival_time(arrival);
    return stub->EstimateWaits(Ctx().get(), req, resp);
  }
};

TEST_CASE("gRPC plugs: EstimateWaits with a connector mask", "[grpc][plugs]") {
  Fixture f;
  REQUIRE(f.Announce("leaf", kChademo, kNow + 60, 1800).ok());
  {
    csdbpb::ListVehicleStopsRequest req;
    req.set_vehicle("leaf");
    csdbpb::ListVehicleStopsResponse stops;
    REQUIRE(f.stub->ListVehicleStops(Fixture::Ctx().get(), req, &stops).ok());
    REQUIRE(stops.stops_size() == 1);
    CHECK(stops.stops(0).connectors() == kChademo);
  }
  csdbpb::EstimateWaitsResponse resp;
  REQUIRE(f.Waits(kChademo, kNow + 300, &resp).ok());
  CHECK(resp.estimates(0).wait() == Approx(1560));  // the CHAdeMO point is the Leaf's until now + 31 min
  REQUIRE(f.Waits(kCcs, kNow + 300, &resp).ok());
  CHECK(resp.estimates(0).wait() == 0);
  REQUIRE(f.Waits(0, kNow + 300, &resp).ok());
  CHECK(resp.estimates(0).wait() == 0);
  REQUIRE(f.Waits(8, kNow + 300, &resp).ok());  // Tesla: no point here
  CHECK_FALSE(resp.estimates(0).in_service());

  csdbpb::EstimateWaitProfilesRequest preq;
  preq.set_now(kNow);
  preq.set_horizon(3600);
  preq.set_connectors(kChademo);
  csdbpb::EstimateWaitProfilesResponse presp;
  REQUIRE(f.stub->EstimateWaitProfiles(Fixture::Ctx().get(), preq, &presp).ok());
  REQUIRE(presp.profiles_size() == 1);
  REQUIRE(presp.profiles(0).arrival_times_size() == 1);
  CHECK(presp.profiles(0).arrival_times(0) == Approx(kNow + 60));
  CHECK(presp.profiles(0).charge_start_times(0) == Approx(kNow + 1860));
  preq.set_connectors(kCcs);
  REQUIRE(f.stub->EstimateWaitProfiles(Fixture::Ctx().get(), preq, &presp).ok());
  CHECK(presp.profiles(0).arrival_times_size() == 0);

  csdbpb::GetStationRequest sreq;
  sreq.set_name("stations/0");
  csdbpb::Station station;
  REQUIRE(f.stub->GetStation(Fixture::Ctx().get(), sreq, &station).ok());
  REQUIRE(station.charge_points_size() == 3);
  CHECK(station.charge_points(0).connectors() == kCcs);
  CHECK(station.charge_points(2).connectors() == kChademo);
  CHECK(station.charge_points(2).power_kw() == 50);
}

TEST_CASE("gRPC plugs: bits beyond the defined connectors are INVALID_ARGUMENT", "[grpc][plugs]") {
  Fixture f;
  csdbpb::EstimateWaitsResponse resp;
  grpc::Status s = f.Waits(256, kNow + 300, &resp);
  CHECK(s.error_code() == grpc::StatusCode::INVALID_ARGUMENT);
  CHECK(s.error_message().find("connectors") != std::string::npos);
  CHECK(f.Announce("car", 0x1FF, kNow + 60, 60).error_code() == grpc::StatusCode::INVALID_ARGUMENT);
  csdbpb::EstimateWaitProfilesRequest preq;
  preq.set_now(kNow);
  preq.set_connectors(1u << 31);
  csdbpb::EstimateWaitProfilesResponse presp;
  CHECK(f.stub->EstimateWaitProfiles(Fixture::Ctx().get(), preq, &presp).error_code() ==
        grpc::StatusCode::INVALID_ARGUMENT);
}

}  // namespace
}  // namespace evr::server
#endif  // EVR_CSDB_SERVICE
