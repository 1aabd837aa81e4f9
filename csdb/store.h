#ifndef EVROUTE_CSDB_STORE_H_
#define EVROUTE_CSDB_STORE_H_

#include <cstdint>
#include <functional>
#include <string>
#include <variant>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "csdb/statistics.h"
#include "csdb/time.h"

namespace evr::csdb {

// What the CSDB persists. Everything an estimate depends on is here, so that a restart restores
// the same estimates.
struct ScenarioRow {
  std::string name;
  bool weekday_statistics = false;
  bool learn_statistics = true;
};
struct StopRow {
  std::string scenario, vehicle, trip;
  uint32_t index = 0;
  uint32_t station = 0;
  TimeMs arrival = 0;
  DurationMs duration = 0;
  uint64_t order = 0;      // tie-break among equal arrivals (announcement sequence)
  uint8_t connectors = 0;  // the announcing car's (csdb/station.h Connectors; 0: any)
};
// The live part of one station in one scenario.
struct StationRow {
  std::string scenario;
  uint32_t station = 0;
  std::vector<TimeMs> busy_until;
  UtilizationBuckets learned;    // accumulating
  UtilizationBuckets published;  // what estimates use
  TimeMs last_observed = -1;
};

struct DropScenario {
  std::string name;
};
// Removes stops and live state; statistics too unless keep_statistics.
struct ClearScenario {
  std::string name;
  bool keep_statistics = false;
};
struct DeleteStop {
  std::string scenario, vehicle, trip;
  uint32_t index = 0;
};
using Mutation = std::variant<ScenarioRow, DropScenario, ClearScenario, StopRow, DeleteStop, StationRow>;

// A durable store. Batches are applied atomically and in submission order; the CSDB acknowledges
// a write only after WhenDurable reported it. An interface so that a server database (e.g.
// PostgreSQL) can replace the embedded SQLite one.
class Store {
 public:
  virtual ~Store() = default;

  struct Contents {
    std::vector<ScenarioRow> scenarios;
    std::vector<StopRow> stops;
    std::vector<StationRow> stations;
  };
  virtual absl::StatusOr<Contents> Load() = 0;

  // Queues a batch and returns its ticket (increasing).
  virtual uint64_t Submit(std::vector<Mutation> batch) = 0;
  // Calls `done` once the batch `ticket` and all before it are durable (OK) or lost (error). It
  // may run at once on this thread or later on the store's own thread.
  virtual void WhenDurable(uint64_t ticket, std::function<void(absl::Status)> done) = 0;
  // Waits for every submitted batch, then stops accepting more.
  virtual absl::Status Close() = 0;

  // Blocking form of WhenDurable.
  absl::Status Wait(uint64_t ticket);
};

}  // namespace evr::csdb

#endif  // EVROUTE_CSDB_STORE_H_
