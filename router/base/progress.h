#ifndef EVROUTE_ROUTER_BASE_PROGRESS_H_
#define EVROUTE_ROUTER_BASE_PROGRESS_H_

#include <functional>
#include <string_view>

#include "absl/strings/string_view.h"

namespace evr {

// Long phases report through this callback (RoutingKit's way): the core knows no terminal or
// logger; a main turns it into a progress bar. `fraction` is in [0, 1]; 1 ends the phase.
using ProgressCallback = std::function<void(absl::string_view phase, double fraction)>;

inline void Report(const ProgressCallback& progress, absl::string_view phase, double fraction) {
  if (progress) progress(phase, fraction);
}

}  // namespace evr

#endif  // EVROUTE_ROUTER_BASE_PROGRESS_H_
