#ifndef EVROUTE_SERVER_CSDB_SERVICE_H_
#define EVROUTE_SERVER_CSDB_SERVICE_H_

#include <atomic>
#include <memory>
#include <mutex>
#include <set>
#include <string>

#include <grpcpp/grpcpp.h>

#include "csdb/database.h"
#include "proto/csdb.grpc.pb.h"

namespace evr::server {

namespace csdbpb = ::evr::csdb::v1;

// The CSDB over gRPC (callback API): parses requests into core types, calls csdb::Database,
// writes the answer. Writes are acknowledged only when the store has them on disk.
//
// Overload: a unary call holds one of `max_queue` places from its admission until its handler
// returns or, for a write, until the store has it on disk; a call that finds them all taken is
// RESOURCE_EXHAUSTED at once, so that a burst queued on the database's locks or on the disk
// cannot push every call past its deadline (the router's --max-queue, for the CSDB).
class CsdbService final : public csdbpb::Csdb::CallbackService {
 public:
  struct Options {
    std::string token;  // non-empty: write methods need "authorization: Bearer <token>"
    // With a token: ListVehicleStops and Watch need it too, since they show where a vehicle
    // will be (a vehicle's stops are personal data; the station-level reads stay open).
    bool protect_vehicle_reads = false;
    int max_queue = kDefaultMaxQueue;  // unary calls in the service at once; 0: no limit
  };
  static constexpr int kDefaultMaxQueue = 256;
  CsdbService(csdb::Database* db, Options options);
  ~CsdbService() override;

  // Ends every Watch stream (UNAVAILABLE) so that the server can shut down.
  void Shutdown();
  // Calls refused because `max_queue` calls were already in the service.
  uint64_t rejected_calls() const { return rejected_.load(std::memory_order_relaxed); }

  grpc::ServerUnaryReactor* GetStation(grpc::CallbackServerContext* ctx, const csdbpb::GetStationRequest* req,
                                       csdbpb::Station* resp) override;
  grpc::ServerUnaryReactor* ListStations(grpc::CallbackServerContext* ctx, const csdbpb::ListStationsRequest* req,
                                         csdbpb::ListStationsResponse* resp) override;
  grpc::ServerUnaryReactor* CreateScenario(grpc::CallbackServerContext* ctx, const csdbpb::CreateScenarioRequest* req,
                                           csdbpb::Scenario* resp) override;
  grpc::ServerUnaryReactor* GetScenario(grpc::CallbackServerContext* ctx, const csdbpb::GetScenarioRequest* req,
                                        csdbpb::Scenario* resp) override;
  grpc::ServerUnaryReactor* ListScenarios(grpc::CallbackServerContext* ctx, const csdbpb::ListScenariosRequest* req,
                                          csdbpb::ListScenariosResponse* resp) override;
  grpc::ServerUnaryReactor* ResetScenario(grpc::CallbackServerContext* ctx, const csdbpb::ResetScenarioRequest* req,
                                          csdbpb::Scenario* resp) override;
  grpc::ServerUnaryReactor* DeleteScenario(grpc::CallbackServerContext* ctx, const csdbpb::DeleteScenarioRequest* req,
                                           csdbpb::DeleteScenarioResponse* resp) override;
  grpc::ServerUnaryReactor* AnnounceStops(grpc::CallbackServerContext* ctx, const csdbpb::AnnounceStopsRequest* req,
                                          csdbpb::AnnounceStopsResponse* resp) override;
  grpc::ServerUnaryReactor* CancelStops(grpc::CallbackServerContext* ctx, const csdbpb::CancelStopsRequest* req,
                                        csdbpb::CancelStopsResponse* resp) override;
  grpc::ServerUnaryReactor* ListVehicleStops(grpc::CallbackServerContext* ctx,
                                             const csdbpb::ListVehicleStopsRequest* req,
                                             csdbpb::ListVehicleStopsResponse* resp) override;
  grpc::ServerUnaryReactor* ReportStatus(grpc::CallbackServerContext* ctx, const csdbpb::ReportStatusRequest* req,
                                         csdbpb::ReportStatusResponse* resp) override;
  grpc::ServerUnaryReactor* ImportStatistics(grpc::CallbackServerContext* ctx,
                                             const csdbpb::ImportStatisticsRequest* req,
                                             csdbpb::ImportStatisticsResponse* resp) override;
  grpc::ServerUnaryReactor* ExportStatistics(grpc::CallbackServerContext* ctx,
                                             const csdbpb::ExportStatisticsRequest* req,
                                             csdbpb::ExportStatisticsResponse* resp) override;
  grpc::ServerUnaryReactor* EstimateWaits(grpc::CallbackServerContext* ctx, const csdbpb::EstimateWaitsRequest* req,
                                          csdbpb::EstimateWaitsResponse* resp) override;
  grpc::ServerUnaryReactor* EstimateWaitProfiles(grpc::CallbackServerContext* ctx,
                                                 const csdbpb::EstimateWaitProfilesRequest* req,
                                                 csdbpb::EstimateWaitProfilesResponse* resp) override;
  grpc::ServerWriteReactor<csdbpb::WaitChange>* Watch(grpc::CallbackServerContext* ctx,
                                                      const csdbpb::WatchRequest* req) override;
  grpc::ServerUnaryReactor* Ping(grpc::CallbackServerContext* ctx, const csdbpb::PingRequest* req,
                                 csdbpb::PingResponse* resp) override;

 private:
  class WatchReactor;
  friend class WatchReactor;

  // One admitted unary call's place among `max_queue`, given back when the last copy goes.
  class Place {
   public:
    explicit Place(std::atomic<int>* taken) : taken_(taken) {}
    Place(const Place&) = delete;
    Place& operator=(const Place&) = delete;
    ~Place() { taken_->fetch_sub(1, std::memory_order_relaxed); }

   private:
    std::atomic<int>* taken_;
  };
  using PlaceHandle = std::shared_ptr<Place>;

  // Checks the deadline and, when `needs_token` (writes, protected vehicle reads), the bearer
  // token; with `place`, takes one of `max_queue` places into it (RESOURCE_EXHAUSTED if none).
  grpc::Status Admit(grpc::CallbackServerContext* ctx, bool needs_token, PlaceHandle* place = nullptr);
  // Finishes `reactor` once `written` is durable, and only then gives its place back.
  void FinishWhenDurable(grpc::ServerUnaryReactor* reactor, PlaceHandle place,
                         const absl::StatusOr<csdb::Written>& written);
  void Forget(WatchReactor* reactor);

  csdb::Database* db_;
  Options options_;
  std::mutex watches_mu_;
  std::set<WatchReactor*> watches_;
  bool shutting_down_ = false;
  std::atomic<int> places_taken_{0};
  std::atomic<uint64_t> rejected_{0};
};

// Resource names: "stations/17" -> 17, "scenarios/x" (or "") -> "x" ("default").
absl::StatusOr<uint32_t> ParseStationName(absl::string_view name);
absl::StatusOr<std::string> ParseScenarioName(absl::string_view name);
grpc::Status ToGrpc(const absl::Status& status);

}  // namespace evr::server

#endif  // EVROUTE_SERVER_CSDB_SERVICE_H_
