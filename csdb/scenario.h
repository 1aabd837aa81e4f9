#ifndef EVROUTE_CSDB_SCENARIO_H_
#define EVROUTE_CSDB_SCENARIO_H_

#include <atomic>
#include <compare>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <shared_mutex>
#include <span>
#include <string>
#include <vector>

#include "absl/container/flat_hash_map.h"
#include "absl/status/statusor.h"
#include "csdb/station.h"
#include "csdb/statistics.h"
#include "csdb/store.h"
#include "csdb/time.h"
#include "csdb/timeline.h"

namespace evr::csdb {

// A planned stop is known by (vehicle, trip, stop index): announcing it again replaces it.
struct StopKey {
  std::string vehicle;
  std::string trip;
  uint32_t index = 0;
  auto operator<=>(const StopKey&) const = default;
};

struct StopSpec {
  uint32_t index = 0;
  StationId station;
  TimeMs arrival = 0;
  DurationMs duration = 0;
  // The announcing car's connectors: the stop takes only points that fit them (any: every point).
  Connectors connectors = kAnyConnectors;
};

struct PointReport {
  uint32_t point = 0;
  TimeMs busy_until = 0;  // 0 free, kNever out of service
};

struct EstimateQuery {
  StationId station;
  TimeMs arrival = 0;
  // The asking car's connectors: it waits for the soonest point that fits them (csdb/plugs.h).
  Connectors connectors = kAnyConnectors;
};

struct Estimate {
  TimeMs arrival = 0;  // as answered: an arrival before now counts as arriving now
  TimeMs start = 0;
  DurationMs wait = 0;
  bool in_service = true;  // false: no (fitting) charge point in service, start and wait are meaningless
};

// What a watcher is told: a stop of its vehicle whose estimated wait moved by more than its
// threshold (or is new to it). `closed` alone: the scenario is gone, the watch ends.
struct WaitChange {
  StopKey key;
  StationId station;
  TimeMs arrival = 0;
  std::optional<DurationMs> previous_wait;
  Estimate estimate;
  bool closed = false;
};
using WatchCallback = std::function<void(const WaitChange&)>;

struct AnnounceResult {
  int stored = 0;     // new or changed
  int unchanged = 0;  // identical to what was stored (idempotent repeat)
  int past = 0;       // arrival not after now: not stored (it would expire at once)
  int removed = 0;    // replaced trips: stops no longer in the plan
};

// Submits a batch to the store, in the order the scenario applied it; returns its ticket.
using Submitter = std::function<uint64_t(std::vector<Mutation>)>;

// One isolated namespace of dynamic state (planned stops, live status, statistics, watchers) over
// the shared, static station table. Thread-safe: reads share a lock, writes take it alone and
// submit their store batch while holding it, so the store sees writes in the order memory did.
// Callers validate arguments (station ids, times, sizes) before calling.
class Scenario {
 public:
  Scenario(ScenarioRow options, const std::vector<Station>* stations, std::atomic<uint64_t>* next_order,
           Submitter submit);

  const ScenarioRow& options() const { return options_; }

  uint64_t Announce(const std::string& vehicle, const std::string& trip, std::span<const StopSpec> stops,
                    bool replace_trip, TimeMs now, AnnounceResult* result);
  // Cancels one stop (index set), one trip (trip non-empty) or all of a vehicle's stops.
  uint64_t Cancel(const std::string& vehicle, const std::string& trip, std::optional<uint32_t> index, TimeMs now,
                  int* removed);
  uint64_t ReportStatus(StationId station, std::span<const PointReport> reports, TimeMs now);
  uint64_t ImportStatistics(std::span<const StatisticsRow> rows, TimeMs now);
  std::string ExportStatistics() const;
  uint64_t Reset(bool keep_statistics, TimeMs now);

  void EstimateWaits(std::span<const EstimateQuery> queries, bool use_statistics, TimeMs now,
                     std::vector<Estimate>* out);
  // What EstimateWaits would answer for every arrival up to `until` at each of `stations` (all
  // stations, by id, when empty), prepared as it prepares (stops through now expire, statistical
  // stops are made up to `until`) and taken under one lock. Arrivals before now count as now.
  // `car`: the connectors of the car the profiles are for (EstimateQuery::connectors).
  void EstimateWaitProfiles(std::span<const StationId> stations, bool use_statistics, TimeMs now, TimeMs until,
                            Connectors car, std::vector<WaitProfile>* out);

