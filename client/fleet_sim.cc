#include "client/fleet_sim.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <tuple>

#include "absl/strings/str_cat.h"
#include "client/fleet_pool.h"
#include "router/model/charging_model.h"
#include "router/model/vehicle.h"
#include "spdlog/spdlog.h"

namespace evr::fleet {

const char* VehicleStatusName(VehicleStatus status) {
  switch (status) {
    case VehicleStatus::kPending:
      return "pending";
    case VehicleStatus::kOk:
      return "ok";
    case VehicleStatus::kUnreachable:
      return "unreachable";
    case VehicleStatus::kFailed:
      return "failed";
  }
  return "pending";
}

double Utilization(const StationHour& hour, uint32_t points) {
  return points == 0 ? 0 : hour.busy_point_s / (static_cast<double>(points) * kSecondsPerHour);
}

namespace {

constexpr uint32_t kNoVehicle = std::numeric_limits<uint32_t>::max();
// A leg shorter than this is the empty leg of a plan that charges first at its origin station.
constexpr double kEmptyLegS = 1e-3;

enum class EventKind : uint8_t {
  kDepart,      // leave the origin: the first plan
  kLegEnd,      // the end of the current leg: a station of the plan, or the destination
  kChargeDone,  // charging finished: free the point, drive on
  kReplan,      // a level-3 re-plan (Watch event) takes effect
  kSwitch,      // the vehicle reached the node where its level-3 re-plan starts
};

struct Event {
  double time = 0;
  uint32_t vehicle = 0;
  uint64_t seq = 0;
  EventKind kind = EventKind::kDepart;
  uint64_t epoch = 0;
  bool operator<(const Event& o) const { return std::tie(time, vehicle, seq) < std::tie(o.time, o.vehicle, o.seq); }
};

enum class Phase { kWaiting, kDriving, kAtStation, kDone };

struct Vehicle {
  TripSpec trip;
  std::optional<ChargingModel> model;
  VehicleResult result;
  std::string name;
  Phase phase = Phase::kWaiting;
  TripPlan plan;
  size_t leg = 0;
  double soc = 1.0;
  double leg_start_time = 0;
  double leg_start_soc = 1.0;
  uint64_t epoch = 0;  // events of older epochs are stale
  // The re-plan on arrival at the end of the current leg (levels 2 and 3).
  std::optional<PlanQuery> station_query;
  int trip_version = 0;
  std::string trip_name;
  bool announced = false;
  std::optional<uint64_t> watch;
  // Level-3 re-plan from a node ahead on the current leg.
  TripPlan switch_plan;
  double switch_time = 0;
  double switch_soc = 0;
  // At a station.
  uint32_t station = 0;
  size_t stop = 0;
  double station_arrival = 0;
  double charge_target = 0;
  double charge_s = 0;
  double charge_start = 0;
};

struct Station {
  StationSpec spec;
  std::vector<uint32_t> occupant;  // per point; kNoVehicle when free
  std::vector<double> busy_until;
  std::deque<uint32_t> queue;
  std::vector<PointStatus> last_report;
};

class Simulation {
 public:
  Simulation(const std::vector<TripSpec>& trips, const std::vector<StationSpec>& stations, RouterApi* router,
             CsdbApi* csdb, const SimOptions& options)
      : router_(router), csdb_(csdb), options_(options), pool_(options.concurrency) {
    for (const StationSpec& s : stations) {
      Station st;
      st.spec = s;
      st.occupant.assign(s.points, kNoVehicle);
      st.busy_until.assign(s.points, 0);
      stations_.push_back(std::move(st));
    }
    result_.stations.assign(stations.size(), {});
    vehicles_.resize(trips.size());
    for (size_t i = 0; i < trips.size(); ++i) {
      Vehicle& v = vehicles_[i];
      v.trip = trips[i];
      v.result.trip = trips[i];
      v.name = absl::StrCat("v", trips[i].vehicle);
    }
  }

  absl::StatusOr<SimResult> Run();

