// evr-prepare: OSM / GraphML roads and charging-station lists in, one versioned data set out.
#include <cstdio>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/string_view.h"
#include "router/export/network_export.h"
#include "router/network/network_summary.h"
#include "router/prepare/prepare.h"
#include "router/storage/dataset.h"
#include "router/storage/network_io.h"
#include "router/tools/absl_fmt.h"
#include "router/tools/terminal_progress.h"
#include "spdlog/sinks/stdout_color_sinks.h"
#include "spdlog/spdlog.h"

namespace evr {
namespace {

constexpr char kUsage[] = R"(usage:
  evr-prepare --roads FILE [--roads FILE ...] [--stations FILE ...] [--profile NAME|FILE]
              [--max-snap-km KM] [--station-type fast|normal|all] [--min-kw KW]
              [--tree-budget-kwh KWH] [--pair-budget-kwh KWH] [--threads N] [--no-trees] [--no-table] [--pareto-core-degree D]
              [--log-level LEVEL] [--no-progress] --out FILE
  evr-prepare --verify FILE
  evr-prepare --export-dimacs PREFIX FILE.evr      (PREFIX.co, PREFIX-t.gr, PREFIX-e.gr,
                                                    PREFIX-te.txt, PREFIX-stations.txt)
  evr-prepare --export-geojson FILE.geojson FILE.evr

Roads: OpenStreetMap (.osm.pbf, .osm, .osm.gz, .osm.bz2) or GraphML (.graphml).
Stations: Bundesnetzagentur register CSV, our CSV (id,name,lat,lon,points,kw), or an OSM file
(amenity=charging_station). Built-in profiles: paper (default), car, autobahn.
)";

struct Options {
  PrepareOptions prepare;
  std::string verify;
  // Export modes: (output, data set) pairs.
  std::string export_dimacs_prefix, export_dimacs_input;
  std::string export_geojson_path, export_geojson_input;
  std::string log_level = "info";
  bool progress = true;
};

absl::StatusOr<Options> ParseArgs(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&]() -> absl::StatusOr<std::string> {
      if (i + 1 >= argc) return absl::InvalidArgumentError(absl::StrCat(arg, " needs a value"));
      return std::string(argv[++i]);
    };
    auto number = [&](double* out) -> absl::Status {
      absl::StatusOr<std::string> v = value();
      if (!v.ok()) return v.status();
      if (!absl::SimpleAtod(*v, out) || !std::isfinite(*out) || *out < 0) {
        return absl::InvalidArgumentError(absl::StrCat(arg, ": '", *v, "' is not a number >= 0"));
      }
      return absl::OkStatus();
    };
    absl::Status status;
    absl::StatusOr<std::string> v;
    if (arg == "--roads" || arg == "--stations" || arg == "--profile" || arg == "--out" ||
        arg == "--verify" || arg == "--log-level" || arg == "--station-type") {
      v = value();
      if (!v.ok()) return v.status();
      if (arg == "--roads") o.prepare.roads.push_back(*v);
      if (arg == "--stations") o.prepare.stations.push_back(*v);
      if (arg == "--profile") o.prepare.profile = *v;
      if (arg == "--out") o.prepare.out = *v;
      if (arg == "--verify") o.verify = *v;
      if (arg == "--log-level") o.log_level = *v;
      if (arg == "--station-type") {
        if (*v == "fast") o.prepare.filter.type = StationFilter::Type::kFast;
        else if (*v == "normal") o.prepare.filter.type = StationFilter::Type::kNormal;
        else if (*v == "all") o.prepare.filter.type = StationFilter::Type::kAll;
        else return absl::InvalidArgumentError(absl::StrCat("--station-type: '", *v, "' is not fast, normal or all"));
      }
    } else if (arg == "--max-snap-km") {
      status = number(&o.prepare.max_snap_km);
    } else if (arg == "--min-kw") {
      status = number(&o.prepare.filter.min_kw);
    } else if (arg == "--export-dimacs" || arg == "--export-geojson") {
      if (i + 2 >= argc) return absl::InvalidArgumentError(absl::StrCat(arg, " needs an output and a data set file"));
      std::string& output = arg == "--export-dimacs" ? o.export_dimacs_prefix : o.export_geojson_path;
      std::string& input = arg == "--export-dimacs" ? o.export_dimacs_input : o.export_geojson_input;
      output = argv[++i];
      input = argv[++i];
    } else if (arg == "--no-progress") {
      o.progress = false;
    } else if (arg == "--tree-budget-kwh") {
      double kwh = 0;
      status = number(&kwh);
      o.prepare.routing.tree_budget_mwh = static_cast<uint64_t>(kwh * 1e6);
    } else if (arg == "--pair-budget-kwh") {
      double kwh = 0;
      status = number(&kwh);
      o.prepare.routing.pair_budget_mwh = static_cast<uint64_t>(kwh * 1e6);
    } else if (arg == "--threads") {
      double threads = 0;
      status = number(&threads);
      o.prepare.routing.threads = std::max(1, static_cast<int>(threads));
    } else if (arg == "--pareto-core-degree") {
      status = number(&o.prepare.routing.pareto_ch.max_core_average_degree);
    } else if (arg == "--no-trees") {
      o.prepare.routing.trees = false;
    } else if (arg == "--no-table") {
      o.prepare.routing.table = false;
    } else {
      return absl::InvalidArgumentError(absl::StrCat("unknown argument '", arg, "'"));
    }
    if (!status.ok()) return status;
  }
  const bool exporting = !o.export_dimacs_input.empty() || !o.export_geojson_input.empty();
  if (exporting && (!o.prepare.roads.empty() || !o.prepare.stations.empty() || !o.prepare.out.empty() || !o.verify.empty())) {
    return absl::InvalidArgumentError(
        "--export-dimacs and --export-geojson read a data set; they cannot be combined with --roads, --stations, "
        "--out or --verify");
  }
  if (exporting) return o;
  if (o.verify.empty() && (o.prepare.roads.empty() || o.prepare.out.empty())) {
    return absl::InvalidArgumentError("need --roads and --out (or --verify FILE)");
  }
  return o;
}

