#ifndef EVROUTE_CLIENT_FLEET_API_H_
#define EVROUTE_CLIENT_FLEET_API_H_

// The two narrow interfaces the fleet simulation talks through (router and CSDB), in plain C++
// types, so that the simulation core can be tested against hand-made fakes and run against the
// gRPC servers (fleet_grpc.h) without knowing about protobuf.

#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"

namespace evr::fleet {

// Monday 2022-01-03 00:00 UTC: the simulated day (statistics are keyed by weekday and hour).
inline constexpr double kDayStart = 1'641'168'000.0;
inline constexpr double kSecondsPerHour = 3600.0;
inline constexpr double kSecondsPerDay = 86'400.0;

// Connector types as a bitmask, with the bits of router/base/connectors.h and csdb.proto's
// `connectors` (1 Type 2, 2 CCS, 4 CHAdeMO, 8 Tesla, ...); 0: any (the paper's model).
using Connectors = uint8_t;

struct StationSpec {
  uint32_t node = 0;
  uint32_t points = 1;
  double max_kw = 50;
  // Each point's connectors, in the data set's group order (issue #18 "Plugs"); empty: every
  // point takes every car.
  std::vector<Connectors> point_connectors{};
};

// A car taking `car` can use a point with `point`: either is "any", or they share a type.
inline bool ConnectorsFit(Connectors car, Connectors point) { return car == 0 || point == 0 || (car & point) != 0; }
inline bool PointFits(const StationSpec& s, uint32_t point, Connectors car) {
  return s.point_connectors.empty() || ConnectorsFit(car, s.point_connectors[point]);
}

struct DatasetSummary {
  std::string path;  // as the router sees it; may not be readable here
  uint64_t nodes = 0;
  std::vector<StationSpec> stations;  // index = station id ("stations/{i}")
};

// Where a plan starts: a network node, or a station the vehicle stands at (it may charge first).
struct Origin {
  bool at_station = false;
  uint32_t id = 0;  // node id, or station id when at_station
};

struct PlanQuery {
  uint32_t vehicle = 0;  // for fakes and logs only
  Origin origin;
  uint32_t destination = 0;  // node
  double departure_time = 0;
  double battery_kwh = 30;
  double initial_soc = 1.0;
  Connectors connectors = 0;  // the vehicle's; 0: any
  std::string strategy = "adaptive";
  bool use_csdb = false;  // false: zero waits (level 0)
  std::string scenario;
  bool use_statistics = false;
  double now = 0;           // the CSDB clock for the waits
  bool want_nodes = false;  // legs' nodes with cumulative time and energy (level 3 re-plans mid-leg)
};

struct LegPlan {
  double departure_time = 0;
  double arrival_time = 0;
  double duration_s = 0;
  double energy_kwh = 0;
  double length_m = 0;
  double soc_start = 0;
  double soc_end = 0;
  std::vector<uint32_t> nodes;          // with want_nodes
  std::vector<double> node_time_s;      // from the leg's start
  std::vector<double> node_energy_kwh;  // from the leg's start
};

struct StopPlan {
  uint32_t station = 0;
  double arrival_time = 0;
  double expected_wait_s = 0;
  double soc_in = 0;
  double soc_out = 0;
  double charge_s = 0;
  double departure_time = 0;
};

// stops[i] lies between legs[i] and legs[i + 1]; a plan that charges first at its origin station
// starts with an empty leg (zero duration).
struct TripPlan {
  std::vector<LegPlan> legs;
  std::vector<StopPlan> stops;
  double arrival_time = 0;
};

struct RouteSummary {
  double length_m = 0;
  double duration_s = 0;
  double energy_kwh = 0;
};

class RouterApi {
 public:
  virtual ~RouterApi() = default;
  // FAILED_PRECONDITION: no plan reaches the destination (the vehicle is "unreachable"); any other
  // error is a failure. Thread-safe.
  virtual absl::StatusOr<TripPlan> Plan(const PlanQuery& query) = 0;
  // The Pareto routes between two nodes (sorted by duration), without geometry.
  virtual absl::StatusOr<std::vector<RouteSummary>> Pareto(uint32_t from_node, uint32_t to_node) = 0;
  virtual absl::StatusOr<DatasetSummary> Info() = 0;
};

struct AnnouncedStop {
  uint32_t index = 0;
  uint32_t station = 0;
  double arrival_time = 0;
  double charging_s = 0;
};

struct PointStatus {
  uint32_t point = 0;
  bool charging = false;
  double expected_end = 0;  // when charging
};

struct WaitEvent {
  std::string trip;
  uint32_t index = 0;
  uint32_t station = 0;
  double arrival_time = 0;
  bool has_previous = false;  // false: the first report of a stop, not a change
  double previous_wait = 0;
  double wait = 0;
};

struct WaitQuery {
  uint32_t station = 0;
  double arrival_time = 0;
};

class CsdbApi {
 public:
  using WatchSink = std::function<void(const WaitEvent&)>;
  virtual ~CsdbApi() = default;
  // Creates the scenario, or resets it (forgetting statistics) when it exists.
  virtual absl::Status PrepareScenario(const std::string& scenario, double now) = 0;
  // replace_trip: the stops are the trip's whole plan; `connectors`: the vehicle's (0: any).
  virtual absl::Status Announce(const std::string& scenario, const std::string& vehicle, const std::string& trip,
                                const std::vector<AnnouncedStop>& stops, Connectors connectors, double now) = 0;
  // Empty trip: every trip of the vehicle.
  virtual absl::Status Cancel(const std::string& scenario, const std::string& vehicle, const std::string& trip,
                              double now) = 0;
  virtual absl::Status Report(const std::string& scenario, uint32_t station, const std::vector<PointStatus>& points,
                              double now) = 0;
  virtual absl::StatusOr<std::vector<double>> EstimateWaits(const std::string& scenario,
                                                            const std::vector<WaitQuery>& queries, bool use_statistics,
                                                            double now) = 0;
  // Opens a Watch stream for `vehicle`; `sink` runs on any thread. Returns once the server has
  // registered the watch (so that later writes are seen by it). `expected_initial` is the number of
  // the vehicle's stops in the future (the server reports each once at the start).
  virtual absl::StatusOr<uint64_t> Watch(const std::string& scenario, const std::string& vehicle, double threshold_s,
                                         bool use_statistics, double now, int expected_initial, WatchSink sink) = 0;
  virtual void Unwatch(uint64_t handle) = 0;
  // Waits until the Watch messages caused by writes acknowledged so far have been delivered to the
  // sinks (a fake delivers synchronously and returns at once).
  virtual void Settle() = 0;
  virtual absl::Status ImportStatistics(const std::string& scenario, const std::string& csv, double now) = 0;
  virtual absl::StatusOr<std::string> ExportStatistics(const std::string& scenario) = 0;
};

// Latency samples per RPC method, thread-safe. Every sample is kept (a day is ~10^5 calls).
class LatencyRecorder {
 public:
  struct Summary {
    std::string method;
    uint64_t calls = 0;
    uint64_t errors = 0;
    double p50_ms = 0, p90_ms = 0, p99_ms = 0, max_ms = 0, mean_ms = 0;
    // Calls per latency bucket: histogram[i] counts kHistogramUpperMs[i - 1] < ms <= kHistogramUpperMs[i]
    // (the last bucket is open-ended).
    std::vector<uint64_t> histogram;
  };
  // Bucket upper bounds in ms, 1-2-5 steps: fine enough to see a loopback call (0.1-1 ms) apart
  // from a plan (1-100 ms) and a stall (seconds).
  static constexpr std::array<double, 15> kHistogramUpperMs = {0.1, 0.2, 0.5, 1,   2,    5,    10,  20,
                                                               50,  100, 200, 500, 1000, 2000, 5000};
  void Record(const std::string& method, double ms, bool ok);
  uint64_t total_calls() const;
  // Sorted by method name.
  std::vector<Summary> Summaries() const;

 private:
  struct Samples {
    std::vector<double> ms;
    uint64_t errors = 0;
  };
  mutable std::mutex mu_;
  std::map<std::string, Samples> by_method_;
  uint64_t total_ = 0;
};

}  // namespace evr::fleet

#endif  // EVROUTE_CLIENT_FLEET_API_H_
