// The CSDB over gRPC on loopback: every method, the error statuses, health and reflection.
#ifdef EVR_CSDB_SERVICE
#include <cmath>
#include <limits>
#include <random>
#include <thread>

#include <catch2/catch.hpp>
#include <google/protobuf/unknown_field_set.h>
#include <grpcpp/generic/generic_stub.h>
#include <grpcpp/grpcpp.h>

#include "proto/csdb.grpc.pb.h"
#include "server/csdb_server.h"
#include "tests/grpc_raw_calls.h"

namespace evr::server {
namespace {

constexpr double kNow = 1'700'000'000;  // seconds; every call brings it
constexpr char kToken[] = "s3cret";

std::vector<csdb::Station> Stations() {
  std::vector<csdb::Station> out(3);
  for (size_t i = 0; i < out.size(); ++i) {
    out[i].name = "S" + std::to_string(i);
    out[i].points.assign(i == 0 ? 1 : 2, csdb::ChargePoint{150});
  }
  return out;
}

struct Fixture {
  csdb::Database db{Stations(), nullptr};
  std::unique_ptr<CsdbServer> server;
  std::shared_ptr<grpc::Channel> channel;
  std::unique_ptr<csdbpb::Csdb::Stub> stub;

  Fixture() {
    REQUIRE(db.Restore().ok());
    auto started = CsdbServer::Start(&db, {"127.0.0.1:0", kToken, "", ""});
    REQUIRE(started.ok());
    server = *std::move(started);
    channel = grpc::CreateChannel("127.0.0.1:" + std::to_string(server->port()), grpc::InsecureChannelCredentials());
    stub = csdbpb::Csdb::NewStub(channel);
  }

  // A context with a deadline (bounded tests) and, for writes, the token.
  static std::unique_ptr<grpc::ClientContext> Ctx(bool write = false, const std::string& token = kToken) {
    auto ctx = std::make_unique<grpc::ClientContext>();
    ctx->set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
    if (write) ctx->AddMetadata("authorization", "Bearer " + token);
    return ctx;
  }

  grpc::Status Announce(const std::string& scenario, const std::string& vehicle, double arrival, double duration,
                        csdbpb::AnnounceStopsResponse* resp, const std::string& station = "stations/0") {
    csdbpb::AnnounceStopsRequest req;
    req.set_scenario(scenario);
    req.set_vehicle(vehicle);
    req.set_trip("trip");
    req.set_now(kNow);
    auto* stop = req.add_stops();
    stop->set_index(0);
    stop->set_station(station);
    stop->set_arrival_time(arrival);
    stop->set_charging_duration(duration);
    return stub->AnnounceStops(Ctx(true).get(), req, resp);
  }

  double Wait(const std::string& scenario, const std::string& station, double arrival, bool stats = false) {
    csdbpb::EstimateWaitsRequest req;
    req.set_scenario(scenario);
    req.set_now(kNow);
    req.set_use_statistics(stats);
    auto* q = req.add_queries();
    q->set_station(station);
    q->set_arrival_time(arrival);
    csdbpb::EstimateWaitsResponse resp;
    const grpc::Status s = stub->EstimateWaits(Ctx().get(), req, &resp);
    REQUIRE(s.ok());
    REQUIRE(resp.estimates_size() == 1);
    return resp.estimates(0).wait();
  }

