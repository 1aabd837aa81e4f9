#ifndef EVROUTE_ROUTER_MODEL_ENERGY_MODEL_H_
#define EVROUTE_ROUTER_MODEL_ENERGY_MODEL_H_

#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace evr {

// Energy a vehicle needs per km at a constant speed. An interface so that searches and the
// network builder never hard-code the paper's fit (Valhalla's costing split).
class EnergyModel {
 public:
  virtual ~EnergyModel() = default;
  // kWh per km at `speed_kmh` (> 0).
  virtual double KwhPerKm(double speed_kmh) const = 0;
  virtual std::string Describe() const = 0;
};

// The paper's fit to Renault ZOE and Tesla S85: B(v) = a + v^2 / b + c / v kWh/km.
class PaperEnergyModel final : public EnergyModel {
 public:
  struct Coefficients {
    double constant_kwh_per_km = 0.05;
    double drag_divisor = 90000.0;  // km^2/h^2 per kWh/km
    double speed_numerator = 2.0;   // kWh/h: consumption that falls with speed
  };
  PaperEnergyModel() = default;
  explicit PaperEnergyModel(Coefficients c) : c_(c) {}

  double KwhPerKm(double speed_kmh) const override {
    return c_.constant_kwh_per_km + speed_kmh * speed_kmh / c_.drag_divisor + c_.speed_numerator / speed_kmh;
  }
  std::string Describe() const override;
  const Coefficients& coefficients() const { return c_; }

 private:
  Coefficients c_;
};

// The model that PaperEnergyModel::Describe() wrote as `text` ("B(v) = 0.05 + v^2/90000 + 2/v
// kWh/km", as a data set's "energy model:" meta line records it); InvalidArgument otherwise.
// Describe() keeps 6 significant digits, so the coefficients are those, rounded.
absl::StatusOr<PaperEnergyModel> ParsePaperEnergyModel(absl::string_view text);

// Whether `a` and `b` are the same model to the 6 significant digits Describe() records.
bool SameEnergyModel(const PaperEnergyModel& a, const PaperEnergyModel& b);

}  // namespace evr

#endif  // EVROUTE_ROUTER_MODEL_ENERGY_MODEL_H_
