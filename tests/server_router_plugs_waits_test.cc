// Plugs (issue #18) between the router and the CSDB, on the Germany skeleton: the CSDB's stations
// carry the data set's plug groups, the router's oracle asks for waits over the points the
// vehicle can use, and a plan's waits are the CSDB's estimates for that vehicle's connectors.
#include <map>
#include <string>
#include <vector>

#include <catch2/catch.hpp>
#include <grpcpp/grpcpp.h>

#include "csdb/database.h"
#include "csdb/plugs.h"
#include "proto/csdb.grpc.pb.h"
#include "proto/router.grpc.pb.h"
#include "server/csdb_oracle.h"
#include "tests/csdb_server_fixture.h"
#include "tests/router_server_fixture.h"

namespace evr::server {
namespace {

namespace pb = ::evr::router::v1;
namespace cpb = ::evr::csdb::v1;
using testing::DeadlineContext;
using testing::InProcessRouter;

constexpr double kNow = 1'700'000'000;
constexpr csdb::Connectors kCcs = 2, kChademo = 4;

// router.proto's Connector v is bit v - 1 of csdb.proto's bitmask.
csdb::Connectors MaskOf(const pb::ChargePointGroup& g) {
  csdb::Connectors m = 0;
  for (int c : g.connectors()) m = static_cast<csdb::Connectors>(m | (1u << (c - 1)));
  return m;
}

// Every charge point fitting `car` at `station` taken by a car with those connectors from `from`
// for `duration_s`.
void Block(testing::InProcessCsdb& csdb, const std::string& station, uint32_t points, csdb::Connectors car, double from,
           double duration_s, const std::string& vehicle) {
  cpb::AnnounceStopsRequest announce;
  announce.set_vehicle(vehicle);
  announce.set_trip("blocking");
  announce.set_now(kNow);
  announce.set_connectors(car);
  for (uint32_t i = 0; i < points; ++i) {
    cpb::PlannedStop* s = announce.add_stops();
    s->set_index(i);
    s->set_station(station);
    s->set_arrival_time(from);
    s->set_charging_duration(duration_s);
  }
  cpb::AnnounceStopsResponse announced;
  REQUIRE(csdb.stub->AnnounceStops(DeadlineContext().get(), announce, &announced).ok());
  REQUIRE(announced.stored() == static_cast<int>(points));
}

double DirectWait(testing::InProcessCsdb& csdb, const std::string& station, double arrival, csdb::Connectors car) {
  cpb::EstimateWaitsRequest req;
  req.set_now(kNow);
  req.set_connectors(car);
  cpb::WaitQuery* q = req.add_queries();
  q->set_station(station);
  q->set_arrival_time(arrival);
  cpb::EstimateWaitsResponse resp;
  REQUIRE(csdb.stub->EstimateWaits(DeadlineContext().get(), req, &resp).ok());
  return resp.estimates(0).wait();
}

TEST_CASE("Plugs and waits: the CSDB's points are the data set's plug groups", "[router_server][plugs]") {
  EVR_REQUIRE_ROUTER_DATASET(path, "germany", "");
  InProcessRouter r(path);
  testing::InProcessCsdb csdb(path);
  pb::GetDatasetInfoRequest req;
  req.set_include_stations(true);
  pb::DatasetInfo info;
  REQUIRE(r.stub->GetDatasetInfo(DeadlineContext().get(), req, &info).ok());
  const std::vector<csdb::Station>& stations = csdb.db->stations();
  REQUIRE(static_cast<size_t>(info.station_list_size()) == stations.size());
  int restricted = 0;
  for (size_t s = 0; s < stations.size(); ++s) {
    std::vector<csdb::ChargePoint> want;
    for (const pb::ChargePointGroup& g : info.station_list(static_cast<int>(s)).plugs()) {
      want.insert(want.end(), g.points(), csdb::ChargePoint{g.power_kw(), MaskOf(g)});
    }
    REQUIRE(stations[s].points.size() == want.size());
    for (size_t p = 0; p < want.size(); ++p) {
      CHECK(stations[s].points[p].connectors == want[p].connectors);
      CHECK(stations[s].points[p].power_kw == Approx(want[p].power_kw));
    }
    std::vector<csdb::Connectors> masks;
    for (const csdb::ChargePoint& p : stations[s].points) masks.push_back(p.connectors);
    restricted += csdb::Restricts(kChademo, masks) ? 1 : 0;
  }
  CHECK(restricted > 0);
}

TEST_CASE("Plugs and waits: the oracle asks for the vehicle's connectors", "[router_server][plugs]") {
  EVR_REQUIRE_ROUTER_DATASET(path, "germany", "");
  testing::InProcessCsdb csdb(path);
  // A station with CHAdeMO points and CCS points that do not take CHAdeMO.
  uint32_t station = 0, chademo_points = 0;
  bool found = false;
  const std::vector<csdb::Station>& stations = csdb.db->stations();
  for (uint32_t s = 0; s < stations.size() && !found; ++s) {
    uint32_t chademo = 0, ccs_only = 0;
    for (const csdb::ChargePoint& p : stations[s].points) {
      if (p.connectors != 0 && (p.connectors & kChademo) != 0) ++chademo;
      if (p.connectors != 0 && (p.connectors & kChademo) == 0 && (p.connectors & kCcs) != 0) ++ccs_only;
    }
    if (chademo > 0 && ccs_only > 0) {
      station = s;
      chademo_points = chademo;
      found = true;
    }
  }
  REQUIRE(found);
  Block(csdb, "stations/" + std::to_string(station), chademo_points, kChademo, kNow + 60, 3600, "leafs");
  for (bool per_batch : {false, true}) {
    INFO("per_batch " << per_batch);
    CsdbOracle::Options o;
    o.now = kNow;
    o.per_batch = per_batch;
    const WaitQuery q{station, kNow + 300};
    double wait = -1;
    o.connectors = kChademo;
    CsdbOracle chademo(csdb.stub.get(), o);
    chademo.ExpectedWait({&q, 1}, {&wait, 1});
    CHECK(chademo.failed().ok());
    CHECK(wait == Approx(3360));  // the CHAdeMO points are taken until now + 61 min
    o.connectors = kCcs;
    CsdbOracle ccs(csdb.stub.get(), o);
    ccs.ExpectedWait({&q, 1}, {&wait, 1});
    CHECK(wait == 0);
    o.connectors = 0;
    CsdbOracle any(csdb.stub.get(), o);
    any.ExpectedWait({&q, 1}, {&wait, 1});
    CHECK(wait == 0);
  }
}

TEST_CASE("Plugs and waits: a plan's waits are the CSDB's for the vehicle's connectors", "[router_server][plugs]") {
  EVR_REQUIRE_ROUTER_DATASET(path, "germany", "");
  testing::InProcessCsdb csdb(path);
  InProcessRouter r(path, csdb.address);
  pb::PlanChargingRouteRequest req = testing::HamburgMunichWithoutWaits();
  req.mutable_csdb()->set_enabled(true);
  req.mutable_csdb()->set_now(kNow);
  req.mutable_vehicle()->add_connectors(pb::CONNECTOR_CHADEMO);
  pb::PlanChargingRouteResponse first;
  REQUIRE(r.stub->PlanChargingRoute(DeadlineContext().get(), req, &first).ok());
  REQUIRE(first.stops_size() > 0);
  // Other CHAdeMO cars take every CHAdeMO point of those stops from 10 minutes before for an hour.
  const std::vector<csdb::Station>& stations = csdb.db->stations();
  int k = 0;
  for (const pb::Stop& stop : first.stops()) {
    const uint32_t id = static_cast<uint32_t>(std::stoul(stop.station().substr(9)));
    uint32_t fitting = 0;
    for (const csdb::ChargePoint& p : stations[id].points) fitting += csdb::ConnectorsFit(kChademo, p.connectors);
    Block(csdb, stop.station(), fitting, kChademo, stop.arrival_time() - 600, 3600, "others" + std::to_string(k++));
  }
  pb::PlanChargingRouteResponse second;
  REQUIRE(r.stub->PlanChargingRoute(DeadlineContext().get(), req, &second).ok());
  for (const pb::Stop& stop : second.stops()) {
    INFO(stop.station());
    CHECK(stop.expected_wait_s() ==
          Approx(DirectWait(csdb, stop.station(), stop.arrival_time(), kChademo)).margin(1e-3));
  }
  // The blocked stops wait or are avoided: the plan got later either way.
  CHECK(second.totals().arrival_time() > first.totals().arrival_time());
}

}  // namespace
}  // namespace evr::server
