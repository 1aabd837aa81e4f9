#ifndef EVROUTE_ROUTER_MODEL_CHARGING_MODEL_H_
#define EVROUTE_ROUTER_MODEL_CHARGING_MODEL_H_

#include <algorithm>
#include <cmath>

#include "absl/status/statusor.h"
#include "router/model/vehicle.h"

namespace evr {

// The paper's battery charging model (section "Battery Charging Model") for one vehicle, with a
// fast evaluation for the planner's inner loop. Immutable: copy it (a few doubles) or share one
// between threads freely.
//
// The model, for a charge power limit p_max = min(station kW, car kW):
//   u(soc) = 3.8 V + soc / 0.8 * (4.2 V - 3.8 V)  below SOC 0.8, else 4.2 V
//   i(soc) = i_max  below SOC 0.8, else (1 - soc) / 0.2 * i_max,   i_max = p_max / 4.2 V
//   CC-CV: p = u * i.     CP-CV: p = p_max below SOC 0.8, else u * i.
// Our reading of the units: u is a normalised *cell* voltage. A pack of n_s cells in series and
// n_p in parallel has voltage n_s * u and current n_p * i_cell, so its power n_s * n_p * u * i_cell;
// folding n_s * n_p into the current, "i" is pack power per cell volt (kW / V) and p = u * i is
// the pack's power in kW. The cell count cancels: p(soc) = p_max * (u / 4.2 V) * (i / i_max).
// So CC-CV starts at 3.8/4.2 = 90.5 % of p_max, both reach p_max at SOC 0.8, and above it both
// give p_max * (1 - soc) / 0.2 (5 % of p_max at SOC 0.99).
//
// Time: the paper evaluates the power once per second and stops at SOC 0.99 (Vehicle::end_soc):
//   soc += p(soc) * 1 s / (3600 s/h * capacity kWh)   each second.
// That per-second process *is* the model (ReferenceSecondsToCharge below runs it literally). Its
// result is made continuous by charging the last, partial second at that second's power, so that
// times are fractional, strictly monotone in the target SOC and exactly invertible by SocAfter.
// The paper's whole-second count is ceil() of it. No charging losses (the paper has none).
//
// The fast path is the closed form of that same per-second recurrence (not of the continuous
// ODE): each phase is affine per step, soc' = soc + alpha + beta * soc, so after n seconds
// soc_n = s* + (soc_0 - s*) (1 + beta)^n (or soc_0 + n * alpha for CP). It agrees with the
// reference to rounding (tested: within 1 s on grids and random inputs; worst seen 1.3e-7 s).
// The continuous ODE would differ from the per-second model by up to ~1.5 s in the CV tail.
//
// Edge cases (decided here, the paper is silent):
//   - soc_to <= soc_from: 0 s. soc_to above end_soc is clamped to end_soc (charging stops there),
//     so SecondsToCharge(s, 1.0, p) is the time to a full charge. soc_from is clamped to [0, 1].
//   - Charge power p = min(station_kw, car max) NaN, <= 0 or infinite: the station cannot charge
//     this car: SecondsToCharge = +infinity (a planner's min never picks it), SocAfter = soc_from,
//     PowerAt = 0. NaN SOCs give +infinity from SecondsToCharge and NaN from SocAfter.
//   - seconds <= 0 or NaN: SocAfter = soc_from. SocAfter never exceeds max(soc_from, end_soc).
class ChargingCurve;

class ChargingModel {
 public:
  static constexpr double kPhaseSwitchSoc = 0.8;
  static constexpr double kLowVolts = 3.8;   // u at SOC 0
  static constexpr double kHighVolts = 4.2;  // u from SOC 0.8 on
  static constexpr double kStepSeconds = 1.0;

  // InvalidArgument when ValidateVehicle fails.
  static absl::StatusOr<ChargingModel> Create(const Vehicle& vehicle);

