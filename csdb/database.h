#ifndef EVROUTE_CSDB_DATABASE_H_
#define EVROUTE_CSDB_DATABASE_H_

#include <atomic>
#include <functional>
#include <memory>
#include <optional>
#include <shared_mutex>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "absl/container/flat_hash_map.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "csdb/point_status.h"
#include "csdb/scenario.h"
#include "csdb/station.h"
#include "csdb/store.h"
#include "csdb/time.h"

namespace evr::csdb {

inline constexpr absl::string_view kDefaultScenario = "default";

struct DatabaseOptions {
  Clock clock = WallClockMs;                       // "now" for calls that bring none
  DurationMs assumed_session = 30 * kMsPerMinute;  // an occupied point without a known end
  DurationMs max_horizon = 7 * kMsPerDay;          // arrivals further ahead are refused
  size_t max_batch = 10'000;                       // stops, reports or queries in one call
};

// A write has been applied in memory; `ticket` says when it is durable (Database::WhenDurable).
// Acknowledge the caller only then.
struct Written {
  uint64_t ticket = 0;
};

struct PointUpdate {
  uint32_t point = 0;
  PointStatus status = PointStatus::kAvailable;
  std::optional<TimeMs> expected_end;
};

// The CSDB: a static station table, named scenarios of dynamic state, and an optional durable
// store. Every method validates its arguments and returns INVALID_ARGUMENT, NOT_FOUND or
// FAILED_PRECONDITION with a message naming what is wrong. Thread-safe.
class Database {
 public:
  // `store` may be null (memory only); it must outlive the Database.
  Database(std::vector<Station> stations, Store* store, DatabaseOptions options = {});

  // Loads the store's contents (scenarios, stops, live state, statistics); creates the default
  // scenario when absent. Call once before serving.
  absl::Status Restore();

  const std::vector<Station>& stations() const { return stations_; }
  absl::StatusOr<const Station*> FindStation(uint32_t id) const;
  TimeMs Now(std::optional<TimeMs> now) const { return now ? *now : options_.clock(); }
  const DatabaseOptions& options() const { return options_; }

  absl::StatusOr<Written> CreateScenario(const ScenarioRow& scenario);
  absl::StatusOr<Written> ResetScenario(absl::string_view name, bool keep_statistics,
                                        std::optional<TimeMs> now = std::nullopt);
  absl::StatusOr<Written> DropScenario(absl::string_view name);
  std::vector<ScenarioRow> ListScenarios() const;
  absl::StatusOr<ScenarioRow> GetScenario(absl::string_view name) const;
  // Each scenario's name and planned stops held (Scenario::planned_stops), by name.
  std::vector<std::pair<std::string, size_t>> PlannedStops() const;

  absl::StatusOr<Written> AnnounceStops(absl::string_view scenario, const std::string& vehicle, const std::string& trip,
                                        std::span<const StopSpec> stops, bool replace_trip, std::optional<TimeMs> now,
                                        AnnounceResult* result);
  absl::StatusOr<Written> CancelStops(absl::string_view scenario, const std::string& vehicle, const std::string& trip,
                                      std::optional<uint32_t> index, std::optional<TimeMs> now, int* removed);
  absl::StatusOr<Written> ReportStatus(absl::string_view scenario, uint32_t station,
                                       std::span<const PointUpdate> updates, std::optional<TimeMs> now);
  absl::StatusOr<Written> ImportStatistics(absl::string_view scenario, absl::string_view csv, std::optional<TimeMs> now,
                                           size_t* rows);
  absl::StatusOr<std::string> ExportStatistics(absl::string_view scenario) const;

  absl::Status EstimateWaits(absl::string_view scenario, std::span<const EstimateQuery> queries, bool use_statistics,
                             std::optional<TimeMs> now, std::vector<Estimate>* out) const;
  // Wait profiles of `stations` (every station, in id order, when empty) for arrivals up to
  // `until`, which may be at most options().max_horizon after `now` (use Now() for a call's
  // optional clock); out[i] belongs to stations[i]. Evaluated with max(t, now) for t, a profile
  // gives what EstimateWaits answers at this moment.
  // `car`: the connectors of the car asking (EstimateQuery::connectors; any by default).
  absl::Status EstimateWaitProfiles(absl::string_view scenario, std::span<const StationId> stations,
                                    bool use_statistics, TimeMs now, TimeMs until, std::vector<WaitProfile>* out,
                                    Connectors car = kAnyConnectors) const;
  absl::StatusOr<Scenario::StationView> ViewStation(absl::string_view scenario, uint32_t station,
                                                    std::optional<TimeMs> now) const;
  absl::StatusOr<std::vector<std::pair<StopKey, StopSpec>>> VehicleStops(absl::string_view scenario,
                                                                         const std::string& vehicle) const;

  // Level-3 route updates: `callback` hears about `vehicle`'s stops whose wait moved by more than
  // `threshold` (first a report of each current stop). It runs under the scenario's lock and must
  // not call back into the Database. Ends with Unwatch or with a `closed` change when the scenario
  // is dropped.
  struct WatchHandle {
    std::weak_ptr<Scenario> scenario;
    uint64_t id = 0;
  };
  absl::StatusOr<WatchHandle> Watch(absl::string_view scenario, const std::string& vehicle, DurationMs threshold,
                                    bool use_statistics, std::optional<TimeMs> now, WatchCallback callback);
  void Unwatch(const WatchHandle& handle);

  // `done` runs once the write is durable (at once without a store).
  void WhenDurable(Written written, std::function<void(absl::Status)> done);

 private:
  absl::StatusOr<std::shared_ptr<Scenario>> Find(absl::string_view name) const;
  std::shared_ptr<Scenario> Make(const ScenarioRow& row);
  absl::Status CheckStation(uint32_t id) const;
  // `what` (and `index` when >= 0) name the value in the message, built only on error.
  absl::Status CheckArrival(TimeMs arrival, TimeMs now, absl::string_view what, int64_t index = -1) const;
  uint64_t SubmitToStore(std::vector<Mutation> batch);

  std::vector<Station> stations_;
  Store* store_;
  DatabaseOptions options_;
  std::atomic<uint64_t> next_order_{1};
  mutable std::shared_mutex mu_;  // guards scenarios_ (the map, not their contents)
  absl::flat_hash_map<std::string, std::shared_ptr<Scenario>> scenarios_;
};

// Scenario names: 1..63 of [a-z0-9_-], so they fit a resource name "scenarios/{name}".
absl::Status CheckScenarioName(absl::string_view name);

}  // namespace evr::csdb

#endif  // EVROUTE_CSDB_DATABASE_H_
