#include "server/metrics.h"

#include <sstream>
#include <utility>

#include <prometheus/text_serializer.h>

#include "absl/strings/str_cat.h"

namespace evr::server {
namespace {

// From a quick GetDatasetInfo (~0.1 ms) to a plan across Germany that queues behind others.
prometheus::Histogram::BucketBoundaries LatencyBuckets() {
  return {0.0005, 0.001, 0.0025, 0.005, 0.01, 0.025, 0.05, 0.1, 0.25, 0.5, 1, 2.5, 5, 10, 30, 60};
}

}  // namespace

Metrics::Metrics(std::string service)
    : service_(std::move(service)), registry_(std::make_shared<prometheus::Registry>()) {
  requests_ = &prometheus::BuildCounter()
                   .Name("evr_http_requests_total")
                   .Help("HTTP requests answered, by method, route and HTTP status")
                   .Register(*registry_);
  latency_ = &prometheus::BuildHistogram()
                  .Name("evr_http_request_duration_seconds")
                  .Help("HTTP request latency from routing to the answer, by method and route")
                  .Register(*registry_);
  in_flight_ = &prometheus::BuildGauge()
                    .Name("evr_http_requests_in_flight")
                    .Help("HTTP requests being handled now")
                    .Register(*registry_)
                    .Add({{"service", service_}});
  grpc_calls_ = &prometheus::BuildCounter()
                     .Name("evr_grpc_requests_total")
                     .Help("gRPC calls answered (HTTP's included), by method and status code")
                     .Register(*registry_);
  grpc_latency_ = &prometheus::BuildHistogram()
                       .Name("evr_grpc_request_duration_seconds")
                       .Help("gRPC call latency from the call's start to its status, by method")
                       .Register(*registry_);
  grpc_in_flight_ = &prometheus::BuildGauge()
                         .Name("evr_grpc_requests_in_flight")
                         .Help("gRPC calls being handled now")
                         .Register(*registry_)
                         .Add({{"service", service_}});
}

void Metrics::RecordGrpc(const std::string& method, const std::string& code, double seconds) {
  grpc_calls_->Add({{"service", service_}, {"method", method}, {"code", code}}).Increment();
  grpc_latency_->Add({{"service", service_}, {"method", method}}, LatencyBuckets()).Observe(seconds);
}

void Metrics::RecordRequest(const std::string& method, const std::string& path, int status, double seconds) {
  requests_->Add({{"service", service_}, {"method", method}, {"path", path}, {"code", absl::StrCat(status)}})
      .Increment();
  latency_->Add({{"service", service_}, {"method", method}, {"path", path}}, LatencyBuckets()).Observe(seconds);
}

prometheus::Gauge& Metrics::Gauge(const std::string& name, const std::string& help,
                                  const std::map<std::string, std::string>& labels) {
  // Registration happens at startup only (one thread), the Add of an existing label set is
  // prometheus-cpp's thread-safe lookup.
  auto it = gauges_.find(name);
  if (it == gauges_.end()) {
    it = gauges_.emplace(name, &prometheus::BuildGauge().Name(name).Help(help).Register(*registry_)).first;
  }
  return it->second->Add(labels);
}

prometheus::Counter& Metrics::Counter(const std::string& name, const std::string& help,
                                      const std::map<std::string, std::string>& labels) {
  auto it = counters_.find(name);
  if (it == counters_.end()) {
    it = counters_.emplace(name, &prometheus::BuildCounter().Name(name).Help(help).Register(*registry_)).first;
  }
  return it->second->Add(labels);
}

prometheus::Histogram& Metrics::Histogram(const std::string& name, const std::string& help,
                                          const prometheus::Histogram::BucketBoundaries& buckets,
                                          const std::map<std::string, std::string>& labels) {
  auto it = histograms_.find(name);
  if (it == histograms_.end()) {
    it = histograms_.emplace(name, &prometheus::BuildHistogram().Name(name).Help(help).Register(*registry_)).first;
  }
  return it->second->Add(labels, buckets);
}

void Metrics::RemoveGauge(const std::string& name, const std::map<std::string, std::string>& labels) {
  auto it = gauges_.find(name);
  if (it == gauges_.end() || !it->second->Has(labels)) return;
  it->second->Remove(&it->second->Add(labels));
}

std::string Metrics::Scrape() const {
  std::ostringstream out;
  prometheus::TextSerializer().Serialize(out, registry_->Collect());
  return out.str();
}

}  // namespace evr::server
