#include "csdb/database.h"

#include <mutex>

#include "absl/strings/escaping.h"
#include "absl/strings/str_cat.h"

namespace evr::csdb {

absl::Status CheckScenarioName(absl::string_view name) {
  // Only a name of the right length is quoted, and escaped: the message must stay short and
  // printable whatever a client sent.
  if (name.empty() || name.size() > 63) {
    return absl::InvalidArgumentError(absl::StrCat("scenario name must have 1 to 63 characters, got ", name.size()));
  }
  for (char c : name) {
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-' || c == '_')) {
      return absl::InvalidArgumentError(
          absl::StrCat("scenario name '", absl::CHexEscape(name), "' may only contain a-z, 0-9, '-' and '_'"));
    }
  }
  return absl::OkStatus();
}

Database::Database(std::vector<Station> stations, Store* store, DatabaseOptions options)
    : stations_(std::move(stations)), store_(store), options_(std::move(options)) {
  for (size_t i = 0; i < stations_.size(); ++i) stations_[i].id = StationId(static_cast<uint32_t>(i));
}

uint64_t Database::SubmitToStore(std::vector<Mutation> batch) {
  return store_ == nullptr ? 0 : store_->Submit(std::move(batch));
}

std::shared_ptr<Scenario> Database::Make(const ScenarioRow& row) {
  return std::make_shared<Scenario>(row, &stations_, &next_order_,
                                    [this](std::vector<Mutation> batch) { return SubmitToStore(std::move(batch)); });
}

absl::Status Database::Restore() {
  std::unique_lock<std::shared_mutex> lock(mu_);
  if (store_ != nullptr) {
    absl::StatusOr<Store::Contents> contents = store_->Load();
    if (!contents.ok()) return contents.status();
    for (const ScenarioRow& row : contents->scenarios) scenarios_[row.name] = Make(row);
    for (const StationRow& row : contents->stations) {
      auto it = scenarios_.find(row.scenario);
      if (it != scenarios_.end() && row.station < stations_.size()) it->second->RestoreStation(row);
    }
    uint64_t max_order = 0;
    for (const StopRow& row : contents->stops) {
      auto it = scenarios_.find(row.scenario);
      if (it == scenarios_.end() || row.station >= stations_.size()) continue;
      it->second->RestoreStop(row);
      max_order = std::max(max_order, row.order);
    }
    next_order_ = max_order + 1;
  }
  if (!scenarios_.contains(kDefaultScenario)) {
    ScenarioRow row;
    row.name = std::string(kDefaultScenario);
    scenarios_[row.name] = Make(row);
    if (store_ != nullptr) {
      if (absl::Status s = store_->Wait(store_->Submit({row})); !s.ok()) return s;
    }
  }
  return absl::OkStatus();
}

absl::StatusOr<const Station*> Database::FindStation(uint32_t id) const {
  if (absl::Status s = CheckStation(id); !s.ok()) return s;
  return &stations_[id];
}

absl::Status Database::CheckStation(uint32_t id) const {
  if (id >= stations_.size()) {
    return absl::NotFoundError(
        absl::StrCat("station ", id, " does not exist (the CSDB knows stations 0..", stations_.size() - 1, ")"));
  }
  return absl::OkStatus();
}

absl::Status Database::CheckArrival(TimeMs arrival, TimeMs now, absl::string_view what, int64_t index) const {
  if (arrival > now + options_.max_horizon) {
    const std::string name = index < 0 ? std::string(what) : absl::StrCat(what, " ", index);
    return absl::InvalidArgumentError(absl::StrCat(name, " is ", ToSeconds(arrival - now), " s after now; at most ",
                                                   ToSeconds(options_.max_horizon), " s ahead are accepted"));
  }
  return absl::OkStatus();
}

