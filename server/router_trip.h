#ifndef EVROUTE_SERVER_ROUTER_TRIP_H_
#define EVROUTE_SERVER_ROUTER_TRIP_H_

// The trip options of PlanChargingRoute (issue #18) between proto and core: their range checks
// and what the response shows of them. Only translation; the planner does the planning.
#include "absl/status/status.h"
#include "proto/router.pb.h"
#include "router/model/vehicle.h"

namespace evr::server {

namespace routerpb = ::evr::router::v1;

// INVALID_ARGUMENT naming the field for a vehicle's SOC targets and consumption extras out of
// range (NaN and infinity included): min_arrival_soc, min_charger_arrival_soc in [0, 1];
// aux_power_kw in [0, kMaxAuxPowerKw]; consumption_factor in (0, kMaxConsumptionFactor].
absl::Status CheckTripVehicleRanges(const routerpb::Vehicle& v);

// The same for the request's own: stop_overhead_s in [0, kMaxStopOverheadS], at most kMaxVias
// vias, each dwell_s in [0, kMaxDwellS]. The vias' points are resolved by the service.
absl::Status CheckTripRequestRanges(const routerpb::PlanChargingRouteRequest& req);

// The path's per-node energies are B(v)'s; with the car's consumption extras the leg's total is
// f E + a T, and so must every node's be (T the time to that node).
void AdjustNodeEnergies(const Vehicle& car, routerpb::Route* route);

}  // namespace evr::server

#endif  // EVROUTE_SERVER_ROUTER_TRIP_H_
