// evr-synth: writes a generated country-sized road network with charging stations as .osm.pbf,
// for scale benchmarks through the normal import path (evr-prepare).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "absl/strings/string_view.h"
#include "router/synth/synth.h"
#include "router/tools/absl_fmt.h"
#include "router/tools/terminal_progress.h"
#include "spdlog/sinks/stdout_color_sinks.h"
#include "spdlog/spdlog.h"

namespace evr {
namespace {

constexpr char kUsage[] = R"(usage:
  evr-synth --out FILE.osm.pbf [--seed N] [--width-km KM] [--height-km KM] [--centre LAT,LON]
            [--nodes N] [--places N] [--motorway-cities N] [--trunk-places N] [--primary-places N]
            [--dual-trunk-share F] [--stations N] [--log-level LEVEL] [--no-progress]

Defaults: an 800 x 600 km country around 51.0,10.4 with 4.3M road nodes (the paper's Germany),
6,000 places and 1,051 charging stations; counts not given scale with the area.
Then: evr-prepare --roads FILE --stations FILE --out FILE.evr
)";

struct Args {
  SynthOptions synth;
  std::string out;
  std::string log_level = "info";
  bool progress = true;
};

absl::StatusOr<Args> ParseArgs(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--no-progress") {
      a.progress = false;
      continue;
    }
    if (i + 1 >= argc) return absl::InvalidArgumentError(absl::StrCat(arg, " needs a value"));
    const std::string v = argv[++i];
    auto bad = [&]() { return absl::InvalidArgumentError(absl::StrCat(arg, ": '", v, "' is not valid")); };
    auto number = [&](double* out) { return absl::SimpleAtod(v, out) && std::isfinite(*out); };
    auto count = [&](int32_t* out) { return absl::SimpleAtoi(v, out) && *out >= 0; };
    bool ok = true;
    if (arg == "--out") {
      a.out = v;
    } else if (arg == "--log-level") {
      a.log_level = v;
    } else if (arg == "--seed") {
      ok = absl::SimpleAtoi(v, &a.synth.seed);
    } else if (arg == "--width-km") {
      ok = number(&a.synth.width_km);
    } else if (arg == "--height-km") {
      ok = number(&a.synth.height_km);
    } else if (arg == "--centre" || arg == "--center") {
      const std::pair<std::string, std::string> parts = absl::StrSplit(v, ',');
      ok = absl::SimpleAtod(parts.first, &a.synth.centre.lat) && absl::SimpleAtod(parts.second, &a.synth.centre.lon);
    } else if (arg == "--nodes") {
      ok = absl::SimpleAtoi(v, &a.synth.target_nodes) && a.synth.target_nodes >= 0;
    } else if (arg == "--places") {
      ok = count(&a.synth.places);
    } else if (arg == "--motorway-cities") {
      ok = count(&a.synth.motorway_cities);
    } else if (arg == "--trunk-places") {
      ok = count(&a.synth.trunk_places);
    } else if (arg == "--primary-places") {
      ok = count(&a.synth.primary_places);
    } else if (arg == "--dual-trunk-share") {
      ok = number(&a.synth.dual_trunk_share);
    } else if (arg == "--stations") {
      ok = count(&a.synth.stations);
    } else {
      return absl::InvalidArgumentError(absl::StrCat("unknown argument '", arg, "'"));
    }
    if (!ok) return bad();
  }
  if (a.out.empty()) return absl::InvalidArgumentError("need --out FILE.osm.pbf");
  return a;
}

}  // namespace
}  // namespace evr

int main(int argc, char** argv) {
  spdlog::set_default_logger(spdlog::stderr_color_mt("evr-synth"));
  absl::StatusOr<evr::Args> args = evr::ParseArgs(argc, argv);
  if (!args.ok()) {
    std::fprintf(stderr, "evr-synth: %s\n\n%s", std::string(args.status().message()).c_str(), evr::kUsage);
    return 2;
  }
  spdlog::set_level(spdlog::level::from_str(args->log_level));
  evr::TerminalProgress terminal;
  evr::ProgressCallback progress;
  if (args->progress) progress = [&terminal](absl::string_view phase, double f) { terminal(phase, f); };
  spdlog::info("generating {} x {} km, seed {}", args->synth.width_km, args->synth.height_km, args->synth.seed);
  const auto start = std::chrono::steady_clock::now();
  absl::StatusOr<evr::SynthSummary> summary = evr::GenerateSyntheticNetwork(args->synth, args->out, progress);
  if (!summary.ok()) {
    spdlog::error("{}", summary.status().message());
    return 1;
  }
  spdlog::info("wrote {} in {:.1f} s", args->out,
               std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  std::printf("%s", evr::FormatSynthSummary(*summary).c_str());
  return 0;
}
