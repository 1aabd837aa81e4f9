#ifndef EVROUTE_SERVER_ROUTER_SERVER_H_
#define EVROUTE_SERVER_ROUTER_SERVER_H_

#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include <grpcpp/grpcpp.h>

#include "absl/status/statusor.h"
#include "router/search/routing_data.h"
#include "router/storage/dataset.h"
#include "server/metrics.h"
#include "server/router_service.h"

namespace evr::server {

struct RouterServerOptions {
  std::string listen = "127.0.0.1:50051";  // port 0: pick a free one (see port())
  std::string dataset;                     // the data set file to map
  std::string csdb;                        // default CSDB address; empty: none
  std::vector<std::string> csdb_allow;     // further CSDB addresses requests may name
  int threads = 0;                         // search workers; 0: one per core
  // Searches that may wait for a worker; beyond, calls are RESOURCE_EXHAUSTED. 0: no limit.
  int max_queue = RouterService::kDefaultMaxQueue;
  Metrics* metrics = nullptr;  // counts every call when set; must outlive the server
};

// A running router gRPC server over one mapped data set: the Router service, grpc.health.v1 and
// server reflection.
class RouterServer {
 public:
  static absl::StatusOr<std::unique_ptr<RouterServer>> Start(const RouterServerOptions& options);
  ~RouterServer();

  int port() const { return port_; }
  // A channel to the services without a socket (the HTTP routes' way in), without the default
  // 4 MB limit on answers: a plan's geometry across a country may be larger.
  std::shared_ptr<grpc::Channel> InProcessChannel() {
    grpc::ChannelArguments args;
    args.SetMaxReceiveMessageSize(-1);
    return server_->InProcessChannel(args);
  }
  RouterService& service() { return *service_; }
  const RoutingData& data() const { return data_; }
  const DataSet& dataset() const { return *dataset_; }
  // Health NOT_SERVING, then in-flight calls drain until `drain` has passed (after that they are
  // cancelled, which stops their searches), then the workers stop.
  void Shutdown(std::chrono::milliseconds drain);

 private:
  RouterServer() = default;
  std::unique_ptr<DataSet> dataset_;
  RoutingData data_;
  std::unique_ptr<RouterService> service_;
  std::unique_ptr<grpc::Server> server_;
  int port_ = 0;
  bool stopped_ = false;
};

}  // namespace evr::server

#endif  // EVROUTE_SERVER_ROUTER_SERVER_H_
