#ifndef EVROUTE_SERVER_METRICS_H_
#define EVROUTE_SERVER_METRICS_H_

// Prometheus metrics of one server (issue #17), kept with prometheus-cpp's core library
// (Debian's prometheus-cpp-dev): its registry, families and text serializer are thread-safe and
// write the exposition format, which is easy to get subtly wrong by hand. Its own HTTP exposer
// (civetweb) is not used: /metrics is one more route of the server's cpp-httplib port.
#include <map>
#include <memory>
#include <string>

#include <prometheus/counter.h>
#include <prometheus/family.h>
#include <prometheus/gauge.h>
#include <prometheus/histogram.h>
#include <prometheus/registry.h>

namespace evr::server {

class Metrics {
 public:
  // `service` ("router", "csdb") is a label of every HTTP and gRPC call metric.
  explicit Metrics(std::string service);

  // One finished HTTP call: `path` is the route's pattern ("/v1/stations/{id}"), never the
  // request's own path, so that the label set stays small.
  void RecordRequest(const std::string& method, const std::string& path, int status, double seconds);
  void AddInFlight(double delta) { in_flight_->Increment(delta); }
  // One finished gRPC call (over the network or HTTP's in-process channel): `method` is the
  // method's name ("PlanChargingRoute"), `code` the gRPC status name.
  void RecordGrpc(const std::string& method, const std::string& code, double seconds);
  void AddGrpcInFlight(double delta) { grpc_in_flight_->Increment(delta); }

  // A gauge of the server's own (data set figures, queue lengths); the same name and labels
  // give the same gauge.
  prometheus::Gauge& Gauge(const std::string& name, const std::string& help,
                           const std::map<std::string, std::string>& labels = {});
  prometheus::Counter& Counter(const std::string& name, const std::string& help,
                               const std::map<std::string, std::string>& labels = {});
  prometheus::Histogram& Histogram(const std::string& name, const std::string& help,
                                   const prometheus::Histogram::BucketBoundaries& buckets,
                                   const std::map<std::string, std::string>& labels = {});
  // Forgets the gauge `name` with these labels (a scenario that is gone); nothing if unknown.
  void RemoveGauge(const std::string& name, const std::map<std::string, std::string>& labels);

  // Everything in the text exposition format (version 0.0.4).
  std::string Scrape() const;

 private:
  std::string service_;
  std::shared_ptr<prometheus::Registry> registry_;
  prometheus::Family<prometheus::Counter>* requests_;
  prometheus::Family<prometheus::Histogram>* latency_;
  prometheus::Gauge* in_flight_;
  prometheus::Family<prometheus::Counter>* grpc_calls_;
  prometheus::Family<prometheus::Histogram>* grpc_latency_;
  prometheus::Gauge* grpc_in_flight_;
  std::map<std::string, prometheus::Family<prometheus::Gauge>*> gauges_;
  std::map<std::string, prometheus::Family<prometheus::Counter>*> counters_;
  std::map<std::string, prometheus::Family<prometheus::Histogram>*> histograms_;
};

}  // namespace evr::server

#endif  // EVROUTE_SERVER_METRICS_H_
