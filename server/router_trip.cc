#include "server/router_trip.h"

#include "absl/strings/str_cat.h"
#include "server/input_limits.h"

namespace evr::server {

// Every check is written so that NaN fails it.
absl::Status CheckTripVehicleRanges(const routerpb::Vehicle& v) {
  if (v.has_min_arrival_soc() && !(v.min_arrival_soc() >= 0 && v.min_arrival_soc() <= 1)) {
    return absl::InvalidArgumentError(
        absl::StrCat("vehicle.min_arrival_soc must be in [0, 1] (unset: 0), got ", v.min_arrival_soc()));
  }
  if (v.has_min_charger_arrival_soc() && !(v.min_charger_arrival_soc() >= 0 && v.min_charger_arrival_soc() <= 1)) {
    return absl::InvalidArgumentError(absl::StrCat("vehicle.min_charger_arrival_soc must be in [0, 1] (unset: 0), got ",
                                                   v.min_charger_arrival_soc()));
  }
  if (v.has_aux_power_kw() && !(v.aux_power_kw() >= 0 && v.aux_power_kw() <= kMaxAuxPowerKw)) {
    return absl::InvalidArgumentError(absl::StrCat("vehicle.aux_power_kw must be in [0, ", kMaxAuxPowerKw,
                                                   "] kW (unset: 0), got ", v.aux_power_kw()));
  }
  if (v.has_consumption_factor() && !(v.consumption_factor() > 0 && v.consumption_factor() <= kMaxConsumptionFactor)) {
    return absl::InvalidArgumentError(absl::StrCat("vehicle.consumption_factor must be in (0, ", kMaxConsumptionFactor,
                                                   "] (unset: 1), got ", v.consumption_factor()));
  }
  return absl::OkStatus();
}

absl::Status CheckTripRequestRanges(const routerpb::PlanChargingRouteRequest& req) {
  if (!(req.stop_overhead_s() >= 0 && req.stop_overhead_s() <= kMaxStopOverheadS)) {
    return absl::InvalidArgumentError(
        absl::StrCat("stop_overhead_s must be in [0, ", kMaxStopOverheadS, "] s, got ", req.stop_overhead_s()));
  }
  if (req.alternatives() > kMaxAlternatives) {
    return absl::InvalidArgumentError(
        absl::StrCat("alternatives must be at most ", kMaxAlternatives, ", got ", req.alternatives()));
  }
  if (static_cast<size_t>(req.vias_size()) > kMaxVias) {
    return absl::InvalidArgumentError(
        absl::StrCat("vias has ", req.vias_size(), " entries; at most ", kMaxVias, " are accepted"));
  }
  for (int i = 0; i < req.vias_size(); ++i) {
    const double dwell = req.vias(i).dwell_s();
    if (!(dwell >= 0 && dwell <= kMaxDwellS)) {
      return absl::InvalidArgumentError(
          absl::StrCat("vias[", i, "].dwell_s must be in [0, ", kMaxDwellS, "] s, got ", dwell));
    }
  }
  return absl::OkStatus();
}

void AdjustNodeEnergies(const Vehicle& car, routerpb::Route* route) {
  for (int i = 0; i < route->node_energy_kwh_size() && i < route->node_time_s_size(); ++i) {
    route->set_node_energy_kwh(
        i, car.consumption_factor * route->node_energy_kwh(i) + car.aux_power_kw * route->node_time_s(i) / 3600.0);
  }
}

}  // namespace evr::server
