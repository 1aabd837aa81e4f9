#include "router/model/energy_model.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"

namespace evr {

std::string PaperEnergyModel::Describe() const {
  return absl::StrFormat("B(v) = %g + v^2/%g + %g/v kWh/km", c_.constant_kwh_per_km, c_.drag_divisor,
                         c_.speed_numerator);
}

absl::StatusOr<PaperEnergyModel> ParsePaperEnergyModel(absl::string_view text) {
  const auto bad = [&] {
    return absl::InvalidArgumentError(absl::StrCat(
        "not an energy model of the form \"B(v) = a + v^2/b + c/v kWh/km\": \"", text.substr(0, 80), "\""));
  };
  absl::string_view rest = absl::StripAsciiWhitespace(text);
  if (!absl::ConsumePrefix(&rest, "B(v) = ") || !absl::ConsumeSuffix(&rest, "/v kWh/km")) return bad();
  const std::vector<absl::string_view> terms = absl::StrSplit(rest, " + ");
  if (terms.size() != 3) return bad();
  absl::string_view drag = terms[1];
  if (!absl::ConsumePrefix(&drag, "v^2/")) return bad();
  PaperEnergyModel::Coefficients c;
  if (!absl::SimpleAtod(terms[0], &c.constant_kwh_per_km) || !absl::SimpleAtod(drag, &c.drag_divisor) ||
      !absl::SimpleAtod(terms[2], &c.speed_numerator)) {
    return bad();
  }
  return PaperEnergyModel(c);
}

namespace {

bool SameTo6Digits(double a, double b) {
  if (a == b) return true;
  return std::abs(a - b) <= 5e-6 * std::max(std::abs(a), std::abs(b));
}

}  // namespace

bool SameEnergyModel(const PaperEnergyModel& a, const PaperEnergyModel& b) {
  const PaperEnergyModel::Coefficients& x = a.coefficients();
  const PaperEnergyModel::Coefficients& y = b.coefficients();
  return SameTo6Digits(x.constant_kwh_per_km, y.constant_kwh_per_km) && SameTo6Digits(x.drag_divisor, y.drag_divisor) &&
         SameTo6Digits(x.speed_numerator, y.speed_numerator);
}

}  // namespace evr
