#ifndef EVROUTE_CLIENT_FLEET_SIM_H_
#define EVROUTE_CLIENT_FLEET_SIM_H_

// The fleet simulation core: one simulated day of electric vehicles that plan through a RouterApi,
// coordinate through a CsdbApi, and really queue and charge at simulated stations (first come,
// first served, the paper's charging model). See docs/fleet.md for the rules it follows.

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "client/fleet_api.h"

namespace evr::fleet {

// One vehicle's trip, as drawn (fleet_trips.h) or written by a test.
struct TripSpec {
  uint32_t vehicle = 0;
  int level = 0;  // CSDB route update level 0..3
  double battery_kwh = 30;
  Connectors connectors = 0;  // the vehicle's (issue #18 "Plugs"); 0 (default): every point fits
  uint32_t origin = 0;        // network nodes
  uint32_t destination = 0;
  double distance_km = 0;  // fastest route's length, for the output only
  double departure_time = kDayStart;
};

struct SimProgress {
  double sim_time = 0;
  uint32_t finished = 0;  // arrived, unreachable or failed
  uint32_t total = 0;
};

struct SimOptions {
  std::string scenario = "fleet-1";
  std::string strategy = "adaptive";
  bool use_statistics = false;  // levels 1-3 plan with the CSDB's statistical stops
  // Loaded into the scenario (ImportStatistics) after it was reset, before the day starts.
  std::string statistics_csv;
  // Simulated time is processed in windows: the plans of a window run concurrently against the
  // CSDB state at its start, then its events are applied one by one in (time, vehicle) order.
  double window_s = 60;
  int concurrency = 16;
  double watch_threshold_s = 300;
  // Safety limits: a vehicle that re-planned this often follows its last plan; the run ends (the
  // rest "failed") when the simulated clock passes day start + max_sim_s.
  int max_replans = 100;
  double max_sim_s = 7 * kSecondsPerDay;
  std::function<void(const SimProgress&)> progress;  // after every window, on the calling thread
};

enum class VehicleStatus { kPending, kOk, kUnreachable, kFailed };
const char* VehicleStatusName(VehicleStatus status);  // "pending", "ok", "unreachable", "failed"

struct VehicleResult {
  TripSpec trip;
  VehicleStatus status = VehicleStatus::kPending;
  std::string reason;  // why unreachable or failed
  double arrival_time = 0;
  int stops = 0;    // charging sessions
  int replans = 0;  // plans after the first
  double driving_s = 0;
  double waiting_s = 0;
  double charging_s = 0;
  double total_s() const { return status == VehicleStatus::kOk ? arrival_time - trip.departure_time : 0; }
};

// One station in one hour of the simulated day (UTC hour 0..23 from kDayStart).
struct StationHour {
  double busy_point_s = 0;  // occupied point-seconds
  uint32_t sessions = 0;    // charging sessions of vehicles that arrived in this hour
  double wait_sum_s = 0;    // their waits
};

struct SimCounters {
  uint64_t plans = 0;
  uint64_t plan_errors = 0;   // failed re-plans (the vehicle kept its plan)
  uint64_t watch_events = 0;  // changes received (first reports not counted)
  uint64_t watch_replans = 0;
  uint64_t writes = 0;  // announce, cancel and status calls
  uint64_t windows = 0;
};

struct SimResult {
  std::vector<VehicleResult> vehicles;  // in TripSpec order
  std::vector<std::array<StationHour, 24>> stations;
  SimCounters counters;
  double end_time = 0;
};

// Runs the day. Errors only for unusable input or a CSDB that cannot prepare the scenario;
// vehicles whose calls fail are recorded as failed. Deterministic for given trips as long as the
// router and the CSDB answer deterministically.
absl::StatusOr<SimResult> RunFleet(const std::vector<TripSpec>& trips, const std::vector<StationSpec>& stations,
                                   RouterApi* router, CsdbApi* csdb, const SimOptions& options);

// Hourly utilization of a station: busy point-seconds / (points * 3600).
double Utilization(const StationHour& hour, uint32_t points);

}  // namespace evr::fleet

#endif  // EVROUTE_CLIENT_FLEET_SIM_H_