absl::StatusOr<std::shared_ptr<Scenario>> Database::Find(absl::string_view name) const {
  if (absl::Status s = CheckScenarioName(name); !s.ok()) return s;
  std::shared_lock<std::shared_mutex> lock(mu_);
  auto it = scenarios_.find(name);
  if (it == scenarios_.end()) return absl::NotFoundError(absl::StrCat("scenario '", name, "' does not exist"));
  return it->second;
}

absl::StatusOr<Written> Database::CreateScenario(const ScenarioRow& scenario) {
  if (absl::Status s = CheckScenarioName(scenario.name); !s.ok()) return s;
  std::unique_lock<std::shared_mutex> lock(mu_);
  if (scenarios_.contains(scenario.name)) {
    return absl::AlreadyExistsError(absl::StrCat("scenario '", scenario.name, "' exists already"));
  }
  scenarios_[scenario.name] = Make(scenario);
  return Written{SubmitToStore({scenario})};
}

absl::StatusOr<Written> Database::ResetScenario(absl::string_view name, bool keep_statistics,
                                                std::optional<TimeMs> now) {
  absl::StatusOr<std::shared_ptr<Scenario>> s = Find(name);
  if (!s.ok()) return s.status();
  return Written{(*s)->Reset(keep_statistics, Now(now))};
}

absl::StatusOr<Written> Database::DropScenario(absl::string_view name) {
  if (name == kDefaultScenario) {
    return absl::FailedPreconditionError("the default scenario cannot be dropped (reset it instead)");
  }
  absl::StatusOr<std::shared_ptr<Scenario>> s = Find(name);
  if (!s.ok()) return s.status();
  std::unique_lock<std::shared_mutex> lock(mu_);
  scenarios_.erase(name);
  return Written{(*s)->Drop()};
}

std::vector<ScenarioRow> Database::ListScenarios() const {
  std::shared_lock<std::shared_mutex> lock(mu_);
  std::vector<ScenarioRow> out;
  for (const auto& [name, s] : scenarios_) out.push_back(s->options());
  std::sort(out.begin(), out.end(), [](const ScenarioRow& a, const ScenarioRow& b) { return a.name < b.name; });
  return out;
}

std::vector<std::pair<std::string, size_t>> Database::PlannedStops() const {
  std::vector<std::pair<std::string, std::shared_ptr<Scenario>>> scenarios;
  {
    std::shared_lock<std::shared_mutex> lock(mu_);
    for (const auto& [name, s] : scenarios_) scenarios.emplace_back(name, s);
  }
  std::sort(scenarios.begin(), scenarios.end());
  std::vector<std::pair<std::string, size_t>> out;
  out.reserve(scenarios.size());
  for (const auto& [name, s] : scenarios) out.emplace_back(name, s->planned_stops());
  return out;
}

absl::StatusOr<ScenarioRow> Database::GetScenario(absl::string_view name) const {
  absl::StatusOr<std::shared_ptr<Scenario>> s = Find(name);
  if (!s.ok()) return s.status();
  return (*s)->options();
}

absl::StatusOr<Written> Database::AnnounceStops(absl::string_view scenario, const std::string& vehicle,
                                                const std::string& trip, std::span<const StopSpec> stops,
                                                bool replace_trip, std::optional<TimeMs> now_opt,
                                                AnnounceResult* result) {
  if (vehicle.empty()) return absl::InvalidArgumentError("vehicle id is empty");
  if (stops.size() > options_.max_batch) {
    return absl::InvalidArgumentError(
        absl::StrCat(stops.size(), " stops in one call; at most ", options_.max_batch, " are accepted"));
  }
  const TimeMs now = Now(now_opt);
  for (const StopSpec& stop : stops) {
    if (absl::Status s = CheckStation(stop.station.value()); !s.ok()) return s;
    if (absl::Status s = CheckArrival(stop.arrival, now, "arrival of stop", stop.index); !s.ok()) return s;
  }
  if (stops.size() > 1) {
    std::vector<uint32_t> indices;
    indices.reserve(stops.size());
    for (const StopSpec& stop : stops) indices.push_back(stop.index);
    std::sort(indices.begin(), indices.end());
    if (auto twice = std::adjacent_find(indices.begin(), indices.end()); twice != indices.end()) {
      return absl::InvalidArgumentError(absl::StrCat("stop index ", *twice, " appears twice in one call"));
    }
  }
  absl::StatusOr<std::shared_ptr<Scenario>> s = Find(scenario);
  if (!s.ok()) return s.status();
  return Written{(*s)->Announce(vehicle, trip, stops, replace_trip, now, result)};
}

