#include "server/csdb_server.h"

#include <memory>
#include <utility>
#include <vector>

#include <grpcpp/ext/proto_server_reflection_plugin.h>
#include <grpcpp/health_check_service_interface.h>

#include "absl/strings/str_cat.h"
#include "server/grpc_metrics.h"
#include "server/server_main.h"

namespace evr::server {
namespace {

constexpr char kServiceName[] = "evr.csdb.v1.Csdb";

// gRPC only logs why it rejects PEM data and then fails to listen, which would read as an address
// problem; the common mistakes (swapped or non-PEM files) are caught here with the file's name.
absl::Status CheckPem(const std::string& pem, const char* marker, const std::string& path, const char* what) {
  if (pem.find("-----BEGIN ") == std::string::npos || pem.find(marker) == std::string::npos) {
    return absl::InvalidArgumentError(absl::StrCat("'", path, "' is not a PEM ", what, " (no '", marker, "')"));
  }
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<std::unique_ptr<CsdbServer>> CsdbServer::Start(csdb::Database* db, const CsdbServerOptions& options) {
  std::shared_ptr<grpc::ServerCredentials> credentials = grpc::InsecureServerCredentials();
  if (!options.tls_cert_file.empty() || !options.tls_key_file.empty()) {
    if (options.tls_cert_file.empty() || options.tls_key_file.empty()) {
      return absl::InvalidArgumentError("TLS needs both a certificate and a key file");
    }
    absl::StatusOr<std::string> cert = ReadWholeFile(options.tls_cert_file);
    if (!cert.ok()) return cert.status();
    absl::StatusOr<std::string> key = ReadWholeFile(options.tls_key_file);
    if (!key.ok()) return key.status();
    if (absl::Status st = CheckPem(*cert, "CERTIFICATE-----", options.tls_cert_file, "certificate"); !st.ok()) {
      return st;
    }
    if (absl::Status st = CheckPem(*key, "PRIVATE KEY-----", options.tls_key_file, "private key"); !st.ok()) {
      return st;
    }
    grpc::SslServerCredentialsOptions ssl;
    ssl.pem_key_cert_pairs.push_back({*key, *cert});
    credentials = grpc::SslServerCredentials(ssl);
  }
  if (options.protect_vehicle_reads && options.token.empty()) {
    return absl::InvalidArgumentError("protecting the vehicle reads needs a token");
  }
  std::unique_ptr<CsdbServer> s(new CsdbServer());
  s->service_ = std::make_unique<CsdbService>(
      db, CsdbService::Options{options.token, options.protect_vehicle_reads, options.max_queue});
  grpc::EnableDefaultHealthCheckService(true);
  grpc::reflection::InitProtoReflectionServerBuilderPlugin();
  grpc::ServerBuilder builder;
  builder.AddListeningPort(options.listen, credentials, &s->port_);
  builder.RegisterService(s->service_.get());
  if (options.metrics != nullptr) {
    std::vector<std::unique_ptr<grpc::experimental::ServerInterceptorFactoryInterface>> interceptors;
    interceptors.push_back(MetricsInterceptorFactory(options.metrics, /*router=*/false));
    builder.experimental().SetInterceptorCreators(std::move(interceptors));
  }
  s->server_ = builder.BuildAndStart();
  if (!s->server_ || s->port_ == 0) {
    if (options.tls_cert_file.empty()) {
      return absl::UnavailableError(absl::StrCat("cannot listen on '", options.listen, "'"));
    }
    return absl::UnavailableError(absl::StrCat("cannot serve TLS on '", options.listen,
                                               "': the address is in use, or gRPC rejected the certificate '",
                                               options.tls_cert_file, "' with the key '", options.tls_key_file,
                                               "' (does the key belong to the certificate?)"));
  }
  grpc::HealthCheckServiceInterface* health = s->server_->GetHealthCheckService();
  health->SetServingStatus(kServiceName, true);
  health->SetServingStatus(true);
  return s;
}

CsdbServer::~CsdbServer() { Shutdown(std::chrono::milliseconds(0)); }

void CsdbServer::Shutdown(std::chrono::milliseconds drain) {
  if (stopped_ || !server_) return;
  stopped_ = true;
  server_->GetHealthCheckService()->SetServingStatus(kServiceName, false);
  server_->GetHealthCheckService()->SetServingStatus(false);
  service_->Shutdown();
  server_->Shutdown(std::chrono::system_clock::now() + drain);
  server_->Wait();
}

}  // namespace evr::server
