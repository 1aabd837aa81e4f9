#include "router/tools/terminal_progress.h"

#include <cstdio>

#include <unistd.h>

#include "absl/strings/str_format.h"
#include "absl/strings/string_view.h"
#include "spdlog/spdlog.h"

namespace evr {

std::string TimeLeft(double seconds, double fraction) {
  if (fraction < 0.01 || fraction >= 1 || seconds < 2) return "";
  const int left = static_cast<int>(seconds * (1 - fraction) / fraction + 0.5);
  if (left >= 3600) return absl::StrFormat(", %dh%02dm left", left / 3600, left / 60 % 60);
  return absl::StrFormat(", %dm%02ds left", left / 60, left % 60);
}

TerminalProgress::TerminalProgress() : tty_(::isatty(STDERR_FILENO) == 1) {}

void TerminalProgress::operator()(absl::string_view phase, double fraction) {
  const auto now = std::chrono::steady_clock::now();
  if (phase != phase_) {
    phase_ = std::string(phase);
    phase_start_ = now;
    last_percent_ = -1;
    last_logged_tenth_ = 0;
  }
  const int percent = static_cast<int>(fraction * 100);
  if (percent == last_percent_) return;
  last_percent_ = percent;
  const double seconds = std::chrono::duration<double>(now - phase_start_).count();
  const std::string left = TimeLeft(seconds, fraction);
  if (tty_) {
    constexpr int kWidth = 30;
    const int filled = percent * kWidth / 100;
    std::fprintf(stderr, "\r%-36.36s [%.*s%*s] %3d%% %6.1fs%-16s", phase_.c_str(), filled,
                 "##############################", kWidth - filled, "", percent, seconds, left.c_str());
    if (percent >= 100) std::fputc('\n', stderr);
    std::fflush(stderr);
  } else if (percent >= 100) {
    spdlog::info("{}: done in {:.2f} s", phase_, seconds);
  } else if (percent / 10 > last_logged_tenth_) {
    // Without a terminal, a line per tenth still shows that a long phase moves.
    last_logged_tenth_ = percent / 10;
    if (last_logged_tenth_ > 0) spdlog::info("{}: {}% after {:.1f} s{}", phase_, percent, seconds, left);
  }
}

}  // namespace evr