 private:
  bool UsesCsdb(const Vehicle& v) const { return v.trip.level >= 1; }
  uint32_t Id(const Vehicle& v) const { return static_cast<uint32_t>(&v - vehicles_.data()); }
  // `query`: the plan the event needs; it may be fetched ahead (window phase A).
  void Schedule(Vehicle& v, EventKind kind, double time, std::optional<PlanQuery> query = std::nullopt) {
    const uint64_t seq = next_seq_++;
    if (query) queries_.emplace(seq, *std::move(query));
    events_.insert(Event{time, Id(v), seq, kind, v.epoch});
  }
  bool Stale(const Event& e) const { return e.epoch != vehicles_[e.vehicle].epoch; }

  PlanQuery BaseQuery(const Vehicle& v, Origin origin, double departure, double soc, double now) const {
    PlanQuery q;
    q.vehicle = v.trip.vehicle;
    q.origin = origin;
    q.destination = v.trip.destination;
    q.departure_time = departure;
    q.battery_kwh = v.trip.battery_kwh;
    q.connectors = v.trip.connectors;
    q.initial_soc = std::clamp(soc, 0.0, 1.0);
    q.strategy = options_.strategy;
    q.use_csdb = UsesCsdb(v);
    q.scenario = options_.scenario;
    q.use_statistics = q.use_csdb && options_.use_statistics;
    q.now = now;
    q.want_nodes = v.trip.level >= 3;
    return q;
  }

  absl::StatusOr<TripPlan> TakePlan(const Event& e);
  absl::Status CheckPlan(const TripPlan& plan) const;
  void Announce(Vehicle& v, const TripPlan& plan, double now);
  void Finish(Vehicle& v, VehicleStatus status, const std::string& reason, double time);
  void Adopt(Vehicle& v, TripPlan plan, double now);
  void Withdraw(Vehicle& v, double now);
  void StartLeg(Vehicle& v, size_t leg, double time);
  void EnterStation(Vehicle& v, size_t stop, double time);
  void StartCharging(Station& st, uint32_t point, Vehicle& v, double time);
  void ReportStation(uint32_t station, double time);
  void Process(const Event& e);
  void OnDepart(Vehicle& v, const Event& e);
  void OnLegEnd(Vehicle& v, const Event& e);
  void OnChargeDone(Vehicle& v, double t);
  void OnReplan(Vehicle& v, const Event& e);
  void OnSwitch(Vehicle& v, double t);
  void DrainWatchInbox(double window_start);
  void Prefetch(double window_start, double window_end);
  void CountWrite(const absl::Status& s, const char* what) {
    ++result_.counters.writes;
    ++window_writes_;
    if (!s.ok()) spdlog::warn("csdb {} failed: {}", what, std::string(s.message()));
  }

