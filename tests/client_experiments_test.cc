// evr-experiments' library: config parsing, grid expansion, the process runner (with a fake
// evr-fleet shell script), aggregation over seeds and the report with its five figures, all on
// synthetic run directories whose right numbers are known by hand.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <catch2/catch.hpp>
#include <sys/stat.h>
#include <unistd.h>

#include "client/experiments_config.h"
#include "client/experiments_figures.h"
#include "client/experiments_grid.h"
#include "client/experiments_json.h"
#include "client/experiments_report.h"
#include "client/experiments_results.h"

namespace fs = std::filesystem;

namespace {

struct TempDir {
  fs::path path;
  TempDir() {
    std::string pattern = (fs::temp_directory_path() / "evr-experiments-XXXXXX").string();
    REQUIRE(mkdtemp(pattern.data()) != nullptr);
    path = pattern;
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

std::string Slurp(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void Spit(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

// One synthetic evr-fleet output directory.
struct FakeRun {
  std::string strategy = "adaptive";
  double penetration = 0;
  int seed = 1;
  bool statistics = false;
  double waiting[4] = {0, 0, 0, 0};  // per level, s
  double vehicles[4] = {10, 0, 0, 0};
  double driving = 18000, charging = 3600, waiting_all = 7200;
  // station -> utilization at hours 14..18 (index 0 = hour 14)
  std::map<std::string, std::vector<double>> hourly = {{"stations/0", {0, 0.5, 0.5, 0.5, 0}}};
  // station -> {cars, their mean wait in s, max kW}, all in hour 12; stations not here charge none.
  std::map<std::string, std::array<double, 3>> day;
  bool max_kw_column = true;  // false: a stations_hourly.csv from before the column
  double p50 = 1, p99 = 5;
  double wall_ms = 2, cpu_ms = 1;
};

void WriteFakeRun(const fs::path& dir, const FakeRun& r) {
  std::ostringstream j;
  j << "{\"vehicles\":" << (r.vehicles[0] + r.vehicles[1] + r.vehicles[2] + r.vehicles[3])
    << ",\"penetration\":" << r.penetration << ",\"strategy\":\"" << r.strategy << "\",\"seed\":" << r.seed
    << ",\"statistics\":" << (r.statistics ? "true" : "false") << ",\"distance_km\":500,\"wall_s\":3"
    << ",\"cpu_s\":1,\"wall_ms_per_vehicle\":" << r.wall_ms << ",\"cpu_ms_per_vehicle\":" << r.cpu_ms
    << ",\"unreachable\":0,\"failed\":0,\"mean_waiting_s\":" << r.waiting_all << ",\"mean_driving_s\":" << r.driving
    << ",\"mean_charging_s\":" << r.charging << ",\"mean_total_s\":" << (r.driving + r.charging + r.waiting_all)
    << ",\"by_level\":{";
  for (int l = 0; l < 4; ++l) {
    if (l > 0) j << ',';
    j << "\"" << l << "\":{\"vehicles\":" << r.vehicles[l] << ",\"mean_waiting_s\":" << r.waiting[l]
      << ",\"mean_driving_s\":" << r.driving << ",\"mean_charging_s\":" << r.charging
      << ",\"mean_total_s\":" << (r.driving + r.charging + r.waiting[l]) << "}";
  }
  j << "}}\n";
  Spit(dir / "summary.json", j.str());
  std::ostringstream h;
  h << "station,hour,utilization,charge_points,sessions,mean_wait_s" << (r.max_kw_column ? ",max_kw\n" : "\n");
  for (const auto& [station, u] : r.hourly) {
    const auto d = r.day.find(station);
    for (int hour = 0; hour < 24; ++hour) {
      const double v = hour >= 14 && hour <= 18 ? u[static_cast<size_t>(hour - 14)] : 0.0;
      const bool charges = hour == 12 && d != r.day.end();
      h << station << ',' << hour << ',' << v << ",2," << (charges ? d->second[0] : 0) << ','
        << (charges ? d->second[1] : 0);
      if (r.max_kw_column) h << ',' << (d != r.day.end() ? d->second[2] : 50);
      h << '\n';
    }
  }
  Spit(dir / "stations_hourly.csv", h.str());
  std::ostringstream l;
  l << "method,calls,errors,p50_ms,p90_ms,p99_ms,max_ms,mean_ms\n"
    << "PlanChargingRoute,100,1," << r.p50 << ",3," << r.p99 << ",9,2\n";
  Spit(dir / "rpc_latency.csv", l.str());
  Spit(dir / "statistics.csv", "station,weekday,hour,utilization\nstations/0,0,15,0.5\n");
}

std::string Name(const FakeRun& r) { return evr::RunName(r.strategy, r.penetration, r.seed, r.statistics); }

}  // namespace

TEST_CASE("JSON: summary-like documents parse, broken ones name the offset", "[experiments]") {
  auto v = evr::ParseJson(R"({"a": 1.5, "b": {"c": [true, null, "x\"y"]}, "d": false, "e": -2e3})");
  REQUIRE(v.ok());
  CHECK(v->NumberOr("a", 0) == 1.5);
  CHECK(v->NumberOr("e", 0) == -2000);
  CHECK(v->NumberOr("d", 7) == 0);
  CHECK(v->NumberOr("missing", 7) == 7);
  const evr::JsonValue* c = v->Find("b")->Find("c");
  REQUIRE(c != nullptr);
  REQUIRE(c->array.size() == 3);
  CHECK(c->array[2].string == "x\"y");
  auto bad = evr::ParseJson(R"({"a": 1,})");
  REQUIRE_FALSE(bad.ok());
  CHECK(std::string(bad.status().message()).find("at byte") != std::string::npos);
  CHECK_FALSE(evr::ParseJson("{\"a\": 1} x").ok());
  CHECK_FALSE(evr::ParseJson("[1, 2").ok());
  CHECK_FALSE(evr::ParseJson(std::string(1000, '[')).ok());  // depth limit, no stack overflow
  auto nan = evr::ParseJson(R"({"mean_waiting_s": NaN, "x": -inf, "y": 2})");
  REQUIRE(nan.ok());
  CHECK(nan->NumberOr("mean_waiting_s", -1) == -1);  // absent, not a number
  CHECK(nan->NumberOr("y", 0) == 2);
}

TEST_CASE("config: keys, lists, percentages, booleans; errors name the line", "[experiments]") {
  evr::ExperimentConfig c;
  REQUIRE(evr::ParseConfig("# grid\nrouter = localhost:1\ncsdb=localhost:2  # trailing comment\n\n"
                           "vehicles = 200\npenetrations = 0, 50%, 1\nseeds = 3\nstrategies = adaptive,economic\n"
                           "statistics-experiment = no\njobs = 2\nfleet_args = --concurrency 4\n",
                           c)
              .ok());
  CHECK(c.router == "localhost:1");
  CHECK(c.csdb == "localhost:2");
  CHECK(c.vehicles == 200);
  CHECK(c.penetrations == std::vector<double>{0, 0.5, 1});
  CHECK(c.seeds == 3);
  CHECK(c.strategies == std::vector<std::string>{"adaptive", "economic"});
  CHECK_FALSE(c.statistics_experiment);
  CHECK(c.jobs == 2);
  CHECK(c.fleet_args == std::vector<std::string>{"--concurrency", "4"});

  auto error = [](const std::string& text) {
    evr::ExperimentConfig x;
    return std::string(evr::ParseConfig(text, x).message());
  };
  CHECK(error("vehicles = 5\n\nvehicle = 3\n") == "line 3: unknown key 'vehicle'");
  CHECK(error("penetrations = 0,1.5\n").find("line 1: penetration '1.5' is outside") == 0);
  CHECK(error("seeds = 0\n").find("line 1:") == 0);
  CHECK(error("jobs = two\n").find("line 1:") == 0);
  CHECK(error("router localhost\n").find("line 1: expected 'key = value'") == 0);
  CHECK(error("strategies = adaptive,greedy\n").find("unknown strategy 'greedy'") != std::string::npos);
  CHECK(error("penetrations = 0,,1\n").find("empty list item") != std::string::npos);
  CHECK(error("scenario_prefix = My.Grid\n").find("line 1: scenario_prefix 'My.Grid' must be") == 0);
  CHECK(error("network = europe\n").find("line 1: network 'europe' is neither") == 0);
  CHECK(error("trip_ends = towns\n").find("line 1: trip_ends 'towns' is neither") == 0);

  // The Germany-like network's keys; population trip ends need a places file.
  evr::ExperimentConfig de;
  REQUIRE(evr::ParseConfig("network = germany-like\ntrip_ends = population\n", de).ok());
  CHECK(de.network == "germany-like");
  CHECK(evr::ValidateConfig(de, false).message() == "trip_ends = population and places = FILE go together");
  REQUIRE(evr::SetConfigValue(de, "places", "/data/towns.csv").ok());
  CHECK(evr::ValidateConfig(de, false).ok());

  evr::ExperimentConfig none;
  CHECK_FALSE(evr::ValidateConfig(none, true).ok());  // no addresses
  CHECK(evr::ValidateConfig(none, false).ok());
}

TEST_CASE("grid: the paper's grid expands to each run once, sources first", "[experiments]") {
  evr::ExperimentConfig c;
  c.seeds = 2;
  auto runs = evr::ExpandGrid(c);
  REQUIRE(runs.ok());
  // 11 penetrations x 2 seeds without statistics, the 10 above 0 % with statistics, and 5
  // strategies besides adaptive at 50 % with statistics (adaptive-p050-sN-stats is experiment 2's).
  CHECK(runs->size() == 22 + 20 + 10);
  std::map<std::string, size_t> index;
  for (size_t i = 0; i < runs->size(); ++i) {
    const evr::RunSpec& r = (*runs)[i];
    CHECK(index.emplace(r.name, i).second);  // unique names
  }
  REQUIRE(index.count("adaptive-p000-s1") == 1);
  REQUIRE(index.count("adaptive-p100-s2-stats") == 1);
  REQUIRE(index.count("economic-p050-s2-stats") == 1);
  CHECK(index.count("economic-p050-s2") == 0);
  CHECK(index.count("adaptive-p000-s1-stats") == 0);
  for (const evr::RunSpec& r : *runs) {
    if (!r.statistics) continue;
    CHECK(r.statistics_source == evr::RunName("adaptive", r.penetration, r.seed, false));
    REQUIRE(index.count(r.statistics_source) == 1);
    CHECK(index[r.statistics_source] < index[r.name]);
  }
  const evr::RunSpec& eco = (*runs)[index["economic-p050-s2-stats"]];
  CHECK(eco.strategy == "economic");
  CHECK(eco.seed == 2);
  CHECK(eco.penetration == 0.5);

  c.strategy_statistics = false;
  c.statistics_experiment = false;
  c.penetrations = {0.3};
  c.strategy_penetrations = {0.3, 0.7};
  auto plain = evr::ExpandGrid(c);
  REQUIRE(plain.ok());
  // adaptive-p030 is shared by experiments 1 and 3: 2 seeds x (1 + 6 + 5) runs.
  CHECK(plain->size() == 2 * 12);
  for (const evr::RunSpec& r : *plain) CHECK_FALSE(r.statistics);

  CHECK(evr::RunName("charge-80", 0.125, 7, true) == "charge-80-p012_5-s7-stats");

  // Every run's CSDB scenario is a name the CSDB accepts: 1..63 of a-z, 0-9, '-', '_'.
  evr::ExperimentConfig odd;
  odd.seeds = 12;
  odd.penetrations = {0.125, 1.0};
  odd.strategy_penetrations = {0.125};
  auto odd_runs = evr::ExpandGrid(odd);
  REQUIRE(odd_runs.ok());
  for (const evr::RunSpec& r : *odd_runs) {
    const std::vector<std::string> argv = evr::FleetCommand(r, odd, "/tmp/o");
    const auto at = std::find(argv.begin(), argv.end(), "--scenario");
    REQUIRE(at + 1 < argv.end());
    const std::string& scenario = *(at + 1);
    INFO(scenario);
    CHECK(scenario.size() <= 63);
    CHECK(scenario.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789-_") == std::string::npos);
  }
}

TEST_CASE("grid: the evr-fleet command line of a run", "[experiments]") {
  evr::ExperimentConfig c;
  c.fleet = "/bin/fleet";
  c.router = "r:1";
  c.csdb = "c:2";
  c.vehicles = 42;
  c.fleet_args = {"--concurrency", "3"};
  const evr::RunSpec spec{"min-charge-p050-s3-stats", "min-charge", 0.5, 3, true, "adaptive-p050-s3"};
  const std::vector<std::string> argv = evr::FleetCommand(spec, c, "/tmp/out");
  auto after = [&](const std::string& flag) {
    for (size_t i = 0; i + 1 < argv.size(); ++i) {
      if (argv[i] == flag) return argv[i + 1];
    }
    return std::string("<absent>");
  };
  CHECK(argv.front() == "/bin/fleet");
  CHECK(after("--router") == "r:1");
  CHECK(after("--csdb") == "c:2");
  CHECK(after("--vehicles") == "42");
  CHECK(after("--penetration") == "0.5");
  CHECK(after("--strategy") == "min-charge");
  CHECK(after("--seed") == "3");
  CHECK(after("--scenario") == "exp-min-charge-p050-s3-stats");
  CHECK(after("--statistics") == "/tmp/out/runs/adaptive-p050-s3/statistics.csv");
  CHECK(after("--out") == "/tmp/out/runs/min-charge-p050-s3-stats");
  CHECK(after("--trip-ends") == "<absent>");  // uniform: evr-fleet's default
  CHECK(argv.back() == "3");
  c.trip_ends = "population";
  c.places = "/data/towns.csv";
  const std::vector<std::string> weighted = evr::FleetCommand(spec, c, "/tmp/out");
  const auto at = std::find(weighted.begin(), weighted.end(), "--trip-ends");
  REQUIRE(weighted.end() - at >= 4);
  CHECK(std::vector<std::string>(at, at + 4) ==
        std::vector<std::string>{"--trip-ends", "population", "--places", "/data/towns.csv"});
}

namespace {

// A stand-in for evr-fleet: writes a summary.json for its --out, appends its run to calls.txt,
// refuses a --statistics file that does not exist yet (so ordering mistakes fail the run), and
// fails for seed 2 at 50 %.
void WriteFakeFleet(const fs::path& path, const fs::path& calls) {
  Spit(path,
       "#!/bin/sh\nout=; stats=; pen=; seed=; strategy=\n"
       "while [ $# -gt 0 ]; do case $1 in --out) out=$2; shift;; --statistics) stats=$2; shift;;\n"
       "  --penetration) pen=$2; shift;; --seed) seed=$2; shift;; --strategy) strategy=$2; shift;; esac; shift; done\n"
       "echo \"$(basename \"$out\")\" >> '" +
           calls.string() +
           "'\n"
           "if [ -n \"$stats\" ] && [ ! -f \"$stats\" ]; then echo \"no $stats\" >&2; exit 4; fi\n"
           "if [ \"$pen\" = 0.5 ] && [ \"$seed\" = 2 ]; then echo boom >&2; exit 1; fi\n"
           "mkdir -p \"$out\"\n"
           "echo 'station,weekday,hour,utilization' > \"$out/statistics.csv\"\n"
           "st=false; [ -n \"$stats\" ] && st=true\n"
           "echo "
           "\"{\\\"penetration\\\":$pen,\\\"seed\\\":$seed,\\\"strategy\\\":\\\"$strategy\\\",\\\"statistics\\\":$st,"
           "\\\"vehicles\\\":4,\\\"mean_waiting_s\\\":60}\" > \"$out/summary.json\"\n");
  fs::permissions(path, fs::perms::owner_all);
}

std::vector<std::string> Lines(const fs::path& p) {
  std::vector<std::string> out;
  std::ifstream in(p);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

}  // namespace

TEST_CASE("grid runner: parallel runs, a failure is reported not fatal, resume skips done runs", "[experiments]") {
  TempDir tmp;
  const fs::path out = tmp.path / "out";
  evr::ExperimentConfig c;
  c.fleet = (tmp.path / "fake-fleet").string();
  WriteFakeFleet(c.fleet, tmp.path / "calls.txt");
  c.router = "r";
  c.csdb = "c";
  c.seeds = 2;
  c.penetrations = {0, 0.5};
  c.strategies = {"adaptive", "economic"};
  c.strategy_penetrations = {0.5};
  c.jobs = 3;
  auto runs = evr::ExpandGrid(c);
  REQUIRE(runs.ok());
  // Without statistics: p000-s1, p050-s1, p000-s2, p050-s2; with: p050-s{1,2} and
  // economic-p050-s{1,2}-stats.
  REQUIRE(runs->size() == 8);

  std::vector<evr::GridProgress> seen;
  auto outcome = evr::RunGrid(*runs, c, out.string(), [&](const evr::GridProgress& p) { seen.push_back(p); });
  REQUIRE(outcome.ok());
  // p050-s2 fails (exit 1), and so do the two runs that read its statistics.
  CHECK(outcome->succeeded == 5);
  REQUIRE(outcome->failed.size() == 3);
  std::map<std::string, std::string> failed(outcome->failed.begin(), outcome->failed.end());
  CHECK(failed["adaptive-p050-s2"].find("exited with status 1") != std::string::npos);
  CHECK(failed["adaptive-p050-s2-stats"].find("statistics source adaptive-p050-s2 failed") != std::string::npos);
  CHECK(failed.count("economic-p050-s2-stats") == 1);
  CHECK(Slurp(out / "runs" / "adaptive-p050-s2" / "fleet.log").find("boom") != std::string::npos);
  CHECK(fs::exists(out / "runs" / "adaptive-p050-s2" / "failed.txt"));
  CHECK(fs::exists(out / "runs" / "economic-p050-s1-stats" / "summary.json"));
  // The fake refuses missing statistics: no run was started before its source finished.
  CHECK(Lines(tmp.path / "calls.txt").size() == 6);  // the two dependants never started
  REQUIRE_FALSE(seen.empty());
  CHECK(seen.back().done == 8);
  CHECK(seen.back().failed == 3);
  CHECK(seen.back().eta_s == Approx(0).margin(1e-9));
  CHECK(fs::exists(out / "grid.txt"));

  // Resume: only the three failed runs are tried again (and fail again).
  fs::remove(tmp.path / "calls.txt");
  auto again = evr::RunGrid(*runs, c, out.string(), nullptr);
  REQUIRE(again.ok());
  CHECK(again->skipped == 5);
  CHECK(again->succeeded == 0);
  CHECK(again->failed.size() == 3);
  CHECK(Lines(tmp.path / "calls.txt") == std::vector<std::string>{"adaptive-p050-s2"});

  // The report lists the failures and still draws the finished runs.
  auto results = evr::LoadResults(out.string());
  REQUIRE(results.ok());
  CHECK(results->size() == 8);
  evr::ReportOptions options;
  options.gnuplot = "/nonexistent/gnuplot";
  auto report = evr::WriteReport(*results, out.string(), options);
  REQUIRE(report.ok());
  CHECK(report->runs_failed == 3);
  const std::string md = Slurp(out / "report.md");
  CHECK(md.find("| adaptive-p050-s2 | evr-fleet exited with status 1") != std::string::npos);
  CHECK(md.find("| economic-p050-s2-stats | its statistics source") != std::string::npos);

  // A missing fleet binary is an error before anything starts.
  fs::remove_all(out);
  c.fleet = (tmp.path / "no-such-fleet").string();
  CHECK_FALSE(evr::RunGrid(*runs, c, out.string(), nullptr).ok());
}

TEST_CASE("aggregation: means over seeds per level, peak-hour utilization, statistics", "[experiments]") {
  TempDir tmp;
  FakeRun a;
  a.penetration = 0.1;
  a.seed = 1;
  a.vehicles[0] = 9;
  a.vehicles[3] = 1;
  a.waiting[0] = 3600;
  a.waiting[3] = 600;
  a.hourly = {{"stations/0", {1.0, 0.3, 0.6, 0.9, 1.0}}, {"stations/1", {0, 0.1, 0.1, 0.1, 0}}};
  FakeRun b = a;
  b.seed = 2;
  b.waiting[0] = 7200;
  b.vehicles[3] = 0;  // no level-3 vehicle in this seed: it must not count as 0 s waiting
  b.waiting[3] = 0;
  a.day = {{"stations/0", {10, 600, 150}}, {"stations/1", {2, 60, 50}}};
  b.hourly = {{"stations/0", {0, 0.0, 0.0, 0.0, 0}}};  // stations/1 absent: idle
  b.day = {{"stations/0", {4, 300, 150}}};
  FakeRun s = a;
  s.statistics = true;
  s.waiting[3] = 300;
  for (const FakeRun& r : {a, b, s}) WriteFakeRun(tmp.path / "runs" / Name(r), r);

  auto results = evr::LoadResults(tmp.path.string());
  REQUIRE(results.ok());
  REQUIRE(results->size() == 3);
  for (const evr::RunResult& r : *results) CHECK(r.ok);
  const evr::RunResult* first = evr::SelectRuns(*results, "adaptive", 0.1, false).front();
  CHECK(first->peak_utilization.at("stations/0") == Approx(0.6));  // hours 15, 16, 17 only
  CHECK(first->rpc.at(0).method == "PlanChargingRoute");

  const evr::ReportData d = evr::BuildReportData(*results, {0.1});
  REQUIRE(d.levels.size() == 1);
  const evr::LevelPoint& p = d.levels[0];
  CHECK(p.waiting[0].n == 2);
  CHECK(p.waiting[0].mean == Approx(5400));
  CHECK(p.waiting[0].sd == Approx(std::sqrt(2 * 1800.0 * 1800.0)));
  CHECK(p.waiting[0].min == 3600);
  CHECK(p.waiting[0].max == 7200);
  CHECK(p.waiting[3].n == 1);
  CHECK(p.waiting[3].mean == Approx(600));
  CHECK(p.waiting[1].n == 0);
  CHECK(p.total.mean == Approx(18000 + 3600 + 7200));

  REQUIRE(d.utilization.size() == 1);
  const auto& curve = d.utilization[0].stations;
  REQUIRE(curve.size() == 2);
  CHECK(curve[0].first == "stations/0");
  CHECK(curve[0].second == Approx((0.6 + 0.0) / 2));
  CHECK(curve[1].second == Approx((0.1 + 0.0) / 2));
  // The waiting per station and day, over both seeds: stations/0 (10 cars x 600 s + 4 x 300 s) / 2.
  const auto& waiting = d.utilization[0].waiting;
  REQUIRE(waiting.size() == 2);
  CHECK(waiting[0].station == "stations/0");
  CHECK(waiting[0].day.sessions == Approx(7));
  CHECK(waiting[0].day.waiting_s == Approx(3600));
  CHECK(waiting[0].day.max_kw == 150);
  CHECK(waiting[0].day.points == 2);
  CHECK(waiting[1].station == "stations/1");
  CHECK(waiting[1].day.sessions == Approx(1));  // one seed's 2 cars over 2 seeds
  CHECK(waiting[1].day.waiting_s == Approx(60));

  REQUIRE(d.statistics.size() == 1);
  CHECK(d.statistics[0].with.mean == Approx(300));
  CHECK(d.statistics[0].without.mean == Approx(600));  // seed 2 has no L3 vehicle
  CHECK(d.strategies.empty());
}

namespace {

// A full synthetic grid: penetrations 0, 10, 50, 100 % x 2 seeds, statistics at 10/50/100 %,
// the six strategies at 50 % with statistics. Waiting falls linearly with penetration.
void WriteGrid(const fs::path& out) {
  for (int seed = 1; seed <= 2; ++seed) {
    for (double p : {0.0, 0.1, 0.5, 1.0}) {
      for (bool stats : {false, true}) {
        if (stats && p == 0.0) continue;
        FakeRun r;
        r.penetration = p;
        r.seed = seed;
        r.statistics = stats;
        const double share = p / 3;
        r.vehicles[0] = 30 * (1 - p);
        for (int l = 1; l < 4; ++l) r.vehicles[l] = 30 * share;
        for (int l = 0; l < 4; ++l) r.waiting[l] = (1 - p) * 20000 + 1000 * (4 - l) + seed * 10 - (stats ? 500 : 0);
        r.waiting_all = (1 - p) * 20000 + 1000 + seed * 10;
        r.hourly = {{"stations/0", {0, p, p, p, 0}}, {"stations/1", {0, 1 - p, 1 - p, 1 - p, 0}}};
        r.day = {{"stations/0", {10, 600 * (1 - p), 150}}, {"stations/1", {20, 60, 50}}};
        WriteFakeRun(out / "runs" / Name(r), r);
      }
    }
    int k = 0;
    for (const char* strategy : {"min-charge", "charge-80", "full-charge", "fastest", "economic"}) {
      FakeRun r;
      r.strategy = strategy;
      r.penetration = 0.5;
      r.seed = seed;
      r.statistics = true;
      r.waiting_all = 0.5 * 20000 + 1000 + seed * 10;  // as adaptive at 50 %
      r.driving = 18000 + 600.0 * ++k;                 // economic is the slowest in total
      WriteFakeRun(out / "runs" / Name(r), r);
    }
  }
}

}  // namespace

TEST_CASE("report: all five figures and the tables, next to the paper's numbers", "[experiments]") {
  TempDir tmp;
  WriteGrid(tmp.path);
  auto results = evr::LoadResults(tmp.path.string());
  REQUIRE(results.ok());
  REQUIRE(results->size() == 2 * (4 + 3 + 5));
  evr::ReportOptions options;
  auto outcome = evr::WriteReport(*results, tmp.path.string(), options);
  REQUIRE(outcome.ok());
  CHECK(outcome->runs_failed == 0);
  REQUIRE(outcome->figures.size() == 5);
  const bool have_gnuplot = !evr::FindExecutable("gnuplot").empty();
  if (!have_gnuplot) WARN("gnuplot not installed: SVGs not checked");
  for (const evr::Figure& f : outcome->figures) {
    INFO(f.stem << ": " << f.problem);
    CHECK(f.has_data);
    CHECK(fs::exists(tmp.path / (f.stem + ".gp")));
    CHECK(fs::exists(tmp.path / (f.stem + ".dat")));
    if (have_gnuplot) {
      CHECK(f.rendered);
      // The checker itself can fail: a series that is not in the file is caught.
      CHECK(evr::CheckSvg((tmp.path / (f.stem + ".svg")).string(), {"Level 9"}).find("lacks") != std::string::npos);
    }
  }
  // Figure 1's data: the 10 % row, level 0 = mean of (0.9*20000 + 4000 + 10, ... + 20) s in hours.
  const std::string fig1 = Slurp(tmp.path / "fig1_waiting_by_level.dat");
  const double l0_at_10 = (0.9 * 20000 + 4000 + 15) / 3600.0;
  char expect[64];
  std::snprintf(expect, sizeof expect, "\n10 %.4f ", l0_at_10);
  CHECK(fig1.find(expect) != std::string::npos);
  // At 100 % there is no level-0 vehicle: gnuplot's missing value, not 0.
  CHECK(fig1.find("\n100 ? ? ? ? ") != std::string::npos);
  const std::string fig3 = Slurp(tmp.path / "fig3_peak_utilization.dat");
  CHECK(fig3.find("\n1 1.00000 0.50000 1.00000\n") != std::string::npos);  // busiest station at 0/50/100 %
  const std::string fig5 = Slurp(tmp.path / "fig5_strategies.dat");
  CHECK(fig5.find("\"economic 50% +stats\"") != std::string::npos);

  const std::string md = Slurp(tmp.path / "report.md");
  for (int n = 1; n <= 5; ++n) CHECK(md.find("## Figure " + std::to_string(n)) != std::string::npos);
  if (have_gnuplot)
    CHECK(md.find("![Average waiting time per vehicle by CSDB level](fig1_waiting_by_level.svg)") != std::string::npos);
  CHECK(md.find("| 6:03 h |") != std::string::npos);  // the paper's number
  // Ours at 0 %: waiting_all = 21000 + 15 s on average = 5:50 h.
  CHECK(md.find("| average waiting time per vehicle, 0 % penetration | 6:03 h | 5:50 h (2 seeds) |") !=
        std::string::npos);
  // Reduction: 1 - 1015 / 21015.
  CHECK(md.find("| 97 % | 95 % |") != std::string::npos);
  CHECK(md.find("adaptive, min-charge, charge-80, full-charge, fastest, economic |") != std::string::npos);
  CHECK(md.find("| PlanChargingRoute | 24 | 2400 | 24 |") != std::string::npos);
  // Where the waiting is at 0 %: stations/0 waits 10 x 600 s of the 6,000 + 1,200 s.
  CHECK(md.find("| 0 % | 2 | 2 | 30 | 83 % / 100 % / 100 % | stations/0 (150 kW × 2: 10 cars, 10 min), "
                "stations/1 (50 kW × 2: 20 cars, 1 min) |") != std::string::npos);
  // At 100 % stations/0 charges without a wait, so stations/1 is the only one named.
  CHECK(md.find("| 100 % | 2 | 2 | 30 | 100 % / 100 % / 100 % | stations/1 (50 kW × 2: 20 cars, 1 min) |") !=
        std::string::npos);
  CHECK(md.find("failed or unfinished (listed") == std::string::npos);
}

TEST_CASE("report: one evr-fleet directory, and no gnuplot", "[experiments]") {
  TempDir tmp;
  FakeRun r;
  r.penetration = 0.5;
  r.vehicles[0] = 5;
  r.vehicles[1] = r.vehicles[2] = r.vehicles[3] = 2;
  r.day = {{"stations/0", {3, 120, 0}}};
  r.max_kw_column = false;  // a run written before the column: power unknown, the rest read
  WriteFakeRun(tmp.path, r);
  auto results = evr::LoadResults(tmp.path.string());
  REQUIRE(results.ok());
  REQUIRE(results->size() == 1);
  CHECK((*results)[0].ok);
  evr::ReportOptions options;
  options.gnuplot = "/nonexistent/gnuplot";
  auto outcome = evr::WriteReport(*results, tmp.path.string(), options);
  REQUIRE(outcome.ok());
  CHECK(outcome->figures[0].has_data);
  CHECK_FALSE(outcome->figures[0].rendered);
  CHECK(outcome->figures[0].problem.find("not found") != std::string::npos);
  CHECK_FALSE(outcome->figures[3].has_data);  // no statistics run
  CHECK_FALSE(outcome->figures[4].has_data);  // no strategies
  CHECK(fs::exists(tmp.path / "fig1_waiting_by_level.gp"));
  const std::string md = Slurp(tmp.path / "report.md");
  CHECK(md.find("*Figure not drawn: gnuplot") != std::string::npos);
  CHECK(md.find("*Figure not drawn: no runs for this figure.*") != std::string::npos);
  CHECK(md.find("| 50 % |") != std::string::npos);
  CHECK(md.find("| 50 % | 1 | 1 | 3 | 100 % / 100 % / 100 % | stations/0 (? kW × 2: 3 cars, 2 min) |") !=
        std::string::npos);

  TempDir empty;
  CHECK_FALSE(evr::LoadResults(empty.path.string()).ok());
  Spit(empty.path / "runs" / "adaptive-p000-s1" / "summary.json", "{not json");
  auto broken = evr::LoadResults(empty.path.string());
  REQUIRE(broken.ok());
  CHECK_FALSE((*broken)[0].ok);
  CHECK((*broken)[0].error.find("not a JSON object") != std::string::npos);
}

TEST_CASE("report: helpers format the paper's units", "[experiments]") {
  CHECK(evr::FormatHoursMinutes(6 * 3600 + 3 * 60) == "6:03 h");
  CHECK(evr::FormatHoursMinutes(11 * 60 + 20) == "0:11 h");
  CHECK(evr::PercentLabel(0.5) == "50 %");
  CHECK(evr::PercentLabel(0.125) == "12.5 %");
  const evr::Stat s = evr::Summarize({1, 2, 3, 6});
  CHECK(s.mean == 3);
  CHECK(s.min == 1);
  CHECK(s.max == 6);
  CHECK(s.sd == Approx(std::sqrt(14.0 / 3)));
  CHECK(evr::Summarize({}).n == 0);
}
