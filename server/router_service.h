#ifndef EVROUTE_SERVER_ROUTER_SERVICE_H_
#define EVROUTE_SERVER_ROUTER_SERVICE_H_

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <grpcpp/grpcpp.h>

#include "absl/status/status.h"
#include "proto/router.grpc.pb.h"
#include "router/model/energy_model.h"
#include "router/network/node_snap.h"
#include "router/planner/plan_departure.h"
#include "router/planner/planner.h"
#include "router/planner/station_distances.h"
#include "router/search/routing_data.h"
#include "router/storage/dataset.h"
#include "server/csdb_oracle.h"

namespace evr::server {

namespace routerpb = ::evr::router::v1;

// The router over gRPC (callback API): translates requests into core types, runs the search and
// translates the result back. Stateless apart from the immutable data set it maps.
//
// Threads: the gRPC callback threads only parse and answer; every search runs on a pool of
// `threads` workers, each owning its Planner and ParetoRouter (the per-thread query objects), so
// at most `threads` searches run at once and at most `max_queue` more wait; a call beyond those is
// RESOURCE_EXHAUSTED. A queued call whose deadline passes or that the client cancels is answered
// without searching.
class RouterService final : public routerpb::Router::CallbackService {
 public:
  struct Options {
    std::string dataset_path;  // reported by GetDatasetInfo
    std::string csdb_address;  // default CSDB for plans; empty: requests must name one
    // Further CSDBs a request may name in csdb.address; any other is PERMISSION_DENIED.
    std::vector<std::string> csdb_allow;
    int threads = 0;  // 0: std::thread::hardware_concurrency()
    // Searches that may wait for a worker; a call beyond them is RESOURCE_EXHAUSTED at once, so a
    // burst cannot push every queued call past its deadline. 0: no limit.
    int max_queue = kDefaultMaxQueue;
  };
  static constexpr int kDefaultMaxQueue = 256;
  // `dataset` and `data` must outlive the service.
  RouterService(const DataSet& dataset, const RoutingData& data, Options options);
  ~RouterService() override;

  // Lets the workers finish what is queued, then stops them. Call after the gRPC server has
  // shut down (in-flight calls need the workers to finish).
  void Shutdown();

  int threads() const { return static_cast<int>(workers_.size()); }
  // Searches stopped by a deadline or a cancellation (for tests and metrics).
  uint64_t interrupted_searches() const { return interrupted_.load(std::memory_order_relaxed); }
  // Calls refused because `max_queue` searches were already waiting.
  uint64_t rejected_calls() const { return rejected_.load(std::memory_order_relaxed); }

  grpc::ServerUnaryReactor* ComputeParetoRoutes(grpc::CallbackServerContext* ctx,
                                                const routerpb::ComputeParetoRoutesRequest* req,
                                                routerpb::ComputeParetoRoutesResponse* resp) override;
  grpc::ServerUnaryReactor* PlanChargingRoute(grpc::CallbackServerContext* ctx,
                                              const routerpb::PlanChargingRouteRequest* req,
                                              routerpb::PlanChargingRouteResponse* resp) override;
  grpc::ServerUnaryReactor* GetDatasetInfo(grpc::CallbackServerContext* ctx, const routerpb::GetDatasetInfoRequest* req,
                                           routerpb::DatasetInfo* resp) override;
  // Issue #18's reachable range: resolved and checked here, searched on a worker.
  grpc::ServerUnaryReactor* ComputeReachableRange(grpc::CallbackServerContext* ctx,
                                                  const routerpb::ComputeReachableRangeRequest* req,
                                                  routerpb::ComputeReachableRangeResponse* resp) override;

 private:
  class Call;
  struct Worker;
  using Job = std::function<void(Worker&)>;

  // Queues `job` for a worker; false (and `job` dropped) when `max_queue` jobs already wait.
  bool Submit(Job job);
  // RESOURCE_EXHAUSTED for a call Submit refused.
  grpc::Status Overloaded();
  // Finishes `call` with `s`, counting it in interrupted_searches() when it is the call's deadline
  // or cancellation that stopped the search.
  void FinishStopped(Call* call, const absl::Status& s);
  void WorkerLoop();
  // PlanChargingRoute's steps: on the gRPC thread, which CSDB to ask for waits (if any); on a
  // worker, the plan and the answer.
  absl::Status CheckCsdbAddress(const std::string& address) const;
  absl::Status ChooseCsdb(const routerpb::CsdbOptions& csdb, std::chrono::system_clock::time_point call_deadline,
                          std::shared_ptr<csdb::v1::Csdb::Stub>* stub, CsdbOracle::Options* oracle_options,
                          bool* fallback_now);
  void RunPlan(Worker& w, Call* call, const routerpb::PlanChargingRouteRequest& req, PlanRequest& plan_req,
               const std::optional<DepartureWindow>& window, csdb::v1::Csdb::Stub* stub,
               const CsdbOracle::Options& oracle_options, bool fallback, routerpb::PlanChargingRouteResponse* resp);

  const DataSet& dataset_;
  const RoutingData& data_;
  Options options_;
  NodeSnapper snapper_;
  PaperEnergyModel energy_;                            // the data set's B(v), which its precomputed energies follow
  std::shared_ptr<const StationDistances> distances_;  // shared by every worker's Planner
  routerpb::DatasetInfo info_;                         // without the station list
  google::protobuf::RepeatedPtrField<routerpb::StationInfo> station_list_;
  CsdbChannels csdb_;
  std::atomic<uint64_t> interrupted_{0};
  std::atomic<uint64_t> rejected_{0};

  std::mutex mu_;
  std::condition_variable cv_;
  std::deque<Job> queue_;
  bool stopping_ = false;
  std::vector<std::thread> workers_;
};

}  // namespace evr::server

#endif  // EVROUTE_SERVER_ROUTER_SERVICE_H_
