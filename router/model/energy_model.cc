#include "router/model/energy_model.h"

#include "absl/strings/str_format.h"

namespace evr {

std::string PaperEnergyModel::Describe() const {
  return absl::StrFormat("B(v) = %g + v^2/%g + %g/v kWh/km", c_.constant_kwh_per_km, c_.drag_divisor,
                         c_.speed_numerator);
}

}  // namespace evr
