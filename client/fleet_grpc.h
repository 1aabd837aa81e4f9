#ifndef EVROUTE_CLIENT_FLEET_GRPC_H_
#define EVROUTE_CLIENT_FLEET_GRPC_H_

// The fleet's RouterApi and CsdbApi over gRPC (proto/router.proto, proto/csdb.proto). Every call
// is timed into a LatencyRecorder under its method name.

#include <atomic>
#include <condition_variable>
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include <grpcpp/grpcpp.h>

#include "client/fleet_api.h"
#include "proto/csdb.grpc.pb.h"
#include "proto/router.grpc.pb.h"

namespace evr::fleet {

// A channel to ADDR (host:port) with the limits a load test needs (no message size cap).
std::shared_ptr<grpc::Channel> MakeChannel(const std::string& address);

class GrpcRouter final : public RouterApi {
 public:
  GrpcRouter(std::shared_ptr<grpc::Channel> channel, LatencyRecorder* latency, double deadline_s = 120);
  absl::StatusOr<TripPlan> Plan(const PlanQuery& query) override;
  absl::StatusOr<std::vector<RouteSummary>> Pareto(uint32_t from_node, uint32_t to_node) override;
  absl::StatusOr<DatasetSummary> Info() override;

 private:
  std::unique_ptr<evr::router::v1::Router::Stub> stub_;
  LatencyRecorder* latency_;
  double deadline_s_;
};

class GrpcCsdb final : public CsdbApi {
 public:
  GrpcCsdb(std::shared_ptr<grpc::Channel> channel, LatencyRecorder* latency, std::string token = "",
           double settle_quiet_ms = 3);
  ~GrpcCsdb() override;

  absl::Status PrepareScenario(const std::string& scenario, double now) override;
  absl::Status Announce(const std::string& scenario, const std::string& vehicle, const std::string& trip,
                        const std::vector<AnnouncedStop>& stops, Connectors connectors, double now) override;
  absl::Status Cancel(const std::string& scenario, const std::string& vehicle, const std::string& trip,
                      double now) override;
  absl::Status Report(const std::string& scenario, uint32_t station, const std::vector<PointStatus>& points,
                      double now) override;
  absl::StatusOr<std::vector<double>> EstimateWaits(const std::string& scenario, const std::vector<WaitQuery>& queries,
                                                    bool use_statistics, double now) override;
  absl::StatusOr<uint64_t> Watch(const std::string& scenario, const std::string& vehicle, double threshold_s,
                                 bool use_statistics, double now, int expected_initial, WatchSink sink) override;
  void Unwatch(uint64_t handle) override;
  void Settle() override;
  absl::Status ImportStatistics(const std::string& scenario, const std::string& csv, double now) override;
  absl::StatusOr<std::string> ExportStatistics(const std::string& scenario) override;

  class WatchStream;

 private:
  std::unique_ptr<grpc::ClientContext> Context(bool write, double deadline_s = 30) const;
  void Received();

  std::unique_ptr<evr::csdb::v1::Csdb::Stub> stub_;
  LatencyRecorder* latency_;
  std::string token_;
  double settle_quiet_ms_;
  std::mutex mu_;
  std::condition_variable cv_;
  uint64_t received_ = 0;  // Watch messages so far, all streams
  uint64_t next_handle_ = 1;
  std::map<uint64_t, std::unique_ptr<WatchStream>> streams_;
};

}  // namespace evr::fleet

#endif  // EVROUTE_CLIENT_FLEET_GRPC_H_
