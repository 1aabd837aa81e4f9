#ifndef EVROUTE_SERVER_ROUTER_DEPART_H_
#define EVROUTE_SERVER_ROUTER_DEPART_H_

// PlanChargingRoute's best departure (issue #18 item 7) between proto and core: the window's
// checks, the plan(s) it takes and the response's table. The core chooses
// (router/planner/plan_departure.h).
#include <optional>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "proto/router.pb.h"
#include "router/planner/plan_departure.h"
#include "router/planner/planner.h"

namespace evr::server {

namespace routerpb = ::evr::router::v1;

// The request's departure window; nullopt when departure_window is unset (one plan, as before).
// `departure_s` is the plan's departure as resolved (departure_time, or now for 0): the window's
// earliest when that is 0. INVALID_ARGUMENT naming the field for times outside the epoch range,
// a departure_time that disagrees with earliest, latest before earliest, step_s <= 0 or more
// than kMaxDepartureCandidates candidates, an unknown minimize.
absl::StatusOr<std::optional<DepartureWindow>> ToDepartureWindow(const routerpb::PlanChargingRouteRequest& req,
                                                                 double departure_s);

// Without a window PlanTrip, as before; with one PlanBestDeparture, its choice in `choice` and
// its best plan returned.
absl::StatusOr<Plan> PlanDepartures(Planner& planner, const PlanRequest& request, const WaitingOracle& oracle,
                                    const std::optional<DepartureWindow>& window,
                                    std::optional<DepartureChoice>* choice);

// The table, the best candidate and the waiting saved (not the earliest plan's legs and stops).
void FillDepartureChoice(const DepartureChoice& choice, DepartureObjective minimize, routerpb::DepartureChoice* out);

}  // namespace evr::server

#endif  // EVROUTE_SERVER_ROUTER_DEPART_H_
