// The fleet simulation core against fakes on a line world whose right answers are known by hand:
// node n lies at km n, cars drive 100 km/h (36 s/km) and use 0.2 kWh/km.
#include <cmath>
#include <map>
#include <mutex>
#include <set>
#include <tuple>

#include <catch2/catch.hpp>

#include "client/fleet_sim.h"
#include "client/fleet_trips.h"
#include "router/model/charging_model.h"
#include "router/model/vehicle.h"

namespace evr::fleet {
namespace {

constexpr double kSecPerKm = 36;
constexpr double kKwhPerKm = 0.2;
constexpr double kT0 = kDayStart + 8 * kSecondsPerHour;

double ChargeSeconds(double battery, double from, double to, double kw) {
  return ChargingModel::Create(GenericVehicle(battery))->SecondsToCharge(from, to, kw);
}

LegPlan Leg(uint32_t from, uint32_t to, double start, double soc, double battery) {
  LegPlan l;
  const double km = static_cast<double>(to) - static_cast<double>(from);
  l.departure_time = start;
  l.duration_s = km * kSecPerKm;
  l.arrival_time = start + l.duration_s;
  l.energy_kwh = km * kKwhPerKm;
  l.length_m = km * 1000;
  l.soc_start = soc;
  l.soc_end = soc - l.energy_kwh / battery;
  for (uint32_t n = from; n <= to; n += 10) {  // a node every 10 km
    l.nodes.push_back(n);
    l.node_time_s.push_back((n - from) * kSecPerKm);
    l.node_energy_kwh.push_back((n - from) * kKwhPerKm);
  }
  if (l.nodes.back() != to) {
    l.nodes.push_back(to);
    l.node_time_s.push_back(l.duration_s);
    l.node_energy_kwh.push_back(l.energy_kwh);
  }
  return l;
}

// A plan along the line through `stops` (station, target SOC); charge_first: the first stop is the
// station the query starts at (an empty leg first).
TripPlan LinePlan(const PlanQuery& q, const std::vector<StationSpec>& stations,
                  const std::vector<std::pair<uint32_t, double>>& stops) {
  TripPlan p;
  uint32_t at = q.origin.at_station ? stations[q.origin.id].node : q.origin.id;
  double t = q.departure_time, soc = q.initial_soc;
  for (const auto& [station, soc_out] : stops) {
    const StationSpec& s = stations[station];
    p.legs.push_back(Leg(at, s.node, t, soc, q.battery_kwh));
    t = p.legs.back().arrival_time;
    soc = p.legs.back().soc_end;
    StopPlan stop;
    stop.station = station;
    stop.arrival_time = t;
    stop.soc_in = soc;
    stop.soc_out = soc_out;
    stop.charge_s = ChargeSeconds(q.battery_kwh, soc, soc_out, s.max_kw);
    stop.departure_time = t + stop.charge_s;
    p.stops.push_back(stop);
    t = stop.departure_time;
    soc = soc_out;
    at = s.node;
  }
  p.legs.push_back(Leg(at, q.destination, t, soc, q.battery_kwh));
  p.arrival_time = p.legs.back().arrival_time;
  return p;
}

class FakeRouter : public RouterApi {
 public:
  using PlanFn = std::function<absl::StatusOr<TripPlan>(const PlanQuery&)>;
  explicit FakeRouter(PlanFn fn) : fn_(std::move(fn)) {}
  absl::StatusOr<TripPlan> Plan(const PlanQuery& q) override {
    {
      std::lock_guard<std::mutex> lock(mu_);
      queries.push_back(q);
    }
    return fn_(q);
  }
  absl::StatusOr<std::vector<RouteSummary>> Pareto(uint32_t, uint32_t) override { return absl::UnimplementedError(""); }
  absl::StatusOr<DatasetSummary> Info() override { return absl::UnimplementedError(""); }
  std::vector<PlanQuery> Queries() {
    std::lock_guard<std::mutex> lock(mu_);
    return queries;
  }

