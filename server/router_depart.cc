#include "server/router_depart.h"

#include <utility>

#include "absl/strings/str_cat.h"
#include "server/input_limits.h"

namespace evr::server {

absl::StatusOr<std::optional<DepartureWindow>> ToDepartureWindow(const routerpb::PlanChargingRouteRequest& req,
                                                                 double departure_s) {
  if (!req.has_departure_window()) return std::nullopt;
  const routerpb::DepartureWindow& in = req.departure_window();
  DepartureWindow w;
  w.earliest_s = departure_s;
  if (in.earliest() != 0) {
    if (absl::Status s = CheckEpoch(in.earliest(), "departure_window.earliest (0: departure_time)"); !s.ok()) return s;
    if (req.departure_time() != 0 && req.departure_time() != in.earliest()) {
      return absl::InvalidArgumentError(absl::StrCat("departure_time (", req.departure_time(),
                                                     ") and departure_window.earliest (", in.earliest(),
                                                     ") disagree: set one of them, or both to the same time"));
    }
    w.earliest_s = in.earliest();
  }
  if (absl::Status s = CheckEpoch(in.latest(), "departure_window.latest (required)"); !s.ok()) return s;
  w.latest_s = in.latest();
  if (in.has_step_s()) w.step_s = in.step_s();
  switch (in.minimize()) {
    case routerpb::MINIMIZE_UNSPECIFIED:
    case routerpb::MINIMIZE_TOTAL:
      w.minimize = DepartureObjective::kTotal;
      break;
    case routerpb::MINIMIZE_ARRIVAL:
      w.minimize = DepartureObjective::kArrival;
      break;
    default:
      return absl::InvalidArgumentError(
          absl::StrCat("unknown departure_window.minimize ", static_cast<int>(in.minimize())));
  }
  if (absl::Status s = CheckDepartureWindow(w); !s.ok()) return s;
  return w;
}

absl::StatusOr<Plan> PlanDepartures(Planner& planner, const PlanRequest& request, const WaitingOracle& oracle,
                                    const std::optional<DepartureWindow>& window,
                                    std::optional<DepartureChoice>* choice) {
  choice->reset();
  if (!window) return planner.PlanTrip(request, oracle);
  absl::StatusOr<DepartureChoice> chosen = PlanBestDeparture(planner, request, oracle, *window);
  if (!chosen.ok()) return chosen.status();
  Plan best = std::move(chosen->best_plan);
  *choice = *std::move(chosen);
  return best;
}

void FillDepartureChoice(const DepartureChoice& choice, DepartureObjective minimize, routerpb::DepartureChoice* out) {
  for (const DepartureCandidate& c : choice.candidates) {
    routerpb::DepartureCandidate* row = out->add_candidates();
    row->set_departure_time(c.departure_s);
    row->set_reachable(c.reachable);
    row->set_arrival_time(c.arrival_s);
    row->set_total_s(c.total_s);
    row->set_waiting_s(c.waiting_s);
  }
  out->set_best_index(static_cast<uint32_t>(choice.best));
  out->set_best_departure_time(choice.candidates[choice.best].departure_s);
  out->set_minimize(minimize == DepartureObjective::kArrival ? "arrival" : "total");
  out->set_waiting_saved_s(choice.candidates.front().waiting_s - choice.candidates[choice.best].waiting_s);
}

}  // namespace evr::server
