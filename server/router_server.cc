#include "server/router_server.h"

#include <memory>
#include <utility>
#include <vector>

#include <grpcpp/ext/proto_server_reflection_plugin.h>
#include <grpcpp/health_check_service_interface.h>

#include "absl/strings/str_cat.h"
#include "router/storage/routing_sections.h"
#include "server/grpc_metrics.h"

namespace evr::server {
namespace {

constexpr char kServiceName[] = "evr.router.v1.Router";

}  // namespace

absl::StatusOr<std::unique_ptr<RouterServer>> RouterServer::Start(const RouterServerOptions& options) {
  if (options.dataset.empty()) return absl::InvalidArgumentError("a data set file is required");
  absl::StatusOr<DataSet> dataset = DataSet::Open(options.dataset);
  if (!dataset.ok()) return dataset.status();
  std::unique_ptr<RouterServer> s(new RouterServer());
  s->dataset_ = std::make_unique<DataSet>(*std::move(dataset));
  absl::StatusOr<RoutingData> data = LoadRoutingData(*s->dataset_);
  if (!data.ok()) {
    return absl::Status(data.status().code(),
                        absl::StrCat("'", options.dataset, "' has no usable routing data: ", data.status().message()));
  }
  s->data_ = *std::move(data);
  s->service_ = std::make_unique<RouterService>(
      *s->dataset_, s->data_,
      RouterService::Options{options.dataset, options.csdb, options.csdb_allow, options.threads, options.max_queue});
  grpc::EnableDefaultHealthCheckService(true);
  grpc::reflection::InitProtoReflectionServerBuilderPlugin();
  grpc::ServerBuilder builder;
  builder.AddListeningPort(options.listen, grpc::InsecureServerCredentials(), &s->port_);
  builder.RegisterService(s->service_.get());
  if (options.metrics != nullptr) {
    std::vector<std::unique_ptr<grpc::experimental::ServerInterceptorFactoryInterface>> interceptors;
    interceptors.push_back(MetricsInterceptorFactory(options.metrics, /*router=*/true));
    builder.experimental().SetInterceptorCreators(std::move(interceptors));
  }
  s->server_ = builder.BuildAndStart();
  if (!s->server_ || s->port_ == 0) {
    return absl::UnavailableError(absl::StrCat("cannot listen on '", options.listen, "'"));
  }
  grpc::HealthCheckServiceInterface* health = s->server_->GetHealthCheckService();
  health->SetServingStatus(kServiceName, true);
  health->SetServingStatus(true);
  return s;
}

RouterServer::~RouterServer() { Shutdown(std::chrono::milliseconds(0)); }

void RouterServer::Shutdown(std::chrono::milliseconds drain) {
  if (stopped_) return;
  stopped_ = true;
  if (server_) {
    server_->GetHealthCheckService()->SetServingStatus(kServiceName, false);
    server_->GetHealthCheckService()->SetServingStatus(false);
    server_->Shutdown(std::chrono::system_clock::now() + drain);
    server_->Wait();
  }
  if (service_) service_->Shutdown();
}

}  // namespace evr::server
