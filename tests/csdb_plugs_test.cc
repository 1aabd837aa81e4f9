// The CSDB's connector filter (issue #18 "Plugs"): the FCFS estimate restricted to the points a
// car can use, against a slow simulation over point identities; the paper's numbers unchanged
// when every mask is "any".
#include <algorithm>
#include <filesystem>
#include <random>
#include <string>
#include <tuple>

#include <catch2/catch.hpp>
#include <sqlite3.h>
#include <unistd.h>

#include "csdb/database.h"
#include "csdb/plugs.h"
#include "csdb/sqlite_store.h"
#include "tests/csdb_test_util.h"

namespace evr::csdb {
namespace {

using testing::FixedClock;
using testing::kT0;
using testing::Min;

constexpr Connectors kType2 = 1, kCcs = 2, kChademo = 4, kTesla = 8;

Station StationOf(std::vector<PointGroup> groups) {
  Station s;
  s.name = "plugs";
  s.points = PointsOfGroups(groups);
  return s;
}

struct RefStop {
  TimeMs arrival;
  uint64_t order;
  DurationMs duration;
  Connectors connectors;
};

// Obviously right: every point by itself, the stops before t in (arrival, order) order, each on
// the fitting point it can start at soonest (lowest index on ties), then the car's soonest point.
TimeMs ReferenceStart(const Station& station, std::vector<TimeMs> free, std::vector<RefStop> stops, Connectors car,
                      TimeMs t) {
  std::sort(stops.begin(), stops.end(), [](const RefStop& a, const RefStop& b) {
    return std::tie(a.arrival, a.order) < std::tie(b.arrival, b.order);
  });
  for (const RefStop& s : stops) {
    if (s.arrival >= t) break;
    int best = -1;
    for (size_t p = 0; p < free.size(); ++p) {
      if (!ConnectorsFit(s.connectors, station.points[p].connectors)) continue;
      if (best < 0 || std::max(s.arrival, free[p]) < std::max(s.arrival, free[static_cast<size_t>(best)])) {
        best = static_cast<int>(p);
      }
    }
    if (best < 0) continue;
    const TimeMs start = std::max(s.arrival, free[static_cast<size_t>(best)]);
    free[static_cast<size_t>(best)] = start >= kNever ? kNever : std::min(start + s.duration, kNever);
  }
  TimeMs soonest = kNever;
  for (size_t p = 0; p < free.size(); ++p) {
    if (ConnectorsFit(car, station.points[p].connectors)) soonest = std::min(soonest, free[p]);
  }
  return soonest >= kNever ? kNever : std::max(t, soonest);
}

Connectors RandomMask(std::mt19937& rng) {
  constexpr Connectors kMasks[] = {0, kType2, kCcs, kChademo, kTesla, kCcs | kChademo, kType2 | kCcs, 0xFF};
  return kMasks[rng() % std::size(kMasks)];
}

TEST_CASE("Plugs: the filtered estimate equals a slow simulation over the points", "[plugs]") {
  std::mt19937 rng(18);
  for (int round = 0; round < 200; ++round) {
    std::vector<PointGroup> groups;
    const int n_groups = 1 + static_cast<int>(rng() % 3);
    for (int g = 0; g < n_groups; ++g) groups.push_back({RandomMask(rng), 50, 1 + static_cast<uint32_t>(rng() % 3)});
    const Station station = StationOf(groups);
    Database db({station}, nullptr, FixedClock());
    REQUIRE(db.Restore().ok());

    // Some points busy or out of service now.
    std::vector<TimeMs> free(station.points.size(), 0);
    std::vector<PointUpdate> updates;
    for (uint32_t p = 0; p < free.size(); ++p) {
      const int kind = static_cast<int>(rng() % 4);
      if (kind == 1) {
        free[p] = kT0 + Min(static_cast<double>(rng() % 60 + 1));
        updates.push_back({p, PointStatus::kCharging, free[p]});
      } else if (kind == 2 && round % 5 == 0) {
        free[p] = kNever;
        updates.push_back({p, PointStatus::kOutOfOrder, std::nullopt});
      }
    }
    REQUIRE(db.ReportStatus(kDefaultScenario, 0, updates, kT0).ok());

    std::vector<RefStop> ref;
    const int cars = static_cast<int>(rng() % 12);
    for (int c = 0; c < cars; ++c) {
      const Connectors mask = RandomMask(rng);
      const StopSpec stop{0, StationId(0), kT0 + Min(static_cast<double>(rng() % 120 + 1)),
                          Min(static_cast<double>(rng() % 50 + 5)), mask};
      AnnounceResult result;
      REQUIRE(db.AnnounceStops(kDefaultScenario, "car" + std::to_string(c), "t", {&stop, 1}, false, kT0, &result).ok());
      auto mine = db.VehicleStops(kDefaultScenario, "car" + std::to_string(c));
      REQUIRE(mine.ok());
      REQUIRE(mine->size() == 1);
      ref.push_back({stop.arrival, 0, stop.duration, mask});
    }
    // Orders follow the announcements, so the reference ties break alike.
    for (size_t i = 0; i < ref.size(); ++i) ref[i].order = i;

    for (int q = 0; q < 20; ++q) {
      const Connectors car = RandomMask(rng);
      const TimeMs t = kT0 + Min(static_cast<double>(rng() % 200));
      std::vector<Estimate> out;
      const EstimateQuery query{StationId(0), t, car};
      REQUIRE(db.EstimateWaits(kDefaultScenario, {&query, 1}, false, kT0, &out).ok());
      const TimeMs want = ReferenceStart(station, free, ref, car, t);
      INFO("round " << round << " query " << q << " car " << int(car));
      REQUIRE(out[0].in_service == (want < kNever));
      if (want < kNever) CHECK(out[0].start == want);
      // The profile for the same car answers the same.
      std::vector<WaitProfile> profiles;
      const StationId id(0);
      REQUIRE(db.EstimateWaitProfiles(kDefaultScenario, {&id, 1}, false, kT0, kT0 + Min(300), &profiles, car).ok());
      CHECK(profiles[0].StartTime(std::max(t, kT0)) == (want < kNever ? want : kNever));
    }
  }
}

TEST_CASE("Plugs: a CHAdeMO car waits behind CHAdeMO users while the CCS points are free", "[plugs]") {
  Database db({StationOf({{kCcs, 150, 2}, {kChademo, 50, 1}})}, nullptr, FixedClock());
  REQUIRE(db.Restore().ok());
  const StopSpec leaf{0, StationId(0), kT0 + Min(1), Min(30), kChademo};
  AnnounceResult result;
  REQUIRE(db.AnnounceStops(kDefaultScenario, "leaf", "t", {&leaf, 1}, false, kT0, &result).ok());
  std::vector<Estimate> out;
  const std::vector<EstimateQuery> queries = {{StationId(0), kT0 + Min(5), kChademo},
                                              {StationId(0), kT0 + Min(5), kCcs},
                                              {StationId(0), kT0 + Min(5), kAnyConnectors},
                                              {StationId(0), kT0 + Min(5), kTesla}};
  REQUIRE(db.EstimateWaits(kDefaultScenario, queries, false, kT0, &out).ok());
  CHECK(out[0].wait == Min(26));   // the one CHAdeMO point is the Leaf's until 31 min
  CHECK(out[1].wait == 0);         // both CCS points are free
  CHECK(out[2].wait == 0);         // a car that takes every point too
  CHECK_FALSE(out[3].in_service);  // no Tesla point here

  // Two CCS cars take both CCS points; the CHAdeMO point stays the Leaf's alone.
  for (int c = 0; c < 2; ++c) {
    const StopSpec ccs{0, StationId(0), kT0 + Min(2), Min(40), kCcs};
    REQUIRE(db.AnnounceStops(kDefaultScenario, "ccs" + std::to_string(c), "t", {&ccs, 1}, false, kT0, &result).ok());
  }
  REQUIRE(db.EstimateWaits(kDefaultScenario, queries, false, kT0, &out).ok());
  CHECK(out[0].wait == Min(26));
  CHECK(out[1].wait == Min(37));  // the CCS points are free at 42 min
  CHECK(out[2].wait == Min(26));  // any car: the CHAdeMO point first
  // A stop of a car that fits no point here occupies none.
  const StopSpec tesla{0, StationId(0), kT0 + Min(3), Min(60), kTesla};
  REQUIRE(db.AnnounceStops(kDefaultScenario, "tesla", "t", {&tesla, 1}, false, kT0, &result).ok());
  std::vector<Estimate> again;
  REQUIRE(db.EstimateWaits(kDefaultScenario, queries, false, kT0, &again).ok());
  for (size_t i = 0; i < 3; ++i) CHECK(again[i].start == out[i].start);
}

TEST_CASE("Plugs: a restart keeps the announced stops' connectors, also in a store from before them", "[plugs]") {
  const auto dir = std::filesystem::temp_directory_path() / ("evr_csdb_plugs_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "plugs.db").string();
  for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(path + suffix);
  {
    // The stop table as it was before connectors (the upgrade adds the column, "any" for old rows).
    sqlite3* db = nullptr;
    REQUIRE(sqlite3_open(path.c_str(), &db) == SQLITE_OK);
    REQUIRE(sqlite3_exec(db,
                         "CREATE TABLE stop(scenario TEXT NOT NULL, vehicle TEXT NOT NULL, trip TEXT NOT NULL, "
                         "idx INTEGER NOT NULL, station INTEGER NOT NULL, arrival_ms INTEGER NOT NULL, "
                         "duration_ms INTEGER NOT NULL, ord INTEGER NOT NULL, "
                         "PRIMARY KEY(scenario, vehicle, trip, idx)) WITHOUT ROWID",
                         nullptr, nullptr, nullptr) == SQLITE_OK);
    sqlite3_close(db);
  }
  const std::vector<PointGroup> groups = {{kCcs, 150, 2}, {kChademo, 50, 1}};
  const EstimateQuery query{StationId(0), kT0 + Min(5), kChademo};
  std::vector<Estimate> before, after;
  {
    auto store = SqliteStore::Open(path);
    REQUIRE(store.ok());
    Database db({StationOf(groups)}, store->get(), FixedClock());
    REQUIRE(db.Restore().ok());
    const StopSpec leaf{0, StationId(0), kT0 + Min(1), Min(30), kChademo};
    AnnounceResult result;
    auto w = db.AnnounceStops(kDefaultScenario, "leaf", "t", {&leaf, 1}, false, kT0, &result);
    REQUIRE(w.ok());
    REQUIRE((*store)->Wait(w->ticket).ok());
    REQUIRE(db.EstimateWaits(kDefaultScenario, {&query, 1}, false, kT0, &before).ok());
    REQUIRE((*store)->Close().ok());
  }
  auto store = SqliteStore::Open(path);
  REQUIRE(store.ok());
  Database db({StationOf(groups)}, store->get(), FixedClock());
  REQUIRE(db.Restore().ok());
  REQUIRE(db.EstimateWaits(kDefaultScenario, {&query, 1}, false, kT0, &after).ok());
  CHECK(before[0].wait == Min(26));
  CHECK(after[0].wait == before[0].wait);
  std::filesystem::remove_all(dir);
}

TEST_CASE("Plugs: a watcher hears the wait its own car sees", "[plugs][watch]") {
  Database db({StationOf({{kCcs, 150, 1}, {kChademo, 50, 1}})}, nullptr, FixedClock());
  REQUIRE(db.Restore().ok());
  AnnounceResult result;
  const StopSpec mine{0, StationId(0), kT0 + Min(20), Min(30), kChademo};
  REQUIRE(db.AnnounceStops(kDefaultScenario, "leaf", "t", {&mine, 1}, false, kT0, &result).ok());
  std::vector<WaitChange> heard;
  auto watch = db.Watch(kDefaultScenario, "leaf", 0, false, kT0, [&](const WaitChange& c) { heard.push_back(c); });
  REQUIRE(watch.ok());
  REQUIRE(heard.size() == 1);  // the first report: no wait
  CHECK(heard[0].estimate.wait == 0);
  // A CCS car before it takes the CCS point: the Leaf's CHAdeMO point is still free.
  const StopSpec ccs{0, StationId(0), kT0 + Min(10), Min(60), kCcs};
  REQUIRE(db.AnnounceStops(kDefaultScenario, "ccs", "t", {&ccs, 1}, false, kT0, &result).ok());
  CHECK(heard.size() == 1);
  // A CHAdeMO car before it: the Leaf now waits for it (until 10 + 30 min).
  const StopSpec other{0, StationId(0), kT0 + Min(15), Min(25), kChademo};
  REQUIRE(db.AnnounceStops(kDefaultScenario, "other", "t", {&other, 1}, false, kT0, &result).ok());
  REQUIRE(heard.size() == 2);
  CHECK(heard[1].estimate.wait == Min(20));
  db.Unwatch(*watch);
}

// The paper's model is the special case where every car takes every point: with "any" masks a
// station with groups answers bit for bit what one without groups answers, with statistics too.
TEST_CASE("Plugs: empty masks give exactly the unfiltered estimates", "[plugs]") {
  std::mt19937 rng(7);
  const std::vector<PointGroup> groups = {{kCcs, 150, 2}, {kChademo, 50, 1}, {kType2, 22, 2}};
  Database grouped({StationOf(groups)}, nullptr, FixedClock());
  Database plain(testing::Stations({5}), nullptr, FixedClock());
  for (Database* db : {&grouped, &plain}) {
    REQUIRE(db->Restore().ok());
    std::string csv = "station,weekday,hour,utilization,observed_h\n";
    for (int h = 0; h < 24; ++h) csv += "0,*," + std::to_string(h) + ",0.3,100\n";
    size_t rows = 0;
    REQUIRE(db->ImportStatistics(kDefaultScenario, csv, kT0, &rows).ok());
    REQUIRE(rows == 24);
    std::vector<PointUpdate> updates = {{1, PointStatus::kCharging, kT0 + Min(25)},
                                        {3, PointStatus::kOutOfOrder, std::nullopt}};
    REQUIRE(db->ReportStatus(kDefaultScenario, 0, updates, kT0).ok());
  }
  for (int c = 0; c < 30; ++c) {
    const StopSpec stop{0, StationId(0), kT0 + Min(static_cast<double>(rng() % 180 + 1)),
                        Min(static_cast<double>(rng() % 40 + 5))};
    AnnounceResult r1, r2;
    REQUIRE(grouped.AnnounceStops(kDefaultScenario, "car" + std::to_string(c), "t", {&stop, 1}, false, kT0, &r1).ok());
    REQUIRE(plain.AnnounceStops(kDefaultScenario, "car" + std::to_string(c), "t", {&stop, 1}, false, kT0, &r2).ok());
  }
  std::vector<EstimateQuery> queries;
  for (int m = 0; m < 240; m += 3) queries.push_back({StationId(0), kT0 + Min(m)});
  for (bool stats : {false, true}) {
    std::vector<Estimate> a, b;
    REQUIRE(grouped.EstimateWaits(kDefaultScenario, queries, stats, kT0, &a).ok());
    REQUIRE(plain.EstimateWaits(kDefaultScenario, queries, stats, kT0, &b).ok());
    for (size_t i = 0; i < queries.size(); ++i) {
      CHECK(a[i].start == b[i].start);
      CHECK(a[i].wait == b[i].wait);
    }
    std::vector<WaitProfile> pa, pb;
    REQUIRE(grouped.EstimateWaitProfiles(kDefaultScenario, {}, stats, kT0, kT0 + Min(300), &pa).ok());
    REQUIRE(plain.EstimateWaitProfiles(kDefaultScenario, {}, stats, kT0, kT0 + Min(300), &pb).ok());
    CHECK(pa == pb);
  }
}

// MaskedProfile itself with every mask "any" is Timeline::Profile (the Scenario takes the
// Timeline then, so this is the only place the two meet).
TEST_CASE("Plugs: MaskedProfile with any masks equals Timeline::Profile", "[plugs]") {
  std::mt19937 rng(3);
  for (int round = 0; round < 300; ++round) {
    const uint32_t n = 1 + static_cast<uint32_t>(rng() % 5);
    std::vector<TimeMs> free(n, 0);
    for (TimeMs& f : free) {
      const int kind = static_cast<int>(rng() % 5);
      f = kind == 0 ? kNever : kind == 1 ? kT0 + Min(static_cast<double>(rng() % 30)) : 0;
    }
    Timeline line(n);
    line.SetFreeTimes(free);
    std::vector<Timeline::Stop> stops;
    for (int k = 0; k < static_cast<int>(rng() % 25); ++k) {
      stops.push_back({kT0 + Min(static_cast<double>(rng() % 90)), static_cast<uint64_t>(k),
                       Min(static_cast<double>(rng() % 30 + 1))});
    }
    line.InsertMany(stops);
    const std::vector<Connectors> points(n, kAnyConnectors);
    const TimeMs until = kT0 + Min(static_cast<double>(rng() % 120));
    CHECK(MaskedProfile(line, points, free, {}, kAnyConnectors, until) == line.Profile(until));
  }
}

}  // namespace
}  // namespace evr::csdb
