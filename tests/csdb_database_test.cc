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

Estimate One(Database& db, uint32_t station, TimeMs arrival, bool stats = false, TimeMs now = kT0,
             absl::string_view scenario = kDefaultScenario) {
  std::vector<Estimate> out;
  const EstimateQuery q{StationId(station), arrival};
  REQUIRE(db.EstimateWaits(scenario, {&q, 1}, stats, now, &out).ok());
  return out[0];
}

TEST_CASE("Database: announcing is idempotent by (vehicle, trip, index); replace and cancel", "[csdb]") {
  Database db(Stations({1, 2}), nullptr, FixedClock());
  REQUIRE(db.Restore().ok());
  const std::vector<StopSpec> plan = {{0, StationId(0), kT0 + Min(10), Min(30)},
                                      {1, StationId(1), kT0 + Min(90), Min(20)}};
  AnnounceResult r1, r2;
  REQUIRE(db.AnnounceStops(kDefaultScenario, "car1", "trip1", plan, false, std::nullopt, &r1).ok());
  CHECK(r1.stored == 2);
  REQUIRE(db.AnnounceStops(kDefaultScenario, "car1", "trip1", plan, false, std::nullopt, &r2).ok());
  CHECK(r2.stored == 0);
  CHECK(r2.unchanged == 2);
  // One point at station 0: an arrival at +20 min waits for car1 until +40.
  CHECK(One(db, 0, kT0 + Min(20)).wait == Min(20));

  // Moving stop 0 replaces it rather than adding a second one.
  const std::vector<StopSpec> moved = {{0, StationId(0), kT0 + Min(50), Min(30)}};
  AnnounceResult r3;
  REQUIRE(db.AnnounceStops(kDefaultScenario, "car1", "trip1", moved, false, std::nullopt, &r3).ok());
  CHECK(r3.stored == 1);
  CHECK(One(db, 0, kT0 + Min(20)).wait == 0);
  CHECK(One(db, 0, kT0 + Min(60)).wait == Min(20));
  CHECK(db.VehicleStops(kDefaultScenario, "car1")->size() == 2);

  // Replacing the trip drops the stops missing from the new plan (index 1 here).
  AnnounceResult r4;
  REQUIRE(db.AnnounceStops(kDefaultScenario, "car1", "trip1", moved, true, std::nullopt, &r4).ok());
  CHECK(r4.removed == 1);
  CHECK(db.VehicleStops(kDefaultScenario, "car1")->size() == 1);

  int removed = 0;
  REQUIRE(db.CancelStops(kDefaultScenario, "car1", "", std::nullopt, std::nullopt, &removed).ok());
  CHECK(removed == 1);
  CHECK(One(db, 0, kT0 + Min(60)).wait == 0);
}

TEST_CASE("Database: planned stops per scenario", "[csdb]") {
  Database db(Stations({1, 2}), nullptr, FixedClock());
  REQUIRE(db.Restore().ok());
  REQUIRE(db.CreateScenario({"other", false, true}).ok());
  const std::vector<StopSpec> plan = {{0, StationId(0), kT0 + Min(10), Min(30)},
                                      {1, StationId(1), kT0 + Min(90), Min(20)}};
  AnnounceResult r;
  REQUIRE(db.AnnounceStops("other", "car1", "trip1", plan, false, std::nullopt, &r).ok());
  using Counts = std::vector<std::pair<std::string, size_t>>;
  CHECK(db.PlannedStops() == Counts{{"default", 0}, {"other", 2}});
  int removed = 0;
  REQUIRE(db.CancelStops("other", "car1", "trip1", uint32_t{1}, std::nullopt, &removed).ok());
  CHECK(db.PlannedStops() == Counts{{"default", 0}, {"other", 1}});
  REQUIRE(db.DropScenario("other").ok());
  CHECK(db.PlannedStops() == Counts{{"default", 0}});
}

