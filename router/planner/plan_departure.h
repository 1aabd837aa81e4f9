#ifndef EVROUTE_ROUTER_PLANNER_PLAN_DEPARTURE_H_
#define EVROUTE_ROUTER_PLANNER_PLAN_DEPARTURE_H_

// Best departure (issue #18 item 7): the same trip planned at every candidate departure of a
// window, each with the oracle's waits for the arrivals that departure implies, and the best of
// them by arrival or by total time (docs/planner.md "Best departure").
#include <cstddef>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "router/planner/planner.h"

namespace evr {

enum class DepartureObjective {
  kTotal,    // least driving + waiting + charging (+ overheads, dwells): arrival - departure
  kArrival,  // earliest arrival
};

struct DepartureWindow {
  double earliest_s = 0;  // epoch seconds; the first candidate
  double latest_s = 0;    // epoch seconds, >= earliest_s; the last candidate is at most this
  double step_s = 900;    // candidates earliest_s + k * step_s; > 0
  DepartureObjective minimize = DepartureObjective::kTotal;
};

// Each candidate is a whole plan, so their count is capped: 96 is a day at 15 minutes (00:00 to
// 23:45).
inline constexpr size_t kMaxDepartureCandidates = 96;

// InvalidArgument (naming the field) for a non-finite time, latest_s before earliest_s, a step
// that is not > 0 or a window with more than kMaxDepartureCandidates candidates.
absl::Status CheckDepartureWindow(const DepartureWindow& window);

// earliest_s, earliest_s + step_s, ... up to latest_s (a candidate within a millisecond of it
// counts, so that 2 h at 15 min is 9 candidates whatever the rounding). Window checked first.
std::vector<double> DepartureTimes(const DepartureWindow& window);

struct DepartureCandidate {
  double departure_s = 0;
  bool reachable = false;  // false: the plan at this departure is kUnreachable (the rest is 0)
  double arrival_s = 0;
  double total_s = 0;
  double waiting_s = 0;
};

struct DepartureChoice {
  std::vector<DepartureCandidate> candidates;  // in departure order
  size_t best = 0;                             // index into candidates; ties go to the earlier departure
  Plan best_plan;                              // with the request's alternatives; its stats sum every plan made
  Plan earliest_plan;                          // candidates[0]'s (without alternatives); may be kUnreachable
};

// Plans `request` (its departure_s replaced) at every DepartureTimes(window), in order, with the
// same oracle: a shared oracle answers each candidate for the arrivals it implies. The request's
// alternatives are planned for the best candidate only, once more at its departure. Errors: the
// window's, and the first plan's error (an interrupt stops between candidates too). When no
// candidate is reachable, best_plan is the earliest's kUnreachable plan.
absl::StatusOr<DepartureChoice> PlanBestDeparture(Planner& planner, const PlanRequest& request,
                                                  const WaitingOracle& oracle, const DepartureWindow& window);

}  // namespace evr

#endif  // EVROUTE_ROUTER_PLANNER_PLAN_DEPARTURE_H_
