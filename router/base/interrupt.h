#ifndef EVROUTE_ROUTER_BASE_INTERRUPT_H_
#define EVROUTE_ROUTER_BASE_INTERRUPT_H_

#include <atomic>
#include <chrono>

#include "absl/status/status.h"

namespace evr {

// Lets the owner of a long search stop it: a server whose call passed its deadline or was
// cancelled by the client. Searches poll it every few thousand steps, so it must be cheap and
// thread-safe (another thread may flip the flag).
class Interrupt {
 public:
  virtual ~Interrupt() = default;
  // Ok to go on; otherwise the status the search returns (DeadlineExceeded, Cancelled).
  virtual absl::Status Check() const = 0;
};

// Stops at a steady-clock deadline or when `cancel()` was called.
class DeadlineInterrupt final : public Interrupt {
 public:
  explicit DeadlineInterrupt(
      std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max())
      : deadline_(deadline) {}
  absl::Status Check() const override {
    if (cancelled_.load(std::memory_order_relaxed)) return absl::CancelledError("the call was cancelled");
    if (std::chrono::steady_clock::now() >= deadline_) {
      return absl::DeadlineExceededError("the deadline passed during the search");
    }
    return absl::OkStatus();
  }
  void cancel() { cancelled_.store(true, std::memory_order_relaxed); }

 private:
  std::chrono::steady_clock::time_point deadline_;
  std::atomic<bool> cancelled_{false};
};

// How many search steps pass between two polls: a poll reads the clock (~20 ns), a step costs
// ~50-100 ns, so this keeps the overhead below 0.1 % and the reaction within a millisecond.
inline constexpr uint32_t kInterruptPollSteps = 4096;

}  // namespace evr

#endif  // EVROUTE_ROUTER_BASE_INTERRUPT_H_