 private:
  PlanFn fn_;
  std::mutex mu_;
  std::vector<PlanQuery> queries;
};

// Keeps announced stops; a watcher with a stop at a station hears of every other vehicle's
// announcement there (at once, as a change of 600 s).
class FakeCsdb : public CsdbApi {
 public:
  absl::Status PrepareScenario(const std::string&, double) override { return absl::OkStatus(); }
  absl::Status Announce(const std::string&, const std::string& vehicle, const std::string& trip,
                        const std::vector<AnnouncedStop>& stops, Connectors connectors, double) override {
    std::lock_guard<std::mutex> lock(mu_);
    trips_[vehicle] = {trip, stops};
    announced_connectors[vehicle] = connectors;
    ++announces;
    for (const AnnouncedStop& s : stops) {
      for (auto& [watched, sink] : sinks_) {
        if (watched == vehicle) continue;
        const auto& [wtrip, wstops] = trips_[watched];
        for (const AnnouncedStop& w : wstops) {
          if (w.station == s.station) sink(WaitEvent{wtrip, w.index, w.station, w.arrival_time, true, 0, 600});
        }
      }
    }
    return absl::OkStatus();
  }
  absl::Status Cancel(const std::string&, const std::string& vehicle, const std::string& trip, double) override {
    std::lock_guard<std::mutex> lock(mu_);
    if (trips_[vehicle].first == trip) trips_.erase(vehicle);
    return absl::OkStatus();
  }
  absl::Status Report(const std::string&, uint32_t station, const std::vector<PointStatus>& points,
                      double now) override {
    std::lock_guard<std::mutex> lock(mu_);
    reports.push_back({station, points, now});
    return absl::OkStatus();
  }
  absl::StatusOr<std::vector<double>> EstimateWaits(const std::string&, const std::vector<WaitQuery>& queries, bool,
                                                    double) override {
    std::lock_guard<std::mutex> lock(mu_);
    std::vector<double> out;
    for (const WaitQuery& q : queries) out.push_back(600.0 * StopsAtLocked(q.station));
    return out;
  }
  absl::StatusOr<uint64_t> Watch(const std::string&, const std::string& vehicle, double, bool, double, int,
                                 WatchSink sink) override {
    std::lock_guard<std::mutex> lock(mu_);
    sinks_[vehicle] = std::move(sink);
    ++watches;
    return watches;
  }
  void Unwatch(uint64_t) override {}
  void Settle() override {}
  absl::Status ImportStatistics(const std::string&, const std::string&, double) override { return absl::OkStatus(); }
  absl::StatusOr<std::string> ExportStatistics(const std::string&) override { return std::string(); }

  int StopsAt(uint32_t station) {
    std::lock_guard<std::mutex> lock(mu_);
    return StopsAtLocked(station);
  }
  struct ReportRow {
    uint32_t station;
    std::vector<PointStatus> points;
    double now;
  };
  std::vector<ReportRow> reports;
  int announces = 0;
  uint64_t watches = 0;
  std::map<std::string, Connectors> announced_connectors;

