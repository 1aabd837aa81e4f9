#include "server/input_limits.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "absl/strings/escaping.h"
#include "absl/strings/str_cat.h"

namespace evr::server {

std::string Quoted(absl::string_view value) {
  if (value.size() <= kQuotedPrefixBytes) return absl::StrCat("'", absl::CHexEscape(value), "'");
  return absl::StrCat("'", absl::CHexEscape(value.substr(0, kQuotedPrefixBytes)), "...' (", value.size(), " bytes)");
}

absl::Status CheckLength(absl::string_view value, absl::string_view field, size_t max) {
  if (value.size() <= max) return absl::OkStatus();
  return absl::InvalidArgumentError(
      absl::StrCat(field, " is ", value.size(), " bytes long; at most ", max, " are accepted"));
}

absl::Status CheckEpoch(double t, absl::string_view field) {
  if (std::isfinite(t) && t >= kMinEpochS && t < kMaxEpochS) return absl::OkStatus();
  return absl::InvalidArgumentError(absl::StrCat(field, " must be epoch seconds in [", kMinEpochS, ", ", kMaxEpochS,
                                                 ") (years 2000 to 2099), got ", t));
}

std::string BoundedMessage(absl::string_view message) {
  if (message.size() <= kMaxErrorMessageBytes) return std::string(message);
  return absl::StrCat(message.substr(0, kMaxErrorMessageBytes), "... (message cut)");
}

bool ConstantTimeEquals(absl::string_view a, absl::string_view b) {
  // Every byte of the longer string is read whatever the contents; only the lengths show.
  const size_t n = std::max(a.size(), b.size());
  uint8_t diff = a.size() == b.size() ? 0 : 1;
  for (size_t i = 0; i < n; ++i) {
    const uint8_t x = i < a.size() ? static_cast<uint8_t>(a[i]) : 0;
    const uint8_t y = i < b.size() ? static_cast<uint8_t>(b[i]) : 0;
    diff |= static_cast<uint8_t>(x ^ y);
  }
  // A volatile read keeps the compiler from turning the loop into an early-exit comparison.
  volatile uint8_t result = diff;
  return result == 0;
}

}  // namespace evr::server
