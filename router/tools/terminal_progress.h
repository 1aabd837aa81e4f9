#ifndef EVROUTE_ROUTER_TOOLS_TERMINAL_PROGRESS_H_
#define EVROUTE_ROUTER_TOOLS_TERMINAL_PROGRESS_H_

#include <chrono>
#include <string>
#include <string_view>

#include "absl/strings/string_view.h"

namespace evr {

// ", 12m34s left" for a phase `fraction` done after `seconds`, at its pace so far; empty below 1 %
// or 2 s, where the pace says little.
std::string TimeLeft(double seconds, double fraction);

// Turns the cores' progress callbacks into a one-line bar on a terminal (stderr), or into one
// log line per finished phase with its duration when stderr is not a terminal.
class TerminalProgress {
 public:
  TerminalProgress();
  void operator()(absl::string_view phase, double fraction);

 private:
  bool tty_;
  std::string phase_;
  int last_percent_ = -1;
  int last_logged_tenth_ = 0;
  std::chrono::steady_clock::time_point phase_start_;
};

}  // namespace evr

#endif  // EVROUTE_ROUTER_TOOLS_TERMINAL_PROGRESS_H_
