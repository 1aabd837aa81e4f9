#include "router/model/vehicle.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"

namespace evr {
namespace {

// Capacities are usable energy; powers are the peak DC power the car accepts. Sources and
// assumptions are listed in docs/models.md (manufacturer data and published charge curves).
const std::vector<VehiclePreset>& Catalogue() {
  static const std::vector<VehiclePreset> presets = {
      {"renault-zoe-ze40", "Renault ZOE Z.E. 40 (R110): 41 kWh, 22 kW AC (Chameleon charger, no DC)", 41.0, 22.0,
       kConnectorType2, 22.0},
      {"renault-zoe-ze50", "Renault ZOE Z.E. 50 (R135, CCS option): 52 kWh, 46 kW DC", 52.0, 46.0,
       kConnectorType2 | kConnectorCcs, 22.0, 46.0},
      {"tesla-model-s-85", "Tesla Model S 85: 85 kWh, 120 kW Supercharger", 85.0, 120.0,
       kConnectorTesla | kConnectorType2, 11.0, 120.0},
      {"nissan-leaf-40", "Nissan Leaf ZE1: 39 kWh usable, 46 kW CHAdeMO (50 kW nominal)", 39.0, 46.0,
       kConnectorChademo | kConnectorType2, 6.6, 46.0},
      {"generic-20kwh", "the paper's experiment car: 20 kWh, no power cap of its own", 20.0, Vehicle::kUncappedKw},
      {"generic-30kwh", "the paper's experiment car: 30 kWh, no power cap of its own", 30.0, Vehicle::kUncappedKw},
      {"generic-40kwh", "the paper's experiment car: 40 kWh, no power cap of its own", 40.0, Vehicle::kUncappedKw},
  };
  return presets;
}

absl::Status Bad(const Vehicle& v, absl::string_view field, double value, absl::string_view want) {
  return absl::InvalidArgumentError(
      absl::StrFormat("vehicle '%s': %s must be %s, got %g", v.name, std::string(field), std::string(want), value));
}

bool InUnitInterval(double x) { return x >= 0.0 && x <= 1.0; }  // false for NaN

}  // namespace

absl::string_view ChargingProtocolName(ChargingProtocol protocol) {
  switch (protocol) {
    case ChargingProtocol::kCpCv:
      return "cp-cv";
    case ChargingProtocol::kCcCv:
      return "cc-cv";
  }
  return "?";
}

absl::StatusOr<ChargingProtocol> ParseChargingProtocol(absl::string_view name) {
  const std::string lower = absl::AsciiStrToLower(name);
  if (lower == "cp-cv" || lower == "cpcv") return ChargingProtocol::kCpCv;
  if (lower == "cc-cv" || lower == "cccv") return ChargingProtocol::kCcCv;
  return absl::InvalidArgumentError(absl::StrCat("unknown charging protocol '", name, "' (want cp-cv or cc-cv)"));
}

absl::Status ValidateVehicle(const Vehicle& v) {
  if (!std::isfinite(v.battery_kwh) || v.battery_kwh <= 0) {
    return Bad(v, "battery_kwh", v.battery_kwh, "a finite number > 0 (kWh)");
  }
  // +infinity is allowed: it means no cap of the car's own.
  if (std::isnan(v.max_charge_kw) || v.max_charge_kw <= 0) {
    return Bad(v, "max_charge_kw", v.max_charge_kw, "> 0 (kW; infinity for no cap)");
  }
  if (!(v.end_soc > 0.0 && v.end_soc < 1.0)) {
    return Bad(v, "end_soc", v.end_soc, "in (0, 1) (SOC 1 is never reached in the CV phase)");
  }
  if (!InUnitInterval(v.initial_soc)) return Bad(v, "initial_soc", v.initial_soc, "in [0, 1]");
  if (!InUnitInterval(v.reserve_soc) || v.reserve_soc >= 1.0) {
    return Bad(v, "reserve_soc", v.reserve_soc, "in [0, 1)");
  }
  if (v.reserve_soc >= v.end_soc) {
    return Bad(v, "reserve_soc", v.reserve_soc,
               absl::StrFormat("below end_soc %g (no charge could ever leave a margin)", v.end_soc));
  }
  if (!InUnitInterval(v.min_arrival_soc)) return Bad(v, "min_arrival_soc", v.min_arrival_soc, "in [0, 1]");
  if (!InUnitInterval(v.min_charger_arrival_soc)) {
    return Bad(v, "min_charger_arrival_soc", v.min_charger_arrival_soc, "in [0, 1]");
  }
  if (!std::isfinite(v.aux_power_kw) || v.aux_power_kw < 0) {
    return Bad(v, "aux_power_kw", v.aux_power_kw, "a finite number >= 0 (kW)");
  }
  if (!std::isfinite(v.consumption_factor) || v.consumption_factor <= 0) {
    return Bad(v, "consumption_factor", v.consumption_factor, "a finite number > 0");
  }
  if (std::isnan(v.max_ac_kw) || v.max_ac_kw <= 0)
    return Bad(v, "max_ac_kw", v.max_ac_kw, "> 0 (kW; infinity for no cap)");
  if (std::isnan(v.max_dc_kw) || v.max_dc_kw <= 0)
    return Bad(v, "max_dc_kw", v.max_dc_kw, "> 0 (kW; infinity for no cap)");
  const PaperEnergyModel::Coefficients& c = v.energy_model.coefficients();
  if (!std::isfinite(c.constant_kwh_per_km) || c.constant_kwh_per_km < 0) {
    return Bad(v, "energy constant_kwh_per_km", c.constant_kwh_per_km, "a finite number >= 0");
  }
  if (!std::isfinite(c.drag_divisor) || c.drag_divisor <= 0) {
    return Bad(v, "energy drag_divisor", c.drag_divisor, "a finite number > 0");
  }
  if (!std::isfinite(c.speed_numerator) || c.speed_numerator < 0) {
    return Bad(v, "energy speed_numerator", c.speed_numerator, "a finite number >= 0");
  }
  return absl::OkStatus();
}

uint64_t Vehicle::AdjustedEnergyMwh(uint64_t energy_mwh, uint64_t time_ms) const {
  // 1 kW for 1 ms is 1 J, and 1 mWh is 3.6 J.
  const double mwh =
      consumption_factor * static_cast<double>(energy_mwh) + aux_power_kw * static_cast<double>(time_ms) / 3.6;
  // Beyond 2^62 mWh nothing fits any battery; saturate rather than overflow.
  if (!(mwh < 0x1p62)) return uint64_t{1} << 62;
  return static_cast<uint64_t>(std::llround(mwh));
}

double Vehicle::PointKw(ConnectorMask point_connectors, double point_kw) const {
  if (!ConnectorsFit(connectors, point_connectors)) return -1;
  // The connectors the car would plug into: the point's that it takes (all when either is "any").
  const ConnectorMask used = connectors == kAnyConnector         ? point_connectors
                             : point_connectors == kAnyConnector ? kAnyConnector
                                                                 : ConnectorMask(connectors & point_connectors);
  double cap = std::max(max_ac_kw, max_dc_kw);
  if (used != kAnyConnector) {
    cap = 0;
    if ((used & kDcConnectors) != 0) cap = std::max(cap, max_dc_kw);
    if ((used & ~kDcConnectors & 0xff) != 0) cap = std::max(cap, max_ac_kw);
  }
  return std::min(point_kw, cap);
}

uint64_t Vehicle::RawBudgetMwh(uint64_t budget_mwh) const {
  // factor * E rounds to at most budget only if factor * E < budget + 0.5.
  const double raw = (static_cast<double>(budget_mwh) + 0.5) / consumption_factor;
  if (!(raw < 0x1p62)) return uint64_t{1} << 62;
  return static_cast<uint64_t>(std::ceil(raw));
}

const std::vector<VehiclePreset>& VehiclePresets() { return Catalogue(); }

std::vector<std::string> VehiclePresetNames() {
  std::vector<std::string> names;
  for (const VehiclePreset& p : Catalogue()) names.emplace_back(p.name);
  return names;
}

absl::StatusOr<Vehicle> VehicleFromPreset(absl::string_view name) {
  const std::string lower = absl::AsciiStrToLower(name);
  for (const VehiclePreset& p : Catalogue()) {
    if (lower == p.name) {
      Vehicle v;
      v.name = p.name;
      v.battery_kwh = p.battery_kwh;
      v.max_charge_kw = p.max_charge_kw;
      v.connectors = p.connectors;
      v.max_ac_kw = p.max_ac_kw;
      v.max_dc_kw = p.max_dc_kw;
      return v;
    }
  }
  return absl::NotFoundError(
      absl::StrCat("unknown vehicle preset '", name, "' (known: ", absl::StrJoin(VehiclePresetNames(), ", "), ")"));
}

Vehicle GenericVehicle(double battery_kwh) {
  Vehicle v;
  v.name = absl::StrFormat("generic-%gkwh", battery_kwh);
  v.battery_kwh = battery_kwh;
  v.max_charge_kw = Vehicle::kUncappedKw;
  return v;
}

}  // namespace evr