TEST_CASE("Database: stops in the past expire and are not stored", "[csdb]") {
  Database db(Stations({1}), nullptr, FixedClock());
  REQUIRE(db.Restore().ok());
  const std::vector<StopSpec> plan = {{0, StationId(0), kT0 + Min(10), Min(30)},
                                      {1, StationId(0), kT0 - Min(1), Min(30)}};
  AnnounceResult r;
  REQUIRE(db.AnnounceStops(kDefaultScenario, "car1", "t", plan, false, std::nullopt, &r).ok());
  CHECK(r.stored == 1);
  CHECK(r.past == 1);
  CHECK(One(db, 0, kT0 + Min(15)).wait == Min(25));
  // Once now passes the arrival, the stop is the station's business (its live status).
  CHECK(One(db, 0, kT0 + Min(15), false, kT0 + Min(11)).wait == 0);
  CHECK(db.VehicleStops(kDefaultScenario, "car1")->empty());
}

TEST_CASE("Database: live status in OCPI terms", "[csdb]") {
  Database db(Stations({2}), nullptr, FixedClock());
  REQUIRE(db.Restore().ok());
  std::vector<PointUpdate> updates = {{0, PointStatus::kCharging, kT0 + Min(20)},
                                      {1, PointStatus::kCharging, std::nullopt}};
  REQUIRE(db.ReportStatus(kDefaultScenario, 0, updates, std::nullopt).ok());
  // Point 1 has no known end: assumed 30 minutes; point 0 ends at +20.
  CHECK(One(db, 0, kT0 + Min(5)).wait == Min(15));
  updates = {{0, PointStatus::kOutOfOrder, std::nullopt}};
  REQUIRE(db.ReportStatus(kDefaultScenario, 0, updates, std::nullopt).ok());
  CHECK(One(db, 0, kT0 + Min(5)).wait == Min(25));
  updates = {{1, PointStatus::kRemoved, std::nullopt}};
  REQUIRE(db.ReportStatus(kDefaultScenario, 0, updates, std::nullopt).ok());
  CHECK_FALSE(One(db, 0, kT0 + Min(5)).in_service);
  updates = {{0, PointStatus::kAvailable, std::nullopt}};
  REQUIRE(db.ReportStatus(kDefaultScenario, 0, updates, std::nullopt).ok());
  CHECK(One(db, 0, kT0 + Min(5)).wait == 0);
  CHECK(ParsePointStatus("out_of_order").value() == PointStatus::kOutOfOrder);
  CHECK(ParsePointStatus("Charging").value() == PointStatus::kCharging);
  CHECK_FALSE(ParsePointStatus("BUSY").ok());
}

