#ifndef EVROUTE_SERVER_CSDB_ORACLE_H_
#define EVROUTE_SERVER_CSDB_ORACLE_H_

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <grpcpp/grpcpp.h>

#include "absl/container/flat_hash_map.h"
#include "absl/status/status.h"
#include "proto/csdb.grpc.pb.h"
#include "router/base/interrupt.h"
#include "router/planner/planner.h"

namespace evr::server {

// The planner's waiting-time oracle over a CSDB, under the router call's deadline. One object
// per plan; nothing is cached across plans, so waits are as fresh as the CSDB's data.
//
// On its first question it fetches the wait profiles of every station with one
// EstimateWaitProfiles call (arrivals from now to `profile_window_s` past the latest time asked,
// at most 7 days ahead) and from then on answers locally, exactly as EstimateWaits would have
// answered at the time of that call; a question beyond the window fetches a wider one. A CSDB
// without EstimateWaitProfiles (UNIMPLEMENTED), profiles larger than the channel accepts
// (RESOURCE_EXHAUSTED), or `per_batch` make every batch the planner asks one EstimateWaits call
// instead (several beyond the CSDB's 10,000 queries per call). After the first failure it
// answers zeros without calling again and failed() says why; the caller then either fails the
// plan (UNAVAILABLE) or keeps it as a zero-wait fallback.
class CsdbOracle final : public WaitingOracle {
 public:
  static constexpr size_t kMaxBatch = 10'000;
  // The CSDB refuses windows reaching further than this after its now.
  static constexpr double kMaxWindowS = 7 * 24 * 3600.0;

  struct Options {
    std::string scenario;
    bool use_statistics = false;
    std::optional<double> now;  // the CSDB's clock; unset: its wall clock
    std::chrono::system_clock::time_point deadline = std::chrono::system_clock::time_point::max();
    // One EstimateWaits call per batch, as with a CSDB that predates EstimateWaitProfiles.
    bool per_batch = false;
    // Profiles reach this far past the latest arrival asked when they are fetched. Longer
    // windows save calls for long trips but make the CSDB generate (and keep) statistical stops
    // that far ahead at every station.
    double profile_window_s = 12 * 3600.0;
    // The car's connectors (csdb.proto's bitmask, router ConnectorMask bits): the CSDB estimates
    // each wait over the points that fit them. 0: any point (the paper's model). A CSDB that
    // predates the field ignores it and answers for any point.
    uint32_t connectors = 0;
  };
  CsdbOracle(evr::csdb::v1::Csdb::StubInterface* stub, Options options);

  void ExpectedWait(std::span<const WaitQuery> queries, std::span<double> wait_s) const override;
  // Per batch, a call costs a loopback round trip (~0.1-0.3 ms) against ~10 us for an exact edge
  // evaluation, so larger batches win. With profiles the answers are local and the batch size
  // barely matters (Hamburg-Munich: 443 exact evaluations at 64 against 435 at 1, the same
  // time). Kept at 64 so that plans stay those of the batched search in both modes; the
  // questions differ in number (the planner skips candidates that cannot win), not in answers.
  size_t PreferredBatch() const override { return kPreferredBatch; }
  // With profiles, after the first question (before it, and in batch mode, a question is a call).
  bool AnswersLocally() const override { return mode_ == Mode::kProfiles; }
  static constexpr size_t kPreferredBatch = 64;

  // The first error (prefixed with what failed); ok while every call succeeded.
  absl::Status failed() const;
  // RPCs made (EstimateWaitProfiles and EstimateWaits calls).
  uint64_t calls() const { return calls_; }
  // Whether answers come from profiles (false before the first question and after a fallback to
  // EstimateWaits).
  bool using_profiles() const { return mode_ == Mode::kProfiles; }

 private:
  enum class Mode { kUnknown, kProfiles, kBatch };
  // Wait profiles of every station the CSDB knows, in whole milliseconds (see WaitProfile in
  // proto/csdb.proto), flat: station s has breakpoints [begin[s], begin[s + 1]).
  struct Profiles {
    int64_t now_ms = 0;
    int64_t until_ms = 0;
    std::vector<uint32_t> begin;
    std::vector<int64_t> initial_ms;
    std::vector<bool> in_service;
    std::vector<int64_t> arrival_ms;
    std::vector<int64_t> start_ms;
    size_t stations() const { return initial_ms.size(); }
  };

  void Batched(std::span<const WaitQuery> queries, std::span<double> wait_s) const;
  // Fetches profiles reaching past `latest_s` (seconds; unset: now). Sets mode_: kProfiles, or
  // kBatch when the CSDB does not know the call; false after a failure.
  bool Fetch(std::optional<double> latest_s) const;
  void Fail(absl::StatusCode code, std::string message) const;

  evr::csdb::v1::Csdb::StubInterface* stub_;
  Options options_;
  // ExpectedWait is const in the interface; the planner calls it from one thread per plan.
  mutable Mode mode_ = Mode::kUnknown;
  mutable Profiles profiles_;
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
  static constexpr int kMaxReceiveBytes = 256 << 20;
  // Never null; the stub stays valid while the caller holds it.
  std::shared_ptr<evr::csdb::v1::Csdb::Stub> Get(const std::string& address);

 private:
  std::mutex mu_;
  absl::flat_hash_map<std::string, std::shared_ptr<evr::csdb::v1::Csdb::Stub>> stubs_;
};

}  // namespace evr::server

#endif  // EVROUTE_SERVER_CSDB_ORACLE_H_