 private:
  int StopsAtLocked(uint32_t station) const {
    int n = 0;
    for (const auto& [v, trip] : trips_) {
      for (const AnnouncedStop& s : trip.second) n += s.station == station ? 1 : 0;
    }
    return n;
  }
  std::mutex mu_;
  std::map<std::string, std::pair<std::string, std::vector<AnnouncedStop>>> trips_;
  std::map<std::string, WatchSink> sinks_;
};

TripSpec Trip(uint32_t id, int level, double battery, uint32_t from, uint32_t to, double departure) {
  TripSpec t;
  t.vehicle = id;
  t.level = level;
  t.battery_kwh = battery;
  t.origin = from;
  t.destination = to;
  t.departure_time = departure;
  return t;
}

void RequireTimesAddUp(const VehicleResult& r) {
  REQUIRE(r.status == VehicleStatus::kOk);
  CHECK(r.driving_s + r.waiting_s + r.charging_s == Approx(r.arrival_time - r.trip.departure_time).margin(1e-6));
}

TEST_CASE("fleet: FCFS with two points and three cars, charging times from the model") {
  const std::vector<StationSpec> stations = {{100, 2, 50}};
  FakeRouter router([&](const PlanQuery& q) { return LinePlan(q, stations, {{0, 0.8}}); });
  FakeCsdb csdb;
  const std::vector<TripSpec> trips = {Trip(0, 0, 30, 0, 200, kT0), Trip(1, 0, 30, 0, 200, kT0 + 10),
                                       Trip(2, 0, 30, 0, 200, kT0 + 20)};
  SimOptions options;
  options.concurrency = 3;
  absl::StatusOr<SimResult> result = RunFleet(trips, stations, &router, &csdb, options);
  REQUIRE(result.ok());
  const double soc_in = 1.0 - 100 * kKwhPerKm / 30;
  const double charge = ChargeSeconds(30, soc_in, 0.8, 50);
  const auto& v = result->vehicles;
  REQUIRE(v.size() == 3);
  for (const VehicleResult& r : v) {
    RequireTimesAddUp(r);
    CHECK(r.charging_s == Approx(charge));
    CHECK(r.driving_s == Approx(200 * kSecPerKm));
    CHECK(r.stops == 1);
  }
  CHECK(v[0].waiting_s == 0);
  CHECK(v[1].waiting_s == 0);
  // The third car gets the point the first one frees.
  CHECK(v[2].waiting_s == Approx(charge - 20));
  CHECK(v[2].arrival_time == Approx(kT0 + 3600 + charge + charge + 3600));
  // The station told the CSDB about its queue: while the third car waited, one point was reported
  // busy until the queue was served.
  bool saw_queue = false;
  for (const auto& row : csdb.reports) {
    for (const PointStatus& p : row.points) {
      if (p.charging && p.expected_end == Approx(kT0 + 3600 + 2 * charge)) saw_queue = true;
    }
  }
  CHECK(saw_queue);
  CHECK(csdb.announces == 0);                   // level 0 announces nothing
  CHECK(result->stations[0][9].sessions == 3);  // all arrived between 09:00 and 10:00
}

// Plugs (issue #18): a car queues only for the points it can use. Station 0 has two CCS points
// and one CHAdeMO point; the second CHAdeMO car waits for the first although both CCS points are
// free, and a CCS car arriving after them does not wait.
TEST_CASE("fleet: cars queue only at the points they can use") {
  constexpr Connectors kCcs = 2, kChademo = 4;
  const std::vector<StationSpec> stations = {{100, 3, 50, {kCcs, kCcs, kChademo}}};
  FakeRouter router([&](const PlanQuery& q) { return LinePlan(q, stations, {{0, 0.8}}); });
  FakeCsdb csdb;
  std::vector<TripSpec> trips = {Trip(0, 1, 30, 0, 200, kT0), Trip(1, 1, 30, 0, 200, kT0 + 10),
                                 Trip(2, 1, 30, 0, 200, kT0 + 20), Trip(3, 1, 30, 0, 200, kT0 + 30)};
  trips[0].connectors = kChademo;
  trips[1].connectors = kChademo;
  trips[2].connectors = kCcs;
  trips[3].connectors = 0;  // takes every point: a CCS one is free
  SimOptions options;
  options.concurrency = 4;
  absl::StatusOr<SimResult> result = RunFleet(trips, stations, &router, &csdb, options);
  REQUIRE(result.ok());
  const double charge = ChargeSeconds(30, 1.0 - 100 * kKwhPerKm / 30, 0.8, 50);
  const auto& v = result->vehicles;
  for (const VehicleResult& r : v) RequireTimesAddUp(r);
  CHECK(v[0].waiting_s == 0);
  CHECK(v[1].waiting_s == Approx(charge - 10));  // behind the first CHAdeMO car
  CHECK(v[2].waiting_s == 0);
  CHECK(v[3].waiting_s == 0);
  // The station reported the CHAdeMO point busy until the queue behind it is served.
  bool saw_queue = false;
  for (const auto& row : csdb.reports) {
    if (row.points[2].charging && row.points[2].expected_end == Approx(kT0 + 3600 + 2 * charge)) saw_queue = true;
  }
  CHECK(saw_queue);
  // The router is asked for, and the CSDB told of, each car's connectors.
  for (const PlanQuery& q : router.Queries()) CHECK(q.connectors == trips[q.vehicle].connectors);
  CHECK(csdb.announced_connectors.at("v0") == kChademo);
  CHECK(csdb.announced_connectors.at("v2") == kCcs);
  CHECK(csdb.announced_connectors.at("v3") == 0);
}

TEST_CASE("fleet: a day with no vehicles and with one") {
  const std::vector<StationSpec> stations = {{100, 1, 150}};
  FakeRouter router([&](const PlanQuery& q) { return LinePlan(q, stations, {{0, 0.99}}); });
  FakeCsdb csdb;
  absl::StatusOr<SimResult> none = RunFleet({}, stations, &router, &csdb, {});
  REQUIRE(none.ok());
  CHECK(none->vehicles.empty());
  CHECK(router.Queries().empty());

  absl::StatusOr<SimResult> one = RunFleet({Trip(7, 1, 25, 0, 180, kT0)}, stations, &router, &csdb, {});
  REQUIRE(one.ok());
  REQUIRE(one->vehicles.size() == 1);
  const VehicleResult& r = one->vehicles[0];
  RequireTimesAddUp(r);
  CHECK(r.waiting_s == 0);
  CHECK(r.replans == 0);
  CHECK(r.charging_s == Approx(ChargeSeconds(25, 1.0 - 20.0 / 25, 0.99, 150)));
  CHECK(csdb.announces == 1);  // level 1 announces its plan once
  // Utilization = busy point-seconds / 3600 of the hour the car charged in.
  double busy = 0;
  for (const StationHour& h : one->stations[0]) busy += h.busy_point_s;
  CHECK(busy == Approx(r.charging_s));
}

TEST_CASE("fleet: unreachable and failing plans are recorded, never hang") {
  FakeRouter router([](const PlanQuery& q) -> absl::StatusOr<TripPlan> {
    if (q.vehicle == 0) return absl::FailedPreconditionError("no station in range");
    return absl::UnavailableError("router down");
  });
  FakeCsdb csdb;
  absl::StatusOr<SimResult> r =
      RunFleet({Trip(0, 0, 30, 0, 500, kT0), Trip(1, 2, 30, 0, 500, kT0)}, {}, &router, &csdb, {});
  REQUIRE(r.ok());
  CHECK(r->vehicles[0].status == VehicleStatus::kUnreachable);
  CHECK(r->vehicles[1].status == VehicleStatus::kFailed);
}

TEST_CASE("fleet: level 2 re-plans at every station and may skip one") {
  // S0 at km 100, S1 at km 200, S2 at km 140.
  const std::vector<StationSpec> stations = {{100, 1, 50}, {200, 1, 50}, {140, 1, 50}};
  auto plan = [&](bool skip_s0) {
    return [&stations, skip_s0](const PlanQuery& q) -> absl::StatusOr<TripPlan> {
      if (!q.origin.at_station) return LinePlan(q, stations, {{0, 0.99}, {1, 0.99}});
      if (q.origin.id == 0) {
        if (skip_s0) return LinePlan(q, stations, {{2, 0.99}});  // drive on to S2 and charge there
        return LinePlan(q, stations, {{0, 0.99}, {1, 0.99}});    // charge here (empty first leg)
      }
      return LinePlan(q, stations, {{q.origin.id, 0.99}});  // charge here, then the destination
    };
  };
  SECTION("charging where planned") {
    FakeRouter router(plan(false));
    FakeCsdb csdb;
    absl::StatusOr<SimResult> r = RunFleet({Trip(0, 2, 30, 0, 300, kT0)}, stations, &router, &csdb, {});
    REQUIRE(r.ok());
    const VehicleResult& v = r->vehicles[0];
    RequireTimesAddUp(v);
    CHECK(v.replans == 2);
    CHECK(v.stops == 2);
    const std::vector<PlanQuery> q = router.Queries();
    REQUIRE(q.size() == 3);
    CHECK(!q[0].origin.at_station);
    CHECK(q[1].origin.at_station);
    CHECK(q[1].origin.id == 0);
    CHECK(q[1].departure_time == Approx(kT0 + 100 * kSecPerKm));
    CHECK(q[1].initial_soc == Approx(1.0 - 20.0 / 30));
    CHECK(q[2].origin.id == 1);
    CHECK(q[1].use_csdb);
  }
  SECTION("skipping the first station") {
    FakeRouter router(plan(true));
    FakeCsdb csdb;
    absl::StatusOr<SimResult> r = RunFleet({Trip(0, 2, 30, 0, 300, kT0)}, stations, &router, &csdb, {});
    REQUIRE(r.ok());
    const VehicleResult& v = r->vehicles[0];
    RequireTimesAddUp(v);
    CHECK(v.replans == 2);  // at S0 (skipped) and at S2
    CHECK(v.stops == 1);
    uint32_t s0 = 0, s2 = 0;
    for (const StationHour& h : r->stations[0]) s0 += h.sessions;
    for (const StationHour& h : r->stations[2]) s2 += h.sessions;
    CHECK(s0 == 0);
    CHECK(s2 == 1);
  }
  SECTION("level 1 never re-plans") {
    FakeRouter router(plan(true));
    FakeCsdb csdb;
    absl::StatusOr<SimResult> r = RunFleet({Trip(0, 1, 30, 0, 300, kT0)}, stations, &router, &csdb, {});
    REQUIRE(r.ok());
    CHECK(r->vehicles[0].replans == 0);
    CHECK(r->vehicles[0].stops == 2);
    CHECK(router.Queries().size() == 1);
  }
}

TEST_CASE("fleet: level 3 re-plans from the next node when a Watch event arrives") {
  // S0 at km 100 is the first plan's stop; a re-plan mid-leg goes to S1 at km 120.
  const std::vector<StationSpec> stations = {{100, 1, 50}, {120, 1, 50}, {250, 1, 50}};
  FakeRouter router([&](const PlanQuery& q) -> absl::StatusOr<TripPlan> {
    if (q.origin.at_station) return LinePlan(q, stations, {{q.origin.id, 0.99}});
    if (q.vehicle == 1) return LinePlan(q, stations, {{0, 0.99}});
    if (q.origin.id == 0) return LinePlan(q, stations, {{0, 0.99}});
    return LinePlan(q, stations, {{1, 0.99}});  // the re-plan from a node on the way
  });
  auto run = [&](int level_a, FakeCsdb* csdb) {
    // Vehicle 1 (level 1, starting at km 50 ten minutes later) announces a stop at S0.
    return RunFleet({Trip(0, level_a, 30, 0, 200, kT0), Trip(1, 1, 30, 50, 200, kT0 + 600)}, stations, &router, csdb,
                    {});
  };
  SECTION("level 3") {
    FakeCsdb csdb;
    absl::StatusOr<SimResult> r = run(3, &csdb);
    REQUIRE(r.ok());
    CHECK(r->counters.watch_events >= 1);
    CHECK(r->counters.watch_replans == 1);
    const VehicleResult& a = r->vehicles[0];
    RequireTimesAddUp(a);
    RequireTimesAddUp(r->vehicles[1]);
    // The event arrived at kT0 + 600; at the next window start (kT0 + 660 s) the car is between
    // km 18.3 and km 20, so it re-plans from node 20, reached at kT0 + 720 s.
    bool saw = false;
    for (const PlanQuery& q : router.Queries()) {
      if (q.vehicle == 0 && !q.origin.at_station && q.origin.id == 20) {
        saw = true;
        CHECK(q.departure_time == Approx(kT0 + 20 * kSecPerKm));
        CHECK(q.initial_soc == Approx(1.0 - 20 * kKwhPerKm / 30));
      }
    }
    CHECK(saw);
    uint32_t at_s1 = 0;
    for (const StationHour& h : r->stations[1]) at_s1 += h.sessions;
    CHECK(at_s1 == 1);  // it charged at S1, as the re-plan said
    CHECK(a.driving_s == Approx(200 * kSecPerKm));
  }
  SECTION("level 2 ignores the event") {
    FakeCsdb csdb;
    absl::StatusOr<SimResult> r = run(2, &csdb);
    REQUIRE(r.ok());
    CHECK(r->counters.watch_replans == 0);
    CHECK(csdb.watches == 0);
    RequireTimesAddUp(r->vehicles[0]);
  }
}

// A planner on the line that avoids stations with announced stops (by the CSDB's waits), so that
// the levels interact through the CSDB.
FakeRouter::PlanFn Greedy(const std::vector<StationSpec>& stations, FakeCsdb* csdb) {
  return [&stations, csdb](const PlanQuery& q) -> absl::StatusOr<TripPlan> {
    const uint32_t start = q.origin.at_station ? stations[q.origin.id].node : q.origin.id;
    const double range_km = q.initial_soc * q.battery_kwh / kKwhPerKm;
    if (start + range_km >= q.destination) return LinePlan(q, stations, {});
    std::vector<std::pair<double, uint32_t>> options;
    if (q.origin.at_station) options.push_back({0, q.origin.id});
    for (uint32_t s = 0; s < stations.size(); ++s) {
      if (stations[s].node > start && stations[s].node <= start + range_km) {
        const double wait = q.use_csdb ? csdb->EstimateWaits("", {{s, 0}}, false, 0)->at(0) : 0;
        options.push_back({wait - stations[s].node, s});
      }
    }
    if (options.empty()) return absl::FailedPreconditionError("no station in range");
    const uint32_t best = std::min_element(options.begin(), options.end())->second;
    // One stop at a time: the rest is planned on arrival (levels 2, 3) or not at all.
    return LinePlan(q, stations, {{best, 0.99}});
  };
}

TEST_CASE("fleet: the same seed gives the same day, at any concurrency") {
  std::vector<StationSpec> stations;
  for (uint32_t km = 40; km < 1000; km += 37) stations.push_back({km, 1 + km % 3, 50.0 + km % 100});
  std::vector<uint32_t> nodes;
  for (uint32_t n = 0; n < 100; ++n) nodes.push_back(n);
  auto draw = [&](uint64_t seed) {
    TripDrawOptions o;
    o.vehicles = 40;
    o.penetration = 0.75;
    o.distance_km = 200;
    o.seed = seed;
    // Destinations ahead on the line: the distance is the difference of the node numbers + 150.
    auto km = [](uint32_t a, uint32_t b) { return b > a ? 150.0 + (b - a) : -1.0; };
    absl::StatusOr<DrawnTrips> d = DrawTrips(nodes, km, o);
    REQUIRE(d.ok());
    for (TripSpec& t : d->trips) t.destination = t.origin + 350;
    return d->trips;
  };
  auto run = [&](uint64_t seed, int concurrency) {
    FakeCsdb csdb;
    FakeRouter router(Greedy(stations, &csdb));
    SimOptions o;
    o.concurrency = concurrency;
    absl::StatusOr<SimResult> r = RunFleet(draw(seed), stations, &router, &csdb, o);
    REQUIRE(r.ok());
    return *r;
  };
  const SimResult a = run(5, 1), b = run(5, 8), c = run(6, 8);
  REQUIRE(a.vehicles.size() == 40);
  auto same = [](const SimResult& x, const SimResult& y) {
    for (size_t i = 0; i < x.vehicles.size(); ++i) {
      const VehicleResult &p = x.vehicles[i], &q = y.vehicles[i];
      if (p.status != q.status || p.arrival_time != q.arrival_time || p.waiting_s != q.waiting_s ||
          p.stops != q.stops || p.replans != q.replans || p.trip.level != q.trip.level) {
        return false;
      }
    }
    return true;
  };
  CHECK(same(a, b));
  CHECK(!same(a, c));
  for (const VehicleResult& v : a.vehicles) RequireTimesAddUp(v);
  CHECK(a.counters.plans > 40);  // levels 2 and 3 re-planned
}

TEST_CASE("fleet: trips follow the drawing rules") {
  std::vector<uint32_t> nodes;
  for (uint32_t n = 0; n < 2000; ++n) nodes.push_back(n);
  auto km = [](uint32_t a, uint32_t b) { return std::abs(static_cast<double>(a) - static_cast<double>(b)); };
  TripDrawOptions o;
  o.vehicles = 3000;
  o.penetration = 0.3;
  o.distance_km = 500;
  absl::StatusOr<DrawnTrips> d = DrawTrips(nodes, km, o);
  REQUIRE(d.ok());
  CHECK(!d->scaled);
  std::map<int, int> levels;
  int morning = 0, afternoon = 0;
  for (const TripSpec& t : d->trips) {
    CHECK(t.distance_km >= 450);
    CHECK(t.distance_km <= 550);
    CHECK(t.battery_kwh >= 20);
    CHECK(t.battery_kwh <= 40);
    CHECK(t.departure_time >= kDayStart);
    CHECK(t.departure_time < kDayStart + kSecondsPerDay);
    ++levels[t.level];
    const double h = (t.departure_time - kDayStart) / 3600;
    morning += h < 1 ? 1 : 0;
    afternoon += h >= 12 && h < 13 ? 1 : 0;
  }
  CHECK(levels[0] == 2100);
  CHECK(levels[1] == 300);
  CHECK(levels[2] == 300);
  CHECK(levels[3] == 300);
  // 2.67 % vs 7.8 % of the trips (80 and 234 expected): well apart even with noise.
  CHECK(morning < 130);
  CHECK(afternoon > 180);
  // A map of 300 km: 60 % of its diameter.
  std::vector<uint32_t> small(nodes.begin(), nodes.begin() + 301);
  o.vehicles = 10;
  absl::StatusOr<DrawnTrips> s = DrawTrips(small, km, o);
  REQUIRE(s.ok());
  CHECK(s->scaled);
  CHECK(s->distance_km == Approx(0.6 * s->diameter_km));
  CHECK(s->diameter_km > 250);
  CHECK(DepartureSecondOfDay(0, 0) == 0);
  CHECK(DepartureSecondOfDay(0.9999999, 0.5) == Approx(23.5 * 3600));
}

TEST_CASE("fleet: a connector mix draws the same trips, each car its connectors by share") {
  std::vector<uint32_t> nodes;
  for (uint32_t n = 0; n < 2000; ++n) nodes.push_back(n);
  auto km = [](uint32_t a, uint32_t b) { return std::abs(static_cast<double>(a) - static_cast<double>(b)); };
  TripDrawOptions o;
  o.vehicles = 2000;
  o.penetration = 0.5;
  absl::StatusOr<DrawnTrips> plain = DrawTrips(nodes, km, o);
  absl::StatusOr<std::vector<std::pair<Connectors, double>>> mix = ParseConnectorMix("ccs+type2:0.7,chademo:0.2");
  REQUIRE(mix.ok());
  REQUIRE(mix->size() == 2);
  CHECK((*mix)[0].first == 3);  // Type 2 | CCS
  CHECK((*mix)[1].first == 4);
  o.connector_mix = *mix;
  absl::StatusOr<DrawnTrips> mixed = DrawTrips(nodes, km, o);
  REQUIRE(plain.ok());
  REQUIRE(mixed.ok());
  std::map<int, int> count;
  for (size_t i = 0; i < plain->trips.size(); ++i) {
    const TripSpec &a = plain->trips[i], &b = mixed->trips[i];
    CHECK(a.connectors == 0);
    CHECK(std::tie(a.origin, a.destination, a.level, a.battery_kwh, a.departure_time) ==
          std::tie(b.origin, b.destination, b.level, b.battery_kwh, b.departure_time));
    ++count[b.connectors];
  }
  // 1400, 400 and 200 expected.
  CHECK(std::abs(count[3] - 1400) < 100);
  CHECK(std::abs(count[4] - 400) < 80);
  CHECK(std::abs(count[0] - 200) < 60);
  for (const char* bad : {"ccs", "ccs:0", "ccs:1.5", "warp:0.5", "ccs:0.6,chademo:0.6", "ccs:x"}) {
    INFO(bad);
    CHECK(ParseConnectorMix(bad).status().code() == absl::StatusCode::kInvalidArgument);
  }
}

TEST_CASE("fleet: population-weighted trip ends are drawn in proportion to the weights") {
  std::vector<uint32_t> nodes;
  std::vector<double> weights;
  // Towns at 0, 500, 1000 and 1500 km on a line, weights 1 : 3 : 6 : 2, and a weightless node.
  for (uint32_t n : {0u, 500u, 1000u, 1500u, 1999u}) nodes.push_back(n);
  weights = {1, 3, 6, 2, 0};
  auto km = [](uint32_t a, uint32_t b) { return std::abs(static_cast<double>(a) - static_cast<double>(b)); };
  TripDrawOptions o;
  o.vehicles = 4000;
  o.distance_km = 500;
  absl::StatusOr<DrawnTrips> d = DrawTrips(nodes, km, o, weights);
  REQUIRE(d.ok());
  CHECK(!d->scaled);
  std::map<uint32_t, int> origins;
  std::map<std::pair<uint32_t, uint32_t>, int> pairs;
  for (const TripSpec& t : d->trips) {
    CHECK(t.distance_km == 500);  // only neighbouring towns are 450-550 km apart
    CHECK(t.origin != 1999u);
    CHECK(t.destination != 1999u);
    ++origins[t.origin];
    ++pairs[{t.origin, t.destination}];
  }
  // Every origin has a town 500 km away, so origins follow the weights: 1/12, 3/12, 6/12, 2/12 of
  // 4000 (333, 1000, 2000, 667). Binomial sd at most 32: 5 sd apart.
  CHECK(std::abs(origins[0] - 333) < 100);
  CHECK(std::abs(origins[500] - 1000) < 160);
  CHECK(std::abs(origins[1000] - 2000) < 160);
  CHECK(std::abs(origins[1500] - 667) < 150);
  // From 500 the destination is 0 or 1000, in proportion 1 : 6; from 1000, 500 or 1500 as 3 : 2.
  const double to_1000 = pairs[{500, 1000}] / static_cast<double>(origins[500]);
  CHECK(to_1000 == Approx(6.0 / 7).margin(0.06));
  const double to_500 = pairs[{1000, 500}] / static_cast<double>(origins[1000]);
  CHECK(to_500 == Approx(3.0 / 5).margin(0.06));
  // Bad weights are refused.
  CHECK_FALSE(DrawTrips(nodes, km, o, std::vector<double>{1, 2}).ok());
  CHECK_FALSE(DrawTrips(nodes, km, o, std::vector<double>{0, 0, 0, 0, 0}).ok());
  CHECK_FALSE(DrawTrips(nodes, km, o, std::vector<double>{1, -1, 1, 1, 1}).ok());
}

TEST_CASE("fleet: towns go to their nearest node, their populations add up there") {
  // Nodes on a 0.1 degree lattice; only even ids are usable.
  std::vector<FixedLatLon> coords;
  std::vector<uint32_t> usable;
  for (int i = 0; i < 20; ++i) {
    for (int j = 0; j < 20; ++j) {
      if ((coords.size() % 2) == 0) usable.push_back(static_cast<uint32_t>(coords.size()));
      coords.push_back(ToFixed({48.0 + 0.1 * i, 9.0 + 0.1 * j}));
    }
  }
  const std::string csv =
      "geonames_id,name,lat,lon,population,feature_code\n"
      "1,\"A\",48.51,9.52,1000,PPL\n"
      "2,\"B, Stadt\",48.52,9.49,500,PPL\n"
      "3,\"A-Mitte\",48.5,9.5,9999,PPLX\n"  // a district: left out
      "4,\"C\",49.93,10.93,2000,PPLA\n"
      "5,\"D\",47.0,8.0,300,PPL\n";  // outside the lattice: its nearest corner
  absl::StatusOr<WeightedNodes> w = TownNodes(csv, usable, coords);
  REQUIRE(w.ok());
  CHECK(w->towns == 4);
  // Brute force over the usable nodes.
  std::map<uint32_t, double> expected;
  for (const auto& [lat, lon, people] : std::vector<std::tuple<double, double, double>>{
           {48.51, 9.52, 1000}, {48.52, 9.49, 500}, {49.93, 10.93, 2000}, {47.0, 8.0, 300}}) {
    uint32_t best = usable[0];
    for (uint32_t n : usable) {
      if (HaversineM({lat, lon}, FromFixed(coords[n])) < HaversineM({lat, lon}, FromFixed(coords[best]))) best = n;
    }
    expected[best] += people;
  }
  REQUIRE(w->nodes.size() == expected.size());
  size_t k = 0;
  for (const auto& [node, people] : expected) {
    CHECK(w->nodes[k] == node);
    CHECK(w->weights[k] == people);
    ++k;
  }
  CHECK_FALSE(TownNodes("name,lat\nA,48\n", usable, coords).ok());
}

}  // namespace
}  // namespace evr::fleet

