// evr-synth: writes a generated country-sized road network with charging stations as .osm.pbf,
// for scale benchmarks through the normal import path (evr-prepare).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <optional>
#include <string>
#include <utility>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "absl/strings/string_view.h"
#include "router/synth/synth.h"
#include "router/tools/absl_fmt.h"
#include "router/tools/flags.h"
#include "router/tools/terminal_progress.h"
#include "spdlog/sinks/stdout_color_sinks.h"
#include "spdlog/spdlog.h"

namespace evr {
namespace {

constexpr char kUsage[] = R"(usage:
  evr-synth --out FILE.osm.pbf [--seed N] [--width-km KM] [--height-km KM] [--centre LAT,LON]
            [--nodes N] [--places N] [--motorway-cities N] [--trunk-places N] [--primary-places N]
            [--dual-trunk-share F] [--stations N] [--log-level LEVEL] [--no-progress]
  evr-synth --out FILE.osm.pbf --skeleton FILE.graphml --places FILE.csv [--motorway-nodes DIR]
            [--seed N] [--nodes N] [--trunk-places N] [--primary-places N] [--dual-trunk-share F]

Defaults: an 800 x 600 km country around 51.0,10.4 with 4.3M road nodes (the paper's Germany),
6,000 places and 1,051 charging stations; counts not given scale with the area.
Then: evr-prepare --roads FILE --stations FILE --out FILE.evr

With --skeleton (real-data mode): motorways along the skeleton's links (ETISplus GraphML), bent
to the OSM motorway node positions in DIR's *.csv ("lat,lon"); the places are the towns of the
places file (geonames_id,name,lat,lon,population,feature_code); 4.3M road nodes; no stations:
  evr-prepare --roads FILE --stations BNETZA.csv --commissioned-before 2020-01-01 --out FILE.evr
)";

struct Args {
  SynthOptions synth;
  std::string out;
  std::string log_level = "info";
  bool progress = true;
};

// Wraps a parse of the value; a value it rejects gets the old parser's message.
Flags::Setter Valid(std::function<bool(const std::string&)> parse) {
  return [parse = std::move(parse)](const std::string& v) {
    if (!parse(v)) return absl::InvalidArgumentError(absl::StrCat("'", v, "' is not valid"));
    return absl::OkStatus();
  };
}

Flags::Setter Number(double* out) {
  return Valid([out](const std::string& v) { return absl::SimpleAtod(v, out) && std::isfinite(*out); });
}

template <typename Int>
Flags::Setter Count(Int* out) {
  return Valid([out](const std::string& v) { return absl::SimpleAtoi(v, out) && *out >= 0; });
}

void AddFlags(Flags& flags, Args& a) {
  SynthOptions& s = a.synth;
  flags.String("--out", "FILE.osm.pbf", &a.out, "the network to write (required)");
  flags.String("--log-level", "LEVEL", &a.log_level, "debug, info, warn or error (default info)");
  flags.Value("--seed", "N", "random seed (default 1)",
              Valid([&s](const std::string& v) { return absl::SimpleAtoi(v, &s.seed); }));
  flags.Value("--width-km", "KM", "country width (default 800)", Number(&s.width_km));
  flags.Value("--height-km", "KM", "country height (default 600)", Number(&s.height_km));
  flags.Value("--centre,--center", "LAT,LON", "country centre (default 51.0,10.4)", Valid([&s](const std::string& v) {
                const std::pair<std::string, std::string> parts = absl::StrSplit(v, ',');
                return absl::SimpleAtod(parts.first, &s.centre.lat) && absl::SimpleAtod(parts.second, &s.centre.lon);
              }));
  flags.Value("--nodes", "N", "road nodes (default scales with the area)", Count(&s.target_nodes));
  flags.Value("--places", "N|FILE.csv", "places: a count, or (with --skeleton) the towns file",
              [&s](const std::string& v) {
                if (absl::SimpleAtoi(v, &s.places)) {
                  if (s.places < 0) return absl::InvalidArgumentError(absl::StrCat("'", v, "' is not valid"));
                  return absl::OkStatus();
                }
                s.places = 0;
                s.places_path = v;
                return absl::OkStatus();
              });
  flags.String("--skeleton", "FILE.graphml", &s.skeleton_path, "real-data mode: the motorway links (ETISplus)");
  flags.String("--motorway-nodes", "DIR", &s.motorway_nodes_dir, "real-data mode: OSM motorway node CSVs");
  flags.Value("--motorway-cities", "N", "cities on the motorway network", Count(&s.motorway_cities));
  flags.Value("--trunk-places", "N", "places on trunk roads", Count(&s.trunk_places));
  flags.Value("--primary-places", "N", "places on primary roads", Count(&s.primary_places));
  flags.Value("--dual-trunk-share", "F", "share of dual-carriageway trunk roads", Number(&s.dual_trunk_share));
  flags.Value("--stations", "N", "charging stations", Count(&s.stations));
  flags.Switch("--no-progress", &a.progress, false, "no progress bar");
}

}  // namespace
}  // namespace evr

int main(int argc, char** argv) {
  spdlog::set_default_logger(spdlog::stderr_color_mt("evr-synth"));
  evr::Args args;
  evr::Flags flags("evr-synth", evr::kUsage);
  evr::AddFlags(flags, args);
  if (std::optional<int> rc = flags.Parse(argc, argv)) return *rc;
  if (args.out.empty()) return flags.UsageError("need --out FILE.osm.pbf");
  if (args.synth.skeleton_path.empty() != args.synth.places_path.empty())
    return flags.UsageError("--skeleton and --places FILE.csv go together");
  spdlog::set_level(spdlog::level::from_str(args.log_level));
  evr::TerminalProgress terminal;
  evr::ProgressCallback progress;
  if (args.progress) progress = [&terminal](absl::string_view phase, double f) { terminal(phase, f); };
  if (args.synth.skeleton_path.empty()) {
    spdlog::info("generating {} x {} km, seed {}", args.synth.width_km, args.synth.height_km, args.synth.seed);
  } else {
    spdlog::info("generating from {} and {}, seed {}", args.synth.skeleton_path, args.synth.places_path,
                 args.synth.seed);
  }
  const auto start = std::chrono::steady_clock::now();
  absl::StatusOr<evr::SynthSummary> summary = evr::GenerateSyntheticNetwork(args.synth, args.out, progress);
  if (!summary.ok()) {
    spdlog::error("{}", summary.status().message());
    return 1;
  }
  spdlog::info("wrote {} in {:.1f} s", args.out,
               std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  std::printf("%s", evr::FormatSynthSummary(*summary).c_str());
  return 0;
}