absl::StatusOr<Written> Database::CancelStops(absl::string_view scenario, const std::string& vehicle,
                                              const std::string& trip, std::optional<uint32_t> index,
                                              std::optional<TimeMs> now, int* removed) {
  if (vehicle.empty()) return absl::InvalidArgumentError("vehicle id is empty");
  if (index && trip.empty()) return absl::InvalidArgumentError("a stop index needs its trip id");
  absl::StatusOr<std::shared_ptr<Scenario>> s = Find(scenario);
  if (!s.ok()) return s.status();
  return Written{(*s)->Cancel(vehicle, trip, index, Now(now), removed)};
}

absl::StatusOr<Written> Database::ReportStatus(absl::string_view scenario, uint32_t station,
                                               std::span<const PointUpdate> updates, std::optional<TimeMs> now_opt) {
  if (updates.size() > options_.max_batch) {
    return absl::InvalidArgumentError(absl::StrCat(updates.size(), " charge point reports in one call; at most ",
                                                   options_.max_batch, " are accepted"));
  }
  if (absl::Status s = CheckStation(station); !s.ok()) return s;
  const size_t points = stations_[station].points.size();
  const TimeMs now = Now(now_opt);
  std::vector<PointReport> reports;
  for (const PointUpdate& u : updates) {
    if (u.point >= points) {
      return absl::InvalidArgumentError(
          absl::StrCat("station ", station, " has ", points, " charge points (0..", points - 1, "), not ", u.point));
    }
    if (u.expected_end) {
      if (absl::Status st = CheckArrival(*u.expected_end, now, "expected end of point", u.point); !st.ok()) return st;
    }
    reports.push_back({u.point, BusyUntil(u.status, u.expected_end, now, options_.assumed_session)});
  }
  absl::StatusOr<std::shared_ptr<Scenario>> s = Find(scenario);
  if (!s.ok()) return s.status();
  return Written{(*s)->ReportStatus(StationId(station), reports, now)};
}

absl::StatusOr<Written> Database::ImportStatistics(absl::string_view scenario, absl::string_view csv,
                                                   std::optional<TimeMs> now, size_t* rows_out) {
  absl::StatusOr<std::vector<StatisticsRow>> rows = ParseStatisticsCsv(csv);
  if (!rows.ok()) return rows.status();
  for (const StatisticsRow& row : *rows) {
    if (absl::Status s = CheckStation(row.station); !s.ok()) {
      return absl::InvalidArgumentError(absl::StrCat("statistics CSV: ", s.message()));
    }
  }
  absl::StatusOr<std::shared_ptr<Scenario>> s = Find(scenario);
  if (!s.ok()) return s.status();
  if (rows_out != nullptr) *rows_out = rows->size();
  return Written{(*s)->ImportStatistics(*rows, Now(now))};
}

absl::StatusOr<std::string> Database::ExportStatistics(absl::string_view scenario) const {
  absl::StatusOr<std::shared_ptr<Scenario>> s = Find(scenario);
  if (!s.ok()) return s.status();
  return (*s)->ExportStatistics();
}

