#include "server/router_vehicle.h"

#include <utility>

#include "absl/strings/str_cat.h"
#include "server/input_limits.h"
#include "server/router_plugs.h"
#include "server/router_trip.h"

namespace evr::server {
namespace {

// The ranges beyond ValidateVehicle's: a battery or a charging power can be valid for the model
// and still absurd (1e-300 kW charges for 1e305 s), and the planner's sums must stay finite.
absl::Status CheckVehicleRanges(const routerpb::Vehicle& v) {
  if (absl::Status s = CheckLength(v.preset(), "vehicle.preset", kMaxPresetBytes); !s.ok()) return s;
  if (v.has_battery_kwh() && !(v.battery_kwh() > 0 && v.battery_kwh() <= kMaxBatteryKwh)) {
    return absl::InvalidArgumentError(
        absl::StrCat("vehicle.battery_kwh must be in (0, ", kMaxBatteryKwh, "] kWh, got ", v.battery_kwh()));
  }
  if (v.has_max_charge_kw() && !(v.max_charge_kw() >= kMinChargeKw && v.max_charge_kw() <= kMaxChargeKw)) {
    return absl::InvalidArgumentError(absl::StrCat("vehicle.max_charge_kw must be in [", kMinChargeKw, ", ",
                                                   kMaxChargeKw, "] kW (unset: no cap), got ", v.max_charge_kw()));
  }
  return CheckTripVehicleRanges(v);
}

}  // namespace

absl::StatusOr<Strategy> ToStrategy(routerpb::Strategy s) {
  switch (s) {
    case routerpb::STRATEGY_UNSPECIFIED:
    case routerpb::STRATEGY_ADAPTIVE:
      return Strategy::kAdaptive;
    case routerpb::STRATEGY_MIN_CHARGE:
      return Strategy::kMinCharge;
    case routerpb::STRATEGY_CHARGE_80:
      return Strategy::kCharge80;
    case routerpb::STRATEGY_FULL_CHARGE:
      return Strategy::kFullCharge;
    case routerpb::STRATEGY_FASTEST:
      return Strategy::kFastest;
    case routerpb::STRATEGY_ECONOMIC:
      return Strategy::kEconomic;
    default:
      return absl::InvalidArgumentError(absl::StrCat("unknown strategy ", static_cast<int>(s)));
  }
}

void SetCoefficients(const PaperEnergyModel& m, routerpb::EnergyCoefficients* out) {
  out->set_constant_kwh_per_km(m.coefficients().constant_kwh_per_km);
  out->set_drag_divisor(m.coefficients().drag_divisor);
  out->set_speed_numerator(m.coefficients().speed_numerator);
}

absl::StatusOr<Vehicle> ToVehicle(const routerpb::Vehicle& v, const PaperEnergyModel& dataset_energy) {
  if (absl::Status s = CheckVehicleRanges(v); !s.ok()) return s;
  Vehicle car;
  if (!v.preset().empty()) {
    absl::StatusOr<Vehicle> preset = VehicleFromPreset(v.preset());
    if (!preset.ok()) return preset.status();
    car = *std::move(preset);
  } else if (!v.has_battery_kwh()) {
    return absl::InvalidArgumentError("vehicle.battery_kwh is required without vehicle.preset");
  }
  if (v.has_battery_kwh()) {
    if (v.preset().empty()) car = GenericVehicle(v.battery_kwh());
    car.battery_kwh = v.battery_kwh();
  }
  if (v.has_initial_soc()) car.initial_soc = v.initial_soc();
  if (v.has_reserve_soc()) car.reserve_soc = v.reserve_soc();
  if (v.has_end_soc()) car.end_soc = v.end_soc();
  if (v.has_min_arrival_soc()) car.min_arrival_soc = v.min_arrival_soc();
  if (v.has_min_charger_arrival_soc()) car.min_charger_arrival_soc = v.min_charger_arrival_soc();
  if (v.has_aux_power_kw()) car.aux_power_kw = v.aux_power_kw();
  if (v.has_consumption_factor()) car.consumption_factor = v.consumption_factor();
  if (v.has_max_charge_kw()) car.max_charge_kw = v.max_charge_kw();
  if (absl::Status s = ApplyVehiclePlugs(v, &car); !s.ok()) return s;
  switch (v.protocol()) {
    case routerpb::CHARGING_PROTOCOL_UNSPECIFIED:
    case routerpb::CHARGING_PROTOCOL_CP_CV:
      car.protocol = ChargingProtocol::kCpCv;
      break;
    case routerpb::CHARGING_PROTOCOL_CC_CV:
      car.protocol = ChargingProtocol::kCcCv;
      break;
    default:
      return absl::InvalidArgumentError(absl::StrCat("unknown vehicle.protocol ", static_cast<int>(v.protocol())));
  }
  if (v.has_energy()) {
    PaperEnergyModel::Coefficients c = dataset_energy.coefficients();  // unset fields: the data set's
    if (v.energy().has_constant_kwh_per_km()) c.constant_kwh_per_km = v.energy().constant_kwh_per_km();
    if (v.energy().has_drag_divisor()) c.drag_divisor = v.energy().drag_divisor();
    if (v.energy().has_speed_numerator()) c.speed_numerator = v.energy().speed_numerator();
    car.energy_model = PaperEnergyModel(c);
  } else {
    car.energy_model = dataset_energy;
  }
  if (absl::Status s = ValidateVehicle(car); !s.ok()) {
    return absl::InvalidArgumentError(absl::StrCat("vehicle: ", s.message()));
  }
  if (!SameEnergyModel(car.energy_model, dataset_energy)) {
    return absl::InvalidArgumentError(absl::StrCat(
        "vehicle.energy asks for ", car.energy_model.Describe(), ", but this data set's precomputed energies use ",
        dataset_energy.Describe(),
        " (constant_kwh_per_km, drag_divisor, speed_numerator as recorded by evr-prepare); leave vehicle.energy "
        "unset or give these coefficients"));
  }
  car.energy_model = dataset_energy;
  return car;
}

}  // namespace evr::server