namespace evr::fleet {
namespace {

TEST_CASE("LatencyRecorder: nearest-rank percentiles and histogram buckets", "[fleet]") {
  LatencyRecorder r;
  // 0.05 and 0.1 fall in the first bucket (<= 0.1), 0.15 in (0.1, 0.2], 7 in (5, 10], 9000 in the open one.
  for (double ms : {0.05, 0.1, 0.15, 7.0, 9000.0}) r.Record("m", ms, ms < 100);
  const std::vector<LatencyRecorder::Summary> s = r.Summaries();
  REQUIRE(s.size() == 1);
  CHECK(s[0].calls == 5);
  CHECK(s[0].errors == 1);
  CHECK(s[0].p50_ms == 0.15);
  CHECK(s[0].max_ms == 9000.0);
  REQUIRE(s[0].histogram.size() == LatencyRecorder::kHistogramUpperMs.size() + 1);
  CHECK(s[0].histogram[0] == 2);
  CHECK(s[0].histogram[1] == 1);
  CHECK(s[0].histogram[6] == 1);
  CHECK(s[0].histogram.back() == 1);
  uint64_t sum = 0;
  for (uint64_t c : s[0].histogram) sum += c;
  CHECK(sum == 5);
}

}  // namespace
}  // namespace evr::fleet
