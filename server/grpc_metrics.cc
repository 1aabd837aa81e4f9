#include "server/grpc_metrics.h"

#include <chrono>
#include <cstring>
#include <string>

#include "proto/router.pb.h"
#include "server/tsan_handoff.h"

namespace evr::server {
namespace {

namespace rpb = ::evr::router::v1;

// The router's search statistics, summed over every answer.
struct SearchCounters {
  explicit SearchCounters(Metrics& m)
      : expanded(m.Counter("evr_router_search_expanded_total", "Search labels expanded (plans)")),
        pareto_queries(m.Counter("evr_router_pareto_queries_total", "Pareto route queries run (plans and pareto)")),
        exact_evaluations(m.Counter("evr_router_exact_evaluations_total", "Exact leg evaluations of plans")),
        oracle_queries(m.Counter("evr_router_oracle_queries_total", "Waiting times asked of the oracle (plans)")),
        csdb_calls(m.Counter("evr_router_csdb_calls_total", "Calls to the CSDB for waits (plans)")) {}
  void Add(const rpb::SearchStats& s) {
    expanded.Increment(static_cast<double>(s.expanded()));
    pareto_queries.Increment(static_cast<double>(s.pareto_queries()));
    exact_evaluations.Increment(static_cast<double>(s.exact_evaluations()));
    oracle_queries.Increment(static_cast<double>(s.oracle_queries()));
    csdb_calls.Increment(static_cast<double>(s.csdb_calls()));
  }
  prometheus::Counter& expanded;
  prometheus::Counter& pareto_queries;
  prometheus::Counter& exact_evaluations;
  prometheus::Counter& oracle_queries;
  prometheus::Counter& csdb_calls;
};

class MetricsInterceptor final : public grpc::experimental::Interceptor {
 public:
  MetricsInterceptor(Metrics* metrics, SearchCounters* search, const char* full_method)
      : metrics_(metrics), search_(search), start_(std::chrono::steady_clock::now()) {
    // "/evr.router.v1.Router/PlanChargingRoute" -> "PlanChargingRoute".
    const char* slash = full_method != nullptr ? std::strrchr(full_method, '/') : nullptr;
    method_ = slash != nullptr ? slash + 1 : (full_method != nullptr ? full_method : "unknown");
    metrics_->AddGrpcInFlight(1);
    // gRPC creates the interceptor on one of its threads and runs its hooks on others, ordered
    // inside libgrpc (server/tsan_handoff.h).
    TsanHandoffRelease(this);
  }
  ~MetricsInterceptor() override {
    TsanHandoffAcquire(this);
    metrics_->AddGrpcInFlight(-1);
  }

  void Intercept(grpc::experimental::InterceptorBatchMethods* methods) override {
    TsanHandoffAcquire(this);
    using grpc::experimental::InterceptionHookPoints;
    if (search_ != nullptr && methods->QueryInterceptionHookPoint(InterceptionHookPoints::PRE_SEND_MESSAGE)) {
      CountSearch(methods->GetSendMessage());
    }
    if (methods->QueryInterceptionHookPoint(InterceptionHookPoints::PRE_SEND_STATUS)) {
      metrics_->RecordGrpc(method_, GrpcCodeName(methods->GetSendStatus().error_code()),
                           std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count());
    }
    methods->Proceed();
  }

 private:
  // The answer as the service wrote it (null once serialized: then it is not counted).
  void CountSearch(const void* message) {
    if (message == nullptr) return;
    if (method_ == "PlanChargingRoute") {
      search_->Add(static_cast<const rpb::PlanChargingRouteResponse*>(message)->stats());
    } else if (method_ == "ComputeParetoRoutes") {
      search_->Add(static_cast<const rpb::ComputeParetoRoutesResponse*>(message)->stats());
    }
  }

  Metrics* metrics_;
  SearchCounters* search_;
  std::chrono::steady_clock::time_point start_;
  std::string method_;
};

class MetricsInterceptorFactoryImpl final : public grpc::experimental::ServerInterceptorFactoryInterface {
 public:
  MetricsInterceptorFactoryImpl(Metrics* metrics, bool router)
      : metrics_(metrics), search_(router ? std::make_unique<SearchCounters>(*metrics) : nullptr) {}
  grpc::experimental::Interceptor* CreateServerInterceptor(grpc::experimental::ServerRpcInfo* info) override {
    return new MetricsInterceptor(metrics_, search_.get(), info->method());
  }

 private:
  Metrics* metrics_;
  std::unique_ptr<SearchCounters> search_;
};

}  // namespace

const char* GrpcCodeName(grpc::StatusCode code) {
  switch (code) {
    case grpc::StatusCode::OK:
      return "OK";
    case grpc::StatusCode::CANCELLED:
      return "CANCELLED";
    case grpc::StatusCode::UNKNOWN:
      return "UNKNOWN";
    case grpc::StatusCode::INVALID_ARGUMENT:
      return "INVALID_ARGUMENT";
    case grpc::StatusCode::DEADLINE_EXCEEDED:
      return "DEADLINE_EXCEEDED";
    case grpc::StatusCode::NOT_FOUND:
      return "NOT_FOUND";
    case grpc::StatusCode::ALREADY_EXISTS:
      return "ALREADY_EXISTS";
    case grpc::StatusCode::PERMISSION_DENIED:
      return "PERMISSION_DENIED";
    case grpc::StatusCode::RESOURCE_EXHAUSTED:
      return "RESOURCE_EXHAUSTED";
    case grpc::StatusCode::FAILED_PRECONDITION:
      return "FAILED_PRECONDITION";
    case grpc::StatusCode::ABORTED:
      return "ABORTED";
    case grpc::StatusCode::OUT_OF_RANGE:
      return "OUT_OF_RANGE";
    case grpc::StatusCode::UNIMPLEMENTED:
      return "UNIMPLEMENTED";
    case grpc::StatusCode::INTERNAL:
      return "INTERNAL";
    case grpc::StatusCode::UNAVAILABLE:
      return "UNAVAILABLE";
    case grpc::StatusCode::DATA_LOSS:
      return "DATA_LOSS";
    case grpc::StatusCode::UNAUTHENTICATED:
      return "UNAUTHENTICATED";
    default:
      return "UNKNOWN";
  }
}

std::unique_ptr<grpc::experimental::ServerInterceptorFactoryInterface> MetricsInterceptorFactory(Metrics* metrics,
                                                                                                 bool router) {
  return std::make_unique<MetricsInterceptorFactoryImpl>(metrics, router);
}

}  // namespace evr::server