// Prints what a data set holds; used after writing (so a written file is always re-read and
// checked) and by --verify.
int PrintSummary(const std::string& path) {
  absl::StatusOr<DataSet> ds = DataSet::Open(path);
  if (!ds.ok()) {
    spdlog::error("{}", ds.status().message());
    return 1;
  }
  absl::StatusOr<RoadNetworkView> network = NetworkFromDataSet(*ds);
  if (!network.ok()) {
    spdlog::error("{}: {}", path, network.status().message());
    return 1;
  }
  absl::StatusOr<absl::string_view> meta = ds->GetText("meta");
  std::printf("data set: %s\n", path.c_str());
  std::printf("file bytes: %llu\nsections: %zu\n", static_cast<unsigned long long>(ds->file_size()),
              ds->sections().size());
  std::printf("fingerprint: %016llx\n", static_cast<unsigned long long>(ds->fingerprint()));
  if (meta.ok()) std::printf("%.*s", static_cast<int>(meta->size()), meta->data());
  std::printf("%s", FormatFigures(ComputeFigures(*network)).c_str());
  return 0;
}

// Writes one export of a data set; `write` gets the network and its source description.
using ExportFn = std::function<absl::Status(const RoadNetworkView&, const ExportSource&, const ProgressCallback&)>;
int ExportOne(absl::string_view what, const std::string& input, const std::string& output, bool show_progress,
              const ExportFn& write) {
  absl::StatusOr<DataSet> ds = DataSet::Open(input);
  if (!ds.ok()) {
    spdlog::error("{}", ds.status().message());
    return 1;
  }
  absl::StatusOr<RoadNetworkView> network = NetworkFromDataSet(*ds);
  if (!network.ok()) {
    spdlog::error("{}: {}", input, network.status().message());
    return 1;
  }
  TerminalProgress terminal;
  ProgressCallback progress;
  if (show_progress) progress = [&terminal](absl::string_view phase, double f) { terminal(phase, f); };
  const ExportSource source = ExportSourceOf(*ds, std::filesystem::path(input).filename().string());
  if (absl::Status s = write(*network, source, progress); !s.ok()) {
    spdlog::error("{} export of {}: {}", what, input, s.message());
    return 1;
  }
  spdlog::info("{} export of {} written to {}", what, input, output);
  const uint32_t alternatives = network->first_alternative.empty() ? 0 : network->first_alternative.back();
  std::printf("%.*s export: %s\nsource: %s\nfingerprint: %016llx\nnodes: %u\narcs: %u\narc alternatives: %u\n"
              "stations: %u\n",
              static_cast<int>(what.size()), what.data(), output.c_str(), input.c_str(),
              static_cast<unsigned long long>(ds->fingerprint()), network->node_count(), network->arc_count(),
              alternatives, network->station_count());
  return 0;
}

int Export(const Options& o) {
  if (!o.export_dimacs_input.empty()) {
    const int rc = ExportOne("dimacs", o.export_dimacs_input, o.export_dimacs_prefix, o.progress,
                             [&](const RoadNetworkView& n, const ExportSource& s, const ProgressCallback& p) {
                               return ExportDimacs(n, s, o.export_dimacs_prefix, p);
                             });
    if (rc != 0) return rc;
  }
  if (!o.export_geojson_input.empty()) {
    return ExportOne("geojson", o.export_geojson_input, o.export_geojson_path, o.progress,
                     [&](const RoadNetworkView& n, const ExportSource& s, const ProgressCallback& p) {
                       return ExportGeoJson(n, s, o.export_geojson_path, p);
                     });
  }
  return 0;
}

int Prepare(const Options& o) {
  TerminalProgress terminal;
  ProgressCallback progress;
  if (o.progress) progress = [&terminal](absl::string_view phase, double f) { terminal(phase, f); };
  PrepareOptions p = o.prepare;
  p.version = EVR_VERSION;
  const PrepareLog log = [](bool warning, const std::string& m) {
    if (warning) {
      spdlog::warn("{}", m);
    } else {
      spdlog::info("{}", m);
    }
  };
  if (absl::Status s = PrepareDataSet(p, log, progress); !s.ok()) {
    spdlog::error("{}", s.message());
    return 1;
  }
  return PrintSummary(p.out);
}

}  // namespace
}  // namespace evr

int main(int argc, char** argv) {
  spdlog::set_default_logger(spdlog::stderr_color_mt("evr-prepare"));
  absl::StatusOr<evr::Options> options = evr::ParseArgs(argc, argv);
  if (!options.ok()) {
    std::fprintf(stderr, "evr-prepare: %s\n\n%s", std::string(options.status().message()).c_str(), evr::kUsage);
    return 2;
  }
  spdlog::set_level(spdlog::level::from_str(options->log_level));
  if (!options->verify.empty()) return evr::PrintSummary(options->verify);
  if (!options->export_dimacs_input.empty() || !options->export_geojson_input.empty()) {
    return evr::Export(*options);
  }
  return evr::Prepare(*options);
}