  grpc::Status RawUnary(const std::string& method, const std::string& request, std::string* response) {
    return testing::RawUnary(channel, method, request, response);
  }
};

TEST_CASE("gRPC: every method on loopback", "[grpc]") {
  Fixture f;
  {
    csdbpb::PingRequest req;
    req.set_payload("hello");
    csdbpb::PingResponse resp;
    REQUIRE(f.stub->Ping(Fixture::Ctx().get(), req, &resp).ok());
    CHECK(resp.payload() == "hello");
  }
  {
    csdbpb::ListStationsRequest req;
    req.set_page_size(2);
    csdbpb::ListStationsResponse resp;
    REQUIRE(f.stub->ListStations(Fixture::Ctx().get(), req, &resp).ok());
    REQUIRE(resp.stations_size() == 2);
    CHECK(resp.stations(1).name() == "stations/1");
    CHECK(resp.next_page_token() == "2");
    req.set_page_token(resp.next_page_token());
    resp.Clear();
    REQUIRE(f.stub->ListStations(Fixture::Ctx().get(), req, &resp).ok());
    CHECK(resp.stations_size() == 1);
    CHECK(resp.next_page_token().empty());
  }
  {
    csdbpb::CreateScenarioRequest req;
    req.set_scenario_id("sim-1");
    req.mutable_scenario()->set_learn_statistics(true);
    csdbpb::Scenario resp;
    REQUIRE(f.stub->CreateScenario(Fixture::Ctx(true).get(), req, &resp).ok());
    CHECK(resp.name() == "scenarios/sim-1");
    csdbpb::GetScenarioRequest get;
    get.set_name("scenarios/sim-1");
    REQUIRE(f.stub->GetScenario(Fixture::Ctx().get(), get, &resp).ok());
    CHECK(resp.learn_statistics());
    csdbpb::ListScenariosResponse list;
    REQUIRE(f.stub->ListScenarios(Fixture::Ctx().get(), {}, &list).ok());
    CHECK(list.scenarios_size() == 2);
  }
  csdbpb::AnnounceStopsResponse announced;
  REQUIRE(f.Announce("scenarios/sim-1", "car", kNow + 600, 1800, &announced).ok());
  CHECK(announced.stored() == 1);
  REQUIRE(f.Announce("scenarios/sim-1", "car", kNow + 600, 1800, &announced).ok());
  CHECK(announced.unchanged() == 1);
  // One point; the car charges 10..40 min from now: arriving at 20 min waits 20 min.
  CHECK(f.Wait("scenarios/sim-1", "stations/0", kNow + 1200) == Approx(1200));
  CHECK(f.Wait("", "stations/0", kNow + 1200) == 0);  // the default scenario is another namespace
  {
    csdbpb::ListVehicleStopsRequest req;
    req.set_scenario("scenarios/sim-1");
    req.set_vehicle("car");
    csdbpb::ListVehicleStopsResponse resp;
    REQUIRE(f.stub->ListVehicleStops(Fixture::Ctx().get(), req, &resp).ok());
    REQUIRE(resp.stops_size() == 1);
    CHECK(resp.stops(0).stop().arrival_time() == kNow + 600);
    CHECK(resp.stops(0).stop().station() == "stations/0");
  }
  {
    csdbpb::ReportStatusRequest req;
    req.set_scenario("scenarios/sim-1");
    req.set_station("stations/1");
    req.set_now(kNow);
    auto* p = req.add_charge_points();
    p->set_charge_point(1);
    p->set_status("CHARGING");
    p->set_expected_end_time(kNow + 900);
    auto* q = req.add_charge_points();
    q->set_charge_point(0);
    q->set_status("OUTOFORDER");
    csdbpb::ReportStatusResponse resp;
    REQUIRE(f.stub->ReportStatus(Fixture::Ctx(true).get(), req, &resp).ok());
    CHECK(f.Wait("scenarios/sim-1", "stations/1", kNow + 300) == Approx(600));
    csdbpb::GetStationRequest get;
    get.set_name("stations/1");
    get.set_scenario("scenarios/sim-1");
    get.set_now(kNow);
    csdbpb::Station station;
    REQUIRE(f.stub->GetStation(Fixture::Ctx().get(), get, &station).ok());
    REQUIRE(station.charge_points_size() == 2);
    CHECK_FALSE(station.charge_points(0).in_service());
    CHECK(station.charge_points(1).busy());
    CHECK(station.charge_points(1).busy_until() == kNow + 900);
    CHECK(station.hourly_utilization_size() == 24);
    CHECK(station.forecast_size() == 0);  // only when asked for
    // The forecast: EstimateWaits at now, +1 h, +2 h; point 1 is free from +15 min on.
    get.set_forecast_hours(2);
    REQUIRE(f.stub->GetStation(Fixture::Ctx().get(), get, &station).ok());
    REQUIRE(station.forecast_size() == 3);
    CHECK(station.forecast(0).arrival_time() == kNow);
    CHECK(station.forecast(0).estimate().wait() == Approx(900));
    CHECK(station.forecast(2).arrival_time() == kNow + 7200);
    CHECK(station.forecast(1).estimate().wait() == Approx(f.Wait("scenarios/sim-1", "stations/1", kNow + 3600)));
    CHECK(station.forecast(1).estimate().in_service());
    get.set_forecast_hours(169);  // beyond the 7-day horizon
    CHECK(f.stub->GetStation(Fixture::Ctx().get(), get, &station).error_code() == grpc::StatusCode::INVALID_ARGUMENT);
  }
  {
    csdbpb::ImportStatisticsRequest req;
    req.set_scenario("scenarios/sim-1");
    req.set_csv("station,weekday,hour,utilization\n2,*,0,0.25\n2,*,1,0.5\n");
    csdbpb::ImportStatisticsResponse resp;
    REQUIRE(f.stub->ImportStatistics(Fixture::Ctx(true).get(), req, &resp).ok());
    CHECK(resp.rows() == 2);
    csdbpb::ExportStatisticsRequest ex;
    ex.set_scenario("scenarios/sim-1");
    csdbpb::ExportStatisticsResponse csv;
    REQUIRE(f.stub->ExportStatistics(Fixture::Ctx().get(), ex, &csv).ok());
    CHECK(csv.csv().find("2,3,1,0.5") != std::string::npos);  // every weekday, hour 1
  }
  {
    csdbpb::CancelStopsRequest req;
    req.set_scenario("scenarios/sim-1");
    req.set_vehicle("car");
    csdbpb::CancelStopsResponse resp;
    REQUIRE(f.stub->CancelStops(Fixture::Ctx(true).get(), req, &resp).ok());
    CHECK(resp.removed() == 1);
    CHECK(f.Wait("scenarios/sim-1", "stations/0", kNow + 1200) == 0);
  }
  {
    REQUIRE(f.Announce("scenarios/sim-1", "car", kNow + 600, 1800, &announced).ok());
    csdbpb::ResetScenarioRequest req;
    req.set_name("scenarios/sim-1");
    csdbpb::Scenario resp;
    REQUIRE(f.stub->ResetScenario(Fixture::Ctx(true).get(), req, &resp).ok());
    CHECK(f.Wait("scenarios/sim-1", "stations/0", kNow + 1200) == 0);
    csdbpb::DeleteScenarioRequest del;
    del.set_name("scenarios/sim-1");
    csdbpb::DeleteScenarioResponse gone;
    REQUIRE(f.stub->DeleteScenario(Fixture::Ctx(true).get(), del, &gone).ok());
    csdbpb::GetScenarioRequest get;
    get.set_name("scenarios/sim-1");
    CHECK(f.stub->GetScenario(Fixture::Ctx().get(), get, &resp).error_code() == grpc::StatusCode::NOT_FOUND);
  }
}

TEST_CASE("gRPC: bad requests get the right status and a message", "[grpc]") {
  Fixture f;
  csdbpb::AnnounceStopsResponse r;
  grpc::Status s = f.Announce("", "car", kNow + 60, 60, &r, "stations/99");
  CHECK(s.error_code() == grpc::StatusCode::NOT_FOUND);
  CHECK(s.error_message().find("station 99") != std::string::npos);
  CHECK(f.Announce("", "car", kNow + 60, 60, &r, "99").error_code() == grpc::StatusCode::INVALID_ARGUMENT);
  s = f.Announce("", "car", std::nan(""), 60, &r);
  CHECK(s.error_code() == grpc::StatusCode::INVALID_ARGUMENT);
  CHECK(s.error_message().find("NaN") != std::string::npos);
  CHECK(f.Announce("", "car", kNow + 60, -5, &r).error_code() == grpc::StatusCode::INVALID_ARGUMENT);
  CHECK(f.Announce("", "car", -1, 60, &r).error_code() == grpc::StatusCode::INVALID_ARGUMENT);
  CHECK(f.Announce("scenarios/nope", "car", kNow + 60, 60, &r).error_code() == grpc::StatusCode::NOT_FOUND);
  CHECK(f.Announce("nope", "car", kNow + 60, 60, &r).error_code() == grpc::StatusCode::INVALID_ARGUMENT);
  {
    csdbpb::EstimateWaitsRequest req;
    for (int i = 0; i < 10'001; ++i) req.add_queries()->set_station("stations/0");
    csdbpb::EstimateWaitsResponse resp;
    s = f.stub->EstimateWaits(Fixture::Ctx().get(), req, &resp);
    CHECK(s.error_code() == grpc::StatusCode::INVALID_ARGUMENT);
    CHECK(s.error_message().find("10001") != std::string::npos);
  }
  {
    csdbpb::ReportStatusRequest req;
    req.set_station("stations/0");
    auto* p = req.add_charge_points();
    p->set_status("BUSY");
    csdbpb::ReportStatusResponse resp;
    CHECK(f.stub->ReportStatus(Fixture::Ctx(true).get(), req, &resp).error_code() ==
          grpc::StatusCode::INVALID_ARGUMENT);
  }
  {  // token
    csdbpb::CreateScenarioRequest req;
    req.set_scenario_id("x");
    csdbpb::Scenario resp;
    grpc::ClientContext no_token;
    CHECK(f.stub->CreateScenario(&no_token, req, &resp).error_code() == grpc::StatusCode::UNAUTHENTICATED);
    CHECK(f.stub->CreateScenario(Fixture::Ctx(true, "wrong").get(), req, &resp).error_code() ==
          grpc::StatusCode::UNAUTHENTICATED);
    REQUIRE(f.stub->CreateScenario(Fixture::Ctx(true).get(), req, &resp).ok());
    CHECK(f.stub->CreateScenario(Fixture::Ctx(true).get(), req, &resp).error_code() ==
          grpc::StatusCode::ALREADY_EXISTS);
    grpc::ClientContext read_without_token;  // reads need none
    csdbpb::ListScenariosResponse list;
    CHECK(f.stub->ListScenarios(&read_without_token, {}, &list).ok());
  }
  {
    csdbpb::DeleteScenarioRequest req;
    req.set_name("scenarios/default");
    csdbpb::DeleteScenarioResponse resp;
    CHECK(f.stub->DeleteScenario(Fixture::Ctx(true).get(), req, &resp).error_code() ==
          grpc::StatusCode::FAILED_PRECONDITION);
  }
  {  // a deadline already passed
    grpc::ClientContext ctx;
    ctx.set_deadline(std::chrono::system_clock::now() - std::chrono::seconds(1));
    csdbpb::PingResponse resp;
    CHECK(f.stub->Ping(&ctx, {}, &resp).error_code() == grpc::StatusCode::DEADLINE_EXCEEDED);
  }
}

// A client following the rule documented at WaitProfile in csdb.proto, in seconds on the wire.
struct ClientProfile {
  static int64_t Ms(double s) { return static_cast<int64_t>(std::round(s * 1000.0)); }
  // (in_service, wait in seconds) for an arrival at `arrival` (s).
  static std::pair<bool, double> Wait(const csdbpb::EstimateWaitProfilesResponse& resp, uint32_t station,
                                      double arrival) {
    const csdbpb::WaitProfile& p = resp.profiles(static_cast<int>(station));
    if (!p.in_service()) return {false, 0};
    const int64_t t = std::max(Ms(arrival), Ms(resp.now()));
    int64_t v = Ms(p.initial_start_time());
    for (int j = 0; j < p.arrival_times_size() && Ms(p.arrival_times(j)) < t; ++j) v = Ms(p.charge_start_times(j));
    return {true, static_cast<double>(std::max(t, v) - t) / 1000.0};
  }
};

TEST_CASE("gRPC: EstimateWaitProfiles, evaluated as documented, equal EstimateWaits", "[grpc][profile]") {
  Fixture f;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> ahead(0, 4 * 3600);
  csdbpb::AnnounceStopsResponse r;
  std::vector<double> arrivals;
  for (int v = 0; v < 40; ++v) {
    const double a = kNow + std::floor(ahead(rng)) + (v % 3) * 0.25;
    arrivals.push_back(a);
    REQUIRE(
        f.Announce("", "car" + std::to_string(v), a, 600 + 60 * (v % 7), &r, "stations/" + std::to_string(v % 2)).ok());
  }
  {  // station 2 out of service
    csdbpb::ReportStatusRequest req;
    req.set_station("stations/2");
    req.set_now(kNow);
    for (uint32_t p = 0; p < 2; ++p) {
      auto* cp = req.add_charge_points();
      cp->set_charge_point(p);
      cp->set_status("OUTOFORDER");
    }
    csdbpb::ReportStatusResponse resp;
    REQUIRE(f.stub->ReportStatus(Fixture::Ctx(true).get(), req, &resp).ok());
  }
  csdbpb::EstimateWaitProfilesRequest req;
  req.set_now(kNow);
  csdbpb::EstimateWaitProfilesResponse prof;
  REQUIRE(f.stub->EstimateWaitProfiles(Fixture::Ctx().get(), req, &prof).ok());
  CHECK(prof.now() == kNow);
  CHECK(prof.until() == kNow + 48 * 3600);  // the default window
  REQUIRE(prof.profiles_size() == 3);
  CHECK(prof.profiles(0).arrival_times_size() > 0);
  CHECK_FALSE(prof.profiles(2).in_service());
  csdbpb::EstimateWaitsRequest est;
  est.set_now(kNow);
  for (uint32_t s = 0; s < 3; ++s) {
    std::vector<double> at = {kNow - 100, kNow, kNow + 0.0004, kNow + 48 * 3600};
    for (double a : arrivals) at.insert(at.end(), {a - 0.001, a - 0.0004, a, a + 0.0004, a + 0.0006, a + 0.001});
    for (int q = 0; q < 200; ++q) at.push_back(kNow + ahead(rng));
    for (double a : at) {
      auto* q = est.add_queries();
      q->set_station("stations/" + std::to_string(s));
      q->set_arrival_time(a);
    }
  }
  csdbpb::EstimateWaitsResponse want;
  REQUIRE(f.stub->EstimateWaits(Fixture::Ctx().get(), est, &want).ok());
  int waits = 0;
  for (int i = 0; i < est.queries_size(); ++i) {
    const uint32_t s = static_cast<uint32_t>(est.queries(i).station().back() - '0');
    const auto [in_service, wait] = ClientProfile::Wait(prof, s, est.queries(i).arrival_time());
    REQUIRE(in_service == want.estimates(i).in_service());
    REQUIRE(wait == want.estimates(i).wait());
    if (wait > 0) ++waits;
  }
  CHECK(waits > 50);

  // A list of stations, an explicit window, the statistics flag.
  req.add_stations("stations/1");
  req.add_stations("stations/0");
  req.set_horizon(3600);
  req.set_use_statistics(true);
  csdbpb::EstimateWaitProfilesResponse two;
  REQUIRE(f.stub->EstimateWaitProfiles(Fixture::Ctx().get(), req, &two).ok());
  REQUIRE(two.profiles_size() == 2);
  CHECK(two.until() == kNow + 3600);
  CHECK(two.profiles(0).station() == 1);
  CHECK(two.profiles(1).station() == 0);
  for (int j = 0; j < two.profiles(1).arrival_times_size(); ++j) {
    CHECK(two.profiles(1).arrival_times(j) == prof.profiles(0).arrival_times(j));
    CHECK(two.profiles(1).arrival_times(j) < kNow + 3600);
  }
  req.set_until(kNow - 50);  // before now: holds up to now
  REQUIRE(f.stub->EstimateWaitProfiles(Fixture::Ctx().get(), req, &two).ok());
  CHECK(two.until() == kNow);
  CHECK(two.profiles(0).arrival_times_size() == 0);
}

TEST_CASE("gRPC: bad EstimateWaitProfiles requests get the right status", "[grpc][profile]") {
  Fixture f;
  const auto code = [&](const csdbpb::EstimateWaitProfilesRequest& req, std::string* message = nullptr) {
    csdbpb::EstimateWaitProfilesResponse resp;
    const grpc::Status s = f.stub->EstimateWaitProfiles(Fixture::Ctx().get(), req, &resp);
    if (message != nullptr) *message = s.error_message();
    return s.error_code();
  };
  csdbpb::EstimateWaitProfilesRequest req;
  req.set_now(kNow);
  CHECK(code(req) == grpc::StatusCode::OK);
  req.set_scenario("scenarios/nope");
  CHECK(code(req) == grpc::StatusCode::NOT_FOUND);
  req.set_scenario("nope");
  CHECK(code(req) == grpc::StatusCode::INVALID_ARGUMENT);
  req.clear_scenario();
  std::string message;
  req.add_stations("stations/0");
  req.add_stations("stations/99");
  CHECK(code(req, &message) == grpc::StatusCode::NOT_FOUND);
  CHECK_THAT(message, Catch::Contains("station 99"));
  req.clear_stations();
  req.add_stations("99");
  CHECK(code(req, &message) == grpc::StatusCode::INVALID_ARGUMENT);
  CHECK_THAT(message, Catch::Contains("stations[0]"));
  req.clear_stations();
  req.set_horizon(std::nan(""));
  CHECK(code(req) == grpc::StatusCode::INVALID_ARGUMENT);
  req.set_horizon(-1);
  CHECK(code(req) == grpc::StatusCode::INVALID_ARGUMENT);
  req.set_horizon(std::numeric_limits<double>::infinity());
  CHECK(code(req) == grpc::StatusCode::INVALID_ARGUMENT);
  req.set_horizon(7 * 86400);
  CHECK(code(req) == grpc::StatusCode::OK);
  req.set_horizon(7 * 86400 + 1);
  CHECK(code(req, &message) == grpc::StatusCode::INVALID_ARGUMENT);
  CHECK_THAT(message, Catch::Contains("horizon"));
  req.set_until(kNow + 7 * 86400 + 1);
  CHECK(code(req, &message) == grpc::StatusCode::INVALID_ARGUMENT);
  CHECK_THAT(message, Catch::Contains("until"));
  req.set_until(std::nan(""));
  CHECK(code(req) == grpc::StatusCode::INVALID_ARGUMENT);
  req.set_until(-5);
  CHECK(code(req) == grpc::StatusCode::INVALID_ARGUMENT);
  req.set_until(kNow);
  req.set_now(std::nan(""));
  CHECK(code(req) == grpc::StatusCode::INVALID_ARGUMENT);
  req.set_now(kNow);
  for (int i = 0; i < 10'001; ++i) req.add_stations("stations/0");
  CHECK(code(req, &message) == grpc::StatusCode::INVALID_ARGUMENT);
  CHECK_THAT(message, Catch::Contains("10001"));
}

TEST_CASE("gRPC: Watch streams wait changes of a vehicle's stops", "[grpc][watch]") {
  Fixture f;
  {
    csdbpb::CreateScenarioRequest req;
    req.set_scenario_id("w");
    csdbpb::Scenario resp;
    REQUIRE(f.stub->CreateScenario(Fixture::Ctx(true).get(), req, &resp).ok());
  }
  csdbpb::AnnounceStopsResponse r;
  REQUIRE(f.Announce("scenarios/w", "me", kNow + 3600, 1800, &r).ok());
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(20));
  csdbpb::WatchRequest req;
  req.set_scenario("scenarios/w");
  req.set_vehicle("me");
  req.set_threshold(300);
  req.set_now(kNow);
  auto reader = f.stub->Watch(&ctx, req);
  csdbpb::WaitChange change;
  REQUIRE(reader->Read(&change));
  CHECK(change.vehicle() == "me");
  CHECK(change.estimate().wait() == 0);
  CHECK_FALSE(change.has_previous_wait());
  // Another vehicle takes the only point from 50 min to 90 min: my wait becomes 30 min.
  REQUIRE(f.Announce("scenarios/w", "other", kNow + 3000, 2400, &r).ok());
  REQUIRE(reader->Read(&change));
  CHECK(change.estimate().wait() == Approx(1800));
  CHECK(change.previous_wait() == 0);
  CHECK(change.station() == "stations/0");
  // Deleting the scenario ends the stream.
  csdbpb::DeleteScenarioRequest del;
  del.set_name("scenarios/w");
  csdbpb::DeleteScenarioResponse gone;
  REQUIRE(f.stub->DeleteScenario(Fixture::Ctx(true).get(), del, &gone).ok());
  CHECK_FALSE(reader->Read(&change));
  CHECK(reader->Finish().error_code() == grpc::StatusCode::NOT_FOUND);
}

TEST_CASE("gRPC: Watch hears of another vehicle's cancelled stop, and not of moves within the threshold",
          "[grpc][watch]") {
  Fixture f;
  {
    csdbpb::CreateScenarioRequest req;
    req.set_scenario_id("wc");
    csdbpb::Scenario resp;
    REQUIRE(f.stub->CreateScenario(Fixture::Ctx(true).get(), req, &resp).ok());
  }
  const auto announce = [&](const std::string& vehicle, const std::string& trip, double arrival, double duration) {
    csdbpb::AnnounceStopsRequest req;
    req.set_scenario("scenarios/wc");
    req.set_vehicle(vehicle);
    req.set_trip(trip);
    req.set_now(kNow);
    auto* stop = req.add_stops();
    stop->set_station("stations/0");
    stop->set_arrival_time(arrival);
    stop->set_charging_duration(duration);
    csdbpb::AnnounceStopsResponse resp;
    REQUIRE(f.stub->AnnounceStops(Fixture::Ctx(true).get(), req, &resp).ok());
  };
  const auto cancel = [&](const std::string& vehicle, const std::string& trip) {
    csdbpb::CancelStopsRequest req;
    req.set_scenario("scenarios/wc");
    req.set_vehicle(vehicle);
    req.set_trip(trip);
    req.set_now(kNow);
    csdbpb::CancelStopsResponse resp;
    REQUIRE(f.stub->CancelStops(Fixture::Ctx(true).get(), req, &resp).ok());
    REQUIRE(resp.removed() == 1);
  };
  // Station 0 has one point; A charges there from 60 min on.
  announce("a", "trip", kNow + 3600, 1800);
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(20));
  csdbpb::WatchRequest req;
  req.set_scenario("scenarios/wc");
  req.set_vehicle("a");
  req.set_threshold(300);
  req.set_now(kNow);
  auto reader = f.stub->Watch(&ctx, req);
  csdbpb::WaitChange change;
  REQUIRE(reader->Read(&change));
  CHECK(change.estimate().wait() == 0);
  // B takes the point from 50 to 90 min: A waits 30 min.
  announce("b", "x", kNow + 3000, 2400);
  REQUIRE(reader->Read(&change));
  CHECK(change.estimate().wait() == Approx(1800));
  // B cancels: A's wait is back to 0, and A is told.
  cancel("b", "x");
  REQUIRE(reader->Read(&change));
  CHECK(change.vehicle() == "a");
  CHECK(change.trip() == "trip");
  CHECK(change.estimate().wait() == 0);
  CHECK(change.estimate().charge_start_time() == Approx(kNow + 3600));
  CHECK(change.previous_wait() == Approx(1800));
  // B from 50 to 62 min makes A wait 2 min, and cancelling it saves 2 min: both within the 5 min
  // threshold, so neither is sent. The next message is the one for B from 50 to 70 min (10 min).
  announce("b", "y", kNow + 3000, 720);
  cancel("b", "y");
  announce("b", "z", kNow + 3000, 1200);
  REQUIRE(reader->Read(&change));
  CHECK(change.estimate().wait() == Approx(600));
  CHECK(change.previous_wait() == 0);
  ctx.TryCancel();
  while (reader->Read(&change)) {
  }
  CHECK(reader->Finish().error_code() == grpc::StatusCode::CANCELLED);
}

TEST_CASE("gRPC: shutdown ends Watch streams with UNAVAILABLE", "[grpc][watch]") {
  Fixture f;
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(20));
  csdbpb::WatchRequest req;
  req.set_vehicle("me");
  auto reader = f.stub->Watch(&ctx, req);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  f.server->Shutdown(std::chrono::seconds(2));
  csdbpb::WaitChange change;
  CHECK_FALSE(reader->Read(&change));
  CHECK(reader->Finish().error_code() == grpc::StatusCode::UNAVAILABLE);
}

TEST_CASE("gRPC: health and server reflection are on", "[grpc]") {
  Fixture f;
  // grpc.health.v1.HealthCheckRequest{service = "evr.csdb.v1.Csdb"}: field 1, length-delimited.
  const std::string service = "evr.csdb.v1.Csdb";
  std::string response;
  REQUIRE(f.RawUnary("/grpc.health.v1.Health/Check", std::string("\x0a", 1) + char(service.size()) + service, &response)
              .ok());
  CHECK(response == std::string("\x08\x01", 2));  // status = SERVING
  response.clear();
  CHECK(f.RawUnary("/grpc.health.v1.Health/Check", std::string("\x0a\x03xyz", 5), &response).error_code() ==
        grpc::StatusCode::NOT_FOUND);

  // Reflection lists the services.
  const std::vector<std::string> services = testing::ReflectionServices(f.channel);
  CHECK(std::find(services.begin(), services.end(), "evr.csdb.v1.Csdb") != services.end());
  CHECK(std::find(services.begin(), services.end(), "grpc.health.v1.Health") != services.end());
}

}  // namespace
}  // namespace evr::server
#endif  // EVR_CSDB_SERVICE
