#include "router/charging_model.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace evr {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kSecondsPerHour = 3600.0;
// u(soc) = kLowVolts + kVoltSlope * soc below the switch.
constexpr double kVoltSlope =
    (ChargingModel::kHighVolts - ChargingModel::kLowVolts) / ChargingModel::kPhaseSwitchSoc;

// One phase of the per-second recurrence: each second soc += alpha + beta * soc.
//   CP:  alpha = k, beta = 0                       (p = p_max)
//   CC:  alpha = k * 3.8 / 4.2, beta = k * 0.5 / 4.2 (p = p_max * u(soc) / 4.2)
//   CV:  alpha = k / 0.2, beta = -k / 0.2            (p = p_max * (1 - soc) / 0.2)
// with k = p_max / (3600 * capacity), the SOC per second at p_max. For beta != 0 the fixed point
// s* = -alpha / beta (-7.6 for CC, 1 for CV) gives soc_n = s* + (soc_0 - s*) * (1 + beta)^n.
struct Phase {
  double alpha;
  double beta;

  double Step(double soc) const { return alpha + beta * soc; }

  // SOC after n whole seconds from `soc` (n a non-negative integer held in a double).
  double After(double soc, double n) const {
    if (n == 0) return soc;
    if (beta == 0) return soc + n * alpha;
    const double fixed = -alpha / beta;
    return fixed + (soc - fixed) * std::exp(n * std::log1p(beta));
  }

  // The largest n >= 0 with After(soc, n) < target, for soc < target (the last second that still
  // starts below the target). A closed-form estimate, then corrected against After itself so that
  // rounding in log/exp cannot make the two disagree.
  double LastBelow(double soc, double target) const {
    if (beta <= -1) return 0;  // one second overshoots SOC 1: only when p_max / capacity > 720 /h
    double estimate = 0;
    if (beta == 0) {
      estimate = (target - soc) / alpha;
    } else {
      const double fixed = -alpha / beta;
      estimate = std::log((target - fixed) / (soc - fixed)) / std::log1p(beta);
    }
    double n = std::max(0.0, std::ceil(estimate) - 1);
    for (int i = 0; i < 8 && n > 0 && After(soc, n) >= target; ++i) n -= 1;
    for (int i = 0; i < 8 && After(soc, n + 1) < target; ++i) n += 1;
    return n;
  }

  // Seconds from soc to target when the target is reached within this phase; the partial last
  // second is charged at that second's power.
  double TimeTo(double soc, double target) const {
    const double n = LastBelow(soc, target);
    const double s = After(soc, n);
    return n + (target - s) / Step(s);
  }

  // SOC after t seconds within this phase.
  double SocAt(double soc, double t) const {
    const double n = std::floor(t);
    const double s = After(soc, n);
    return s + (t - n) * Step(s);
  }
};

}  // namespace

absl::StatusOr<ChargingModel> ChargingModel::Create(const Vehicle& vehicle) {
  if (absl::Status s = ValidateVehicle(vehicle); !s.ok()) return s;
  return ChargingModel(vehicle.battery_kwh, vehicle.max_charge_kw, vehicle.protocol, vehicle.end_soc);
}

double ChargingModel::ChargeKw(double station_kw) const { return std::min(station_kw, max_charge_kw_); }

