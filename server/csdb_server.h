#ifndef EVROUTE_SERVER_CSDB_SERVER_H_
#define EVROUTE_SERVER_CSDB_SERVER_H_

#include <chrono>
#include <memory>
#include <string>

#include <grpcpp/grpcpp.h>

#include "absl/status/statusor.h"
#include "csdb/database.h"
#include "server/csdb_service.h"
#include "server/metrics.h"

namespace evr::server {

struct CsdbServerOptions {
  std::string listen = "127.0.0.1:50052";   // port 0: pick a free one (see port())
  std::string token;                        // bearer token for write methods
  std::string tls_cert_file, tls_key_file;  // both set: TLS, else plaintext
  bool protect_vehicle_reads = false;       // with a token: ListVehicleStops and Watch need it too
  // Unary calls in the service at once (a write until durable); beyond, RESOURCE_EXHAUSTED. 0: no limit.
  int max_queue = CsdbService::kDefaultMaxQueue;
  Metrics* metrics = nullptr;  // counts every call when set; must outlive the server
};

// A running csdb gRPC server: the Csdb service, grpc.health.v1 and server reflection.
class CsdbServer {
 public:
  static absl::StatusOr<std::unique_ptr<CsdbServer>> Start(csdb::Database* db, const CsdbServerOptions& options);
  ~CsdbServer();

  int port() const { return port_; }
  // A channel to the services without a socket (the HTTP routes' way in), without the default
  // 4 MB limit on answers: a plan's geometry across a country may be larger.
  std::shared_ptr<grpc::Channel> InProcessChannel() {
    grpc::ChannelArguments args;
    args.SetMaxReceiveMessageSize(-1);
    return server_->InProcessChannel(args);
  }
  // Calls refused because --max-queue calls were already in progress.
  uint64_t rejected_calls() const { return service_->rejected_calls(); }
  // Health NOT_SERVING, Watch streams ended, in-flight calls drained until `drain` has passed.
  void Shutdown(std::chrono::milliseconds drain);

 private:
  CsdbServer() = default;
  std::unique_ptr<CsdbService> service_;
  std::unique_ptr<grpc::Server> server_;
  int port_ = 0;
  bool stopped_ = false;
};

}  // namespace evr::server

#endif  // EVROUTE_SERVER_CSDB_SERVER_H_
