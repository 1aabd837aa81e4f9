#ifndef EVROUTE_ROUTER_MODEL_VEHICLE_H_
#define EVROUTE_ROUTER_MODEL_VEHICLE_H_

#include <algorithm>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "router/base/connectors.h"
#include "router/model/energy_model.h"

namespace evr {

// How the charger drives the battery below the phase switch (SOC 0.8) of the paper's model;
// above it both protocols are constant voltage. CP-CV is the default because it matched the
// paper's measurements within +-2 % (CC-CV was more than 10 % off at the start of a charge).
enum class ChargingProtocol { kCpCv, kCcCv };

// "cp-cv" / "cc-cv".
absl::string_view ChargingProtocolName(ChargingProtocol protocol);
// Accepts "cp-cv", "cpcv", "cc-cv", "cccv" in any case.
absl::StatusOr<ChargingProtocol> ParseChargingProtocol(absl::string_view name);

// One electric vehicle as the planner sees it. A plain value: copy it freely, check it with
// ValidateVehicle before use (ChargingModel::Create does).
struct Vehicle {
  // The paper terminates charging at SOC 0.99: in the CV phase the current falls linearly to zero
  // at SOC 1, so the gap to 1 only shrinks by a constant factor per second and 1 is never reached.
  static constexpr double kPaperEndSoc = 0.99;
  // No cap of the car's own: the station's power is used as is (the paper's generic cars).
  static constexpr double kUncappedKw = std::numeric_limits<double>::infinity();

  std::string name;
  // Usable capacity in kWh: the energy between SOC 0 and SOC 1.
  double battery_kwh = 40.0;
  // Consumption per km at a speed; the paper's B(v) unless coefficients are changed.
  PaperEnergyModel energy_model;
  // The most the car accepts (kW, DC). The charge power is min(station, this); +infinity: no cap.
  double max_charge_kw = kUncappedKw;
  ChargingProtocol protocol = ChargingProtocol::kCpCv;
  // SOC at departure. The paper does not say; we start full, as after a night at home.
  double initial_soc = 1.0;
  // Minimum SOC on arrival anywhere (station or destination): a reserve the planner keeps.
  double reserve_soc = 0.0;
  // Charging stops here; see kPaperEndSoc. Also the most any stop may charge to.
  double end_soc = kPaperEndSoc;
  // Minimum SOC on arrival at the destination and at a charging station, on top of reserve_soc
  // (the larger of the two holds). 0: only the reserve, as before.
  double min_arrival_soc = 0.0;
  double min_charger_arrival_soc = 0.0;
  // Consumption extras on top of B(v) (docs/models.md "Consumption extras"): a route with B(v)
  // energy E and driving time T uses consumption_factor * E + aux_power_kw * T. The defaults
  // (1, 0 kW) are the paper's model exactly.
  double aux_power_kw = 0.0;
  double consumption_factor = 1.0;
  // The connectors the car takes (issue #18 "Plugs"); kAnyConnector (default): every charge
  // point, the paper's model. A station is a stop only if one of its points fits.
  ConnectorMask connectors = kAnyConnector;
  // Caps in kW on the power of an AC point (Type 2, Type 1, Schuko, CEE, other) and of a DC
  // point (CCS, CHAdeMO, Tesla), on top of max_charge_kw; +infinity (default): none. A point
  // whose connectors are unknown gets the larger of the two.
  double max_ac_kw = kUncappedKw;
  double max_dc_kw = kUncappedKw;

  const EnergyModel& energy() const { return energy_model; }
  // Energy <-> SOC for this battery (no charging or driving losses beyond the models).
  double SocOfKwh(double kwh) const { return kwh / battery_kwh; }
  double KwhOfSoc(double soc) const { return soc * battery_kwh; }
  // Energy available for driving from `soc` down to the reserve (0 when already below it).
  double UsableKwh(double soc) const { return soc > reserve_soc ? (soc - reserve_soc) * battery_kwh : 0.0; }
  // The least SOC the car may arrive with at a station (true) or the destination (false).
  double ArrivalFloorSoc(bool at_station) const {
    return std::max(reserve_soc, at_station ? min_charger_arrival_soc : min_arrival_soc);
  }
  // True when aux_power_kw or consumption_factor change B(v)'s energies.
  bool HasConsumptionExtras() const { return aux_power_kw != 0.0 || consumption_factor != 1.0; }
  // True when every charge point fits at its own power: no connectors listed and no AC/DC caps
  // (the paper's model; the planner then uses each station's max_kw as before).
  bool TakesEveryPoint() const {
    return connectors == kAnyConnector && max_ac_kw == kUncappedKw && max_dc_kw == kUncappedKw;
  }
  // The power (kW, before max_charge_kw) the car charges at on a point with `point_connectors`
  // of `point_kw`, or a negative number when the point does not fit.
  double PointKw(ConnectorMask point_connectors, double point_kw) const;
  // A route's energy in mWh with the extras: consumption_factor * energy + aux_power_kw * time,
  // rounded to the nearest mWh (1 kW for 1 ms is 1/3.6 mWh). Monotone in both arguments.
  uint64_t AdjustedEnergyMwh(uint64_t energy_mwh, uint64_t time_ms) const;
  // The largest B(v) energy a route can have and still fit `budget_mwh` with the extras: a
  // conservative bound (the aux term counted as 0), so that a B(v) search within it misses none.
  uint64_t RawBudgetMwh(uint64_t budget_mwh) const;
};

// Ok, or InvalidArgument naming the field and the bad value: battery_kwh not finite or <= 0;
// max_charge_kw NaN or <= 0; initial_soc or reserve_soc outside [0, 1] or NaN; reserve_soc >= 1
// or >= end_soc; end_soc not in (0, 1) (SOC 1 is never reached in the CV phase); min_arrival_soc
// or min_charger_arrival_soc outside [0, 1] or NaN; aux_power_kw not finite or < 0;
// consumption_factor not finite or <= 0; max_ac_kw or max_dc_kw NaN or <= 0; an energy coefficient NaN, infinite or
// negative, or drag_divisor <= 0.
absl::Status ValidateVehicle(const Vehicle& vehicle);

// The built-in catalogue. Each preset uses the paper's B(v) (fitted to a Renault ZOE and a Tesla
// Model S85) and CP-CV; see docs/models.md for the sources of capacities and powers.
struct VehiclePreset {
  const char* name;
  const char* description;
  double battery_kwh;
  double max_charge_kw;  // kUncappedKw for the paper's generic cars
  ConnectorMask connectors = kAnyConnector;
  double max_ac_kw = Vehicle::kUncappedKw;
  double max_dc_kw = Vehicle::kUncappedKw;
};
const std::vector<VehiclePreset>& VehiclePresets();
std::vector<std::string> VehiclePresetNames();
// A preset by name (case-insensitive), or NotFound listing the names.
absl::StatusOr<Vehicle> VehicleFromPreset(absl::string_view name);
// The paper's experiment car: any capacity (it drew 20-40 kWh uniformly), B(v), CP-CV, no cap
// of its own. Named "generic-<kWh>kwh".
Vehicle GenericVehicle(double battery_kwh);

}  // namespace evr

#endif  // EVROUTE_ROUTER_MODEL_VEHICLE_H_