double ChargingModel::PowerAt(double soc, double station_kw) const {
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

double ChargingModel::SocWherePowerFallsTo(double kw, double station_kw) const {
  const double p_max = ChargeKw(station_kw);
  if (!(p_max > 0) || !std::isfinite(p_max)) return kPhaseSwitchSoc;
  const double soc = 1 - (1 - kPhaseSwitchSoc) * std::max(0.0, kw) / p_max;
  return std::clamp(soc, kPhaseSwitchSoc, end_soc_);
}

namespace {

struct Phases {
  Phase first;  // below the switch: CP or CC
  Phase cv;     // from the switch on
};

Phases PhasesFor(ChargingProtocol protocol, double k) {
  Phases p{};
  if (protocol == ChargingProtocol::kCpCv) {
    p.first = {k, 0};
  } else {
    p.first = {k * ChargingModel::kLowVolts / ChargingModel::kHighVolts, k * kVoltSlope / ChargingModel::kHighVolts};
  }
  const double lambda = k / (1 - ChargingModel::kPhaseSwitchSoc);
  p.cv = {lambda, -lambda};
  return p;
}

}  // namespace

double ChargingModel::SecondsToCharge(double soc_from, double soc_to, double station_kw) const {
  if (std::isnan(soc_from) || std::isnan(soc_to)) return kInf;
  const double a = std::clamp(soc_from, 0.0, 1.0);
  const double b = std::min(soc_to, end_soc_);
  if (b <= a) return 0;
  const double p_max = ChargeKw(station_kw);
  if (!(p_max > 0) || !std::isfinite(p_max)) return kInf;
  const Phases phases = PhasesFor(protocol_, p_max / (kSecondsPerHour * battery_kwh_));
  if (a >= kPhaseSwitchSoc) return phases.cv.TimeTo(a, b);
  // Seconds spent below the switch, and the SOC the crossing second ends at.
  const double n1 = phases.first.LastBelow(a, kPhaseSwitchSoc) + 1;
  const double s1 = phases.first.After(a, n1);
  if (b <= s1) return phases.first.TimeTo(a, b);
  return n1 + phases.cv.TimeTo(s1, b);
}

double ChargingModel::SocAfter(double soc_from, double seconds, double station_kw) const {
  if (std::isnan(soc_from)) return soc_from;
  double a = std::clamp(soc_from, 0.0, 1.0);
  if (!(seconds > 0) || a >= end_soc_) return a;
  const double p_max = ChargeKw(station_kw);
  if (!(p_max > 0) || !std::isfinite(p_max)) return a;
  if (seconds == kInf) return end_soc_;
  const Phases phases = PhasesFor(protocol_, p_max / (kSecondsPerHour * battery_kwh_));
  double t = seconds;
  if (a < kPhaseSwitchSoc) {
    const double n1 = phases.first.LastBelow(a, kPhaseSwitchSoc) + 1;
    const double s1 = phases.first.After(a, n1);
    if (s1 >= end_soc_) {  // charging ends below or in the crossing second
      if (t >= phases.first.TimeTo(a, end_soc_)) return end_soc_;
      return phases.first.SocAt(a, t);
    }
    if (t < n1) return phases.first.SocAt(a, t);
    a = s1;
    t -= n1;
  }
  if (t >= phases.cv.TimeTo(a, end_soc_)) return end_soc_;
  return phases.cv.SocAt(a, t);
}

double ReferenceSecondsToCharge(const ChargingModel& model, double soc_from, double soc_to, double station_kw) {
  if (std::isnan(soc_from) || std::isnan(soc_to)) return kInf;
  double soc = std::clamp(soc_from, 0.0, 1.0);
  const double target = std::min(soc_to, model.end_soc());
  if (target <= soc) return 0;
  const double p_max = model.ChargeKw(station_kw);
  if (!(p_max > 0) || !std::isfinite(p_max)) return kInf;
  double t = 0;
  while (true) {
    // kW * s / (s/h * kWh) = SOC gained in this second.
    const double gain = model.PowerAt(soc, station_kw) * ChargingModel::kStepSeconds /
                        (kSecondsPerHour * model.battery_kwh());
    if (soc + gain >= target) return t + (target - soc) / gain * ChargingModel::kStepSeconds;
    soc += gain;
    t += ChargingModel::kStepSeconds;
  }
}

double ReferenceSocAfter(const ChargingModel& model, double soc_from, double seconds, double station_kw) {
  if (std::isnan(soc_from)) return soc_from;
  double soc = std::clamp(soc_from, 0.0, 1.0);
  const double p_max = model.ChargeKw(station_kw);
  if (!(seconds > 0) || !(p_max > 0) || !std::isfinite(p_max)) return soc;
  double left = seconds;
  while (left > 0 && soc < model.end_soc()) {
    const double gain = model.PowerAt(soc, station_kw) * ChargingModel::kStepSeconds /
                        (kSecondsPerHour * model.battery_kwh());
    const double fraction = std::min(left, ChargingModel::kStepSeconds) / ChargingModel::kStepSeconds;
    soc = std::min(soc + fraction * gain, model.end_soc());
    left -= ChargingModel::kStepSeconds;
  }
  return soc;
}

}  // namespace evr