TEST_CASE("Database: bad requests get clear errors", "[csdb]") {
  Database db(Stations({1}), nullptr, FixedClock());
  REQUIRE(db.Restore().ok());
  AnnounceResult r;
  std::vector<StopSpec> plan = {{0, StationId(7), kT0 + Min(10), Min(30)}};
  absl::StatusOr<Written> w = db.AnnounceStops(kDefaultScenario, "car", "t", plan, false, std::nullopt, &r);
  CHECK(w.status().code() == absl::StatusCode::kNotFound);
  CHECK(std::string(w.status().message()).find("station 7") != std::string::npos);
  plan = {{0, StationId(0), kT0 + 8 * kMsPerDay, Min(30)}};
  CHECK(db.AnnounceStops(kDefaultScenario, "car", "t", plan, false, std::nullopt, &r).status().code() ==
        absl::StatusCode::kInvalidArgument);
  plan = {{0, StationId(0), kT0 + Min(1), Min(30)}, {0, StationId(0), kT0 + Min(2), Min(30)}};
  CHECK(db.AnnounceStops(kDefaultScenario, "car", "t", plan, false, std::nullopt, &r).status().code() ==
        absl::StatusCode::kInvalidArgument);
  CHECK(db.AnnounceStops("nope", "car", "t", {}, false, std::nullopt, &r).status().code() ==
        absl::StatusCode::kNotFound);
  CHECK(db.AnnounceStops("Bad Name", "car", "t", {}, false, std::nullopt, &r).status().code() ==
        absl::StatusCode::kInvalidArgument);
  std::vector<EstimateQuery> many(10'001, EstimateQuery{StationId(0), kT0});
  std::vector<Estimate> out;
  CHECK(db.EstimateWaits(kDefaultScenario, many, false, std::nullopt, &out).code() ==
        absl::StatusCode::kInvalidArgument);
  const std::vector<PointUpdate> bad_point = {{3, PointStatus::kCharging, std::nullopt}};
  CHECK(db.ReportStatus(kDefaultScenario, 0, bad_point, std::nullopt).status().code() ==
        absl::StatusCode::kInvalidArgument);
  CHECK(db.DropScenario(kDefaultScenario).status().code() == absl::StatusCode::kFailedPrecondition);
  CHECK(TimeFromSeconds(std::nan(""), "now").status().code() == absl::StatusCode::kInvalidArgument);
  CHECK(DurationFromSeconds(-1, "charging duration").status().code() == absl::StatusCode::kInvalidArgument);
  CHECK(TimeFromSeconds(1.5, "t").value() == 1500);
}

TEST_CASE("Database: scenarios are isolated; reset and drop", "[csdb]") {
  Database db(Stations({1}), nullptr, FixedClock());
  REQUIRE(db.Restore().ok());
  REQUIRE(db.CreateScenario({"a", false, true}).ok());
  REQUIRE(db.CreateScenario({"b", false, true}).ok());
  CHECK(db.CreateScenario({"a", false, true}).status().code() == absl::StatusCode::kAlreadyExists);
  const std::vector<StopSpec> plan = {{0, StationId(0), kT0 + Min(10), Min(30)}};
  AnnounceResult r;
  REQUIRE(db.AnnounceStops("a", "car", "t", plan, false, std::nullopt, &r).ok());
  CHECK(One(db, 0, kT0 + Min(20), false, kT0, "a").wait == Min(20));
  CHECK(One(db, 0, kT0 + Min(20), false, kT0, "b").wait == 0);
  CHECK(One(db, 0, kT0 + Min(20), false, kT0, kDefaultScenario).wait == 0);
  REQUIRE(db.ResetScenario("a", false).ok());
  CHECK(One(db, 0, kT0 + Min(20), false, kT0, "a").wait == 0);
  REQUIRE(db.DropScenario("b").ok());
  CHECK(db.ListScenarios().size() == 2);
  std::vector<Estimate> out;
  const EstimateQuery q{StationId(0), kT0};
  CHECK(db.EstimateWaits("b", {&q, 1}, false, std::nullopt, &out).code() == absl::StatusCode::kNotFound);
}

TEST_CASE("Database: statistics learned from the live feed, exported and imported as CSV", "[csdb][statistics]") {
  Database db(Stations({2}), nullptr, FixedClock());
  REQUIRE(db.Restore().ok());
  // Through the hour kT0..kT0+1h one of two points is busy: 50 %.
  std::vector<PointUpdate> busy = {{0, PointStatus::kCharging, kT0 + kMsPerHour}};
  REQUIRE(db.ReportStatus(kDefaultScenario, 0, busy, kT0).ok());
  CHECK(db.ExportStatistics(kDefaultScenario).value() == std::string(kStatisticsCsvHeader));  // nothing observed yet
  std::vector<PointUpdate> free = {{0, PointStatus::kAvailable, std::nullopt}};
  REQUIRE(db.ReportStatus(kDefaultScenario, 0, free, kT0 + kMsPerHour).ok());
  const std::string csv = db.ExportStatistics(kDefaultScenario).value();
  const auto rows = ParseStatisticsCsv(csv);
  REQUIRE(rows.ok());
  REQUIRE(rows->size() == 1);
  CHECK((*rows)[0].hour == HourOfDay(kT0));
  CHECK((*rows)[0].weekday == Weekday(kT0));
  CHECK((*rows)[0].utilization == Approx(0.5));
  CHECK((*rows)[0].observed_h == Approx(1.0));

  // Imported into a fresh scenario, the same statistics give the same estimates a day later.
  REQUIRE(db.CreateScenario({"copy", false, false}).ok());
  size_t imported = 0;
  REQUIRE(db.ImportStatistics("copy", csv, std::nullopt, &imported).ok());
  CHECK(imported == 1);
  const TimeMs next_day = kT0 + kMsPerDay;
  const std::vector<PointUpdate> other_busy = {{1, PointStatus::kCharging, next_day + 2 * kMsPerHour}};
  REQUIRE(db.ReportStatus(kDefaultScenario, 0, other_busy, next_day).ok());
  REQUIRE(db.ReportStatus("copy", 0, other_busy, next_day).ok());
  // 50 % on two points: a one-minute stop every minute (at 0.5, 1.5, ... min) keeps point 0 busy
  // while point 1 is taken; arriving at +30 min waits for the stop of 29.5..30.5.
  const Estimate learned = One(db, 0, next_day + Min(30), true, next_day);
  const Estimate copied = One(db, 0, next_day + Min(30), true, next_day, "copy");
  CHECK(learned.wait == Min(0.5));
  CHECK(copied.wait == Min(0.5));
  CHECK(One(db, 0, next_day + Min(30), false, next_day).wait == 0);
  CHECK_FALSE(ParseStatisticsCsv("station,weekday,hour,utilization\n0,*,24,0.5\n").ok());
  CHECK_FALSE(ParseStatisticsCsv("station,weekday,hour,utilization\n0,*,3,1.5\n").ok());
  size_t n = 0;
  CHECK(
      db.ImportStatistics("copy", "station,weekday,hour,utilization\n9,*,3,0.5\n", std::nullopt, &n).status().code() ==
      absl::StatusCode::kInvalidArgument);
}

// Through the whole Database (lazy statistical stops, expiry, live status): estimates equal the
// paper's procedure run from scratch on the same inputs.
TEST_CASE("Database: estimates equal a naive re-simulation on random scenarios", "[csdb][random]") {
  std::mt19937_64 rng(7);
  auto uniform = [&](int64_t lo, int64_t hi) { return std::uniform_int_distribution<int64_t>(lo, hi)(rng); };
  const std::vector<uint32_t> points = {1, 2, 3, 4};
  Database db(Stations(points), nullptr, FixedClock());
  REQUIRE(db.Restore().ok());
  REQUIRE(db.CreateScenario({"r", false, false}).ok());
  // Utilization by hour for station s: (s + 1) * 5 % + hour %.
  std::string csv(kStatisticsCsvHeader);
  for (uint32_t s = 0; s < points.size(); ++s) {
    for (int h = 0; h < 24; ++h) csv += absl::StrCat(s, ",*,", h, ",", 0.05 * (s + 1) + 0.01 * h, "\n");
  }
  size_t rows = 0;
  REQUIRE(db.ImportStatistics("r", csv, kT0, &rows).ok());
  auto parsed = ParseStatisticsCsv(csv);
  std::vector<UtilizationBuckets> buckets(points.size());
  for (const auto& row : *parsed) ApplyStatisticsRow(row, points[row.station], &buckets[row.station]);

  TimeMs now = kT0 + Min(7);
  std::vector<std::vector<TimeMs>> busy(points.size());
  for (uint32_t s = 0; s < points.size(); ++s) busy[s].assign(points[s], 0);
  int checked = 0, waited = 0;
  for (int step = 0; step < 300; ++step) {
    const uint32_t s = static_cast<uint32_t>(uniform(0, 3));
    const int64_t kind = uniform(0, 5);
    if (kind <= 2) {
      const std::vector<StopSpec> plan = {{static_cast<uint32_t>(uniform(0, 3)), StationId(s),
                                           now + uniform(1, 6 * kMsPerHour), uniform(Min(5), Min(60))}};
      AnnounceResult r;
      REQUIRE(db.AnnounceStops("r", absl::StrCat("v", uniform(0, 20)), "t", plan, false, now, &r).ok());
    } else if (kind == 3) {
      const uint32_t p = static_cast<uint32_t>(uniform(0, points[s] - 1));
      const TimeMs end = now + uniform(0, Min(90));
      const std::vector<PointUpdate> u = {{p, PointStatus::kCharging, end}};
      REQUIRE(db.ReportStatus("r", s, u, now).ok());
      busy[s][p] = end <= now ? 0 : end;
    } else if (kind == 4) {
      now += uniform(0, Min(20));
    }
    // The reference: every stored planned stop plus the statistical stops of the hours up to t.
    for (int q = 0; q < 5; ++q) {
      const uint32_t qs = static_cast<uint32_t>(uniform(0, 3));
      const TimeMs t = now + uniform(0, 8 * kMsPerHour);
      const bool stats = uniform(0, 1) == 1;
      std::vector<Timeline::Stop> stops;
      for (int v = 0; v <= 20; ++v) {
        const auto vehicle_stops = db.VehicleStops("r", absl::StrCat("v", v));
        REQUIRE(vehicle_stops.ok());
        for (const auto& [key, spec] : *vehicle_stops) {
          if (spec.station == StationId(qs)) stops.push_back({spec.arrival, 0, spec.duration});
        }
      }
      // Orders: announcement order is not visible here, so compare only when arrivals are unique.
      std::sort(stops.begin(), stops.end(), [](auto& a, auto& b) { return a.arrival < b.arrival; });
      bool unique = std::adjacent_find(stops.begin(), stops.end(),
                                       [](auto& a, auto& b) { return a.arrival == b.arrival; }) == stops.end();
      for (size_t i = 0; i < stops.size(); ++i) stops[i].order = i + 1;
      if (stats) {
        for (const auto& st :
             StatisticStops(buckets[qs], false, points[qs], FloorHour(now), FloorHour(t) + kMsPerHour)) {
          stops.push_back(st);
        }
      }
      if (!unique) continue;
      const TimeMs expected = ReferenceStartTime(busy[qs], stops, now, t);
      const Estimate e = One(db, qs, t, stats, now, "r");
      REQUIRE(e.start == expected);
      ++checked;
      if (e.wait > 0) ++waited;
    }
  }
  CHECK(checked > 1000);
  CHECK(waited > checked / 10);  // the inputs do make vehicles wait
}

// Wait profiles against EstimateWaits itself on random scenarios: planned stops, live status,
// statistics, stations out of service, without points or never touched, windows from none to the
// horizon, and query times before now, at and next to every breakpoint and planned arrival.
TEST_CASE("Database: wait profiles evaluate to what EstimateWaits answers", "[csdb][random][profile]") {
  std::mt19937_64 rng(99);
  auto uniform = [&](int64_t lo, int64_t hi) { return std::uniform_int_distribution<int64_t>(lo, hi)(rng); };
  // Station 4 goes out of service, 5 has no points (but stops), 6 is never touched.
  const std::vector<uint32_t> points = {1, 2, 3, 4, 2, 0, 3};
  const uint32_t n = static_cast<uint32_t>(points.size());
  Database db(Stations(points), nullptr, FixedClock());
  REQUIRE(db.Restore().ok());
  REQUIRE(db.CreateScenario({"p", false, false}).ok());
  REQUIRE(db.CreateScenario({"w", true, false}).ok());  // statistics per weekday
  std::string csv(kStatisticsCsvHeader);
  for (uint32_t s = 0; s < 4; ++s) {
    for (int h = 0; h < 24; ++h) csv += absl::StrCat(s, ",*,", h, ",", 0.2 * s + 0.02 * (h % 12), "\n");
  }
  csv += "1,2,13,0.95\n";
  for (const char* scenario : {"p", "w"}) {
    size_t rows = 0;
    REQUIRE(db.ImportStatistics(scenario, csv, kT0, &rows).ok());
    const std::vector<PointUpdate> out_of_order = {{0, PointStatus::kOutOfOrder, std::nullopt},
                                                   {1, PointStatus::kInoperative, std::nullopt}};
    REQUIRE(db.ReportStatus(scenario, 4, out_of_order, kT0).ok());
  }
  TimeMs now = kT0 + Min(3);
  int checked = 0, waited = 0, out_of_service = 0;
  for (int step = 0; step < 240; ++step) {
    const std::string scenario = step % 2 == 0 ? "p" : "w";
    const uint32_t s = static_cast<uint32_t>(uniform(0, 5));
    const int64_t kind = uniform(0, 7);
    if (kind <= 3) {
      std::vector<StopSpec> plan;
      for (uint32_t i = 0; i < static_cast<uint32_t>(uniform(1, 6)); ++i) {
        const TimeMs ahead = uniform(0, 3) == 0 ? uniform(1, 3 * kMsPerDay) : uniform(1, 8 * kMsPerHour);
        plan.push_back({i, StationId(s), now + ahead, uniform(Min(1), Min(90))});
      }
      AnnounceResult r;
      REQUIRE(db.AnnounceStops(scenario, absl::StrCat("v", uniform(0, 30)), "t", plan, false, now, &r).ok());
    } else if (kind == 4 && points[s] > 0 && s != 4) {
      const uint32_t p = static_cast<uint32_t>(uniform(0, points[s] - 1));
      const std::vector<PointUpdate> u = {{p, PointStatus::kCharging, now + uniform(0, Min(120))}};
      REQUIRE(db.ReportStatus(scenario, s, u, now).ok());
    } else if (kind == 5) {
      now += uniform(0, 3) == 0 ? uniform(0, 5 * kMsPerHour) : uniform(0, Min(20));
    }
    const bool stats = uniform(0, 2) != 0;
    const int64_t w = uniform(0, 4);
    const TimeMs until = now + (w == 0   ? 0
                                : w == 1 ? uniform(1, kMsPerHour)
                                : w == 2 ? 48 * kMsPerHour
                                : w == 3 ? uniform(1, 7 * kMsPerDay)
                                         : 7 * kMsPerDay);
    std::vector<WaitProfile> all;
    REQUIRE(db.EstimateWaitProfiles(scenario, {}, stats, now, until, &all).ok());
    REQUIRE(all.size() == n);
    // A list of stations answers in its order, the same profiles.
    const std::vector<StationId> some = {StationId(3), StationId(0), StationId(3)};
    std::vector<WaitProfile> listed;
    REQUIRE(db.EstimateWaitProfiles(scenario, some, stats, now, until, &listed).ok());
    REQUIRE(listed.size() == 3);
    CHECK(listed[0] == all[3]);
    CHECK(listed[1] == all[0]);
    CHECK(listed[2] == all[3]);
    for (uint32_t st = 0; st < n; ++st) {
      const WaitProfile& p = all[st];
      std::vector<TimeMs> at = {now - Min(30), now - 1, now, now + 1, until};
      for (TimeMs a : p.arrivals) at.insert(at.end(), {a - 1, a, a + 1});
      for (int v = 0; v <= 30; ++v) {
        const auto stops = db.VehicleStops(scenario, absl::StrCat("v", v));
        REQUIRE(stops.ok());
        for (const auto& [key, spec] : *stops) {
          if (spec.station == StationId(st)) at.insert(at.end(), {spec.arrival - 1, spec.arrival, spec.arrival + 1});
        }
      }
      for (int q = 0; q < 40; ++q) at.push_back(now + uniform(-Min(60), until - now));
      std::vector<EstimateQuery> queries;
      for (TimeMs t : at) {
        if (t <= until && t >= 0) queries.push_back({StationId(st), t});
      }
      std::vector<Estimate> want;
      for (size_t from = 0; from < queries.size(); from += 10'000) {
        std::vector<Estimate> part;
        const auto chunk =
            std::span<const EstimateQuery>(queries).subspan(from, std::min<size_t>(10'000, queries.size() - from));
        const absl::Status status = db.EstimateWaits(scenario, chunk, stats, now, &part);
        INFO(status);
        REQUIRE(status.ok());
        want.insert(want.end(), part.begin(), part.end());
      }
      for (size_t i = 0; i < queries.size(); ++i) {
        const TimeMs t = std::max(queries[i].arrival, now);
        const TimeMs start = p.StartTime(t);
        const bool in_service = start < kNever;
        if (in_service != want[i].in_service || (in_service && start != want[i].start)) {
          FAIL("step " << step << " station " << st << " stats " << stats << " t-now " << queries[i].arrival - now
                       << " until-now " << until - now << ": profile " << start << ", EstimateWaits " << want[i].start);
        }
        ++checked;
        if (!in_service) ++out_of_service;
        if (in_service && start > t) ++waited;
      }
    }
  }
  CHECK(checked > 50'000);
  CHECK(waited > checked / 20);
  CHECK(out_of_service > 0);
}

TEST_CASE("Database: wait profiles of idle stations, and bad profile requests", "[csdb][profile]") {
  Database db(Stations({2, 1}), nullptr, FixedClock());
  REQUIRE(db.Restore().ok());
  std::vector<WaitProfile> out;
  // Nothing known: free at every time.
  REQUIRE(db.EstimateWaitProfiles(kDefaultScenario, {}, true, kT0, kT0 + 48 * kMsPerHour, &out).ok());
  REQUIRE(out.size() == 2);
  CHECK(out[0] == WaitProfile{});
  CHECK(out[1] == WaitProfile{});
  const std::vector<StopSpec> plan = {{0, StationId(1), kT0 + Min(10), Min(30)}};
  AnnounceResult r;
  REQUIRE(db.AnnounceStops(kDefaultScenario, "car", "t", plan, false, std::nullopt, &r).ok());
  REQUIRE(db.EstimateWaitProfiles(kDefaultScenario, {}, false, kT0, kT0 + kMsPerHour, &out).ok());
  CHECK(out[1] == WaitProfile{true, 0, {kT0 + Min(10)}, {kT0 + Min(40)}});
  // Once now passes the stop, it is gone from the profile as from the estimates.
  REQUIRE(db.EstimateWaitProfiles(kDefaultScenario, {}, false, kT0 + Min(10), kT0 + kMsPerHour, &out).ok());
  CHECK(out[1] == WaitProfile{});
  CHECK(db.VehicleStops(kDefaultScenario, "car")->empty());

  const std::vector<StationId> unknown = {StationId(0), StationId(9)};
  absl::Status s = db.EstimateWaitProfiles(kDefaultScenario, unknown, false, kT0, kT0, &out);
  CHECK(s.code() == absl::StatusCode::kNotFound);
  CHECK_THAT(std::string(s.message()), Catch::Contains("stations[1]: station 9"));
  CHECK(db.EstimateWaitProfiles("nope", {}, false, kT0, kT0, &out).code() == absl::StatusCode::kNotFound);
  CHECK(db.EstimateWaitProfiles("Bad Name", {}, false, kT0, kT0, &out).code() == absl::StatusCode::kInvalidArgument);
  CHECK(db.EstimateWaitProfiles(kDefaultScenario, {}, false, kT0, kT0 + 7 * kMsPerDay, &out).ok());
  s = db.EstimateWaitProfiles(kDefaultScenario, {}, false, kT0, kT0 + 7 * kMsPerDay + 1, &out);
  CHECK(s.code() == absl::StatusCode::kInvalidArgument);
  CHECK_THAT(std::string(s.message()), Catch::Contains("until"));
  const std::vector<StationId> many(10'001, StationId(0));
  CHECK(db.EstimateWaitProfiles(kDefaultScenario, many, false, kT0, kT0, &out).code() ==
        absl::StatusCode::kInvalidArgument);
}

TEST_CASE("Database: a watcher hears of changes beyond its threshold only", "[csdb][watch]") {
  Database db(Stations({1}), nullptr, FixedClock());
  REQUIRE(db.Restore().ok());
  const std::vector<StopSpec> mine = {{0, StationId(0), kT0 + Min(60), Min(30)}};
  AnnounceResult r;
  REQUIRE(db.AnnounceStops(kDefaultScenario, "me", "t", mine, false, std::nullopt, &r).ok());
  std::vector<WaitChange> heard;
  auto handle =
      db.Watch(kDefaultScenario, "me", Min(5), false, std::nullopt, [&](const WaitChange& c) { heard.push_back(c); });
  REQUIRE(handle.ok());
  REQUIRE(heard.size() == 1);  // the current estimate first
  CHECK(heard[0].estimate.wait == 0);
  CHECK_FALSE(heard[0].previous_wait.has_value());
  // Someone arriving 20 min before me and charging 22 min: my wait becomes 2 min (below 5).
  std::vector<StopSpec> other = {{0, StationId(0), kT0 + Min(40), Min(22)}};
  REQUIRE(db.AnnounceStops(kDefaultScenario, "other", "t", other, false, std::nullopt, &r).ok());
  CHECK(heard.size() == 1);
  // ... charging 40 min instead: 20 min wait, told.
  other[0].duration = Min(40);
  REQUIRE(db.AnnounceStops(kDefaultScenario, "other", "t", other, false, std::nullopt, &r).ok());
  REQUIRE(heard.size() == 2);
  CHECK(heard[1].estimate.wait == Min(20));
  CHECK(*heard[1].previous_wait == 0);
  CHECK(heard[1].key.vehicle == "me");
  // A live status change counts too.
  const std::vector<PointUpdate> busy = {{0, PointStatus::kCharging, kT0 + Min(90)}};
  REQUIRE(db.ReportStatus(kDefaultScenario, 0, busy, std::nullopt).ok());
  REQUIRE(heard.size() == 3);
  CHECK(heard[2].estimate.wait == Min(70));
  db.Unwatch(*handle);
  REQUIRE(db.ReportStatus(kDefaultScenario, 0, {}, std::nullopt).ok());
  const std::vector<PointUpdate> freed = {{0, PointStatus::kAvailable, std::nullopt}};
  REQUIRE(db.ReportStatus(kDefaultScenario, 0, freed, std::nullopt).ok());
  CHECK(heard.size() == 3);
}

}  // namespace
}  // namespace evr::csdb

namespace evr::csdb {
namespace {

TEST_CASE("Database: watched stops that expire during a change are dropped, later ones reported", "[csdb][watch]") {
  Database db(Stations({1}), nullptr, FixedClock());
  REQUIRE(db.Restore().ok());
  const std::vector<StopSpec> mine = {{0, StationId(0), kT0 + Min(10), Min(2)},
                                      {1, StationId(0), kT0 + Min(15), Min(2)},
                                      {2, StationId(0), kT0 + Min(60), Min(30)}};
  AnnounceResult r;
  REQUIRE(db.AnnounceStops(kDefaultScenario, "me", "t", mine, false, std::nullopt, &r).ok());
  std::vector<WaitChange> heard;
  auto handle =
      db.Watch(kDefaultScenario, "me", 0, false, std::nullopt, [&](const WaitChange& c) { heard.push_back(c); });
  REQUIRE(handle.ok());
  CHECK(heard.size() == 3);
  heard.clear();
  // At +20 min my first two stops are past; another car arriving at +30 for 45 min delays the third.
  const std::vector<StopSpec> other = {{0, StationId(0), kT0 + Min(30), Min(45)}};
  REQUIRE(db.AnnounceStops(kDefaultScenario, "other", "t", other, false, kT0 + Min(20), &r).ok());
  REQUIRE(heard.size() == 1);
  CHECK(heard[0].key.index == 2);
  CHECK(heard[0].estimate.wait == Min(15));
  CHECK(db.VehicleStops(kDefaultScenario, "me")->size() == 1);
}

}  // namespace
}  // namespace evr::csdb