absl::Status Database::EstimateWaits(absl::string_view scenario, std::span<const EstimateQuery> queries,
                                     bool use_statistics, std::optional<TimeMs> now_opt,
                                     std::vector<Estimate>* out) const {
  if (queries.size() > options_.max_batch) {
    return absl::InvalidArgumentError(
        absl::StrCat(queries.size(), " queries in one call; at most ", options_.max_batch, " are accepted"));
  }
  const TimeMs now = Now(now_opt);
  for (size_t i = 0; i < queries.size(); ++i) {
    if (absl::Status s = CheckStation(queries[i].station.value()); !s.ok()) {
      return absl::Status(s.code(), absl::StrCat("query ", i, ": ", s.message()));
    }
    if (absl::Status s = CheckArrival(queries[i].arrival, now, "arrival of query", static_cast<int64_t>(i)); !s.ok()) {
      return s;
    }
  }
  absl::StatusOr<std::shared_ptr<Scenario>> s = Find(scenario);
  if (!s.ok()) return s.status();
  (*s)->EstimateWaits(queries, use_statistics, now, out);
  return absl::OkStatus();
}

absl::Status Database::EstimateWaitProfiles(absl::string_view scenario, std::span<const StationId> stations,
                                            bool use_statistics, TimeMs now, TimeMs until,
                                            std::vector<WaitProfile>* out, Connectors car) const {
  if (stations.size() > options_.max_batch) {
    return absl::InvalidArgumentError(
        absl::StrCat(stations.size(), " stations in one call; at most ", options_.max_batch, " are accepted"));
  }
  for (size_t i = 0; i < stations.size(); ++i) {
    if (absl::Status s = CheckStation(stations[i].value()); !s.ok()) {
      return absl::Status(s.code(), absl::StrCat("stations[", i, "]: ", s.message()));
    }
  }
  if (absl::Status s = CheckArrival(until, now, "until"); !s.ok()) return s;
  absl::StatusOr<std::shared_ptr<Scenario>> s = Find(scenario);
  if (!s.ok()) return s.status();
  (*s)->EstimateWaitProfiles(stations, use_statistics, now, until, car, out);
  return absl::OkStatus();
}

absl::StatusOr<Scenario::StationView> Database::ViewStation(absl::string_view scenario, uint32_t station,
                                                            std::optional<TimeMs> now) const {
  if (absl::Status s = CheckStation(station); !s.ok()) return s;
  absl::StatusOr<std::shared_ptr<Scenario>> s = Find(scenario);
  if (!s.ok()) return s.status();
  return (*s)->ViewStation(StationId(station), Now(now));
}

absl::StatusOr<std::vector<std::pair<StopKey, StopSpec>>> Database::VehicleStops(absl::string_view scenario,
                                                                                 const std::string& vehicle) const {
  absl::StatusOr<std::shared_ptr<Scenario>> s = Find(scenario);
  if (!s.ok()) return s.status();
  return (*s)->VehicleStops(vehicle);
}

absl::StatusOr<Database::WatchHandle> Database::Watch(absl::string_view scenario, const std::string& vehicle,
                                                      DurationMs threshold, bool use_statistics,
                                                      std::optional<TimeMs> now, WatchCallback callback) {
  if (vehicle.empty()) return absl::InvalidArgumentError("vehicle id is empty");
  absl::StatusOr<std::shared_ptr<Scenario>> s = Find(scenario);
  if (!s.ok()) return s.status();
  const uint64_t id = (*s)->Watch(vehicle, threshold, use_statistics, Now(now), std::move(callback));
  return WatchHandle{*s, id};
}

void Database::Unwatch(const WatchHandle& handle) {
  if (std::shared_ptr<Scenario> s = handle.scenario.lock()) s->Unwatch(handle.id);
}

void Database::WhenDurable(Written written, std::function<void(absl::Status)> done) {
  if (store_ == nullptr || written.ticket == 0) {
    done(absl::OkStatus());
    return;
  }
  store_->WhenDurable(written.ticket, std::move(done));
}

}  // namespace evr::csdb
