// evr-fleet: one simulated day of an EV fleet against a running router-server and csdb-server.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <iterator>
#include <map>
#include <optional>
#include <span>
#include <sstream>
#include <string>

#include <sys/resource.h>
#include <unistd.h>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/strip.h"
#include "client/fleet_grpc.h"
#include "client/fleet_report.h"
#include "client/fleet_sim.h"
#include "client/fleet_trips.h"
#include "router/tools/absl_fmt.h"
#include "router/tools/flags.h"
#include "router/tools/token_flags.h"
#include "spdlog/sinks/stdout_color_sinks.h"
#include "spdlog/spdlog.h"

namespace evr::fleet {
namespace {

constexpr char kUsage[] = R"(usage:
  evr-fleet --router ADDR --csdb ADDR --out DIR [--vehicles N] [--penetration P] [--strategy S]
            [--statistics FILE] [--seed S] [--dataset FILE] [--scenario NAME] [--concurrency N]
            [--distance-km KM] [--battery-min KWH] [--battery-max KWH] [--watch-threshold-s S]
            [--window-s S] [--token-file FILE] [--no-progress] [--log-level debug|info|warn|error]
            [--trip-ends uniform|population --places FILE.csv] [--connector-mix TYPE[+TYPE]:SHARE,...]

--penetration: share of vehicles using the CSDB, 0..1 or 0..100 (percent; "50%" works too).
--strategy: adaptive (default), min-charge, charge-80, full-charge, fastest, economic.
--statistics FILE: a statistics.csv of an earlier run, loaded into the scenario; levels 1-3 then
  plan with statistics.
--connector-mix: the connectors vehicles take, by share, e.g. "ccs+type2:0.8,chademo+type2:0.1"
  (the rest take every point); a car charges and queues only at points that fit it, and the
  router and the CSDB are told its connectors. Default: every vehicle takes every point.
--dataset FILE: the prepared data set to draw trips from (default: the router's own, if readable).
Defaults: 5000 vehicles, penetration 0, seed 1, scenario fleet-<seed>, concurrency 16, 500 km.
Writes DIR/vehicles.csv, stations_hourly.csv, statistics.csv, rpc_latency.csv, summary.json and
summary.md; prints the summary on stdout and a progress bar on stderr.
)";

struct Args {
  std::string router, csdb, out, dataset, statistics, log_level = "info";
  TokenFlags token_flags;
  std::string token;  // resolved from token_flags after parsing
  std::string strategy = "adaptive";
  std::string scenario;
  std::string trip_ends = "uniform";  // or "population" (needs places)
  std::string places;                 // towns with populations, for --trip-ends population
  uint32_t vehicles = 5000;
  double penetration = 0;
  uint64_t seed = 1;
  int concurrency = 16;
  double distance_km = 500, battery_min = 20, battery_max = 40, watch_threshold_s = 300, window_s = 60;
  bool progress = true;
  std::vector<std::pair<Connectors, double>> connector_mix;
};

// A finite number in [lo, hi] for `store`; the old parser's messages.
Flags::Setter Within(double lo, double hi, std::function<void(double)> store) {
  return [lo, hi, store = std::move(store)](const std::string& v) {
    double x = 0;
    if (!absl::SimpleAtod(v, &x) || !std::isfinite(x)) {
      return absl::InvalidArgumentError(absl::StrCat("not a number: '", v, "'"));
    }
    if (x < lo || x > hi) return absl::InvalidArgumentError(absl::StrCat("must be in [", lo, ", ", hi, "], got ", v));
    store(x);
    return absl::OkStatus();
  };
}

// "0.5", "50" and "50%" all mean half of the vehicles.
absl::Status SetPenetration(const std::string& value, double* out) {
  absl::string_view p = value;
  const bool percent = absl::ConsumeSuffix(&p, "%");
  double x = 0;
  if (!absl::SimpleAtod(p, &x) || !std::isfinite(x)) {
    return absl::InvalidArgumentError(absl::StrCat("not a number: '", std::string(p), "'"));
  }
  if (percent || x > 1) x /= 100;
  if (x < 0 || x > 1) return absl::InvalidArgumentError("must be 0..1 or 0..100 %");
  *out = x;
  return absl::OkStatus();
}

void AddFlags(Flags& flags, Args& a) {
  flags.String("--router", "ADDR", &a.router, "router-server (required)");
  flags.String("--csdb", "ADDR", &a.csdb, "csdb-server (required)");
  flags.String("--out", "DIR", &a.out, "output directory (required)");
  flags.String("--dataset", "FILE", &a.dataset, "data set to draw trips from");
  flags.String("--statistics", "FILE", &a.statistics, "statistics.csv of an earlier run");
  AddTokenFlags(flags, &a.token_flags, "for the CSDB's writes");
  flags.String("--log-level", "LEVEL", &a.log_level, "debug, info, warn or error (default info)");
  flags.String("--scenario", "NAME", &a.scenario, "CSDB scenario (default fleet-<seed>)");
  flags.Value("--strategy", "S", "charging strategy (default adaptive)", [&a](const std::string& v) {
    static const char* kNames[] = {"adaptive", "min-charge", "charge-80", "full-charge", "fastest", "economic"};
    for (const char* n : kNames) {
      if (v == n) {
        a.strategy = v;
        return absl::OkStatus();
      }
    }
    return absl::InvalidArgumentError(absl::StrCat("unknown strategy '", v, "'"));
  });
  flags.Value("--penetration", "P", "share of vehicles using the CSDB",
              [&a](const std::string& v) { return SetPenetration(v, &a.penetration); });
  flags.Value("--vehicles", "N", "vehicles (default 5000)",
              Within(0, 10'000'000, [&a](double x) { a.vehicles = static_cast<uint32_t>(x); }));
  flags.Value("--seed", "S", "seed (default 1)",
              Within(0, 9e15, [&a](double x) { a.seed = static_cast<uint64_t>(x); }));
  flags.Value("--concurrency", "N", "calls in flight (default 16)",
              Within(1, 1024, [&a](double x) { a.concurrency = static_cast<int>(x); }));
  flags.Value("--distance-km", "KM", "trip length (default 500)",
              Within(1, 1e5, [&a](double x) { a.distance_km = x; }));
  flags.Value("--trip-ends", "uniform|population",
              "trip ends: uniform over road nodes (default), or by population at the towns of --places",
              [&a](const std::string& v) {
                if (v != "uniform" && v != "population") {
                  return absl::InvalidArgumentError(absl::StrCat("'", v, "' is not uniform or population"));
                }
                a.trip_ends = v;
                return absl::OkStatus();
              });
  flags.String("--places", "FILE.csv", &a.places,
               "towns (lat, lon, population; e.g. GeoNames) for --trip-ends population");
  flags.Value("--battery-min", "KWH", "smallest battery (default 20)",
              Within(1, 1000, [&a](double x) { a.battery_min = x; }));
  flags.Value("--battery-max", "KWH", "largest battery (default 40)",
              Within(1, 1000, [&a](double x) { a.battery_max = x; }));
  flags.Value("--watch-threshold-s", "S", "default 300", Within(0, 1e6, [&a](double x) { a.watch_threshold_s = x; }));
  flags.Value("--window-s", "S", "default 60", Within(1, 3600, [&a](double x) { a.window_s = x; }));
  flags.Switch("--no-progress", &a.progress, false, "no progress bar");
  flags.Value("--connector-mix", "TYPE[+TYPE]:SHARE,...", "connectors vehicles take, by share (default: any)",
              [&a](const std::string& v) {
                absl::StatusOr<std::vector<std::pair<Connectors, double>>> mix = ParseConnectorMix(v);
                if (!mix.ok()) return mix.status();
                a.connector_mix = *std::move(mix);
                return absl::OkStatus();
              });
}

// What single flags cannot tell.
absl::Status CheckArgs(Args& a) {
  if (a.router.empty() || a.csdb.empty() || a.out.empty()) {
    return absl::InvalidArgumentError("--router, --csdb and --out are required");
  }
  if (a.battery_min > a.battery_max) return absl::InvalidArgumentError("--battery-min exceeds --battery-max");
  if (spdlog::level::from_str(a.log_level) == spdlog::level::off && a.log_level != "off") {
    return absl::InvalidArgumentError(absl::StrCat("unknown --log-level '", a.log_level, "'"));
  }
  if ((a.trip_ends == "population") != !a.places.empty()) {
    return absl::InvalidArgumentError("--trip-ends population and --places FILE.csv go together");
  }
  if (a.scenario.empty()) a.scenario = absl::StrCat("fleet-", a.seed);
  return absl::OkStatus();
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
  draw.connector_mix = args.connector_mix;
  DatasetDistances* dist = distances->get();
  WeightedNodes towns;
  if (args.trip_ends == "population") {
    std::ifstream in(args.places, std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (!in && !in.eof()) {
      spdlog::error("cannot read the places file '{}'", args.places);
      return 1;
    }
    absl::StatusOr<WeightedNodes> weighted = TownNodes(text, dist->nodes(), dist->node_coords());
    if (!weighted.ok()) {
      spdlog::error("{}: {}", args.places, weighted.status().message());
      return 1;
    }
    towns = *std::move(weighted);
    spdlog::info("trip ends by population: {} towns on {} nodes, farthest {:.0f} m from its node", towns.towns,
                 towns.nodes.size(), towns.farthest_snap_m);
  }
  const bool weighted = args.trip_ends == "population";
  absl::StatusOr<DrawnTrips> trips = DrawTrips(
      weighted ? std::span<const uint32_t>(towns.nodes) : std::span<const uint32_t>(dist->nodes()),
      [dist](uint32_t a, uint32_t b) { return dist->RouteKm(a, b); }, draw, towns.weights);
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
  evr::fleet::Args args;
  evr::Flags flags("evr-fleet", evr::fleet::kUsage);
  evr::fleet::AddFlags(flags, args);
  if (std::optional<int> rc = flags.Parse(argc, argv)) return *rc;
  if (absl::Status s = evr::fleet::CheckArgs(args); !s.ok()) return flags.UsageError(s.message());
  absl::StatusOr<std::string> token = evr::ResolveToken(args.token_flags, "evr-fleet");
  if (!token.ok()) return flags.UsageError(token.status().message());
  args.token = *std::move(token);
  spdlog::set_level(spdlog::level::from_str(args.log_level));
  return evr::fleet::Run(args);
}
