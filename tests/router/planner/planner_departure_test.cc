// Best departure (issue #18 item 7) in the planner core: candidates by the step, the window's
// checks, and the choice against planning every candidate separately with a scripted oracle.
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "router/network/speed_levels.h"
#include "router/planner/plan_departure.h"
#include "router/planner/planner.h"
#include "tests/map_fixtures.h"
#include "tests/routing_fixture.h"

namespace evr {
namespace {

constexpr double kDay = 1'641'168'000;  // Monday 2022-01-03 00:00 UTC
constexpr double kHour = 3600;

// Every station is busy from 8 to 9 h: an arrival then waits until 9 h; free at any other time.
class BusyHourOracle final : public WaitingOracle {
 public:
  void ExpectedWait(std::span<const WaitQuery> queries, std::span<double> wait_s) const override {
    for (size_t i = 0; i < queries.size(); ++i) {
      const double t = queries[i].arrival_s;
      wait_s[i] = t >= kDay + 8 * kHour && t < kDay + 9 * kHour ? kDay + 9 * kHour - t : 0;
    }
  }
};

struct LineTrip {
  std::unique_ptr<testing::PreparedRouting> f;
  PlanRequest req;
};

LineTrip MakeTrip() {
  // The motorway line with one 2-point 50 kW station at 8.5: a 9 kWh car must charge there.
  static const RoadNetwork network = testing::MotorwayLine({{"b", "", "", {49.001, 8.5}, 2, 50}});
  LineTrip t;
  t.f = testing::PrepareRouting(network, SpeedLevelCaps(*BuiltinProfile("autobahn")), "departure_line");
  REQUIRE(t.f != nullptr);
  const RoadNetworkView& n = t.f->data.network;
  t.req.origin = testing::RoadNodeNear(n, {49.0, 8.0});
  t.req.destination = testing::RoadNodeNear(n, {49.0, 9.0});
  t.req.vehicle = GenericVehicle(9);
  t.req.strategy = Strategy::kAdaptive;
  t.req.with_paths = true;
  return t;
}

DepartureWindow Window(double earliest_h, double latest_h, double step_s, DepartureObjective minimize) {
  return {kDay + earliest_h * kHour, kDay + latest_h * kHour, step_s, minimize};
}

TEST_CASE("Best departure: candidates follow the step, bad windows are INVALID_ARGUMENT", "[planner][departure]") {
  CHECK(DepartureTimes(Window(8, 10, 900, DepartureObjective::kTotal)).size() == 9);
  CHECK(DepartureTimes(Window(8, 10, 7 * 60, DepartureObjective::kTotal)).size() == 18);  // 120 / 7 = 17.1
  CHECK(DepartureTimes(Window(8, 10, 2 * kHour, DepartureObjective::kTotal)).size() == 2);
  CHECK(DepartureTimes(Window(8, 10, 3 * kHour, DepartureObjective::kTotal)).size() == 1);
  CHECK(DepartureTimes(Window(8, 8, 900, DepartureObjective::kTotal)).size() == 1);
  // A whole window of a third of a step: rounding must not lose the last candidate.
  const std::vector<double> thirds = DepartureTimes({0.1, 0.1 + 3 * 0.1, 0.1, DepartureObjective::kTotal});
  CHECK(thirds.size() == 4);
  const std::vector<double> times = DepartureTimes(Window(8, 10, 900, DepartureObjective::kTotal));
  for (size_t k = 0; k < times.size(); ++k) CHECK(times[k] == kDay + 8 * kHour + 900.0 * static_cast<double>(k));
  CHECK(DepartureTimes(Window(0, 23.75, 900, DepartureObjective::kTotal)).size() == kMaxDepartureCandidates);

  const double nan = std::nan(""), inf = std::numeric_limits<double>::infinity();
  struct Bad {
    DepartureWindow window;
    const char* says;
  };
  const Bad bad[] = {{Window(10, 8, 900, DepartureObjective::kTotal), "latest"},
                     {Window(8, 10, 0, DepartureObjective::kTotal), "step_s"},
                     {Window(8, 10, -900, DepartureObjective::kTotal), "step_s"},
                     {Window(8, 10, nan, DepartureObjective::kTotal), "step_s"},
                     {Window(8, 10, inf, DepartureObjective::kTotal), "step_s"},
                     {{nan, kDay, 900, DepartureObjective::kTotal}, "finite"},
                     {{kDay, inf, 900, DepartureObjective::kTotal}, "finite"},
                     {Window(0, 24, 900, DepartureObjective::kTotal), "at most 96"},
                     {Window(0, 10, 60, DepartureObjective::kTotal), "at most 96"}};
  for (const Bad& b : bad) {
    INFO(b.window.earliest_s << " .. " << b.window.latest_s << " step " << b.window.step_s);
    const absl::Status s = CheckDepartureWindow(b.window);
    CHECK(s.code() == absl::StatusCode::kInvalidArgument);
    CHECK_THAT(std::string(s.message()), Catch::Contains(b.says));
    CHECK(DepartureTimes(b.window).empty());
  }
}

TEST_CASE("Best departure avoids the busy hour and equals planning every candidate alone", "[planner][departure]") {
  LineTrip t = MakeTrip();
  Planner planner(t.f->data), slow(t.f->data);
  const BusyHourOracle oracle;
  for (DepartureObjective minimize : {DepartureObjective::kTotal, DepartureObjective::kArrival}) {
    INFO((minimize == DepartureObjective::kTotal ? "total" : "arrival"));
    // A -> B takes ~17 min at 130 km/h: leaving at 7:50 reaches the station at ~8:07, in the busy
    // hour, and so does every candidate up to 8:35; 8:50 reaches it after 9 h.
    const double earliest_h = 7 + 50.0 / 60;
    const DepartureWindow window = Window(earliest_h, earliest_h + 2, 900, minimize);
    absl::StatusOr<DepartureChoice> choice = PlanBestDeparture(planner, t.req, oracle, window);
    REQUIRE(choice.ok());
    REQUIRE(choice->candidates.size() == 9);
    // Each candidate alone, and the best by hand: the least objective, the earliest of equals.
    size_t want_best = 0;
    double want_value = HUGE_VAL;
    for (size_t k = 0; k < choice->candidates.size(); ++k) {
      const DepartureCandidate& c = choice->candidates[k];
      PlanRequest alone = t.req;
      alone.departure_s = window.earliest_s + 900.0 * static_cast<double>(k);
      absl::StatusOr<Plan> plan = slow.PlanTrip(alone, oracle);
      REQUIRE(plan.ok());
      REQUIRE(plan->status == PlanStatus::kOk);
      REQUIRE(plan->stops.size() == 1);
      CHECK(c.departure_s == alone.departure_s);
      CHECK(c.reachable);
      CHECK(c.arrival_s == plan->arrival_s);
      CHECK(c.total_s == plan->total_s);
      CHECK(c.waiting_s == plan->waiting_s);
      const double value = minimize == DepartureObjective::kTotal ? plan->total_s : plan->arrival_s;
      if (value < want_value - 1e-3) want_value = value, want_best = k;
    }
    CHECK(choice->best == want_best);
    const DepartureCandidate& best = choice->candidates[choice->best];
    CHECK(choice->best_plan.arrival_s == best.arrival_s);
    CHECK(choice->best_plan.legs.front().departure_s == best.departure_s);
    CHECK(choice->earliest_plan.legs.front().departure_s == window.earliest_s);
    CHECK(choice->earliest_plan.total_s == choice->candidates[0].total_s);
    CHECK(choice->candidates[0].waiting_s > 0);
    if (minimize == DepartureObjective::kTotal) {
      CHECK(best.total_s <= choice->candidates[0].total_s);
      CHECK(best.waiting_s == 0);
      const double stop_arrival = choice->best_plan.stops[0].arrival_s;
      CHECK((stop_arrival < kDay + 8 * kHour || stop_arrival >= kDay + 9 * kHour));
      CHECK(best.departure_s > window.earliest_s);
    } else {
      for (const DepartureCandidate& c : choice->candidates) CHECK(best.arrival_s <= c.arrival_s + 1e-3);
    }
  }
}

TEST_CASE("Best departure without waits keeps the earliest; alternatives come with the best", "[planner][departure]") {
  LineTrip t = MakeTrip();
  Planner planner(t.f->data);
  absl::StatusOr<DepartureChoice> flat =
      PlanBestDeparture(planner, t.req, ZeroOracle(), Window(8, 10, 1800, DepartureObjective::kTotal));
  REQUIRE(flat.ok());
  REQUIRE(flat->candidates.size() == 5);
  CHECK(flat->best == 0);
  for (const DepartureCandidate& c : flat->candidates) CHECK(c.total_s == Approx(flat->candidates[0].total_s));

  // The main plan at the best departure is the same with alternatives asked; they come along.
  PlanRequest with = t.req;
  with.alternatives = 2;
  const DepartureWindow window = Window(7.75, 9.75, 900, DepartureObjective::kTotal);
  absl::StatusOr<DepartureChoice> plain = PlanBestDeparture(planner, t.req, BusyHourOracle(), window);
  absl::StatusOr<DepartureChoice> alt = PlanBestDeparture(planner, with, BusyHourOracle(), window);
  REQUIRE(plain.ok());
  REQUIRE(alt.ok());
  CHECK(alt->best == plain->best);
  CHECK(alt->best_plan.total_s == plain->best_plan.total_s);
  CHECK(plain->best_plan.alternatives.empty());
  CHECK(alt->earliest_plan.alternatives.empty());

  // An unreachable trip (a 1 kWh car) is unreachable at every candidate.
  PlanRequest tiny = t.req;
  tiny.vehicle = GenericVehicle(1);
  absl::StatusOr<DepartureChoice> none = PlanBestDeparture(planner, tiny, ZeroOracle(), window);
  REQUIRE(none.ok());
  CHECK(none->best_plan.status == PlanStatus::kUnreachable);
  for (const DepartureCandidate& c : none->candidates) CHECK_FALSE(c.reachable);
  // A bad window is the window's error.
  CHECK(
      PlanBestDeparture(planner, t.req, ZeroOracle(), Window(10, 8, 900, DepartureObjective::kTotal)).status().code() ==
      absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace evr
