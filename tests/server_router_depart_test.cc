// Best departure (issue #18 item 7) over gRPC, with a real CSDB holding announced stops: every
// bad window is INVALID_ARGUMENT naming the field, no window is one plan as before, and the
// chosen departure equals planning each candidate departure alone (its plan and its numbers).
#include <cmath>
#include <limits>
#include <memory>
#include <string>

#include <catch2/catch.hpp>
#include <grpcpp/grpcpp.h>

#include "csdb/database.h"
#include "proto/csdb.grpc.pb.h"
#include "proto/router.grpc.pb.h"
#include "server/csdb_server.h"
#include "server/csdb_stations.h"
#include "tests/csdb_server_fixture.h"
#include "tests/router_server_fixture.h"

namespace evr::server {
namespace {

namespace pb = ::evr::router::v1;
namespace cpb = ::evr::csdb::v1;
using testing::DeadlineContext;
using testing::InProcessRouter;

constexpr double kDepart = 1'700'000'000;
constexpr double kHour = 3600;

using Csdb = testing::InProcessCsdb;

grpc::Status Plan(InProcessRouter& r, const pb::PlanChargingRouteRequest& req, pb::PlanChargingRouteResponse* resp) {
  return r.stub->PlanChargingRoute(DeadlineContext().get(), req, resp);
}

pb::PlanChargingRouteRequest WithWaits() {
  pb::PlanChargingRouteRequest req = testing::HamburgMunichWithoutWaits();
  req.set_departure_time(kDepart);
  req.mutable_csdb()->set_enabled(true);
  req.mutable_csdb()->set_now(kDepart);
  return req;
}

// Every charge point of every stop of `plan` taken by another car from 10 minutes before the
// plan's arrival there for an hour: leaving at once waits (or detours), leaving an hour later
// does not.
void FillStops(Csdb& csdb, const pb::PlanChargingRouteResponse& plan) {
  cpb::AnnounceStopsRequest announce;
  announce.set_vehicle("others");
  announce.set_trip("busy-hour");
  announce.set_now(kDepart);
  uint32_t index = 0;
  for (const pb::Stop& stop : plan.stops()) {
    for (uint32_t i = 0; i < stop.charge_points(); ++i) {
      cpb::PlannedStop* s = announce.add_stops();
      s->set_index(index++);
      s->set_station(stop.station());
      s->set_arrival_time(stop.arrival_time() - 600);
      s->set_charging_duration(kHour);
    }
  }
  cpb::AnnounceStopsResponse announced;
  REQUIRE(csdb.stub->AnnounceStops(DeadlineContext().get(), announce, &announced).ok());
}

TEST_CASE("Best departure: bad windows are INVALID_ARGUMENT naming the field", "[router_server][departure]") {
  EVR_REQUIRE_ROUTER_DATASET(path, "germany", "");
  InProcessRouter r(path);
  struct Bad {
    const char* says;
    void (*set)(pb::DepartureWindow*);
  };
  const Bad bad[] = {
      {"latest", [](pb::DepartureWindow* w) { w->set_latest(kDepart - 900); }},  // reversed
      {"latest", [](pb::DepartureWindow* w) { w->set_latest(0); }},              // unset
      {"step_s", [](pb::DepartureWindow* w) { w->set_step_s(0); }},
      {"step_s", [](pb::DepartureWindow* w) { w->set_step_s(-900); }},
      {"step_s", [](pb::DepartureWindow* w) { w->set_step_s(std::nan("")); }},
      {"at most 96", [](pb::DepartureWindow* w) { w->set_latest(kDepart + 24 * kHour); }},
      {"at most 96", [](pb::DepartureWindow* w) { w->set_step_s(60); }},
      {"earliest", [](pb::DepartureWindow* w) { w->set_earliest(1); }},
      {"disagree", [](pb::DepartureWindow* w) { w->set_earliest(kDepart + 60); }},
      {"minimize", [](pb::DepartureWindow* w) { w->set_minimize(static_cast<pb::Minimize>(7)); }},
  };
  for (const Bad& b : bad) {
    pb::PlanChargingRouteRequest req = testing::HamburgMunichWithoutWaits();
    pb::DepartureWindow* w = req.mutable_departure_window();
    w->set_latest(kDepart + 2 * kHour);
    b.set(w);
    INFO(b.says << ": " << w->DebugString());
    pb::PlanChargingRouteResponse resp;
    const grpc::Status s = Plan(r, req, &resp);
    CHECK(s.error_code() == grpc::StatusCode::INVALID_ARGUMENT);
    CHECK_THAT(s.error_message(), Catch::Contains(b.says));
  }
  for (double latest : {std::nan(""), std::numeric_limits<double>::infinity()}) {
    pb::PlanChargingRouteRequest req = testing::HamburgMunichWithoutWaits();
    req.mutable_departure_window()->set_latest(latest);
    pb::PlanChargingRouteResponse resp;
    CHECK(Plan(r, req, &resp).error_code() == grpc::StatusCode::INVALID_ARGUMENT);
  }
  // No window: one plan, no departure table, as before.
  pb::PlanChargingRouteResponse plain;
  REQUIRE(Plan(r, testing::HamburgMunichWithoutWaits(), &plain).ok());
  CHECK_FALSE(plain.has_departure());
}

TEST_CASE("Best departure over gRPC avoids a busy hour at the CSDB and equals each candidate alone",
          "[router_server][departure]") {
  EVR_REQUIRE_ROUTER_DATASET(path, "germany", "");
  Csdb csdb(path);
  InProcessRouter r(path, csdb.address);
  pb::PlanChargingRouteRequest req = WithWaits();
  pb::PlanChargingRouteResponse free_plan;
  REQUIRE(Plan(r, req, &free_plan).ok());
  REQUIRE(free_plan.stops_size() > 0);
  REQUIRE(free_plan.totals().waiting_s() == 0);
  FillStops(csdb, free_plan);

  pb::PlanChargingRouteResponse busy;
  REQUIRE(Plan(r, req, &busy).ok());
  CHECK(busy.totals().total_s() > free_plan.totals().total_s());

  for (pb::Minimize minimize : {pb::MINIMIZE_UNSPECIFIED, pb::MINIMIZE_ARRIVAL}) {
    INFO("minimize " << pb::Minimize_Name(minimize));
    pb::PlanChargingRouteRequest window_req = req;
    window_req.mutable_departure_window()->set_latest(kDepart + 2 * kHour);
    window_req.mutable_departure_window()->set_minimize(minimize);
    pb::PlanChargingRouteResponse resp;
    REQUIRE(Plan(r, window_req, &resp).ok());
    REQUIRE(resp.has_departure());
    const pb::DepartureChoice& d = resp.departure();
    REQUIRE(d.candidates_size() == 9);  // 2 h at the default 15 min
    CHECK(d.minimize() == (minimize == pb::MINIMIZE_ARRIVAL ? "arrival" : "total"));
    // Each candidate planned alone at its departure: the same numbers; the best by hand.
    int want_best = 0;
    for (int k = 0; k < d.candidates_size(); ++k) {
      const pb::DepartureCandidate& c = d.candidates(k);
      CHECK(c.departure_time() == kDepart + 900.0 * k);
      pb::PlanChargingRouteRequest alone = req;
      alone.set_departure_time(c.departure_time());
      pb::PlanChargingRouteResponse want;
      REQUIRE(Plan(r, alone, &want).ok());
      REQUIRE(c.reachable());
      CHECK(c.total_s() == Approx(want.totals().total_s()));
      CHECK(c.arrival_time() == Approx(want.totals().arrival_time()));
      CHECK(c.waiting_s() == Approx(want.totals().waiting_s()));
      const auto value = [&](const pb::DepartureCandidate& x) {
        return minimize == pb::MINIMIZE_ARRIVAL ? x.arrival_time() : x.total_s();
      };
      if (value(c) < value(d.candidates(want_best)) - 1e-3) want_best = k;
    }
    CHECK(d.best_index() == static_cast<uint32_t>(want_best));
    const pb::DepartureCandidate& best = d.candidates(static_cast<int>(d.best_index()));
    CHECK(d.best_departure_time() == best.departure_time());
    // The response's plan is the best candidate's; departure.earliest is leaving at once.
    CHECK(resp.legs(0).departure_time() == best.departure_time());
    CHECK(resp.totals().total_s() == Approx(best.total_s()));
    CHECK(d.earliest().totals().total_s() == Approx(busy.totals().total_s()));
    CHECK(d.earliest().stops_size() == busy.stops_size());
    CHECK(d.waiting_saved_s() == Approx(d.candidates(0).waiting_s() - best.waiting_s()));
    if (minimize != pb::MINIMIZE_ARRIVAL) {
      // An hour later the stations are free again: the best leaves later and spends less time.
      CHECK(best.departure_time() > kDepart);
      CHECK(best.total_s() < d.candidates(0).total_s());
      CHECK(best.total_s() == Approx(free_plan.totals().total_s()));
    }
  }

  // Candidates follow the step; latest == earliest is one candidate, the plan at departure_time.
  pb::PlanChargingRouteRequest step_req = req;
  step_req.mutable_departure_window()->set_latest(kDepart + 2 * kHour);
  step_req.mutable_departure_window()->set_step_s(1800);
  pb::PlanChargingRouteResponse stepped;
  REQUIRE(Plan(r, step_req, &stepped).ok());
  CHECK(stepped.departure().candidates_size() == 5);
  step_req.mutable_departure_window()->set_latest(kDepart);
  pb::PlanChargingRouteResponse one;
  REQUIRE(Plan(r, step_req, &one).ok());
  REQUIRE(one.departure().candidates_size() == 1);
  CHECK(one.totals().total_s() == Approx(busy.totals().total_s()));
}

}  // namespace
}  // namespace evr::server
