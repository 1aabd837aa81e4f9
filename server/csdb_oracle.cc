#include "server/csdb_oracle.h"

#include <algorithm>
#include <limits>

#include "absl/strings/str_cat.h"

namespace evr::server {

namespace csdbpb = ::evr::csdb::v1;

CsdbOracle::CsdbOracle(csdbpb::Csdb::StubInterface* stub, Options options)
    : stub_(stub), options_(std::move(options)) {}

void CsdbOracle::ExpectedWait(std::span<const WaitQuery> queries, std::span<double> wait_s) const {
  std::fill(wait_s.begin(), wait_s.end(), 0.0);
  const size_t n = std::min(queries.size(), wait_s.size());
  for (size_t begin = 0; begin < n && !has_failed_.load(std::memory_order_relaxed); begin += kMaxBatch) {
    const size_t end = std::min(n, begin + kMaxBatch);
    csdbpb::EstimateWaitsRequest req;
    req.set_scenario(options_.scenario);
    req.set_use_statistics(options_.use_statistics);
    if (options_.now) req.set_now(*options_.now);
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
      // NOT_FOUND / INVALID_ARGUMENT are the request's fault (unknown scenario, a CSDB serving
      // another data set's stations) and keep their code; everything else means unreachable.
      // NOT_FOUND / INVALID_ARGUMENT are the request's fault (unknown scenario, a CSDB serving
      // another data set's stations) and keep their code; everything else means unreachable.
      absl::StatusCode code = absl::StatusCode::kUnavailable;
      if (s.error_code() == grpc::StatusCode::NOT_FOUND) code = absl::StatusCode::kNotFound;
      if (s.error_code() == grpc::StatusCode::INVALID_ARGUMENT) code = absl::StatusCode::kInvalidArgument;
      const std::string what =
          s.ok() ? absl::StrCat("answered ", resp.estimates_size(), " estimates for ", end - begin, " queries")
                 : s.error_message();
      failed_ = absl::Status(code, absl::StrCat("CSDB EstimateWaits failed: ", what));
      has_failed_.store(true, std::memory_order_relaxed);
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
  auto stub = std::shared_ptr<csdbpb::Csdb::Stub>(
      csdbpb::Csdb::NewStub(grpc::CreateChannel(address, grpc::InsecureChannelCredentials())));
  stubs_.emplace(address, stub);
  return stub;
}

}  // namespace evr::server
