// Watch (the paper's route update level 3) in the core: every write that can move an estimate
// tells the watchers whose stops moved by more than their threshold, and no one else.
#include <map>
#include <random>

#include <catch2/catch.hpp>

#include "csdb/database.h"
#include "tests/csdb_test_util.h"

namespace evr::csdb {
namespace {

using testing::FixedClock;
using testing::kT0;
using testing::Min;
using testing::Stations;

struct Heard {
  std::vector<WaitChange> changes;
  WatchCallback Callback() {
    return [this](const WaitChange& c) { changes.push_back(c); };
  }
};

// "me" charges at the single point of station 0 from +60 min; "other" may come before.
struct OneWatcher {
  Database db{Stations({1, 1}), nullptr, FixedClock()};
  Heard heard;
  Database::WatchHandle handle;

  explicit OneWatcher(DurationMs threshold, bool use_statistics = false) {
    REQUIRE(db.Restore().ok());
    const std::vector<StopSpec> mine = {{0, StationId(0), kT0 + Min(60), Min(30)}};
    AnnounceResult r;
    REQUIRE(db.AnnounceStops(kDefaultScenario, "me", "t", mine, false, std::nullopt, &r).ok());
    auto h = db.Watch(kDefaultScenario, "me", threshold, use_statistics, std::nullopt, heard.Callback());
    REQUIRE(h.ok());
    handle = *h;
    REQUIRE(heard.changes.size() == 1);
    heard.changes.clear();
  }