  // p_max: min(station_kw, the car's max_charge_kw), in kW.
  double ChargeKw(double station_kw) const { return std::min(station_kw, max_charge_kw_); }
  // Power into the battery at `soc` (kW), by the formulas above; 0 once soc >= end_soc. Inline:
  // the planner asks for every station in range.
  double PowerAt(double soc, double station_kw) const {
    const double p_max = ChargeKw(station_kw);
    if (!(p_max > 0) || !std::isfinite(p_max)) return 0;
    soc = std::clamp(soc, 0.0, 1.0);
    if (soc >= end_soc_) return 0;
    const double i_max = p_max / kHighVolts;
    const bool constant_phase = soc < kPhaseSwitchSoc;
    const double u = constant_phase ? kLowVolts + soc / kPhaseSwitchSoc * (kHighVolts - kLowVolts) : kHighVolts;
    const double i = constant_phase ? i_max : (1 - soc) / (1 - kPhaseSwitchSoc) * i_max;
    if (protocol_ == ChargingProtocol::kCpCv && constant_phase) return p_max;
    return u * i;
  }
  // Seconds to charge from soc_from to soc_to at a station of `station_kw` kW (fast path).
  double SecondsToCharge(double soc_from, double soc_to, double station_kw) const;
  // SOC after charging `seconds` from soc_from (fast path); the inverse of SecondsToCharge.
  double SocAfter(double soc_from, double seconds, double station_kw) const;
  // The lowest SOC >= kPhaseSwitchSoc at which the power at `station_kw` is at most `kw`, capped
  // at end_soc: in the CV phase p = p_max (1 - soc) / 0.2 for both protocols, so it is exact.
  double SocWherePowerFallsTo(double kw, double station_kw) const;
  // Seconds from soc_from to end_soc.
  double SecondsToFull(double soc_from, double station_kw) const {
    return SecondsToCharge(soc_from, end_soc_, station_kw);
  }
  // The model at one station's power, for many questions at that power (the planner's inner
  // loop): the same results as the calls above, without recomputing per-power constants.
  ChargingCurve Curve(double station_kw) const;

  double battery_kwh() const { return battery_kwh_; }
  double max_charge_kw() const { return max_charge_kw_; }
  ChargingProtocol protocol() const { return protocol_; }
  double end_soc() const { return end_soc_; }

 private:
  ChargingModel(double battery_kwh, double max_charge_kw, ChargingProtocol protocol, double end_soc)
      : battery_kwh_(battery_kwh), max_charge_kw_(max_charge_kw), protocol_(protocol), end_soc_(end_soc) {}

  double battery_kwh_;
  double max_charge_kw_;
  ChargingProtocol protocol_;
  double end_soc_;
};

// One phase of the per-second recurrence: each second soc += alpha + beta * soc (see .cc).
struct ChargingPhase {
  double alpha = 0;
  double beta = 0;
  double log_q = 0;  // log1p(beta)
};

class ChargingCurve {
 public:
  ChargingCurve() = default;
  // Seconds from soc_from to soc_to; as ChargingModel::SecondsToCharge at this power.
  double SecondsToCharge(double soc_from, double soc_to) const;
  double SecondsToFull(double soc_from) const { return SecondsToCharge(soc_from, end_soc_); }
  double SocAfter(double soc_from, double seconds) const;
  // A lower bound on SecondsToCharge without its exp/log: the SOC span at full power (the model
  // never charges faster), shrunk by 1e-9, far more than either's rounding. For the planner's
  // bounds on estimates.
  double LeastSeconds(double soc_from, double soc_to) const;
  // False when the station cannot charge this car (SecondsToCharge is then +infinity).
  bool can_charge() const { return can_charge_; }

 private:
  friend class ChargingModel;
  double end_soc_ = 0;
  bool can_charge_ = false;
  double full_rate_ = 0;  // SOC per second at p_max
  ChargingPhase first_;   // below the switch: CP or CC
  ChargingPhase cv_;      // from the switch on
};

// The reference: the paper's per-second loop, written out step by step from PowerAt (slow: one
// iteration per simulated second). Same edge-case rules and the same partial last second as the
// fast path. For tests and the "charging" benchmark.
double ReferenceSecondsToCharge(const ChargingModel& model, double soc_from, double soc_to, double station_kw);
double ReferenceSocAfter(const ChargingModel& model, double soc_from, double seconds, double station_kw);

}  // namespace evr

#endif  // EVROUTE_ROUTER_MODEL_CHARGING_MODEL_H_
