#ifndef EVROUTE_SERVER_CSDB_ORACLE_H_
#define EVROUTE_SERVER_CSDB_ORACLE_H_

#include <grpcpp/grpcpp.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <string>

#include "absl/container/flat_hash_map.h"
#include "absl/status/status.h"
#include "proto/csdb.grpc.pb.h"
#include "router/interrupt.h"
#include "router/planner.h"

namespace evr::server {

// The planner's waiting-time oracle over a CSDB: each batch the planner asks is one EstimateWaits
// call (several when it exceeds the CSDB's 10,000 queries per call), under the router call's
// deadline. One object per plan; nothing is cached across calls, so waits are as fresh as the
// CSDB's data. After the first failure it answers zeros without calling again and failed() says
// why; the caller then either fails the plan (UNAVAILABLE) or keeps it as a zero-wait fallback.
class CsdbOracle final : public WaitingOracle {
 public:
  static constexpr size_t kMaxBatch = 10'000;

  struct Options {
    std::string scenario;
    bool use_statistics = false;
    std::optional<double> now;  // the CSDB's clock; unset: its wall clock
    std::chrono::system_clock::time_point deadline = std::chrono::system_clock::time_point::max();
  };
  CsdbOracle(evr::csdb::v1::Csdb::StubInterface* stub, Options options);

  void ExpectedWait(std::span<const WaitQuery> queries, std::span<double> wait_s) const override;
  // A call costs a loopback round trip (~0.1-0.3 ms) against ~10 us for an exact edge evaluation.
  size_t PreferredBatch() const override { return kPreferredBatch; }
  static constexpr size_t kPreferredBatch = 64;

  // The first error (prefixed with what failed); ok while every call succeeded.
  absl::Status failed() const;
  uint64_t calls() const { return calls_; }

 private:
  evr::csdb::v1::Csdb::StubInterface* stub_;
  Options options_;
  // ExpectedWait is const in the interface; the planner calls it from one thread per plan.
  mutable uint64_t calls_ = 0;
  mutable absl::Status failed_;
  mutable std::atomic<bool> has_failed_{false};
};

// An Interrupt for one router call: the call's deadline, the client's cancellation, and a CSDB
// failure that no fallback covers (so that the search stops instead of planning on zeros).
class CallInterrupt final : public Interrupt {
 public:
  explicit CallInterrupt(std::chrono::steady_clock::time_point deadline) : deadline_(deadline) {}
  absl::Status Check() const override;
  void Cancel() { deadline_.cancel(); }
  void set_oracle(const CsdbOracle* oracle) { oracle_ = oracle; }
  // Deadline or cancellation only (not the oracle).
  absl::Status CheckCall() const { return deadline_.Check(); }

 private:
  DeadlineInterrupt deadline_;
  const CsdbOracle* oracle_ = nullptr;
};

// Channels (thread-safe, reconnecting) to CSDB addresses: the server's --csdb and any a request
// names. Bounded so that requests naming many addresses cannot grow it without limit.
class CsdbChannels {
 public:
  static constexpr size_t kMaxChannels = 16;
  // Never null; the stub stays valid while the caller holds it.
  std::shared_ptr<evr::csdb::v1::Csdb::Stub> Get(const std::string& address);

 private:
  std::mutex mu_;
  absl::flat_hash_map<std::string, std::shared_ptr<evr::csdb::v1::Csdb::Stub>> stubs_;
};

}  // namespace evr::server

#endif  // EVROUTE_SERVER_CSDB_ORACLE_H_