  void Other(const std::string& trip, TimeMs arrival, DurationMs duration, uint32_t station = 0) {
    const std::vector<StopSpec> stops = {{0, StationId(station), arrival, duration}};
    AnnounceResult r;
    REQUIRE(db.AnnounceStops(kDefaultScenario, "other", trip, stops, false, std::nullopt, &r).ok());
  }
  void Cancel(const std::string& trip, std::optional<uint32_t> index = std::nullopt) {
    int removed = 0;
    REQUIRE(db.CancelStops(kDefaultScenario, "other", trip, index, std::nullopt, &removed).ok());
    REQUIRE(removed > 0);
  }
};

TEST_CASE("Watch: cancelling another vehicle's stop that shortens my wait tells me", "[csdb][watch]") {
  OneWatcher w(Min(5));
  w.Other("a", kT0 + Min(40), Min(40));  // my wait: 20 min
  REQUIRE(w.heard.changes.size() == 1);
  CHECK(w.heard.changes[0].estimate.wait == Min(20));
  w.heard.changes.clear();

  SECTION("one stop") { w.Cancel("a", 0); }
  SECTION("one trip") { w.Cancel("a"); }
  SECTION("all of the vehicle's stops") { w.Cancel(""); }
  REQUIRE(w.heard.changes.size() == 1);
  const WaitChange& c = w.heard.changes[0];
  CHECK(c.key == StopKey{"me", "t", 0});
  CHECK(c.station == StationId(0));
  CHECK(c.estimate.wait == 0);
  REQUIRE(c.previous_wait.has_value());
  CHECK(*c.previous_wait == Min(20));
}

TEST_CASE("Watch: a cancel that moves my wait by no more than the threshold sends nothing", "[csdb][watch]") {
  OneWatcher w(Min(5));
  w.Other("a", kT0 + Min(40), Min(22));  // my wait: 2 min, below the threshold: not told
  CHECK(w.heard.changes.empty());
  w.Cancel("a");  // back to 0: a move of 2 min
  CHECK(w.heard.changes.empty());
  // Cancelling a stop at another station changes nothing of mine.
  w.Other("b", kT0 + Min(40), Min(60), 1);
  w.Cancel("b");
  CHECK(w.heard.changes.empty());
  // Changes below the threshold add up against what I was last told (0): 4 + 4 min is told.
  w.Other("c", kT0 + Min(40), Min(24));
  CHECK(w.heard.changes.empty());
  w.Other("d", kT0 + Min(20), Min(24));  // the point is busy 20..44, then 44..68: 8 min
  REQUIRE(w.heard.changes.size() == 1);
  CHECK(w.heard.changes[0].estimate.wait == Min(8));
  CHECK(*w.heard.changes[0].previous_wait == 0);
}

TEST_CASE("Watch: moving or replacing another vehicle's stop away tells me", "[csdb][watch]") {
  OneWatcher w(Min(5));
  w.Other("a", kT0 + Min(40), Min(40));
  REQUIRE(w.heard.changes.size() == 1);
  w.heard.changes.clear();
  SECTION("moved behind me") { w.Other("a", kT0 + Min(120), Min(40)); }
  SECTION("moved to another station") { w.Other("a", kT0 + Min(40), Min(40), 1); }
  SECTION("dropped by replace_trip") {
    const std::vector<StopSpec> plan = {{1, StationId(1), kT0 + Min(200), Min(10)}};
    AnnounceResult r;
    REQUIRE(w.db.AnnounceStops(kDefaultScenario, "other", "a", plan, true, std::nullopt, &r).ok());
    CHECK(r.removed == 1);
  }
  REQUIRE(w.heard.changes.size() == 1);
  CHECK(w.heard.changes[0].estimate.wait == 0);
  CHECK(*w.heard.changes[0].previous_wait == Min(20));
}

TEST_CASE("Watch: live status and imported statistics tell me", "[csdb][watch]") {
  SECTION("status") {
    OneWatcher w(Min(5));
    const std::vector<PointUpdate> busy = {{0, PointStatus::kCharging, kT0 + Min(80)}};
    REQUIRE(w.db.ReportStatus(kDefaultScenario, 0, busy, std::nullopt).ok());
    REQUIRE(w.heard.changes.size() == 1);
    CHECK(w.heard.changes[0].estimate.wait == Min(20));
    const std::vector<PointUpdate> freed = {{0, PointStatus::kAvailable, std::nullopt}};
    REQUIRE(w.db.ReportStatus(kDefaultScenario, 1, freed, std::nullopt).ok());  // another station
    CHECK(w.heard.changes.size() == 1);
    REQUIRE(w.db.ReportStatus(kDefaultScenario, 0, freed, std::nullopt).ok());
    REQUIRE(w.heard.changes.size() == 2);
    CHECK(w.heard.changes[1].estimate.wait == 0);
  }
  SECTION("statistics, for a watcher that uses them") {
    OneWatcher w(0, true);
    OneWatcher plain(0, false);
    // Fully used from 22:00 UTC (now) to my arrival at 23:00: a one-minute stop every minute, the
    // last from 22:59:30 to 23:00:30.
    const std::string csv = "station,weekday,hour,utilization\n0,*,22,1\n";
    REQUIRE(w.db.ImportStatistics(kDefaultScenario, csv, std::nullopt, nullptr).ok());
    REQUIRE(plain.db.ImportStatistics(kDefaultScenario, csv, std::nullopt, nullptr).ok());
    std::vector<Estimate> out;
    const EstimateQuery q{StationId(0), kT0 + Min(60)};
    REQUIRE(w.db.EstimateWaits(kDefaultScenario, {&q, 1}, true, std::nullopt, &out).ok());
    REQUIRE(out[0].wait == kMsPerMinute / 2);
    REQUIRE(w.heard.changes.size() == 1);
    CHECK(w.heard.changes[0].estimate.wait == out[0].wait);
    CHECK(plain.heard.changes.empty());  // its estimates ignore statistics
  }
}

TEST_CASE("Watch: a reset forgets my stops, and stops announced later are reported as new", "[csdb][watch]") {
  OneWatcher w(Min(5));
  w.Other("a", kT0 + Min(40), Min(40));
  REQUIRE(w.heard.changes.size() == 1);
  w.heard.changes.clear();
  REQUIRE(w.db.ResetScenario(kDefaultScenario, false).ok());
  CHECK(w.heard.changes.empty());  // none of my stops is left to report
  const std::vector<StopSpec> mine = {{0, StationId(0), kT0 + Min(60), Min(30)}};
  AnnounceResult r;
  REQUIRE(w.db.AnnounceStops(kDefaultScenario, "me", "t", mine, false, std::nullopt, &r).ok());
  REQUIRE(w.heard.changes.size() == 1);
  CHECK(w.heard.changes[0].estimate.wait == 0);
  CHECK_FALSE(w.heard.changes[0].previous_wait.has_value());
}

// After every random write, what each watcher was last told about each of its stops is within its
// threshold of the estimate EstimateWaits gives now (nothing was missed), and every message was a
// first report or a move by more than the threshold (nothing was sent needlessly).
TEST_CASE("Watch: random writes never leave a watcher more than its threshold off", "[csdb][watch]") {
  std::mt19937_64 rng(20231114);
  const auto uniform = [&](int64_t lo, int64_t hi) { return std::uniform_int_distribution<int64_t>(lo, hi)(rng); };
  int messages = 0, checks = 0;
  for (int round = 0; round < 30; ++round) {
    Database db(Stations({1, 2, 3}), nullptr, FixedClock());
    REQUIRE(db.Restore().ok());
    const std::vector<std::string> vehicles = {"v0", "v1", "v2", "v3", "v4", "v5"};
    struct Watched {
      std::string vehicle;
      DurationMs threshold;
      bool stats;
      std::map<StopKey, DurationMs> told;
      bool bad_message = false;
    };
    std::vector<Watched> watchers = {
        {"v0", Min(3), false, {}, false}, {"v1", 0, false, {}, false}, {"v2", Min(10), true, {}, false}};
    std::vector<Database::WatchHandle> handles;
    for (Watched& w : watchers) {
      auto h = db.Watch(kDefaultScenario, w.vehicle, w.threshold, w.stats, std::nullopt, [&w](const WaitChange& c) {
        auto it = w.told.find(c.key);
        const bool first = !c.previous_wait.has_value();
        if (!first && (it == w.told.end() || *c.previous_wait != it->second ||
                       std::abs(c.estimate.wait - it->second) <= w.threshold)) {
          w.bad_message = true;
        }
        w.told[c.key] = c.estimate.wait;
      });
      REQUIRE(h.ok());
      handles.push_back(*h);
    }
    for (int step = 0; step < 60; ++step) {
      const std::string vehicle = vehicles[static_cast<size_t>(uniform(0, 5))];
      const std::string trip = "t" + std::to_string(uniform(0, 1));
      const int op = static_cast<int>(uniform(0, 9));
      if (op <= 4) {
        std::vector<StopSpec> stops;
        for (uint32_t i = 0; i < static_cast<uint32_t>(uniform(1, 3)); ++i) {
          stops.push_back({i, StationId(static_cast<uint32_t>(uniform(0, 2))),
                           kT0 + Min(static_cast<double>(uniform(1, 240))), Min(static_cast<double>(uniform(5, 60)))});
        }
        AnnounceResult r;
        REQUIRE(db.AnnounceStops(kDefaultScenario, vehicle, trip, stops, op == 4, std::nullopt, &r).ok());
      } else if (op <= 6) {
        int removed = 0;
        const int kind = static_cast<int>(uniform(0, 2));
        const std::optional<uint32_t> index =
            kind == 0 ? std::optional<uint32_t>(static_cast<uint32_t>(uniform(0, 2))) : std::nullopt;
        REQUIRE(db.CancelStops(kDefaultScenario, vehicle, kind == 2 ? "" : trip, index, std::nullopt, &removed).ok());
      } else if (op <= 8) {
        const uint32_t station = static_cast<uint32_t>(uniform(0, 2));
        const std::vector<PointUpdate> u = {{0, uniform(0, 1) == 0 ? PointStatus::kAvailable : PointStatus::kCharging,
                                             kT0 + Min(static_cast<double>(uniform(1, 120)))}};
        REQUIRE(db.ReportStatus(kDefaultScenario, station, u, std::nullopt).ok());
      } else {
        const int64_t hour = (22 + uniform(0, 3)) % 24;  // the hours the stops arrive in
        const std::string csv = "station,weekday,hour,utilization\n" + std::to_string(uniform(0, 2)) + ",*," +
                                std::to_string(hour) + "," + std::to_string(static_cast<double>(uniform(0, 4)) / 4) +
                                "\n";
        REQUIRE(db.ImportStatistics(kDefaultScenario, csv, std::nullopt, nullptr).ok());
      }
      for (Watched& w : watchers) {
        REQUIRE_FALSE(w.bad_message);
        const auto stops = db.VehicleStops(kDefaultScenario, w.vehicle).value();
        for (const auto& [key, spec] : stops) {
          std::vector<Estimate> out;
          const EstimateQuery q{spec.station, spec.arrival};
          REQUIRE(db.EstimateWaits(kDefaultScenario, {&q, 1}, w.stats, std::nullopt, &out).ok());
          auto told = w.told.find(key);
          REQUIRE(told != w.told.end());  // every stop of mine was reported at least once
          INFO("round " << round << " step " << step << " op " << op << " " << key.vehicle << "/" << key.trip << "/"
                        << key.index);
          REQUIRE(std::abs(out[0].wait - told->second) <= w.threshold);
          ++checks;
        }
      }
    }
    for (Watched& w : watchers) messages += static_cast<int>(w.told.size());
    for (const auto& h : handles) db.Unwatch(h);
  }
  CHECK(checks > 1000);
  CHECK(messages > 100);
}

}  // namespace
}  // namespace evr::csdb