  RouterApi* router_;
  CsdbApi* csdb_;
  SimOptions options_;
  TaskPool pool_;
  std::vector<Vehicle> vehicles_;
  std::vector<Station> stations_;
  std::set<Event> events_;
  uint64_t next_seq_ = 0;
  std::map<uint64_t, PlanQuery> queries_;  // by event seq
  std::map<uint64_t, absl::StatusOr<TripPlan>> fetched_;
  SimResult result_;
  uint32_t finished_ = 0;
  uint64_t window_writes_ = 0;
  int watching_ = 0;
  std::mutex inbox_mu_;
  std::vector<std::pair<uint32_t, WaitEvent>> inbox_;
};

absl::Status Simulation::CheckPlan(const TripPlan& plan) const {
  if (plan.legs.size() != plan.stops.size() + 1) {
    return absl::InternalError(absl::StrCat("plan has ", plan.legs.size(), " legs for ", plan.stops.size(), " stops"));
  }
  for (const StopPlan& s : plan.stops) {
    if (s.station >= stations_.size())
      return absl::InternalError(absl::StrCat("plan stops at unknown station ", s.station));
  }
  for (const LegPlan& l : plan.legs) {
    if (!(l.duration_s >= 0) || !std::isfinite(l.energy_kwh) || l.node_time_s.size() != l.nodes.size() ||
        l.node_energy_kwh.size() != l.nodes.size()) {
      return absl::InternalError("plan has a malformed leg");
    }
  }
  return absl::OkStatus();
}

absl::StatusOr<TripPlan> Simulation::TakePlan(const Event& e) {
  ++result_.counters.plans;
  absl::StatusOr<TripPlan> plan = absl::InternalError("no plan query");
  if (auto f = fetched_.find(e.seq); f != fetched_.end()) {
    plan = std::move(f->second);
    fetched_.erase(f);
  } else if (auto q = queries_.find(e.seq); q != queries_.end()) {
    q->second.now = std::min(q->second.now, e.time);
    plan = router_->Plan(q->second);
  }
  queries_.erase(e.seq);
  if (plan.ok()) {
    if (absl::Status s = CheckPlan(*plan); !s.ok()) return s;
  }
  return plan;
}

void Simulation::Finish(Vehicle& v, VehicleStatus status, const std::string& reason, double time) {
  v.phase = Phase::kDone;
  ++v.epoch;
  v.result.status = status;
  v.result.reason = reason;
  v.result.arrival_time = status == VehicleStatus::kOk ? time : 0;
  if (v.watch) {
    csdb_->Unwatch(*v.watch);
    v.watch.reset();
    --watching_;
  }
  ++finished_;
}

// Withdraws the vehicle's announced stops before it re-plans, so that the router does not see
// them as other vehicles' stops.
void Simulation::Withdraw(Vehicle& v, double now) {
  if (!v.announced) return;
  CountWrite(csdb_->Cancel(options_.scenario, v.name, v.trip_name, now), "cancel");
  v.announced = false;
}

// Announces the future stops of `plan` (levels 1-3) under a new trip name, so that a watcher sees
// them as new stops, and opens the level-3 Watch stream on first use.
void Simulation::Announce(Vehicle& v, const TripPlan& plan, double now) {
  if (!UsesCsdb(v)) return;
  Withdraw(v, now);
  v.trip_name = absl::StrCat("t", v.trip_version++);
  std::vector<AnnouncedStop> stops;
  for (size_t i = 0; i < plan.stops.size(); ++i) {
    const StopPlan& s = plan.stops[i];
    if (s.arrival_time <= now) continue;  // the CSDB keeps future stops only
    stops.push_back({static_cast<uint32_t>(i), s.station, s.arrival_time, s.charge_s});
  }
  if (stops.empty()) return;
  CountWrite(csdb_->Announce(options_.scenario, v.name, v.trip_name, stops, v.trip.connectors, now), "announce");
  v.announced = true;
  if (v.trip.level >= 3 && !v.watch) {
    const uint32_t id = Id(v);
    absl::StatusOr<uint64_t> handle =
        csdb_->Watch(options_.scenario, v.name, options_.watch_threshold_s, options_.use_statistics, now,
                     static_cast<int>(stops.size()), [this, id](const WaitEvent& e) {
                       std::lock_guard<std::mutex> lock(inbox_mu_);
                       inbox_.emplace_back(id, e);
                     });
    if (handle.ok()) {
      v.watch = *handle;
      ++watching_;
    } else {
      spdlog::warn("watch for {} failed: {}", v.name, std::string(handle.status().message()));
    }
  }
}

void Simulation::Adopt(Vehicle& v, TripPlan plan, double now) {
  Announce(v, plan, now);
  v.plan = std::move(plan);
}

void Simulation::StartLeg(Vehicle& v, size_t leg, double time) {
  if (leg >= v.plan.legs.size()) {
    Finish(v, VehicleStatus::kOk, "", time);
    return;
  }
  v.phase = Phase::kDriving;
  v.leg = leg;
  v.leg_start_time = time;
  v.leg_start_soc = v.soc;
  ++v.epoch;
  const LegPlan& l = v.plan.legs[leg];
  const double end = time + l.duration_s;
  v.station_query.reset();
  if (leg < v.plan.stops.size() && v.trip.level >= 2 && v.result.replans < options_.max_replans) {
    // Level 2 and 3 re-plan on arrival at each station, standing there with the SOC they arrive with.
    v.station_query = BaseQuery(v, Origin{true, v.plan.stops[leg].station}, end,
                                v.leg_start_soc - l.energy_kwh / v.trip.battery_kwh, end);
  }
  Schedule(v, EventKind::kLegEnd, end, v.station_query);
}

void Simulation::EnterStation(Vehicle& v, size_t stop, double time) {
  const StopPlan& s = v.plan.stops[stop];
  Station& st = stations_[s.station];
  const double target = std::min(s.soc_out, v.model->end_soc());
  const double seconds = v.model->SecondsToCharge(v.soc, target, st.spec.max_kw);
  bool fits = false;  // the car can use some point here (the planner stops only where it can)
  for (uint32_t p = 0; p < st.spec.points && !fits; ++p) fits = PointFits(st.spec, p, v.trip.connectors);
  if (target <= v.soc + 1e-9 || !std::isfinite(seconds) || seconds <= 0 || !fits) {
    StartLeg(v, stop + 1, time);  // nothing to charge here: drive on
    return;
  }
  v.phase = Phase::kAtStation;
  ++v.epoch;
  v.station = s.station;
  v.stop = stop;
  v.station_arrival = time;
  v.charge_target = target;
  v.charge_s = seconds;
  const auto hour = static_cast<int64_t>(std::floor((time - kDayStart) / kSecondsPerHour));
  if (hour >= 0 && hour < 24) {
    StationHour& h = result_.stations[s.station][static_cast<size_t>(hour)];
    ++h.sessions;
  }
  for (uint32_t p = 0; p < st.spec.points; ++p) {
    if (st.occupant[p] == kNoVehicle && PointFits(st.spec, p, v.trip.connectors)) {
      StartCharging(st, p, v, time);
      ReportStation(s.station, time);
      return;
    }
  }
  st.queue.push_back(Id(v));
  ReportStation(s.station, time);
}

void Simulation::StartCharging(Station& st, uint32_t point, Vehicle& v, double time) {
  st.occupant[point] = Id(v);
  st.busy_until[point] = time + v.charge_s;
  const double wait = time - v.station_arrival;
  v.result.waiting_s += wait;
  const auto hour = static_cast<int64_t>(std::floor((v.station_arrival - kDayStart) / kSecondsPerHour));
  if (hour >= 0 && hour < 24) result_.stations[v.station][static_cast<size_t>(hour)].wait_sum_s += wait;
  v.charge_start = time;
  ++v.epoch;
  Schedule(v, EventKind::kChargeDone, time + v.charge_s);
}

// A simulated station reports its points to the CSDB as busy until its queue is served (FCFS to
// the fitting point free first): the CSDB then sees waiting cars too, not only the ones charging.
void Simulation::ReportStation(uint32_t station, double time) {
  Station& st = stations_[station];
  std::vector<double> free_at(st.spec.points);
  for (uint32_t p = 0; p < st.spec.points; ++p) free_at[p] = st.occupant[p] == kNoVehicle ? time : st.busy_until[p];
  for (uint32_t id : st.queue) {
    uint32_t best = st.spec.points;
    for (uint32_t p = 0; p < st.spec.points; ++p) {
      if (PointFits(st.spec, p, vehicles_[id].trip.connectors) &&
          (best == st.spec.points || free_at[p] < free_at[best])) {
        best = p;
      }
    }
    if (best < st.spec.points) free_at[best] += vehicles_[id].charge_s;
  }
  std::vector<PointStatus> report(st.spec.points);
  for (uint32_t p = 0; p < st.spec.points; ++p) {
    report[p].point = p;
    report[p].charging = free_at[p] > time;
    report[p].expected_end = report[p].charging ? free_at[p] : 0;
  }
  const bool same =
      report.size() == st.last_report.size() &&
      std::equal(report.begin(), report.end(), st.last_report.begin(), [](const PointStatus& a, const PointStatus& b) {
        return a.charging == b.charging && a.expected_end == b.expected_end;
      });
  if (same) return;
  st.last_report = report;
  CountWrite(csdb_->Report(options_.scenario, station, report, time), "report");
}

void Simulation::OnDepart(Vehicle& v, const Event& e) {
  absl::StatusOr<TripPlan> plan = TakePlan(e);
  if (!plan.ok()) {
    const bool unreachable = plan.status().code() == absl::StatusCode::kFailedPrecondition;
    Finish(v, unreachable ? VehicleStatus::kUnreachable : VehicleStatus::kFailed, std::string(plan.status().message()),
           e.time);
    return;
  }
  Adopt(v, *std::move(plan), e.time);
  StartLeg(v, 0, e.time);
}

void Simulation::OnLegEnd(Vehicle& v, const Event& e) {
  const double t = e.time;
  const LegPlan& l = v.plan.legs[v.leg];
  v.result.driving_s += t - v.leg_start_time;
  v.soc = std::max(0.0, v.leg_start_soc - l.energy_kwh / v.trip.battery_kwh);
  if (v.leg + 1 >= v.plan.legs.size()) {
    Finish(v, VehicleStatus::kOk, "", t);
    return;
  }
  const uint32_t here = v.plan.stops[v.leg].station;
  if (queries_.contains(e.seq) || fetched_.contains(e.seq)) {
    Withdraw(v, t);
    absl::StatusOr<TripPlan> plan = TakePlan(e);
    if (plan.ok()) {
      ++v.result.replans;
      Adopt(v, *std::move(plan), t);
      const bool charge_here =
          !v.plan.stops.empty() && v.plan.stops[0].station == here && v.plan.legs[0].duration_s < kEmptyLegS;
      if (charge_here) {
        EnterStation(v, 0, t);
      } else {
        StartLeg(v, 0, t);  // the new plan skips this station
      }
      return;
    }
    ++result_.counters.plan_errors;
    spdlog::debug("re-plan of {} at stations/{} failed ({}); keeping its plan", v.name, here,
                  std::string(plan.status().message()));
    Announce(v, v.plan, t);
  }
  EnterStation(v, v.leg, t);
}

void Simulation::OnChargeDone(Vehicle& v, double t) {
  Station& st = stations_[v.station];
  v.result.charging_s += t - v.charge_start;
  ++v.result.stops;
  v.soc = v.charge_target;
  // Busy point-seconds, split over the hours of the day.
  for (double a = v.charge_start; a < t;) {
    const double h = std::floor((a - kDayStart) / kSecondsPerHour);
    const double b = std::min(t, kDayStart + (h + 1) * kSecondsPerHour);
    if (h >= 0 && h < 24) result_.stations[v.station][static_cast<size_t>(h)].busy_point_s += b - a;
    a = b;
  }
  uint32_t point = 0;
  while (point < st.spec.points && st.occupant[point] != Id(v)) ++point;
  st.occupant[point] = kNoVehicle;
  st.busy_until[point] = 0;
  // FCFS among the queued cars that can use this point (the first in line, when every point fits).
  for (auto next = st.queue.begin(); next != st.queue.end(); ++next) {
    Vehicle& car = vehicles_[*next];
    if (!PointFits(st.spec, point, car.trip.connectors)) continue;
    st.queue.erase(next);
    StartCharging(st, point, car, t);
    break;
  }
  ReportStation(v.station, t);
  StartLeg(v, v.stop + 1, t);
}

// A level-3 re-plan (from a node ahead on the current leg) is ready: announce it and follow it
// from that node on; when it failed, the kept plan is announced again (it was withdrawn).
void Simulation::OnReplan(Vehicle& v, const Event& e) {
  absl::StatusOr<TripPlan> plan = TakePlan(e);
  if (!plan.ok()) {
    ++result_.counters.plan_errors;
    Announce(v, v.plan, e.time);
    return;
  }
  ++v.result.replans;
  ++result_.counters.watch_replans;
  ++v.epoch;  // supersedes the leg's end
  Announce(v, *plan, e.time);
  v.switch_plan = *std::move(plan);
  Schedule(v, EventKind::kSwitch, std::max(v.switch_time, e.time));
}

void Simulation::OnSwitch(Vehicle& v, double t) {
  v.result.driving_s += t - v.leg_start_time;
  v.soc = std::max(0.0, v.switch_soc);
  v.plan = std::move(v.switch_plan);
  StartLeg(v, 0, t);
}

void Simulation::Process(const Event& e) {
  Vehicle& v = vehicles_[e.vehicle];
  if (Stale(e) || v.phase == Phase::kDone) {
    queries_.erase(e.seq);
    fetched_.erase(e.seq);
    return;
  }
  switch (e.kind) {
    case EventKind::kDepart:
      OnDepart(v, e);
      break;
    case EventKind::kLegEnd:
      OnLegEnd(v, e);
      break;
    case EventKind::kChargeDone:
      OnChargeDone(v, e.time);
      break;
    case EventKind::kReplan:
      OnReplan(v, e);
      break;
    case EventKind::kSwitch:
      OnSwitch(v, e.time);
      break;
  }
}

// Level 3: the changes that arrived for a driving vehicle's current trip become a re-plan at the
// window start, from the next node of its leg (where it will be when the new plan is ready).
void Simulation::DrainWatchInbox(double window_start) {
  std::vector<std::pair<uint32_t, WaitEvent>> inbox;
  {
    std::lock_guard<std::mutex> lock(inbox_mu_);
    inbox.swap(inbox_);
  }
  std::set<uint32_t> triggered;  // sorted: the order of arrival does not matter
  for (const auto& [id, e] : inbox) {
    const Vehicle& v = vehicles_[id];
    if (!e.has_previous || e.trip != v.trip_name) continue;  // a first report, or an old plan's stop
    ++result_.counters.watch_events;
    triggered.insert(id);
  }
  for (uint32_t id : triggered) {
    Vehicle& v = vehicles_[id];
    if (v.phase != Phase::kDriving || v.result.replans >= options_.max_replans) continue;
    const LegPlan& l = v.plan.legs[v.leg];
    const double elapsed = window_start - v.leg_start_time;
    size_t k = 0;
    while (k < l.nodes.size() && l.node_time_s[k] <= elapsed) ++k;
    if (k == 0 || k + 1 >= l.nodes.size()) continue;  // no nodes, or it reaches the leg's end first
    v.switch_time = v.leg_start_time + l.node_time_s[k];
    v.switch_soc = v.leg_start_soc - l.node_energy_kwh[k] / v.trip.battery_kwh;
    ++v.epoch;  // the leg's end event is superseded by the re-plan, and re-instated below
    Schedule(v, EventKind::kReplan, window_start,
             BaseQuery(v, Origin{false, l.nodes[k]}, v.switch_time, v.switch_soc, window_start));
    // Until the re-plan succeeds (and if it fails) the vehicle drives its leg to the end as before.
    Schedule(v, EventKind::kLegEnd, v.leg_start_time + l.duration_s, v.station_query);
  }
}

// Window phase A: withdraw the stops of the vehicles that re-plan in this window (in event order),
// then fetch all the window's plans concurrently against that CSDB state.
void Simulation::Prefetch(double window_start, double window_end) {
  std::vector<std::pair<uint64_t, const PlanQuery*>> pending;
  for (auto it = events_.begin(); it != events_.end() && it->time < window_end; ++it) {
    if (Stale(*it) || fetched_.contains(it->seq)) continue;
    auto q = queries_.find(it->seq);
    if (q == queries_.end()) continue;
    if (q->second.use_csdb && std::isinf(window_end)) continue;  // only plans that ask no CSDB
    if (it->kind != EventKind::kDepart) Withdraw(vehicles_[it->vehicle], window_start);
    q->second.now = std::min(q->second.now, window_start);
    pending.emplace_back(it->seq, &q->second);
  }
  std::vector<absl::StatusOr<TripPlan>> answers(pending.size(), absl::UnknownError("not fetched"));
  std::vector<std::function<void()>> tasks;
  for (size_t i = 0; i < pending.size(); ++i) {
    tasks.push_back([this, &answers, &pending, i] { answers[i] = router_->Plan(*pending[i].second); });
  }
  pool_.Run(std::move(tasks));
  for (size_t i = 0; i < pending.size(); ++i) fetched_.emplace(pending[i].first, std::move(answers[i]));
}

absl::StatusOr<SimResult> Simulation::Run() {
  if (absl::Status s = csdb_->PrepareScenario(options_.scenario, kDayStart); !s.ok()) return s;
  if (!options_.statistics_csv.empty()) {
    if (absl::Status s = csdb_->ImportStatistics(options_.scenario, options_.statistics_csv, kDayStart); !s.ok()) {
      return s;
    }
  }
  for (Vehicle& v : vehicles_) {
    if (v.trip.destination == v.trip.origin) {
      Finish(v, VehicleStatus::kFailed, "origin equals destination", v.trip.departure_time);
      continue;
    }
    absl::StatusOr<ChargingModel> model = ChargingModel::Create(GenericVehicle(v.trip.battery_kwh));
    if (!model.ok()) {
      Finish(v, VehicleStatus::kFailed, std::string(model.status().message()), v.trip.departure_time);
      continue;
    }
    v.model = *model;
    v.soc = 1.0;
    Schedule(v, EventKind::kDepart, v.trip.departure_time,
             BaseQuery(v, Origin{false, v.trip.origin}, v.trip.departure_time, 1.0, v.trip.departure_time));
  }
  // Level 0 plans ask no CSDB, so their answers do not depend on when they are fetched: fetch all
  // departures at once, at full concurrency, instead of a few per window.
  Prefetch(kDayStart, std::numeric_limits<double>::infinity());
  const double w = options_.window_s > 0 ? options_.window_s : 60;
  const double horizon = kDayStart + options_.max_sim_s;
  double window_start =
      events_.empty() ? kDayStart : kDayStart + std::floor((events_.begin()->time - kDayStart) / w) * w;
  while (!events_.empty()) {
    if (window_start >= horizon) break;
    const double window_end = window_start + w;
    ++result_.counters.windows;
    window_writes_ = 0;
    DrainWatchInbox(window_start);
    Prefetch(window_start, window_end);
    while (!events_.empty() && events_.begin()->time < window_end) {
      const Event e = *events_.begin();
      events_.erase(events_.begin());
      Process(e);
    }
    if (watching_ > 0 && window_writes_ > 0) csdb_->Settle();
    result_.end_time = window_end;
    if (options_.progress) options_.progress({window_end, finished_, static_cast<uint32_t>(vehicles_.size())});
    bool inbox_empty = true;
    {
      std::lock_guard<std::mutex> lock(inbox_mu_);
      inbox_empty = inbox_.empty();
    }
    window_start = window_end;
    if (inbox_empty && !events_.empty() && events_.begin()->time >= window_end + w) {
      window_start = kDayStart + std::floor((events_.begin()->time - kDayStart) / w) * w;  // skip idle time
    }
  }
  for (Vehicle& v : vehicles_) {
    if (v.phase != Phase::kDone) Finish(v, VehicleStatus::kFailed, "still travelling at the simulation horizon", 0);
    result_.vehicles.push_back(v.result);
  }
  return std::move(result_);
}

}  // namespace

absl::StatusOr<SimResult> RunFleet(const std::vector<TripSpec>& trips, const std::vector<StationSpec>& stations,
                                   RouterApi* router, CsdbApi* csdb, const SimOptions& options) {
  for (const TripSpec& t : trips) {
    if (!(t.battery_kwh > 0) || !std::isfinite(t.departure_time) || t.level < 0 || t.level > 3) {
      return absl::InvalidArgumentError(absl::StrCat("vehicle ", t.vehicle, ": bad battery, departure or level"));
    }
  }
  auto sim = std::make_unique<Simulation>(trips, stations, router, csdb, options);
  return sim->Run();
}

}  // namespace evr::fleet
