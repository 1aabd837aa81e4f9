#include "router/planner/plan_departure.h"

#include <cmath>
#include <utility>

#include "absl/strings/str_cat.h"

namespace evr {
namespace {

// A candidate this close to latest_s still counts: a window of 2 h at 15 min must have 9 whatever
// the floating-point sums do.
constexpr double kEdgeToleranceS = 1e-3;
// A later candidate must be better by more than this to win, so that equal plans (zero waits) keep
// the earliest departure rather than one that differs in the last bits of its sums.
constexpr double kTieToleranceS = 1e-3;

double Objective(const DepartureCandidate& c, DepartureObjective minimize) {
  return minimize == DepartureObjective::kArrival ? c.arrival_s : c.total_s;
}

void AddStats(const PlanStats& s, PlanStats* sum) {
  sum->expanded += s.expanded;
  sum->pareto_queries += s.pareto_queries;
  sum->exact_evaluations += s.exact_evaluations;
  sum->routes_considered += s.routes_considered;
  sum->oracle_queries += s.oracle_queries;
  sum->oracle_batches += s.oracle_batches;
}

}  // namespace

absl::Status CheckDepartureWindow(const DepartureWindow& w) {
  if (!std::isfinite(w.earliest_s) || !std::isfinite(w.latest_s)) {
    return absl::InvalidArgumentError(
        absl::StrCat("departure_window: earliest and latest must be finite, got ", w.earliest_s, " and ", w.latest_s));
  }
  if (!(w.latest_s >= w.earliest_s)) {
    return absl::InvalidArgumentError(absl::StrCat("departure_window.latest (", w.latest_s,
                                                   ") is before its earliest departure (", w.earliest_s, ")"));
  }
  if (!(w.step_s > 0) || !std::isfinite(w.step_s)) {
    return absl::InvalidArgumentError(
        absl::StrCat("departure_window.step_s must be > 0 s (unset: 900), got ", w.step_s));
  }
  const double count = std::floor((w.latest_s - w.earliest_s + kEdgeToleranceS) / w.step_s) + 1;
  if (count > static_cast<double>(kMaxDepartureCandidates)) {
    return absl::InvalidArgumentError(absl::StrCat(
        "departure_window has ", count, " candidate departures (latest - earliest = ", w.latest_s - w.earliest_s,
        " s at step_s ", w.step_s, " s); at most ", kMaxDepartureCandidates,
        " are accepted: shorten the window or lengthen the step"));
  }
  return absl::OkStatus();
}

std::vector<double> DepartureTimes(const DepartureWindow& w) {
  std::vector<double> times;
  if (!CheckDepartureWindow(w).ok()) return times;
  // By index, not by summing steps, so that rounding does not accumulate.
  for (size_t k = 0; k < kMaxDepartureCandidates; ++k) {
    const double t = w.earliest_s + static_cast<double>(k) * w.step_s;
    if (t > w.latest_s + kEdgeToleranceS) break;
    times.push_back(t);
  }
  return times;
}

absl::StatusOr<DepartureChoice> PlanBestDeparture(Planner& planner, const PlanRequest& request,
                                                  const WaitingOracle& oracle, const DepartureWindow& window) {
  if (absl::Status s = CheckDepartureWindow(window); !s.ok()) return s;
  DepartureChoice choice;
  PlanRequest req = request;
  req.alternatives = 0;  // only the winner's are wanted: planned once it is known
  bool any_reachable = false;
  PlanStats work;
  for (double t : DepartureTimes(window)) {
    if (req.interrupt != nullptr) {
      if (absl::Status s = req.interrupt->Check(); !s.ok()) return s;
    }
    req.departure_s = t;
    absl::StatusOr<Plan> plan = planner.PlanTrip(req, oracle);
    if (!plan.ok()) return plan.status();
    AddStats(plan->stats, &work);
    DepartureCandidate c;
    c.departure_s = t;
    c.reachable = plan->status == PlanStatus::kOk;
    if (c.reachable) {
      c.arrival_s = plan->arrival_s;
      c.total_s = plan->total_s;
      c.waiting_s = plan->waiting_s;
    }
    const bool first = choice.candidates.empty();
    const bool better =
        c.reachable &&
        (!any_reachable ||
         Objective(c, window.minimize) < Objective(choice.candidates[choice.best], window.minimize) - kTieToleranceS);
    choice.candidates.push_back(c);
    if (first) choice.earliest_plan = *plan;
    if (better) {
      choice.best = choice.candidates.size() - 1;
      any_reachable = true;
      choice.best_plan = *std::move(plan);
    }
  }
  if (!any_reachable) {
    choice.best_plan = choice.earliest_plan;
  } else if (request.alternatives > 0) {
    req.alternatives = request.alternatives;
    req.departure_s = choice.candidates[choice.best].departure_s;
    absl::StatusOr<Plan> plan = planner.PlanTrip(req, oracle);
    if (!plan.ok()) return plan.status();
    AddStats(plan->stats, &work);
    choice.best_plan = *std::move(plan);
  }
  choice.best_plan.stats = work;
  return choice;
}

}  // namespace evr
