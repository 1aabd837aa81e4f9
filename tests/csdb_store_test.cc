#include <filesystem>
#include <mutex>
#include <random>
#include <thread>

#include <catch2/catch.hpp>

#include "csdb/database.h"
#include "csdb/sqlite_store.h"
#include "tests/test_data.h"

namespace evr::csdb {
namespace {

constexpr TimeMs kT0 = 472'222 * kMsPerHour;

std::vector<Station> Stations(size_t count, uint32_t points) {
  std::vector<Station> out(count);
  for (Station& s : out) s.points.assign(points, ChargePoint{50});
  return out;
}

// A fresh directory for one test's store (its -wal and -shm files beside it), removed at the end.
struct TempStore {
  explicit TempStore(const std::string& name) : dir("evr_csdb_" + name) {
    std::filesystem::create_directories(dir.path());
  }
  testing::ScopedTempPath dir;
  const std::string path = (std::filesystem::path(dir.path()) / "csdb.db").string();
};

DatabaseOptions FixedClock() {
  DatabaseOptions o;
  o.clock = [] { return kT0; };
  return o;
}

std::vector<Estimate> Probe(const Database& db, absl::string_view scenario, bool stats) {
  std::vector<EstimateQuery> queries;
  for (uint32_t s = 0; s < db.stations().size(); ++s) {
    for (int m = 0; m < 600; m += 7) queries.push_back({StationId(s), kT0 + m * kMsPerMinute});
  }
  std::vector<Estimate> out;
  REQUIRE(db.EstimateWaits(scenario, queries, stats, kT0, &out).ok());
  return out;
}

bool Same(const std::vector<Estimate>& a, const std::vector<Estimate>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    if (a[i].start != b[i].start || a[i].in_service != b[i].in_service) return false;
  }
  return true;
}

TEST_CASE("SqliteStore: on_commit hears every transaction and the batches it made durable", "[store]") {
  const TempStore store_files("on_commit");
  const std::string& path = store_files.path;
  std::mutex mu;
  size_t commits = 0, batches = 0;
  double seconds = 0;
  SqliteOptions options;
  options.on_commit = [&](double s, size_t n) {
    std::lock_guard<std::mutex> lock(mu);
    ++commits;
    batches += n;
    seconds += s;
  };
  auto store = SqliteStore::Open(path, options);
  REQUIRE(store.ok());
  Database db(Stations(2, 1), store->get(), FixedClock());
  REQUIRE(db.Restore().ok());
  const std::vector<StopSpec> stops = {{0, StationId(0), kT0 + kMsPerHour, 30 * kMsPerMinute}};
  AnnounceResult result;
  absl::StatusOr<Written> w = db.AnnounceStops(kDefaultScenario, "car", "t", stops, false, std::nullopt, &result);
  REQUIRE(w.ok());
  REQUIRE((*store)->Wait(w->ticket).ok());
  REQUIRE((*store)->Close().ok());
  std::lock_guard<std::mutex> lock(mu);
  CHECK(commits == (*store)->transactions());
  CHECK(commits >= 1);
  CHECK(batches == w->ticket);  // the default scenario's row and the announcement, nothing lost
  CHECK(seconds > 0);
}

TEST_CASE("SqliteStore: a restart restores scenarios, stops, live status, statistics and estimates", "[store]") {
  const TempStore store_files("restore");
  const std::string& path = store_files.path;
  std::vector<Estimate> before_default, before_sim, before_sim_stats;
  std::string stats_csv;
  {
    auto store = SqliteStore::Open(path);
    REQUIRE(store.ok());
    Database db(Stations(5, 2), store->get(), FixedClock());
    REQUIRE(db.Restore().ok());
    REQUIRE(db.CreateScenario({"sim", true, true}).ok());
    REQUIRE(db.CreateScenario({"gone", false, true}).ok());
    std::mt19937 rng(3);
    std::vector<Written> writes;
    for (int v = 0; v < 40; ++v) {
      std::vector<StopSpec> plan;
      for (uint32_t i = 0; i < 3; ++i) {
        plan.push_back({i, StationId(static_cast<uint32_t>(rng() % 5)),
                        kT0 + static_cast<TimeMs>(rng() % 500) * kMsPerMinute,
                        static_cast<DurationMs>(10 + rng() % 40) * kMsPerMinute});
      }
      AnnounceResult r;
      auto w = db.AnnounceStops(v % 2 ? "sim" : kDefaultScenario, "v" + std::to_string(v), "t", plan, false,
                                std::nullopt, &r);
      REQUIRE(w.ok());
      writes.push_back(*w);
    }
    const std::vector<PointUpdate> busy = {{1, PointStatus::kCharging, kT0 + 45 * kMsPerMinute}};
    writes.push_back(*db.ReportStatus("sim", 2, busy, std::nullopt));
    size_t rows = 0;
    std::string csv = "station,weekday,hour,utilization\n";
    for (int h = 0; h < 24; ++h) csv += "3,*," + std::to_string(h) + ",0.3\n";
    writes.push_back(*db.ImportStatistics("sim", csv, std::nullopt, &rows));
    writes.push_back(*db.DropScenario("gone"));
    int removed = 0;
    writes.push_back(*db.CancelStops(kDefaultScenario, "v0", "t", 1u, std::nullopt, &removed));
    CHECK(removed == 1);
    for (const Written& w : writes) REQUIRE((*store)->Wait(w.ticket).ok());
    before_default = Probe(db, kDefaultScenario, false);
    before_sim = Probe(db, "sim", false);
    before_sim_stats = Probe(db, "sim", true);
    stats_csv = db.ExportStatistics("sim").value();
    REQUIRE((*store)->Close().ok());
  }
  auto store = SqliteStore::Open(path);
  REQUIRE(store.ok());
  Database db(Stations(5, 2), store->get(), FixedClock());
  REQUIRE(db.Restore().ok());
  const std::vector<ScenarioRow> scenarios = db.ListScenarios();
  REQUIRE(scenarios.size() == 2);
  CHECK(scenarios[0].name == "default");
  CHECK(scenarios[1].name == "sim");
  CHECK(scenarios[1].weekday_statistics);
  CHECK(db.VehicleStops(kDefaultScenario, "v0")->size() == 2);
  CHECK(Same(Probe(db, kDefaultScenario, false), before_default));
  CHECK(Same(Probe(db, "sim", false), before_sim));
  CHECK(Same(Probe(db, "sim", true), before_sim_stats));
  CHECK_FALSE(Same(before_sim, before_sim_stats));  // the statistics do matter here
  CHECK(db.ExportStatistics("sim").value() == stats_csv);
}

TEST_CASE("SqliteStore: concurrent writers share transactions (group commit)", "[store]") {
  const TempStore store_files("group");
  const std::string& path = store_files.path;
  auto store = SqliteStore::Open(path);
  REQUIRE(store.ok());
  Database db(Stations(50, 2), store->get(), FixedClock());
  REQUIRE(db.Restore().ok());
  constexpr int kThreads = 8, kWrites = 50;
  std::vector<std::thread> threads;
  std::atomic<int> failures{0};
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      for (int i = 0; i < kWrites; ++i) {
        const std::vector<StopSpec> plan = {{0, StationId(static_cast<uint32_t>((t * kWrites + i) % 50)),
                                             kT0 + (i + 1) * kMsPerMinute, 20 * kMsPerMinute}};
        AnnounceResult r;
        auto w = db.AnnounceStops(kDefaultScenario, "v" + std::to_string(t), std::to_string(i), plan, false,
                                  std::nullopt, &r);
        if (!w.ok() || !(*store)->Wait(w->ticket).ok()) ++failures;
      }
    });
  }
  for (auto& th : threads) th.join();
  CHECK(failures == 0);
  const uint64_t transactions = (*store)->transactions();
  CHECK(transactions >= 1);
  CHECK(transactions < static_cast<uint64_t>(kThreads * kWrites));
  REQUIRE((*store)->Close().ok());
  auto reopened = SqliteStore::Open(path);
  REQUIRE(reopened.ok());
  auto contents = (*reopened)->Load();
  REQUIRE(contents.ok());
  CHECK(contents->stops.size() == static_cast<size_t>(kThreads * kWrites));
}

TEST_CASE("SqliteStore: an unusable path is a clear error", "[store]") {
  auto store = SqliteStore::Open("/nonexistent-dir/x/csdb.db");
  REQUIRE_FALSE(store.ok());
  CHECK(store.status().code() == absl::StatusCode::kFailedPrecondition);
  CHECK(std::string(store.status().message()).find("/nonexistent-dir/x/csdb.db") != std::string::npos);
}

}  // namespace
}  // namespace evr::csdb