  struct StationView {
    std::vector<TimeMs> busy_until;  // per point
    size_t planned_stops = 0;
    std::array<double, 24> utilization{};  // published, pooled over weekdays
  };
  StationView ViewStation(StationId station, TimeMs now);

  // Planned stops held (those whose arrival has passed leave at the next read or write of their
  // station).
  size_t planned_stops() const;

  // Stops of one vehicle (all trips), in key order.
  std::vector<std::pair<StopKey, StopSpec>> VehicleStops(const std::string& vehicle) const;

  uint64_t Watch(const std::string& vehicle, DurationMs threshold, bool use_statistics, TimeMs now,
                 WatchCallback callback);
  void Unwatch(uint64_t watch_id);
  // Ends the scenario: watchers are told (closed), the store forgets it, and writes still in flight
  // on other threads are no longer stored.
  uint64_t Drop();

  // Restoring from the store (no store writes).
  void RestoreStation(const StationRow& row);
  void RestoreStop(const StopRow& row);

 private:
  struct StopRecord {
    StationId station;
    TimeMs arrival;
    DurationMs duration;
    uint64_t order;
    Connectors connectors;
  };
  struct StationState {
    explicit StationState(std::vector<Connectors> point_connectors);
    std::vector<Connectors> point_connectors;  // the station's, per point
    std::vector<TimeMs> busy_until;
    Timeline plain;          // planned stops only
    Timeline with_stats;     // planned + statistical stops
    TimeMs stats_until = 0;  // statistical stops exist for arrivals before this
    UtilizationBuckets learned;
    UtilizationBuckets published;
    bool has_stats = false;
    TimeMs last_observed = -1;
    std::map<std::pair<TimeMs, uint64_t>, const StopKey*> stops;
    // The connectors of the planned stops (by order) that cannot use every point here; empty (the
    // usual case: the paper's model) lets estimates for cars that fit every point use the Timeline.
    absl::flat_hash_map<uint64_t, Connectors> stop_connectors;
  };
  struct Watcher {
    std::string vehicle;
    DurationMs threshold;
    bool use_statistics;
    WatchCallback callback;
    std::map<StopKey, DurationMs> reported;
  };

  StationState& State(StationId station);
  StationState* FindState(StationId station);
  bool NeedsUpdate(const StationState& st, TimeMs t, bool use_statistics, TimeMs now) const;
  // Expires stops at or before now, extends statistical stops past t: the only changes reads make.
  void Prepare(StationState& st, TimeMs t, bool use_statistics, TimeMs now);
  // `station` is the one `st` (null: nothing known yet) belongs to.
  Estimate EstimateLocked(StationId station, const StationState* st, TimeMs t, bool use_statistics, TimeMs now,
                          Connectors car) const;
  WaitProfile ProfileLocked(StationId station, const StationState* st, TimeMs until, bool use_statistics,
                            Connectors car) const;
  std::vector<Connectors> PointConnectors(StationId station) const;
  void InsertStop(const StopKey& key, const StopRecord& rec);
  void EraseStop(std::map<StopKey, StopRecord>::iterator it);
  void Publish(StationId station, StationState& st);
  StationRow Row(StationId station, const StationState& st) const;
  // The one change-notification path: every write that can move an estimate (announce, replace,
  // cancel, status, statistics import, reset) calls it, under the write lock and after submitting
  // its store batch, with the stations it touched (repeats allowed). Watchers with stops there
  // hear of waits that moved by more than their threshold, and of stops new to them.
  void Changed(std::vector<uint32_t> stations, TimeMs now);
  void NotifyWatchers(StationId station, TimeMs now);
  uint64_t Submit(std::vector<Mutation> batch);

  ScenarioRow options_;
  const std::vector<Station>* stations_;
  std::atomic<uint64_t>* next_order_;
  Submitter submit_;

  mutable std::shared_mutex mu_;
  absl::flat_hash_map<uint32_t, std::unique_ptr<StationState>> state_;
  std::map<StopKey, StopRecord> stops_;
  std::vector<Mutation> pending_;  // deletions of expired stops, sent with the next write
  std::map<uint64_t, Watcher> watchers_;
  std::multimap<std::string, uint64_t> watchers_by_vehicle_;
  uint64_t next_watch_ = 1;
  bool dropped_ = false;
};

}  // namespace evr::csdb

#endif  // EVROUTE_CSDB_SCENARIO_H_
