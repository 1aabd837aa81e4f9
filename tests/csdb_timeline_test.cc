#include <random>

#include <catch2/catch.hpp>

#include "csdb/statistics.h"
#include "csdb/timeline.h"

namespace evr::csdb {
namespace {

// The paper's waiting-time estimation figure (section "Charging Station Database"), read in its
// drawing units. Its statistics example (25 % utilization, two points: a one-minute stop every
// two minutes) fixes the scale: T = 0.8 units = 2 min, so one unit is 2.5 minutes.
//
//   c1 |#####|p1 (2.0)...|     |p3 (1.8)....|       # = occupied now (c1 until 1.8, c2 until 3.0)
//   c2 |#########|p2 (2.6).........|
//      0    1.0 1.8 2.3 3.0 3.8 4.5 5.6 6.3         arrivals: p1 1.0, p2 2.3, p3 4.5
constexpr TimeMs kHour = 100 * kMsPerHour;  // t0: a whole hour, as the statistical stops count from it
constexpr TimeMs U(double units) { return kHour + static_cast<TimeMs>(units * 150'000 + 0.5); }
constexpr DurationMs D(double units) { return static_cast<DurationMs>(units * 150'000 + 0.5); }

Timeline PaperTimeline() {
  Timeline t(2);
  const std::vector<TimeMs> free_at = {U(1.8), U(3.0)};
  t.SetFreeTimes(free_at);
  t.Insert(U(1.0), 1, D(2.0));  // p1
  t.Insert(U(2.3), 2, D(2.6));  // p2
  t.Insert(U(4.5), 3, D(1.8));  // p3
  return t;
}

UtilizationBuckets QuarterUtilization() {
  UtilizationBuckets b;
  ApplyStatisticsRow({0, -1, HourOfDay(kHour), 0.25, 1}, 2, &b);
  return b;
}

TEST_CASE("Timeline: the paper's example without statistics (figure parts a and b)", "[timeline]") {
  const Timeline t = PaperTimeline();
  // (a) nothing planned before t0 + 0.5: the soonest point is c1 at 1.8.
  CHECK(t.StartTime(U(0.5)) == U(1.8));
  // (b) each planned stop starts where the figure draws it: p1 waits for c1, p2 for c2, p3 none.
  CHECK(t.StartTime(U(1.0)) == U(1.8));  // t_start^p1
  CHECK(t.StartTime(U(2.3)) == U(3.0));  // t_start^p2 (c1 is taken by p1 until 3.8)
  CHECK(t.StartTime(U(4.5)) == U(4.5));  // t_start^p3: c1 free since 3.8
  // c1 is busy with p3 until 6.3, c2 with p2 until 5.6.
  CHECK(t.StartTime(U(5.0)) == U(5.6));
  CHECK(t.StartTime(U(5.6)) == U(5.6));
}

TEST_CASE("Timeline: the paper's example with statistical stops (figure parts c and d)", "[timeline]") {
  const std::vector<Timeline::Stop> stats = StatisticStops(QuarterUtilization(), false, 2, kHour, kHour + kMsPerHour);
  // One every T = 0.8 units (2 min), in the middle of each period: 0.4, 1.2, 2.0, ... units.
  REQUIRE(stats.size() == 30);
  CHECK(stats[0].arrival == U(0.4));
  CHECK(stats[1].arrival == U(1.2));
  CHECK(stats[6].arrival == U(5.2));
  CHECK(stats[0].duration == D(0.4));  // one minute

  Timeline t = PaperTimeline();
  t.InsertMany(stats);
  // (c) the planned stops are pushed back by the orange ones: p1 starts at 2.2, p2 at 3.8, p3 at 5.4.
  CHECK(t.StartTime(U(1.0)) == U(2.2));
  CHECK(t.StartTime(U(2.3)) == U(3.8));
  CHECK(t.StartTime(U(4.5)) == U(5.4));
  // (d) the query arriving at 5.6 starts at 6.8 (c2, after the statistical stop 6.4..6.8): 1.2
  // units = 3 minutes of waiting.
  CHECK(t.StartTime(U(5.6)) == U(6.8));
  CHECK(t.StartTime(U(5.6)) - U(5.6) == 3 * kMsPerMinute);
}

TEST_CASE("Timeline: stops at or before now expire, and equal arrivals do not count", "[timeline]") {
  Timeline t = PaperTimeline();
  // A stop arriving exactly at the queried time is not before it.
  CHECK(t.StartTime(U(2.3)) == U(3.0));
  CHECK(t.ExpireThrough(U(1.0)) == 1);  // p1 is now part of the live state (or gone)
  CHECK(t.size() == 2);
  // Without p1, p2 arriving at 2.3 takes c1 (free since 1.8) until 4.9.
  CHECK(t.StartTime(U(2.4)) == U(3.0));
  CHECK(t.StartTime(U(4.5)) == U(4.5));  // c2 free since 3.0
  CHECK(t.StartTime(U(4.6)) == U(4.9));  // p3 took c2; c1 has p2 until 4.9
}

TEST_CASE("Timeline: out-of-service points and stations without points never start", "[timeline]") {
  Timeline none(0);
  none.Insert(1000, 1, 10);
  CHECK(none.StartTime(500) == kNever);
  Timeline broken(2);
  const std::vector<TimeMs> free_at = {kNever, 2000};
  broken.SetFreeTimes(free_at);
  broken.Insert(2500, 1, 1000);
  CHECK(broken.StartTime(1000) == 2000);
  CHECK(broken.StartTime(3000) == 3500);
  const std::vector<TimeMs> all_out = {kNever, kNever};
  broken.SetFreeTimes(all_out);
  CHECK(broken.StartTime(3000) == kNever);
}

// The incremental timeline against the paper's procedure re-run from scratch, over random
// sequences of inserts, erases, live updates and expiries.
TEST_CASE("Timeline: incremental updates equal a naive re-simulation on random inputs", "[timeline][random]") {
  std::mt19937_64 rng(20240521);
  auto uniform = [&](int64_t lo, int64_t hi) { return std::uniform_int_distribution<int64_t>(lo, hi)(rng); };
  int checked = 0;
  for (int round = 0; round < 400; ++round) {
    const uint32_t points = static_cast<uint32_t>(uniform(0, 5));
    const int64_t span = uniform(10, 2000);  // small spans give many ties and collisions
    Timeline t(points);
    std::vector<TimeMs> free_at(points, 0);
    std::vector<Timeline::Stop> stops;
    TimeMs now = 0;
    uint64_t order = 1;
    for (int op = 0; op < 60; ++op) {
      const int64_t kind = uniform(0, 9);
      if (kind <= 4 || stops.empty()) {
        const Timeline::Stop s{now + uniform(1, span), order++, uniform(0, span / 4 + 1)};
        stops.push_back(s);
        t.Insert(s.arrival, s.order, s.duration);
      } else if (kind <= 6) {
        const size_t i = static_cast<size_t>(uniform(0, static_cast<int64_t>(stops.size()) - 1));
        REQUIRE(t.Erase(stops[i].arrival, stops[i].order));
        stops.erase(stops.begin() + static_cast<std::ptrdiff_t>(i));
      } else if (kind == 7 && points > 0) {
        for (TimeMs& f : free_at) {
          const int64_t r = uniform(0, 9);
          f = r == 0 ? kNever : r <= 3 ? 0 : now + uniform(0, span / 2);
        }
        t.SetFreeTimes(free_at);
      } else if (kind == 8) {
        std::vector<Timeline::Stop> many;
        for (int k = 0; k < 5; ++k) many.push_back({now + uniform(1, span), order++, uniform(0, span / 4 + 1)});
        stops.insert(stops.end(), many.begin(), many.end());
        t.InsertMany(many);
      } else {
        now += uniform(0, span / 5);
        t.ExpireThrough(now);
        std::erase_if(stops, [now](const Timeline::Stop& s) { return s.arrival <= now; });
      }
      REQUIRE(t.size() == stops.size());
      for (int q = 0; q < 8; ++q) {
        const TimeMs at = now + uniform(0, span + span / 2);
        const TimeMs expected = ReferenceStartTime(free_at, stops, now, at);
        const TimeMs got = t.StartTime(at);
        if (got != expected) {
          FAIL("round " << round << " op " << op << " points " << points << " query " << at << ": timeline " << got
                        << ", reference " << expected);
        }
        ++checked;
      }
    }
  }
  CHECK(checked == 400 * 60 * 8);
}

// A profile is StartTime in another form: equal at every time up to its `until`, in particular at
// and next to every arrival, with ties, live status and out-of-service points.
TEST_CASE("Timeline: a wait profile evaluates to StartTime at every time up to its end",
          "[timeline][random][profile]") {
  std::mt19937_64 rng(4711);
  auto uniform = [&](int64_t lo, int64_t hi) { return std::uniform_int_distribution<int64_t>(lo, hi)(rng); };
  int checked = 0, waits = 0;
  size_t kept = 0, stops_seen = 0;
  for (int round = 0; round < 300; ++round) {
    const uint32_t points = static_cast<uint32_t>(uniform(0, 4));
    const int64_t span = uniform(10, 3000);
    Timeline t(points);
    std::vector<TimeMs> free_at(points, 0);
    for (TimeMs& f : free_at) {
      const int64_t r = uniform(0, 9);
      f = r == 0 ? kNever : r <= 4 ? 0 : uniform(0, span / 2);
    }
    t.SetFreeTimes(free_at);
    std::vector<TimeMs> arrivals;
    const int64_t count = uniform(0, 80);
    for (int64_t k = 0; k < count; ++k) {
      const TimeMs a = uniform(1, span);
      t.Insert(a, static_cast<uint64_t>(k + 1), uniform(0, span / 8 + 1));
      arrivals.push_back(a);
    }
    const TimeMs until = uniform(0, span + 10);
    const WaitProfile p = t.Profile(until);
    stops_seen += t.size();
    kept += p.arrivals.size();
    REQUIRE(p.arrivals.size() == p.starts.size());
    CHECK(std::adjacent_find(p.arrivals.begin(), p.arrivals.end(), std::greater_equal<>()) == p.arrivals.end());
    CHECK(std::adjacent_find(p.starts.begin(), p.starts.end(), std::greater_equal<>()) == p.starts.end());
    CHECK(p.in_service == (t.StartTime(0) < kNever));
    std::vector<TimeMs> at;
    for (TimeMs a : arrivals) at.insert(at.end(), {a - 1, a, a + 1});
    for (int q = 0; q < 50; ++q) at.push_back(uniform(0, until));
    at.push_back(until);
    for (TimeMs x : at) {
      if (x < 0 || x > until) continue;
      const TimeMs want = t.StartTime(x);
      if (p.StartTime(x) != want) {
        FAIL("round " << round << " points " << points << " t " << x << ": profile " << p.StartTime(x) << ", timeline "
                      << want);
      }
      ++checked;
      if (want < kNever && want > x) ++waits;
    }
  }
  CHECK(checked > 300 * 50);
  CHECK(waits > checked / 10);
  CHECK(kept < stops_seen / 2);  // the compression leaves most breakpoints out
}

TEST_CASE("Timeline: profiles of stations without points, out of service, idle or free", "[timeline][profile]") {
  Timeline none(0);
  none.Insert(1000, 1, 10);
  CHECK_FALSE(none.Profile(5000).in_service);
  CHECK(none.Profile(5000).StartTime(10) == kNever);
  Timeline out(2);
  const std::vector<TimeMs> all_out = {kNever, kNever};
  out.SetFreeTimes(all_out);
  out.Insert(1000, 1, 10);
  const WaitProfile po = out.Profile(5000);
  CHECK_FALSE(po.in_service);
  CHECK(po.arrivals.empty());
  CHECK(po.StartTime(2000) == kNever);
  // Idle: no breakpoints at all; busy now: only the initial value.
  Timeline idle(3);
  CHECK(idle.Profile(5000) == WaitProfile{true, 0, {}, {}});
  Timeline busy(1);
  const std::vector<TimeMs> until_800 = {800};
  busy.SetFreeTimes(until_800);
  CHECK(busy.Profile(5000) == WaitProfile{true, 800, {}, {}});
  // One point, busy until 800: a stop at 1000 for 500 keeps it until 1500; one at 1200 waits
  // until 1500 and keeps it until 1800; one at 3000 finds it free but keeps it until 3100. Stops
  // at or after `until` are left out.
  busy.Insert(1000, 1, 500);
  busy.Insert(1200, 2, 300);
  busy.Insert(3000, 3, 100);
  busy.Insert(4000, 4, 100);
  CHECK(busy.Profile(4000) == WaitProfile{true, 800, {1000, 1200, 3000}, {1500, 1800, 3100}});
  CHECK(busy.Profile(1200) == WaitProfile{true, 800, {1000}, {1500}});
  CHECK(busy.Profile(4001).arrivals.size() == 4);
  CHECK(busy.Profile(4001).StartTime(4001) == 4100);
  CHECK(busy.Profile(4000).StartTime(700) == 800);
  CHECK(busy.Profile(4000).StartTime(1000) == 1000);
  CHECK(busy.Profile(4000).StartTime(1001) == 1500);
  CHECK(busy.Profile(4000).StartTime(1201) == 1800);
  CHECK(busy.Profile(4000).StartTime(3050) == 3100);
  // Two points: one stop leaves a point free (left out); the second fills both until 1500 (kept);
  // a third at the same arrival as the second replaces it.
  Timeline two(2);
  two.Insert(1000, 1, 500);
  CHECK(two.Profile(5000) == WaitProfile{true, 0, {}, {}});
  two.Insert(1100, 2, 900);
  CHECK(two.Profile(5000) == WaitProfile{true, 0, {1100}, {1500}});
  two.Insert(1100, 3, 100);
  CHECK(two.Profile(5000) == WaitProfile{true, 0, {1100}, {1600}});
  CHECK(two.Profile(5000).StartTime(1101) == two.StartTime(1101));
}

TEST_CASE("Timeline: EraseOrdersBelow removes statistical stops only", "[timeline]") {
  Timeline t = PaperTimeline();
  const TimeMs before = t.StartTime(U(5.6));
  t.InsertMany(StatisticStops(QuarterUtilization(), false, 2, kHour, kHour + kMsPerHour));
  CHECK(t.StartTime(U(5.6)) != before);
  t.EraseOrdersBelow(1);
  CHECK(t.size() == 3);
  CHECK(t.StartTime(U(5.6)) == before);
}

}  // namespace
}  // namespace evr::csdb
