// Readers and writers on one scenario at once (run it under -DEVR_SANITIZE=thread as well): the
// shared-lock fast path, the upgrade for expiry and statistical stops, and the store queue.
#include <atomic>
#include <random>
#include <thread>

#include <catch2/catch.hpp>

#include "csdb/database.h"

namespace evr::csdb {
namespace {

constexpr TimeMs kT0 = 472'222 * kMsPerHour;

TEST_CASE("Concurrency: estimates during announces, reports and a moving clock", "[csdb][concurrency]") {
  std::vector<Station> stations(20);
  for (auto& s : stations) s.points.assign(2, ChargePoint{50});
  Database db(stations, nullptr);
  REQUIRE(db.Restore().ok());
  std::string csv(kStatisticsCsvHeader);
  for (int s = 0; s < 20; ++s) {
    for (int h = 0; h < 24; ++h) csv += std::to_string(s) + ",*," + std::to_string(h) + ",0.3\n";
  }
  size_t rows = 0;
  REQUIRE(db.ImportStatistics(kDefaultScenario, csv, kT0, &rows).ok());
  std::atomic<TimeMs> now{kT0};
  std::atomic<bool> stop{false};
  std::atomic<long> estimates{0}, failures{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < 3; ++t) {
    threads.emplace_back([&, t] {
      std::mt19937_64 rng(static_cast<uint64_t>(t));
      std::vector<EstimateQuery> q(50);
      std::vector<Estimate> out;
      while (!stop) {
        const TimeMs n = now;
        for (auto& e : q)
          e = {StationId(static_cast<uint32_t>(rng() % 20)), n + static_cast<TimeMs>(rng() % (10 * kMsPerHour))};
        if (!db.EstimateWaits(kDefaultScenario, q, rng() % 2 == 0, n, &out).ok()) ++failures;
        for (const Estimate& e : out) {
          if (e.start < e.arrival || e.wait < 0) ++failures;
        }
        estimates += static_cast<long>(q.size());
      }
    });
  }
  threads.emplace_back([&] {
    std::mt19937_64 rng(99);
    for (int i = 0; i < 3000; ++i) {
      const TimeMs n = now += static_cast<TimeMs>(rng() % 2000);
      const std::vector<StopSpec> plan = {{static_cast<uint32_t>(rng() % 3),
                                           StationId(static_cast<uint32_t>(rng() % 20)),
                                           n + 1 + static_cast<TimeMs>(rng() % (6 * kMsPerHour)), 20 * kMsPerMinute}};
      AnnounceResult r;
      if (!db.AnnounceStops(kDefaultScenario, "v" + std::to_string(rng() % 50), "t", plan, false, n, &r).ok())
        ++failures;
      const std::vector<PointUpdate> u = {{static_cast<uint32_t>(rng() % 2), PointStatus::kCharging, n + 600'000}};
      if (!db.ReportStatus(kDefaultScenario, static_cast<uint32_t>(rng() % 20), u, n).ok()) ++failures;
    }
    stop = true;
  });
  for (auto& t : threads) t.join();
  CHECK(failures == 0);
  CHECK(estimates > 0);
}

}  // namespace
}  // namespace evr::csdb
