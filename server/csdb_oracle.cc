#include "server/csdb_oracle.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "absl/strings/str_cat.h"

namespace evr::server {

namespace csdbpb = ::evr::csdb::v1;

namespace {

// NOT_FOUND / INVALID_ARGUMENT are the request's fault (unknown scenario, a CSDB serving another
// data set's stations) and keep their code; everything else means unreachable.
absl::StatusCode FailureCode(const grpc::Status& s) {
  if (s.error_code() == grpc::StatusCode::NOT_FOUND) return absl::StatusCode::kNotFound;
  if (s.error_code() == grpc::StatusCode::INVALID_ARGUMENT) return absl::StatusCode::kInvalidArgument;
  return absl::StatusCode::kUnavailable;
}

// The CSDB's latest accepted time (csdb::kMaxTime, the year ~2500).
constexpr double kLatestArrivalS = 16'725'225'600.0;

// Seconds to the CSDB's whole milliseconds, rounded as it rounds them (csdb::TimeFromSeconds).
int64_t Ms(double seconds) { return static_cast<int64_t>(std::round(seconds * 1000.0)); }

double WallClockSeconds() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

}  // namespace

CsdbOracle::CsdbOracle(csdbpb::Csdb::StubInterface* stub, Options options) : stub_(stub), options_(std::move(options)) {
  if (options_.per_batch) mode_ = Mode::kBatch;
}

void CsdbOracle::Fail(absl::StatusCode code, std::string message) const {
  failed_ = absl::Status(code, std::move(message));
  has_failed_.store(true, std::memory_order_relaxed);
}

bool CsdbOracle::Fetch(std::optional<double> latest_s) const {
  // The window is relative to the CSDB's now, which the client knows only once it has answered
  // (or when the request brings it).
  const double now_s = options_.now               ? *options_.now
                       : mode_ == Mode::kProfiles ? static_cast<double>(profiles_.now_ms) / 1000.0
                                                  : WallClockSeconds();
  const double ahead = latest_s ? std::max(0.0, *latest_s - now_s) : 0.0;
  // Beyond the CSDB's limit the call fails as EstimateWaits would for that arrival.
  const double horizon = std::max(ahead, std::min(ahead + options_.profile_window_s, kMaxWindowS));
  csdbpb::EstimateWaitProfilesRequest req;
  req.set_scenario(options_.scenario);
  req.set_use_statistics(options_.use_statistics);
  if (options_.now) req.set_now(*options_.now);
  req.set_horizon(horizon);
  req.set_connectors(options_.connectors);
  grpc::ClientContext ctx;
  ctx.set_deadline(options_.deadline);
  csdbpb::EstimateWaitProfilesResponse resp;
  ++calls_;
  const grpc::Status s = stub_->EstimateWaitProfiles(&ctx, req, &resp);
  if (s.error_code() == grpc::StatusCode::UNIMPLEMENTED || s.error_code() == grpc::StatusCode::RESOURCE_EXHAUSTED) {
    mode_ = Mode::kBatch;  // an older CSDB, or profiles too large for the channel's message limit
    return true;
  }
  if (!s.ok()) {
    Fail(FailureCode(s), absl::StrCat("CSDB EstimateWaitProfiles failed: ", s.error_message()));
    return false;
  }
  Profiles p;
  p.now_ms = Ms(resp.now());
  p.until_ms = Ms(resp.until());
  const size_t n = static_cast<size_t>(resp.profiles_size());
  p.begin.reserve(n + 1);
  p.initial_ms.reserve(n);
  p.in_service.reserve(n);
  p.begin.push_back(0);
  for (size_t i = 0; i < n; ++i) {
    const csdbpb::WaitProfile& w = resp.profiles(static_cast<int>(i));
    if (w.station() != i || w.arrival_times_size() != w.charge_start_times_size()) {
      Fail(absl::StatusCode::kUnavailable,
           absl::StrCat("CSDB EstimateWaitProfiles failed: malformed answer at profile ", i));
      return false;
    }
    p.initial_ms.push_back(Ms(w.initial_start_time()));
    p.in_service.push_back(w.in_service());
    for (double a : w.arrival_times()) p.arrival_ms.push_back(Ms(a));
    for (double v : w.charge_start_times()) p.start_ms.push_back(Ms(v));
    p.begin.push_back(static_cast<uint32_t>(p.arrival_ms.size()));
  }
  profiles_ = std::move(p);
  mode_ = Mode::kProfiles;
  return true;
}

void CsdbOracle::ExpectedWait(std::span<const WaitQuery> queries, std::span<double> wait_s) const {
  std::fill(wait_s.begin(), wait_s.end(), 0.0);
  const size_t n = std::min(queries.size(), wait_s.size());
  if (n == 0 || has_failed_.load(std::memory_order_relaxed)) return;
  double latest = -std::numeric_limits<double>::infinity();
  bool valid = true;  // the CSDB would accept every arrival (else it says what is wrong)
  for (size_t i = 0; i < n; ++i) {
    const double a = queries[i].arrival_s;
    if (!(a >= 0 && a <= kLatestArrivalS)) valid = false;
    latest = std::max(latest, a);
  }
  if (mode_ == Mode::kUnknown && !Fetch(valid ? std::optional<double>(latest) : std::nullopt)) return;
  if (mode_ == Mode::kProfiles && valid && Ms(latest) > profiles_.until_ms && !Fetch(latest)) return;
  if (mode_ != Mode::kProfiles || !valid || Ms(latest) > profiles_.until_ms) {
    Batched(queries.first(n), wait_s.first(n));
    return;
  }
  const Profiles& p = profiles_;
  for (size_t i = 0; i < n; ++i) {
    const uint32_t s = queries[i].station;
    if (s >= p.stations()) {
      Fail(absl::StatusCode::kNotFound,
           absl::StrCat("CSDB wait profiles: station ", s, " does not exist (the CSDB knows stations 0..",
                        static_cast<int64_t>(p.stations()) - 1, ")"));
      std::fill(wait_s.begin(), wait_s.end(), 0.0);
      return;
    }
    if (!p.in_service[s]) {
      // No charge point in service: the station cannot be used (the planner drops infinite waits).
      wait_s[i] = std::numeric_limits<double>::infinity();
      continue;
    }
    const int64_t t = std::max(Ms(queries[i].arrival_s), p.now_ms);
    const auto first = p.arrival_ms.begin() + p.begin[s], last = p.arrival_ms.begin() + p.begin[s + 1];
    const auto after = std::lower_bound(first, last, t);  // the first breakpoint at or after t
    const int64_t free =
        after == first ? p.initial_ms[s] : p.start_ms[static_cast<size_t>(after - p.arrival_ms.begin()) - 1];
    wait_s[i] = static_cast<double>(std::max(t, free) - t) / 1000.0;
  }
}

void CsdbOracle::Batched(std::span<const WaitQuery> queries, std::span<double> wait_s) const {
  const size_t n = queries.size();
  for (size_t begin = 0; begin < n && !has_failed_.load(std::memory_order_relaxed); begin += kMaxBatch) {
    const size_t end = std::min(n, begin + kMaxBatch);
    csdbpb::EstimateWaitsRequest req;
    req.set_scenario(options_.scenario);
    req.set_use_statistics(options_.use_statistics);
    if (options_.now) req.set_now(*options_.now);
    req.set_connectors(options_.connectors);
    req.mutable_queries()->Reserve(static_cast<int>(end - begin));
    for (size_t i = begin; i < end; ++i) {
      csdbpb::WaitQuery* q = req.add_queries();
      q->set_station(absl::StrCat("stations/", queries[i].station));
      q->set_arrival_time(queries[i].arrival_s);
    }
    grpc::ClientContext ctx;
    ctx.set_deadline(options_.deadline);
    csdbpb::EstimateWaitsResponse resp;
    ++calls_;
    const grpc::Status s = stub_->EstimateWaits(&ctx, req, &resp);
    if (!s.ok() || resp.estimates_size() != static_cast<int>(end - begin)) {
      const std::string what =
          s.ok() ? absl::StrCat("answered ", resp.estimates_size(), " estimates for ", end - begin, " queries")
                 : s.error_message();
      Fail(s.ok() ? absl::StatusCode::kUnavailable : FailureCode(s), absl::StrCat("CSDB EstimateWaits failed: ", what));
      std::fill(wait_s.begin(), wait_s.end(), 0.0);
      return;
    }
    for (size_t i = begin; i < end; ++i) {
      const csdbpb::WaitEstimate& e = resp.estimates(static_cast<int>(i - begin));
      // No charge point in service: the station cannot be used (the planner drops infinite waits).
      wait_s[i] = e.in_service() ? std::max(0.0, e.wait()) : std::numeric_limits<double>::infinity();
    }
  }
}

absl::Status CsdbOracle::failed() const {
  if (!has_failed_.load(std::memory_order_relaxed)) return absl::OkStatus();
  return failed_;
}

absl::Status CallInterrupt::Check() const {
  if (absl::Status s = deadline_.Check(); !s.ok()) return s;
  if (oracle_ != nullptr) return oracle_->failed();
  return absl::OkStatus();
}

std::shared_ptr<csdbpb::Csdb::Stub> CsdbChannels::Get(const std::string& address) {
  std::lock_guard<std::mutex> lock(mu_);
  auto it = stubs_.find(address);
  if (it != stubs_.end()) return it->second;
  if (stubs_.size() >= kMaxChannels) stubs_.clear();  // callers keep their shared_ptr alive
  // Wait profiles of every station can exceed gRPC's default 4 MB per message.
  grpc::ChannelArguments args;
  args.SetMaxReceiveMessageSize(kMaxReceiveBytes);
  auto stub = std::shared_ptr<csdbpb::Csdb::Stub>(
      csdbpb::Csdb::NewStub(grpc::CreateCustomChannel(address, grpc::InsecureChannelCredentials(), args)));
  stubs_.emplace(address, stub);
  return stub;
}

}  // namespace evr::server
