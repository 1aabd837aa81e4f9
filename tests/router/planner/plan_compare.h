#ifndef EVROUTE_TESTS_ROUTER_PLANNER_PLAN_COMPARE_H_
#define EVROUTE_TESTS_ROUTER_PLANNER_PLAN_COMPARE_H_

// What the planner tests that compare two ways of planning share: an oracle whose waits are no
// lower bounds, every strategy, random trips, and a bit-for-bit plan comparison.

#include <cstdint>
#include <random>
#include <span>

#include <catch2/catch.hpp>

#include "absl/status/statusor.h"
#include "router/planner/planner.h"

namespace evr::testing {

// Waits that depend on station and arrival time, so that estimates are no lower bounds.
class HashOracle final : public WaitingOracle {
 public:
  void ExpectedWait(std::span<const WaitQuery> queries, std::span<double> wait_s) const override {
    for (size_t i = 0; i < queries.size(); ++i) {
      wait_s[i] =
          static_cast<double>((queries[i].station * 7919u + static_cast<uint32_t>(queries[i].arrival_s) / 600) % 5) *
          300;
    }
  }
  bool AnswersLocally() const override { return true; }
};

// Same stops, same charging, same times: == on doubles, since both searches do the same arithmetic.
inline void CheckSamePlan(const absl::StatusOr<Plan>& a, const absl::StatusOr<Plan>& b) {
  REQUIRE(a.ok());
  REQUIRE(b.ok());
  REQUIRE(a->status == b->status);
  REQUIRE(a->stops.size() == b->stops.size());
  for (size_t i = 0; i < a->stops.size(); ++i) {
    CHECK(a->stops[i].station == b->stops[i].station);
    CHECK(a->stops[i].charge_s == b->stops[i].charge_s);
    CHECK(a->stops[i].soc_out == b->stops[i].soc_out);
    CHECK(a->stops[i].wait_s == b->stops[i].wait_s);
  }
  REQUIRE(a->legs.size() == b->legs.size());
  for (size_t i = 0; i < a->legs.size(); ++i) CHECK(a->legs[i].cost == b->legs[i].cost);
  CHECK(a->total_s == b->total_s);
}

inline constexpr Strategy kStrategies[] = {Strategy::kAdaptive,   Strategy::kMinCharge, Strategy::kCharge80,
                                           Strategy::kFullCharge, Strategy::kFastest,   Strategy::kEconomic};

// A trip between two random nodes of a network of `node_count` nodes, leaving at a random time of
// day with a battery of min_kwh..max_kwh (drawn in that order, so a seed gives the same trips).
inline PlanRequest RandomTrip(std::mt19937& rng, uint32_t node_count, double min_kwh, double max_kwh) {
  std::uniform_int_distribution<uint32_t> node(0, node_count - 1);
  std::uniform_real_distribution<double> battery(min_kwh, max_kwh), start(0, 86400);
  PlanRequest req;
  req.origin = node(rng);
  req.destination = node(rng);
  req.departure_s = start(rng);
  req.vehicle = GenericVehicle(battery(rng));
  return req;
}

}  // namespace evr::testing

#endif  // EVROUTE_TESTS_ROUTER_PLANNER_PLAN_COMPARE_H_
