#include "router/model/charging_model.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace evr {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kSecondsPerHour = 3600.0;
// u(soc) = kLowVolts + kVoltSlope * soc below the switch.
constexpr double kVoltSlope = (ChargingModel::kHighVolts - ChargingModel::kLowVolts) / ChargingModel::kPhaseSwitchSoc;

// One phase of the per-second recurrence: each second soc += alpha + beta * soc.
//   CP:  alpha = k, beta = 0                       (p = p_max)
//   CC:  alpha = k * 3.8 / 4.2, beta = k * 0.5 / 4.2 (p = p_max * u(soc) / 4.2)
//   CV:  alpha = k / 0.2, beta = -k / 0.2            (p = p_max * (1 - soc) / 0.2)
// with k = p_max / (3600 * capacity), the SOC per second at p_max. For beta != 0 the fixed point
// s* = -alpha / beta (-7.6 for CC, 1 for CV) gives soc_n = s* + (soc_0 - s*) * (1 + beta)^n.
ChargingPhase MakePhase(double alpha, double beta) { return {alpha, beta, std::log1p(beta)}; }

double Step(const ChargingPhase& p, double soc) { return p.alpha + p.beta * soc; }

// SOC after n whole seconds from `soc` (n a non-negative integer held in a double).
double After(const ChargingPhase& p, double soc, double n) {
  if (n == 0) return soc;
  if (p.beta == 0) return soc + n * p.alpha;
  const double fixed = -p.alpha / p.beta;
  return fixed + (soc - fixed) * std::exp(n * p.log_q);
}

// The largest n >= 0 with After(soc, n) < target, for soc < target (the last second that still
// starts below the target), and After(soc, n) in *at. A closed-form estimate, then corrected
// against After itself so that rounding in log/exp cannot make the two disagree.
double LastBelow(const ChargingPhase& p, double soc, double target, double* at) {
  *at = soc;
  if (p.beta <= -1) return 0;  // one second overshoots SOC 1: only when p_max / capacity > 720 /h
  double estimate = 0;
  if (p.beta == 0) {
    estimate = (target - soc) / p.alpha;
  } else {
    const double fixed = -p.alpha / p.beta;
    estimate = std::log((target - fixed) / (soc - fixed)) / p.log_q;
  }
  double n = std::max(0.0, std::ceil(estimate) - 1);
  double s = After(p, soc, n);
  for (int i = 0; i < 8 && n > 0 && s >= target; ++i) s = After(p, soc, n -= 1);
  for (int i = 0; i < 8; ++i) {
    const double next = After(p, soc, n + 1);
    if (next >= target) break;
    n += 1;
    s = next;
  }
  *at = s;
  return n;
}

// Seconds from soc to target when the target is reached within this phase; the partial last
// second is charged at that second's power.
double TimeTo(const ChargingPhase& p, double soc, double target) {
  double s = 0;
  const double n = LastBelow(p, soc, target, &s);
  return n + (target - s) / Step(p, s);
}

// SOC after t seconds within this phase.
double SocAt(const ChargingPhase& p, double soc, double t) {
  const double n = std::floor(t);
  const double s = After(p, soc, n);
  return s + (t - n) * Step(p, s);
}

}  // namespace

absl::StatusOr<ChargingModel> ChargingModel::Create(const Vehicle& vehicle) {
  if (absl::Status s = ValidateVehicle(vehicle); !s.ok()) return s;
  return ChargingModel(vehicle.battery_kwh, vehicle.max_charge_kw, vehicle.protocol, vehicle.end_soc);
}

double ChargingModel::SocWherePowerFallsTo(double kw, double station_kw) const {
  const double p_max = ChargeKw(station_kw);
  if (!(p_max > 0) || !std::isfinite(p_max)) return kPhaseSwitchSoc;
  const double soc = 1 - (1 - kPhaseSwitchSoc) * std::max(0.0, kw) / p_max;
  return std::clamp(soc, kPhaseSwitchSoc, end_soc_);
}

