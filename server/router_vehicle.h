#ifndef EVROUTE_SERVER_ROUTER_VEHICLE_H_
#define EVROUTE_SERVER_ROUTER_VEHICLE_H_

// The request's car and strategy between proto and core, with their range checks: only
// translation, for every router RPC that takes a vehicle.
#include "absl/status/statusor.h"
#include "proto/router.pb.h"
#include "router/model/energy_model.h"
#include "router/model/vehicle.h"
#include "router/planner/planner.h"

namespace evr::server {

namespace routerpb = ::evr::router::v1;

// INVALID_ARGUMENT for a strategy this build does not know; unspecified is adaptive.
absl::StatusOr<Strategy> ToStrategy(routerpb::Strategy s);

// The car of the request: its preset or generic car, then every field it sets, each range-checked
// (INVALID_ARGUMENT naming the field). Its energies come from the data set's precomputed arcs,
// Pareto sets and CHs, which evr-prepare computed with `dataset_energy`: coefficients that differ
// from those would be silently ignored, so they are INVALID_ARGUMENT; equal ones are accepted.
absl::StatusOr<Vehicle> ToVehicle(const routerpb::Vehicle& v, const PaperEnergyModel& dataset_energy);

void SetCoefficients(const PaperEnergyModel& m, routerpb::EnergyCoefficients* out);

}  // namespace evr::server

#endif  // EVROUTE_SERVER_ROUTER_VEHICLE_H_
