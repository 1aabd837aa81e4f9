// evr-prepare: OSM / GraphML roads and charging-station lists in, one versioned data set out.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/string_view.h"
#include "router/export/network_export.h"
#include "router/import/station_import.h"
#include "router/network/network_summary.h"
#include "router/prepare/prepare.h"
#include "router/storage/dataset.h"
#include "router/storage/network_io.h"
#include "router/storage/routing_sections.h"
#include "router/tools/absl_fmt.h"
#include "router/tools/flags.h"
#include "router/tools/terminal_progress.h"
#include "spdlog/sinks/stdout_color_sinks.h"
#include "spdlog/spdlog.h"

namespace evr {
namespace {

constexpr char kUsage[] = R"(usage:
  evr-prepare --roads FILE [--roads FILE ...] [--stations FILE ...] [--profile NAME|FILE]
              [--max-snap-km KM] [--station-type fast|normal|all] [--min-kw KW]
              [--commissioned-before YYYY-MM-DD]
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

// A number >= 0 (finite), handed to `store`; the old parser's message.
Flags::Setter NonNegative(std::function<void(double)> store) {
  return [store = std::move(store)](const std::string& v) {
    double x = 0;
    if (!absl::SimpleAtod(v, &x) || !std::isfinite(x) || x < 0) {
      return absl::InvalidArgumentError(absl::StrCat("'", v, "' is not a number >= 0"));
    }
    store(x);
    return absl::OkStatus();
  };
}

Flags::Setter AppendTo(std::vector<std::string>* out) {
  return [out](const std::string& v) {
    out->push_back(v);
    return absl::OkStatus();
  };
}

void AddFlags(Flags& flags, Options& o) {
  PrepareOptions& p = o.prepare;
  flags.Repeated("--roads", "FILE", "road network (.osm.pbf, .osm, .osm.gz, .osm.bz2, .graphml); repeatable",
                 AppendTo(&p.roads));
  flags.Repeated("--stations", "FILE", "charging stations (register CSV, our CSV or OSM); repeatable",
                 AppendTo(&p.stations));
  flags.String("--profile", "NAME|FILE", &p.profile, "vehicle profile: paper (default), car, autobahn or a file");
  flags.String("--out", "FILE", &p.out, "the data set to write");
  flags.String("--verify", "FILE", &o.verify, "print what a data set holds");
  flags.String("--log-level", "LEVEL", &o.log_level, "debug, info, warn or error (default info)");
  flags.Value("--station-type", "fast|normal|all", "which stations to keep", [&p](const std::string& v) {
    if (v == "fast") {
      p.filter.type = StationFilter::Type::kFast;
    } else if (v == "normal") {
      p.filter.type = StationFilter::Type::kNormal;
    } else if (v == "all") {
      p.filter.type = StationFilter::Type::kAll;
    } else {
      return absl::InvalidArgumentError(absl::StrCat("'", v, "' is not fast, normal or all"));
    }
    return absl::OkStatus();
  });
  flags.Value("--max-snap-km", "KM", "farthest a station may be from a road",
              NonNegative([&p](double x) { p.max_snap_km = x; }));
  flags.Value("--min-kw", "KW", "drop stations below this power", NonNegative([&p](double x) { p.filter.min_kw = x; }));
  flags.Value("--commissioned-before", "DATE", "BNetzA: only chargers commissioned before this day (YYYY-MM-DD)",
              [&p](const std::string& v) {
                std::optional<std::string> date = ParseCommissioningDate(v);
                if (!date) return absl::InvalidArgumentError(absl::StrCat("'", v, "' is not a date YYYY-MM-DD"));
                p.filter.commissioned_before = *date;
                return absl::OkStatus();
              });
  flags.Value("--tree-budget-kwh", "KWH",
              "energy budget of the station trees (default 100, or 20 where a Pareto CH keeps a core)",
              NonNegative([&p](double x) { p.routing.tree_budget_mwh = static_cast<uint64_t>(x * 1e6); }));
  flags.Value("--pair-budget-kwh", "KWH", "energy budget of the exact station pairs (default 40; 0: none)",
              NonNegative([&p](double x) { p.routing.pair_budget_mwh = static_cast<uint64_t>(x * 1e6); }));
  flags.Value("--threads", "N", "preprocessing threads",
              NonNegative([&p](double x) { p.routing.threads = std::max(1, static_cast<int>(x)); }));
  flags.Value("--pareto-core-degree", "D", "largest average degree of the Pareto CH core",
              NonNegative([&p](double x) { p.routing.pareto_ch.max_core_average_degree = x; }));
  flags.Switch("--no-trees", &p.routing.trees, false, "no station trees");
  flags.Switch("--no-table", &p.routing.table, false, "no station table");
  flags.Switch("--no-progress", &o.progress, false, "no progress bar");
  flags.Pair("--export-dimacs", "PREFIX FILE.evr", &o.export_dimacs_prefix, &o.export_dimacs_input,
             "write a data set's network as DIMACS files");
  flags.Pair("--export-geojson", "FILE.geojson FILE.evr", &o.export_geojson_path, &o.export_geojson_input,
             "write a data set's network as GeoJSON");
}

// What one flag cannot tell: which mode was asked for, and whether it has what it needs.
absl::Status CheckModes(const Options& o) {
  const bool exporting = !o.export_dimacs_input.empty() || !o.export_geojson_input.empty();
  if (exporting &&
      (!o.prepare.roads.empty() || !o.prepare.stations.empty() || !o.prepare.out.empty() || !o.verify.empty())) {
    return absl::InvalidArgumentError(
        "--export-dimacs and --export-geojson read a data set; they cannot be combined with --roads, --stations, "
        "--out or --verify");
  }
  if (exporting) return absl::OkStatus();
  if (o.verify.empty() && (o.prepare.roads.empty() || o.prepare.out.empty())) {
    return absl::InvalidArgumentError("need --roads and --out (or --verify FILE)");
  }
  return absl::OkStatus();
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
  // Every routing section's indices too, as the servers check them at load.
  if (absl::StatusOr<RoutingData> routing = LoadRoutingData(*ds); !routing.ok()) {
    spdlog::error("{}: {}", path, routing.status().message());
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
  std::printf(
      "%.*s export: %s\nsource: %s\nfingerprint: %016llx\nnodes: %u\narcs: %u\narc alternatives: %u\n"
      "stations: %u\n",
      static_cast<int>(what.size()), what.data(), output.c_str(), input.c_str(),
      static_cast<unsigned long long>(ds->fingerprint()), network->node_count(), network->arc_count(), alternatives,
      network->station_count());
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
  p.version = std::string(ProgramVersion());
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
  evr::Options options;
  evr::Flags flags("evr-prepare", evr::kUsage);
  evr::AddFlags(flags, options);
  if (std::optional<int> rc = flags.Parse(argc, argv)) return *rc;
  if (absl::Status s = evr::CheckModes(options); !s.ok()) return flags.UsageError(s.message());
  spdlog::set_level(spdlog::level::from_str(options.log_level));
  if (!options.verify.empty()) return evr::PrintSummary(options.verify);
  if (!options.export_dimacs_input.empty() || !options.export_geojson_input.empty()) return evr::Export(options);
  return evr::Prepare(options);
}
