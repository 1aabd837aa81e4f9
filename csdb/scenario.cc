#include "csdb/scenario.h"

#include <algorithm>
#include <mutex>
#include <set>

#include "csdb/plugs.h"

namespace evr::csdb {
namespace {

// Statistical stops are generated this far past the latest arrival asked for, so that a
// planner's many queries along one route rarely need to extend them.
constexpr DurationMs kStatsChunk = 6 * kMsPerHour;

}  // namespace

Scenario::StationState::StationState(std::vector<Connectors> connectors)
    : point_connectors(std::move(connectors)),
      busy_until(point_connectors.size(), 0),
      plain(static_cast<uint32_t>(point_connectors.size())),
      with_stats(static_cast<uint32_t>(point_connectors.size())) {}

Scenario::Scenario(ScenarioRow options, const std::vector<Station>* stations, std::atomic<uint64_t>* next_order,
                   Submitter submit)
    : options_(std::move(options)), stations_(stations), next_order_(next_order), submit_(std::move(submit)) {}

Scenario::StationState& Scenario::State(StationId station) {
  auto& slot = state_[station.value()];
  if (!slot) slot = std::make_unique<StationState>(PointConnectors(station));
  return *slot;
}

std::vector<Connectors> Scenario::PointConnectors(StationId station) const {
  std::vector<Connectors> out;
  for (const ChargePoint& p : (*stations_)[station.value()].points) out.push_back(p.connectors);
  return out;
}

Scenario::StationState* Scenario::FindState(StationId station) {
  auto it = state_.find(station.value());
  return it == state_.end() ? nullptr : it->second.get();
}

uint64_t Scenario::Submit(std::vector<Mutation> batch) {
  if (!pending_.empty()) {
    batch.insert(batch.begin(), std::make_move_iterator(pending_.begin()), std::make_move_iterator(pending_.end()));
    pending_.clear();
  }
  // Even an empty batch is submitted: its ticket then waits for earlier writes it may repeat.
  if (dropped_) return 0;
  for (Mutation& m : batch) {
    std::visit(
        [this](auto& row) {
          if constexpr (requires { row.scenario; }) row.scenario = options_.name;
          if constexpr (std::is_same_v<std::decay_t<decltype(row)>, ClearScenario>) row.name = options_.name;
        },
        m);
  }
  return submit_ ? submit_(std::move(batch)) : 0;
}

bool Scenario::NeedsUpdate(const StationState& st, TimeMs t, bool use_statistics, TimeMs now) const {
  if (st.plain.first_arrival() <= now) return true;
  if (use_statistics && st.has_stats) return t >= st.stats_until || st.with_stats.first_arrival() <= now;
  return false;
}

void Scenario::Prepare(StationState& st, TimeMs t, bool use_statistics, TimeMs now) {
  if (st.plain.first_arrival() <= now) {
    st.plain.ExpireThrough(now);
    while (!st.stops.empty() && st.stops.begin()->first.first <= now) {
      const StopKey key = *st.stops.begin()->second;
      st.stop_connectors.erase(st.stops.begin()->first.second);
      st.stops.erase(st.stops.begin());
      stops_.erase(key);
      pending_.push_back(DeleteStop{"", key.vehicle, key.trip, key.index});
    }
  }
  if (st.with_stats.first_arrival() <= now) st.with_stats.ExpireThrough(now);
  if (use_statistics && st.has_stats && t >= st.stats_until) {
    const TimeMs from = std::max(st.stats_until, FloorHour(now));
    const TimeMs to = FloorHour(std::max(t, now)) + kStatsChunk;
    std::vector<Timeline::Stop> add =
        StatisticStops(st.published, options_.weekday_statistics, st.plain.points(), from, to);
    std::erase_if(add, [now](const Timeline::Stop& s) { return s.arrival <= now; });
    st.with_stats.InsertMany(std::move(add));
    st.stats_until = to;
  }
}

Estimate Scenario::EstimateLocked(StationId station, const StationState* st, TimeMs t, bool use_statistics, TimeMs now,
                                  Connectors car) const {
  Estimate e;
  e.arrival = std::max(t, now);
  if (st == nullptr) {
    // Nothing known: free, if the car can use a point at all.
    e.start = car == kAnyConnectors || AnyFits(car, PointConnectors(station)) ? e.arrival : kNever;
  } else {
    const Timeline& line = use_statistics && st->has_stats ? st->with_stats : st->plain;
    if (st->stop_connectors.empty() && !Restricts(car, st->point_connectors)) {
      e.start = line.StartTime(e.arrival);  // the paper's model: every stop and this car fit every point
    } else {
      e.start = MaskedProfile(line, st->point_connectors, st->busy_until, st->stop_connectors, car, e.arrival)
                    .StartTime(e.arrival);
    }
  }
  e.in_service = e.start < kNever;
  e.wait = e.in_service ? e.start - e.arrival : 0;
  return e;
}

void Scenario::EstimateWaits(std::span<const EstimateQuery> queries, bool use_statistics, TimeMs now,
                             std::vector<Estimate>* out) {
  out->resize(queries.size());
  {
    std::shared_lock<std::shared_mutex> lock(mu_);
    bool ready = true;
    for (size_t i = 0; i < queries.size(); ++i) {
      auto it = state_.find(queries[i].station.value());
      const StationState* st = it == state_.end() ? nullptr : it->second.get();
      if (st != nullptr && NeedsUpdate(*st, std::max(queries[i].arrival, now), use_statistics, now)) {
        ready = false;
        break;
      }
      (*out)[i] =
          EstimateLocked(queries[i].station, st, queries[i].arrival, use_statistics, now, queries[i].connectors);
    }
    if (ready) return;
  }
  std::unique_lock<std::shared_mutex> lock(mu_);
  for (size_t i = 0; i < queries.size(); ++i) {
    StationState* st = FindState(queries[i].station);
    if (st != nullptr) Prepare(*st, std::max(queries[i].arrival, now), use_statistics, now);
    (*out)[i] = EstimateLocked(queries[i].station, st, queries[i].arrival, use_statistics, now, queries[i].connectors);
  }
}

WaitProfile Scenario::ProfileLocked(StationId station, const StationState* st, TimeMs until, bool use_statistics,
                                    Connectors car) const {
  if (st == nullptr) {
    // Nothing known: free at every time, as EstimateLocked, if the car can use a point at all.
    if (car == kAnyConnectors || AnyFits(car, PointConnectors(station))) return WaitProfile{};
    return WaitProfile{false, kNever, {}, {}};
  }
  const Timeline& line = use_statistics && st->has_stats ? st->with_stats : st->plain;
  if (st->stop_connectors.empty() && !Restricts(car, st->point_connectors)) return line.Profile(until);
  return MaskedProfile(line, st->point_connectors, st->busy_until, st->stop_connectors, car, until);
}

void Scenario::EstimateWaitProfiles(std::span<const StationId> stations, bool use_statistics, TimeMs now, TimeMs until,
                                    Connectors car, std::vector<WaitProfile>* out) {
  const size_t n = stations.empty() ? stations_->size() : stations.size();
  const auto id = [&](size_t i) { return stations.empty() ? static_cast<uint32_t>(i) : stations[i].value(); };
  const TimeMs t = std::max(until, now);
  out->resize(n);
  const auto fill = [&] {
    for (size_t i = 0; i < n; ++i) {
      auto it = state_.find(id(i));
      (*out)[i] =
          ProfileLocked(StationId(id(i)), it == state_.end() ? nullptr : it->second.get(), t, use_statistics, car);
    }
  };
  {
    std::shared_lock<std::shared_mutex> lock(mu_);
    bool ready = true;
    if (stations.empty()) {
      for (const auto& [s, st] : state_) ready = ready && !NeedsUpdate(*st, t, use_statistics, now);
    } else {
      for (StationId s : stations) {
        auto it = state_.find(s.value());
        if (it != state_.end() && NeedsUpdate(*it->second, t, use_statistics, now)) {
          ready = false;
          break;
        }
      }
    }
    if (ready) {
      fill();
      return;
    }
  }
  std::unique_lock<std::shared_mutex> lock(mu_);
  if (stations.empty()) {
    for (auto& [s, st] : state_) Prepare(*st, t, use_statistics, now);
  } else {
    for (StationId s : stations) {
      if (StationState* st = FindState(s); st != nullptr) Prepare(*st, t, use_statistics, now);
    }
  }
  fill();
}

void Scenario::InsertStop(const StopKey& key, const StopRecord& rec) {
  auto [it, inserted] = stops_.emplace(key, rec);
  StationState& st = State(rec.station);
  st.stops.emplace(std::make_pair(rec.arrival, rec.order), &it->first);
  st.plain.Insert(rec.arrival, rec.order, rec.duration);
  // Statistical stops for this arrival are generated when a query needs them.
  st.with_stats.Insert(rec.arrival, rec.order, rec.duration);
  if (Restricts(rec.connectors, st.point_connectors)) st.stop_connectors[rec.order] = rec.connectors;
}

void Scenario::EraseStop(std::map<StopKey, StopRecord>::iterator it) {
  const StopRecord& rec = it->second;
  StationState& st = State(rec.station);
  st.stops.erase({rec.arrival, rec.order});
  st.plain.Erase(rec.arrival, rec.order);
  st.with_stats.Erase(rec.arrival, rec.order);
  st.stop_connectors.erase(rec.order);
  stops_.erase(it);
}

uint64_t Scenario::Announce(const std::string& vehicle, const std::string& trip, std::span<const StopSpec> stops,
                            bool replace_trip, TimeMs now, AnnounceResult* result) {
  std::unique_lock<std::shared_mutex> lock(mu_);
  std::vector<Mutation> batch;
  batch.reserve(stops.size());
  std::vector<uint32_t> touched;  // stations, possibly repeated
  for (const StopSpec& spec : stops) {
    StopKey key{vehicle, trip, spec.index};
    auto it = stops_.find(key);
    if (it != stops_.end()) {
      const StopRecord& old = it->second;
      if (old.station == spec.station && old.arrival == spec.arrival && old.duration == spec.duration &&
          old.connectors == spec.connectors) {
        ++result->unchanged;
        continue;
      }
      touched.push_back(old.station.value());
      EraseStop(it);
      if (spec.arrival <= now) batch.push_back(DeleteStop{"", vehicle, trip, spec.index});
    }
    if (spec.arrival <= now) {
      ++result->past;
      continue;
    }
    const uint64_t order = next_order_->fetch_add(1);
    InsertStop(key, {spec.station, spec.arrival, spec.duration, order, spec.connectors});
    touched.push_back(spec.station.value());
    batch.push_back(StopRow{"", vehicle, trip, spec.index, spec.station.value(), spec.arrival, spec.duration, order,
                            spec.connectors});
    ++result->stored;
  }
  if (replace_trip) {
    std::vector<uint32_t> indices;
    for (const StopSpec& spec : stops) indices.push_back(spec.index);
    std::sort(indices.begin(), indices.end());
    for (auto it = stops_.lower_bound(StopKey{vehicle, trip, 0});
         it != stops_.end() && it->first.vehicle == vehicle && it->first.trip == trip;) {
      auto next = std::next(it);
      if (!std::binary_search(indices.begin(), indices.end(), it->first.index)) {
        touched.push_back(it->second.station.value());
        batch.push_back(DeleteStop{"", vehicle, trip, it->first.index});
        EraseStop(it);
        ++result->removed;
      }
      it = next;
    }
  }
  const uint64_t ticket = Submit(std::move(batch));
  Changed(std::move(touched), now);
  return ticket;
}

uint64_t Scenario::Cancel(const std::string& vehicle, const std::string& trip, std::optional<uint32_t> index,
                          TimeMs now, int* removed) {
  std::unique_lock<std::shared_mutex> lock(mu_);
  std::vector<Mutation> batch;
  std::vector<uint32_t> touched;  // stations, possibly repeated
  for (auto it = stops_.lower_bound(StopKey{vehicle, trip, index.value_or(0)});
       it != stops_.end() && it->first.vehicle == vehicle;) {
    if (!trip.empty() && it->first.trip != trip) break;
    if (index && it->first.index != *index) break;
    auto next = std::next(it);
    touched.push_back(it->second.station.value());
    batch.push_back(DeleteStop{"", it->first.vehicle, it->first.trip, it->first.index});
    EraseStop(it);
    ++*removed;
    it = next;
  }
  const uint64_t ticket = Submit(std::move(batch));
  Changed(std::move(touched), now);
  return ticket;
}

void Scenario::Publish(StationId, StationState& st) {
  st.published = st.learned;
  st.has_stats = !st.published.empty();
  st.with_stats.EraseOrdersBelow(1);  // statistical stops have order 0
  st.stats_until = 0;
}

StationRow Scenario::Row(StationId station, const StationState& st) const {
  return StationRow{options_.name, station.value(), st.busy_until, st.learned, st.published, st.last_observed};
}

uint64_t Scenario::ReportStatus(StationId station, std::span<const PointReport> reports, TimeMs now) {
  std::unique_lock<std::shared_mutex> lock(mu_);
  StationState& st = State(station);
  if (options_.learn_statistics && st.last_observed >= 0 && now > st.last_observed) {
    Accumulate(st.busy_until, st.last_observed, now, &st.learned);
    // Estimates use the statistics as of the last full hour, so that a busy feed does not rebuild
    // the statistical stops on every report.
    if (FloorHour(now) != FloorHour(st.last_observed)) Publish(station, st);
  }
  st.last_observed = std::max(st.last_observed, now);
  for (const PointReport& r : reports) st.busy_until[r.point] = r.busy_until;
  st.plain.SetFreeTimes(st.busy_until);
  st.with_stats.SetFreeTimes(st.busy_until);
  std::vector<Mutation> batch;
  batch.push_back(Row(station, st));
  const uint64_t ticket = Submit(std::move(batch));
  Changed({station.value()}, now);
  return ticket;
}

uint64_t Scenario::ImportStatistics(std::span<const StatisticsRow> rows, TimeMs now) {
  std::unique_lock<std::shared_mutex> lock(mu_);
  std::set<uint32_t> touched;
  for (const StatisticsRow& row : rows) {
    StationState& st = State(StationId(row.station));
    ApplyStatisticsRow(row, st.plain.points(), &st.learned);
    touched.insert(row.station);
  }
  std::vector<Mutation> batch;
  for (uint32_t s : touched) {
    StationState& st = State(StationId(s));
    Publish(StationId(s), st);
    batch.push_back(Row(StationId(s), st));
  }
  const uint64_t ticket = Submit(std::move(batch));
  Changed({touched.begin(), touched.end()}, now);
  return ticket;
}

std::string Scenario::ExportStatistics() const {
  std::shared_lock<std::shared_mutex> lock(mu_);
  std::vector<uint32_t> ids;
  for (const auto& [id, st] : state_) {
    if (!st->learned.empty()) ids.push_back(id);
  }
  std::sort(ids.begin(), ids.end());
  std::string out(kStatisticsCsvHeader);
  for (uint32_t id : ids) {
    const StationState& st = *state_.at(id);
    out += StatisticsCsvRows(id, st.plain.points(), st.learned);
  }
  return out;
}

uint64_t Scenario::Reset(bool keep_statistics, TimeMs now) {
  std::unique_lock<std::shared_mutex> lock(mu_);
  std::vector<uint32_t> touched;
  touched.reserve(state_.size());
  for (const auto& [id, st] : state_) touched.push_back(id);
  stops_.clear();
  pending_.clear();
  if (keep_statistics) {
    for (auto& [id, st] : state_) {
      auto fresh = std::make_unique<StationState>(st->point_connectors);
      fresh->learned = st->learned;
      fresh->published = st->published;
      fresh->has_stats = st->has_stats;
      st = std::move(fresh);
    }
  } else {
    state_.clear();
  }
  // The watchers' stops are gone with all others: what they were told is forgotten, so that stops
  // announced after the reset are reported as new.
  for (auto& [id, w] : watchers_) w.reported.clear();
  std::vector<Mutation> batch;
  batch.push_back(ClearScenario{options_.name, keep_statistics});
  const uint64_t ticket = Submit(std::move(batch));
  Changed(std::move(touched), now);
  return ticket;
}

Scenario::StationView Scenario::ViewStation(StationId station, TimeMs now) {
  std::unique_lock<std::shared_mutex> lock(mu_);
  StationView v;
  StationState* st = FindState(station);
  if (st == nullptr) {
    v.busy_until.assign((*stations_)[station.value()].points.size(), 0);
    return v;
  }
  Prepare(*st, now, false, now);
  v.busy_until = st->busy_until;
  v.planned_stops = st->stops.size();
  for (int h = 0; h < 24; ++h) v.utilization[static_cast<size_t>(h)] = st->published.Utilization(0, h, false);
  return v;
}

size_t Scenario::planned_stops() const {
  std::shared_lock<std::shared_mutex> lock(mu_);
  return stops_.size();
}

std::vector<std::pair<StopKey, StopSpec>> Scenario::VehicleStops(const std::string& vehicle) const {
  std::shared_lock<std::shared_mutex> lock(mu_);
  std::vector<std::pair<StopKey, StopSpec>> out;
  for (auto it = stops_.lower_bound(StopKey{vehicle, "", 0}); it != stops_.end() && it->first.vehicle == vehicle;
       ++it) {
    out.push_back(
        {it->first,
         {it->first.index, it->second.station, it->second.arrival, it->second.duration, it->second.connectors}});
  }
  return out;
}

uint64_t Scenario::Watch(const std::string& vehicle, DurationMs threshold, bool use_statistics, TimeMs now,
                         WatchCallback callback) {
  std::unique_lock<std::shared_mutex> lock(mu_);
  const uint64_t id = next_watch_++;
  watchers_.emplace(id, Watcher{vehicle, threshold, use_statistics, std::move(callback), {}});
  watchers_by_vehicle_.emplace(vehicle, id);
  std::vector<uint32_t> stations;  // the first report: every stop is new to this watcher
  for (auto it = stops_.lower_bound(StopKey{vehicle, "", 0}); it != stops_.end() && it->first.vehicle == vehicle;
       ++it) {
    stations.push_back(it->second.station.value());
  }
  Changed(std::move(stations), now);
  return id;
}

void Scenario::Unwatch(uint64_t watch_id) {
  std::unique_lock<std::shared_mutex> lock(mu_);
  auto it = watchers_.find(watch_id);
  if (it == watchers_.end()) return;
  for (auto v = watchers_by_vehicle_.lower_bound(it->second.vehicle);
       v != watchers_by_vehicle_.end() && v->first == it->second.vehicle; ++v) {
    if (v->second == watch_id) {
      watchers_by_vehicle_.erase(v);
      break;
    }
  }
  watchers_.erase(it);
}

uint64_t Scenario::Drop() {
  std::unique_lock<std::shared_mutex> lock(mu_);
  WaitChange closed;
  closed.closed = true;
  for (auto& [id, w] : watchers_) w.callback(closed);
  watchers_.clear();
  watchers_by_vehicle_.clear();
  pending_.clear();
  std::vector<Mutation> batch;
  batch.push_back(DropScenario{options_.name});
  const uint64_t ticket = submit_ ? submit_(std::move(batch)) : 0;
  dropped_ = true;
  return ticket;
}

void Scenario::Changed(std::vector<uint32_t> stations, TimeMs now) {
  if (watchers_.empty() || stations.empty()) return;
  // Sorted, so that a watcher hears of its stops in station order whatever the write was.
  std::sort(stations.begin(), stations.end());
  stations.erase(std::unique(stations.begin(), stations.end()), stations.end());
  for (uint32_t s : stations) NotifyWatchers(StationId(s), now);
}

void Scenario::NotifyWatchers(StationId station, TimeMs now) {
  StationState* st = FindState(station);
  if (st == nullptr) return;
  // Copy the keys first: Prepare may expire stops, which frees their keys in st->stops.
  std::vector<std::pair<TimeMs, StopKey>> candidates;
  for (const auto& [at, key] : st->stops) {
    if (watchers_by_vehicle_.contains(key->vehicle)) candidates.push_back({at.first, *key});
  }
  for (const auto& [arrival, key] : candidates) {
    for (auto v = watchers_by_vehicle_.lower_bound(key.vehicle);
         v != watchers_by_vehicle_.end() && v->first == key.vehicle; ++v) {
      Watcher& w = watchers_.at(v->second);
      Prepare(*st, arrival, w.use_statistics, now);
      if (!stops_.contains(key)) break;  // expired just now
      // What the stop's own car sees: its connectors, as it announced them.
      const Estimate e = EstimateLocked(station, st, arrival, w.use_statistics, now, stops_.at(key).connectors);
      auto seen = w.reported.find(key);
      if (seen != w.reported.end() && std::abs(e.wait - seen->second) <= w.threshold) continue;
      WaitChange change{key, station, arrival, std::nullopt, e, false};
      if (seen != w.reported.end()) change.previous_wait = seen->second;
      w.reported[key] = e.wait;
      w.callback(change);
    }
  }
}

void Scenario::RestoreStation(const StationRow& row) {
  std::unique_lock<std::shared_mutex> lock(mu_);
  StationState& st = State(StationId(row.station));
  if (row.busy_until.size() == st.busy_until.size()) st.busy_until = row.busy_until;
  st.learned = row.learned;
  st.published = row.published;
  st.has_stats = !st.published.empty();
  st.last_observed = row.last_observed;
  st.plain.SetFreeTimes(st.busy_until);
  st.with_stats.SetFreeTimes(st.busy_until);
}

void Scenario::RestoreStop(const StopRow& row) {
  std::unique_lock<std::shared_mutex> lock(mu_);
  StopKey key{row.vehicle, row.trip, row.index};
  if (stops_.contains(key)) return;
  InsertStop(key, {StationId(row.station), row.arrival, row.duration, row.order, row.connectors});
}

}  // namespace evr::csdb
