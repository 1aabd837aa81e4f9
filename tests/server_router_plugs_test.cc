// Plugs (issue #18) over gRPC on the Germany skeleton: GetDatasetInfo reports each station's
// charge points by connector, a vehicle's connectors and AC/DC caps reach the planner, and bad
// values are INVALID_ARGUMENT naming the field.
#include <cmath>
#include <limits>
#include <map>
#include <string>

#include <catch2/catch.hpp>
#include <grpcpp/grpcpp.h>

#include "proto/router.grpc.pb.h"
#include "tests/router_server_fixture.h"

namespace evr::server {
namespace {

namespace pb = ::evr::router::v1;
using testing::DeadlineContext;
using testing::InProcessRouter;

grpc::Status Plan(InProcessRouter& r, const pb::PlanChargingRouteRequest& req, pb::PlanChargingRouteResponse* resp) {
  return r.stub->PlanChargingRoute(DeadlineContext().get(), req, resp);
}

// Station name -> its groups, from GetDatasetInfo.
std::map<std::string, pb::StationInfo> Stations(InProcessRouter& r) {
  pb::GetDatasetInfoRequest req;
  req.set_include_stations(true);
  pb::DatasetInfo info;
  REQUIRE(r.stub->GetDatasetInfo(DeadlineContext().get(), req, &info).ok());
  CHECK(info.has_plugs());
  std::map<std::string, pb::StationInfo> out;
  for (const pb::StationInfo& s : info.station_list()) out[s.name()] = s;
  return out;
}

bool Fits(const pb::StationInfo& s, pb::Connector c) {
  for (const pb::ChargePointGroup& g : s.plugs()) {
    if (g.connectors().empty()) return true;
    for (int x : g.connectors()) {
      if (x == c) return true;
    }
  }
  return false;
}

TEST_CASE("Plugs: GetDatasetInfo reports each station's charge points by connector", "[router_server][plugs]") {
  EVR_REQUIRE_ROUTER_DATASET(path, "germany", "");
  InProcessRouter r(path);
  const std::map<std::string, pb::StationInfo> stations = Stations(r);
  REQUIRE(!stations.empty());
  int ccs_only = 0;
  for (const auto& [name, s] : stations) {
    INFO(name);
    uint32_t points = 0;
    double best = 0;
    for (const pb::ChargePointGroup& g : s.plugs()) {
      points += g.points();
      best = std::max(best, g.power_kw());
    }
    CHECK(points == s.charge_points());
    CHECK(best == Approx(s.max_power_kw()));
    ccs_only += Fits(s, pb::CONNECTOR_CCS) && !Fits(s, pb::CONNECTOR_CHADEMO) ? 1 : 0;
  }
  CHECK(ccs_only > 0);  // so that the Leaf below has stations to skip
}

TEST_CASE("Plugs: the vehicle's connectors and caps reach the planner", "[router_server][plugs]") {
  EVR_REQUIRE_ROUTER_DATASET(path, "germany", "");
  InProcessRouter r(path);
  const std::map<std::string, pb::StationInfo> stations = Stations(r);
  pb::PlanChargingRouteRequest any = testing::HamburgMunichWithoutWaits();
  pb::PlanChargingRouteResponse base;
  REQUIRE(Plan(r, any, &base).ok());
  REQUIRE(base.stops_size() > 0);
  for (const pb::Stop& s : base.stops()) CHECK(s.charge_power_kw() == s.max_power_kw());

  SECTION("CHAdeMO only: every stop has a CHAdeMO point, charged at most at the DC cap") {
    pb::PlanChargingRouteRequest req = any;
    req.mutable_vehicle()->add_connectors(pb::CONNECTOR_CHADEMO);
    req.mutable_vehicle()->set_max_dc_kw(46);
    pb::PlanChargingRouteResponse resp;
    REQUIRE(Plan(r, req, &resp).ok());
    REQUIRE(resp.stops_size() > 0);
    for (const pb::Stop& s : resp.stops()) {
      INFO(s.station());
      CHECK(Fits(stations.at(s.station()), pb::CONNECTOR_CHADEMO));
      CHECK(s.charge_power_kw() <= 46);
    }
  }
  SECTION("the Leaf preset takes CHAdeMO and Type 2, not CCS") {
    pb::PlanChargingRouteRequest req = any;
    req.mutable_vehicle()->set_preset("nissan-leaf-40");
    req.mutable_vehicle()->clear_battery_kwh();
    pb::PlanChargingRouteResponse resp;
    REQUIRE(Plan(r, req, &resp).ok());
    for (const pb::Stop& s : resp.stops()) {
      const pb::StationInfo& st = stations.at(s.station());
      CHECK((Fits(st, pb::CONNECTOR_CHADEMO) || Fits(st, pb::CONNECTOR_TYPE2)));
    }
  }
  SECTION("an AC cap alone leaves DC stations as they were") {
    pb::PlanChargingRouteRequest req = any;
    req.mutable_vehicle()->set_max_ac_kw(11);
    pb::PlanChargingRouteResponse resp;
    REQUIRE(Plan(r, req, &resp).ok());
    REQUIRE(resp.stops_size() > 0);
    for (const pb::Stop& s : resp.stops()) CHECK(s.charge_power_kw() <= s.max_power_kw());
  }
}

TEST_CASE("Plugs: bad connectors and caps are INVALID_ARGUMENT naming the field", "[router_server][plugs]") {
  EVR_REQUIRE_ROUTER_DATASET(path, "germany", "");
  InProcessRouter r(path);
  const double nan = std::nan(""), inf = std::numeric_limits<double>::infinity();
  for (double x : {nan, inf, 0.0, 0.5, -1.0, 4001.0}) {
    for (const char* field : {"max_ac_kw", "max_dc_kw"}) {
      INFO(field << " = " << x);
      pb::PlanChargingRouteRequest req = testing::HamburgMunichWithoutWaits();
      if (std::string(field) == "max_ac_kw") {
        req.mutable_vehicle()->set_max_ac_kw(x);
      } else {
        req.mutable_vehicle()->set_max_dc_kw(x);
      }
      pb::PlanChargingRouteResponse resp;
      const grpc::Status s = Plan(r, req, &resp);
      CHECK(s.error_code() == grpc::StatusCode::INVALID_ARGUMENT);
      CHECK_THAT(s.error_message(), Catch::Contains(field));
    }
  }
  for (int c : {0, 9, -1}) {
    INFO("connector " << c);
    pb::PlanChargingRouteRequest req = testing::HamburgMunichWithoutWaits();
    req.mutable_vehicle()->add_connectors(static_cast<pb::Connector>(c));
    pb::PlanChargingRouteResponse resp;
    const grpc::Status s = Plan(r, req, &resp);
    CHECK(s.error_code() == grpc::StatusCode::INVALID_ARGUMENT);
    CHECK_THAT(s.error_message(), Catch::Contains("vehicle.connectors[0]"));
  }
  pb::PlanChargingRouteRequest twice = testing::HamburgMunichWithoutWaits();
  twice.mutable_vehicle()->add_connectors(pb::CONNECTOR_CCS);
  twice.mutable_vehicle()->add_connectors(pb::CONNECTOR_CCS);
  pb::PlanChargingRouteResponse resp;
  const grpc::Status s = Plan(r, twice, &resp);
  CHECK(s.error_code() == grpc::StatusCode::INVALID_ARGUMENT);
  CHECK_THAT(s.error_message(), Catch::Contains("listed twice"));
}

}  // namespace
}  // namespace evr::server