ChargingCurve ChargingModel::Curve(double station_kw) const {
  ChargingCurve c;
  c.end_soc_ = end_soc_;
  const double p_max = ChargeKw(station_kw);
  c.can_charge_ = p_max > 0 && std::isfinite(p_max);
  if (!c.can_charge_) return c;
  const double k = p_max / (kSecondsPerHour * battery_kwh_);
  c.full_rate_ = k;
  if (protocol_ == ChargingProtocol::kCpCv) {
    c.first_ = MakePhase(k, 0);
  } else {
    c.first_ = MakePhase(k * kLowVolts / kHighVolts, k * kVoltSlope / kHighVolts);
  }
  const double lambda = k / (1 - kPhaseSwitchSoc);
  c.cv_ = MakePhase(lambda, -lambda);
  return c;
}

double ChargingModel::SecondsToCharge(double soc_from, double soc_to, double station_kw) const {
  return Curve(station_kw).SecondsToCharge(soc_from, soc_to);
}

double ChargingModel::SocAfter(double soc_from, double seconds, double station_kw) const {
  return Curve(station_kw).SocAfter(soc_from, seconds);
}

double ChargingCurve::SecondsToCharge(double soc_from, double soc_to) const {
  if (std::isnan(soc_from) || std::isnan(soc_to)) return kInf;
  const double a = std::clamp(soc_from, 0.0, 1.0);
  const double b = std::min(soc_to, end_soc_);
  if (b <= a) return 0;
  if (!can_charge_) return kInf;
  if (a >= ChargingModel::kPhaseSwitchSoc) return TimeTo(cv_, a, b);
  // Seconds spent below the switch, and the SOC the crossing second ends at.
  double below = 0;
  const double n1 = LastBelow(first_, a, ChargingModel::kPhaseSwitchSoc, &below) + 1;
  const double s1 = After(first_, a, n1);
  if (b <= s1) return TimeTo(first_, a, b);
  return n1 + TimeTo(cv_, s1, b);
}

double ChargingCurve::LeastSeconds(double soc_from, double soc_to) const {
  if (std::isnan(soc_from) || std::isnan(soc_to)) return kInf;
  const double a = std::clamp(soc_from, 0.0, 1.0);
  const double b = std::min(soc_to, end_soc_);
  if (b <= a) return 0;
  if (!can_charge_) return kInf;
  constexpr double kShrink = 1 - 1e-9;
  return (b - a) / full_rate_ * kShrink;
}

double ChargingCurve::SocAfter(double soc_from, double seconds) const {
  if (std::isnan(soc_from)) return soc_from;
  double a = std::clamp(soc_from, 0.0, 1.0);
  if (!(seconds > 0) || a >= end_soc_) return a;
  if (!can_charge_) return a;
  if (seconds == kInf) return end_soc_;
  double t = seconds;
  if (a < ChargingModel::kPhaseSwitchSoc) {
    double below = 0;
    const double n1 = LastBelow(first_, a, ChargingModel::kPhaseSwitchSoc, &below) + 1;
    const double s1 = After(first_, a, n1);
    if (s1 >= end_soc_) {  // charging ends below or in the crossing second
      if (t >= TimeTo(first_, a, end_soc_)) return end_soc_;
      return SocAt(first_, a, t);
    }
    if (t < n1) return SocAt(first_, a, t);
    a = s1;
    t -= n1;
  }
  if (t >= TimeTo(cv_, a, end_soc_)) return end_soc_;
  return SocAt(cv_, a, t);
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
    const double gain =
        model.PowerAt(soc, station_kw) * ChargingModel::kStepSeconds / (kSecondsPerHour * model.battery_kwh());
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
    const double gain =
        model.PowerAt(soc, station_kw) * ChargingModel::kStepSeconds / (kSecondsPerHour * model.battery_kwh());
    const double fraction = std::min(left, ChargingModel::kStepSeconds) / ChargingModel::kStepSeconds;
    soc = std::min(soc + fraction * gain, model.end_soc());
    left -= ChargingModel::kStepSeconds;
  }
  return soc;
}

}  // namespace evr
