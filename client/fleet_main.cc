// evr-fleet: one simulated day of an EV fleet against a running router-server and csdb-server.
#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/strip.h"
#include "client/fleet_grpc.h"
#include "client/fleet_report.h"
#include "client/fleet_sim.h"
#include "client/fleet_trips.h"
#include "router/tools/absl_fmt.h"
#include "spdlog/sinks/stdout_color_sinks.h"
#include "spdlog/spdlog.h"

namespace evr::fleet {
namespace {

constexpr char kUsage[] = R"(usage:
  evr-fleet --router ADDR --csdb ADDR --out DIR [--vehicles N] [--penetration P] [--strategy S]
            [--statistics FILE] [--seed S] [--dataset FILE] [--scenario NAME] [--concurrency N]
            [--distance-km KM] [--battery-min KWH] [--battery-max KWH] [--watch-threshold-s S]
            [--window-s S] [--token T] [--no-progress] [--log-level debug|info|warn|error]

--penetration: share of vehicles using the CSDB, 0..1 or 0..100 (percent; "50%" works too).
--strategy: adaptive (default), min-charge, charge-80, full-charge, fastest, economic.
--statistics FILE: a statistics.csv of an earlier run, loaded into the scenario; levels 1-3 then
  plan with statistics.
--dataset FILE: the prepared data set to draw trips from (default: the router's own, if readable).
Defaults: 5000 vehicles, penetration 0, seed 1, scenario fleet-<seed>, concurrency 16, 500 km.
Writes DIR/vehicles.csv, stations_hourly.csv, statistics.csv, rpc_latency.csv, summary.json and
summary.md; prints the summary on stdout and a progress bar on stderr.
)";

struct Args {
  std::string router, csdb, out, dataset, statistics, token, log_level = "info";
  std::string strategy = "adaptive";
  std::string scenario;
  uint32_t vehicles = 5000;
  double penetration = 0;
  uint64_t seed = 1;
  int concurrency = 16;
  double distance_km = 500, battery_min = 20, battery_max = 40, watch_threshold_s = 300, window_s = 60;
  bool progress = true;
};

absl::StatusOr<double> Number(const std::string& flag, const std::string& value) {
  double v = 0;
  if (!absl::SimpleAtod(value, &v) || !std::isfinite(v)) {
    return absl::InvalidArgumentError(absl::StrCat(flag, ": not a number: '", value, "'"));
  }
  return v;
}

absl::StatusOr<Args> Parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--help" || arg == "-h") return absl::CancelledError("");
    if (arg == "--no-progress") {
      a.progress = false;
      continue;
    }
    if (i + 1 >= argc) return absl::InvalidArgumentError(absl::StrCat(arg, " needs a value"));
    const std::string value = argv[++i];
    auto num = [&](double lo, double hi) -> absl::StatusOr<double> {
      absl::StatusOr<double> v = Number(arg, value);
      if (v.ok() && (*v < lo || *v > hi)) {
        return absl::InvalidArgumentError(absl::StrCat(arg, " must be in [", lo, ", ", hi, "], got ", value));
      }
      return v;
    };
    absl::StatusOr<double> v = 0.0;
    if (arg == "--router") {
      a.router = value;
    } else if (arg == "--csdb") {
      a.csdb = value;
    } else if (arg == "--out") {
      a.out = value;
    } else if (arg == "--dataset") {
      a.dataset = value;
    } else if (arg == "--statistics") {
      a.statistics = value;
    } else if (arg == "--token") {
      a.token = value;
    } else if (arg == "--log-level") {
      a.log_level = value;
    } else if (arg == "--strategy") {
      a.strategy = value;
      static const char* kNames[] = {"adaptive", "min-charge", "charge-80", "full-charge", "fastest", "economic"};
      bool known = false;
      for (const char* n : kNames) known = known || value == n;
      if (!known) return absl::InvalidArgumentError(absl::StrCat("unknown --strategy '", value, "'"));
    } else if (arg == "--scenario") {
      a.scenario = value;
    } else if (arg == "--vehicles") {
      if ((v = num(0, 10'000'000)).ok()) a.vehicles = static_cast<uint32_t>(*v);
    } else if (arg == "--penetration") {
      absl::string_view p = value;
      const bool percent = absl::ConsumeSuffix(&p, "%");
      if ((v = Number(arg, std::string(p))).ok()) {
        double x = *v;
        if (percent || x > 1) x /= 100;
        if (x < 0 || x > 1) return absl::InvalidArgumentError("--penetration must be 0..1 or 0..100 %");
        a.penetration = x;
      }
    } else if (arg == "--seed") {
      if ((v = num(0, 9e15)).ok()) a.seed = static_cast<uint64_t>(*v);
    } else if (arg == "--concurrency") {
      if ((v = num(1, 1024)).ok()) a.concurrency = static_cast<int>(*v);
    } else if (arg == "--distance-km") {
      if ((v = num(1, 1e5)).ok()) a.distance_km = *v;
    } else if (arg == "--battery-min") {
      if ((v = num(1, 1000)).ok()) a.battery_min = *v;
    } else if (arg == "--battery-max") {
      if ((v = num(1, 1000)).ok()) a.battery_max = *v;
    } else if (arg == "--watch-threshold-s") {
      if ((v = num(0, 1e6)).ok()) a.watch_threshold_s = *v;
    } else if (arg == "--window-s") {
      if ((v = num(1, 3600)).ok()) a.window_s = *v;
    } else {
      return absl::InvalidArgumentError(absl::StrCat("unknown option '", arg, "'"));
    }
    if (!v.ok()) return v.status();
  }
  if (a.router.empty() || a.csdb.empty() || a.out.empty()) {
    return absl::InvalidArgumentError("--router, --csdb and --out are required");
  }
  if (a.battery_min > a.battery_max) return absl::InvalidArgumentError("--battery-min exceeds --battery-max");
  if (a.scenario.empty()) a.scenario = absl::StrCat("fleet-", a.seed);
  return a;
}

double CpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  auto sec = [](const timeval& t) { return static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_usec) * 1e-6; };
  return sec(u.ru_utime) + sec(u.ru_stime);
}

std::string Clock(double t) {
  const auto s = static_cast<int64_t>(t - kDayStart);
  return fmt::format("{}d {:02}:{:02}", s / 86400, (s % 86400) / 3600, (s % 3600) / 60);
}

int Run(const Args& args) {
  const auto wall_start = std::chrono::steady_clock::now();
  const double cpu_start = CpuSeconds();
  LatencyRecorder latency;
  GrpcRouter router(MakeChannel(args.router), &latency);
  GrpcCsdb csdb(MakeChannel(args.csdb), &latency, args.token);

  absl::StatusOr<DatasetSummary> info = router.Info();
  if (!info.ok()) {
    spdlog::error("router at {}: GetDatasetInfo failed: {}", args.router, info.status().message());
    return 1;
  }
  std::string dataset = args.dataset.empty() ? info->path : args.dataset;
  if (dataset.empty() || access(dataset.c_str(), R_OK) != 0) {
    spdlog::error("cannot read the data set '{}' to draw trips from; pass --dataset FILE (the router's file)", dataset);
    return 1;
  }
  absl::StatusOr<std::unique_ptr<DatasetDistances>> distances = DatasetDistances::Open(dataset);
  if (!distances.ok()) {
    spdlog::error("{}: {}", dataset, distances.status().message());
    return 1;
  }
  if ((*distances)->Stations().size() != info->stations.size()) {
    spdlog::error("{} has {} stations, the router's data set {}: not the same data set", dataset,
                  (*distances)->Stations().size(), info->stations.size());
    return 1;
  }
  TripDrawOptions draw;
  draw.vehicles = args.vehicles;
  draw.penetration = args.penetration;
  draw.distance_km = args.distance_km;
  draw.battery_min_kwh = args.battery_min;
  draw.battery_max_kwh = args.battery_max;
  draw.seed = args.seed;
  DatasetDistances* dist = distances->get();
  absl::StatusOr<DrawnTrips> trips =
      DrawTrips(dist->nodes(), [dist](uint32_t a, uint32_t b) { return dist->RouteKm(a, b); }, draw);
  if (!trips.ok()) {
    spdlog::error("drawing trips: {}", trips.status().message());
    return 1;
  }
  if (trips->scaled) {
    spdlog::warn("the map's estimated diameter is {:.0f} km, below {:.0f} km: trips are {:.0f} km (60 %) instead",
                 trips->diameter_km, args.distance_km, trips->distance_km);
  }
  spdlog::info("{} vehicles, {:.0f} km trips, {} stations; scenario {}", trips->trips.size(), trips->distance_km,
               info->stations.size(), args.scenario);

  SimOptions options;
  options.scenario = args.scenario;
  options.strategy = args.strategy;
  options.concurrency = args.concurrency;
  options.watch_threshold_s = args.watch_threshold_s;
  options.window_s = args.window_s;
  if (!args.statistics.empty()) {
    std::ifstream in(args.statistics, std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    if (!in) {
      spdlog::error("cannot read --statistics {}", args.statistics);
      return 1;
    }
    options.statistics_csv = text.str();
    options.use_statistics = true;
  }
  const bool bar = args.progress && isatty(STDERR_FILENO) != 0;
  auto last = std::chrono::steady_clock::now() - std::chrono::seconds(1);
  uint64_t last_calls = 0;
  options.progress = [&](const SimProgress& p) {
    if (!args.progress) return;
    const auto now = std::chrono::steady_clock::now();
    const double dt = std::chrono::duration<double>(now - last).count();
    if (dt < (bar ? 0.2 : 10.0) && p.finished < p.total) return;
    const uint64_t calls = latency.total_calls();
    const double rate = static_cast<double>(calls - last_calls) / std::max(dt, 1e-3);
    last = now;
    last_calls = calls;
    const int width = 30;
    const int filled = p.total == 0 ? width : static_cast<int>(width * static_cast<double>(p.finished) / p.total);
    std::fprintf(stderr, "%s[%s%s] %s  finished %u/%u  %.0f RPC/s%s", bar ? "\r" : "",
                 std::string(static_cast<size_t>(filled), '#').c_str(),
                 std::string(static_cast<size_t>(width - filled), '.').c_str(), Clock(p.sim_time).c_str(), p.finished,
                 p.total, rate, bar ? "   " : "\n");
  };
  absl::StatusOr<SimResult> result = RunFleet(trips->trips, info->stations, &router, &csdb, options);
  if (bar) std::fprintf(stderr, "\n");
  if (!result.ok()) {
    spdlog::error("simulation: {}", result.status().message());
    return 1;
  }
  RunInfo run;
  run.penetration = args.penetration;
  run.strategy = args.strategy;
  run.seed = args.seed;
  run.statistics = !args.statistics.empty();
  run.distance_km = trips->distance_km;
  run.requested_km = args.distance_km;
  run.distance_scaled = trips->scaled;
  run.diameter_km = trips->diameter_km;
  run.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  run.cpu_s = CpuSeconds() - cpu_start;
  run.scenario = args.scenario;
  run.router = args.router;
  run.csdb = args.csdb;
  const std::vector<LatencyRecorder::Summary> rpc = latency.Summaries();
  if (absl::Status s = WriteOutputs(args.out, run, *result, info->stations, rpc); !s.ok()) {
    spdlog::error("{}", s.message());
    return 1;
  }
  std::fputs(SummaryMarkdown(run, *result, rpc).c_str(), stdout);
  return 0;
}

}  // namespace
}  // namespace evr::fleet

int main(int argc, char** argv) {
  auto logger = spdlog::stderr_color_mt("evr-fleet");
  spdlog::set_default_logger(logger);
  absl::StatusOr<evr::fleet::Args> args = evr::fleet::Parse(argc, argv);
  if (!args.ok()) {
    if (args.status().code() == absl::StatusCode::kCancelled) {
      std::fputs(evr::fleet::kUsage, stdout);
      return 0;
    }
    std::fprintf(stderr, "evr-fleet: %s\n%s", std::string(args.status().message()).c_str(), evr::fleet::kUsage);
    return 2;
  }
  const spdlog::level::level_enum level = spdlog::level::from_str(args->log_level);
  if (level == spdlog::level::off && args->log_level != "off") {
    std::fprintf(stderr, "evr-fleet: unknown --log-level '%s'\n", args->log_level.c_str());
    return 2;
  }
  spdlog::set_level(level);
  return evr::fleet::Run(*args);
}
