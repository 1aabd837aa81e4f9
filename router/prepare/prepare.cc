#include "router/prepare/prepare.h"

#include <filesystem>
#include <utility>

#include "absl/status/statusor.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "router/build/network_build.h"
#include "router/import/graphml_import.h"
#include "router/import/osm_import.h"
#include "router/import/profile.h"
#include "router/import/station_import.h"
#include "router/model/energy_model.h"
#include "router/network/road_network.h"
#include "router/storage/dataset.h"
#include "router/storage/network_io.h"

namespace evr {
namespace {

// The steps of one run share the inputs' fingerprint and their description for the meta text.
class Pipeline {
 public:
  Pipeline(const PrepareOptions& options, const PrepareLog& log, const ProgressCallback& progress)
      : o_(options), log_(log), progress_(progress) {}

  absl::Status Run();

 private:
  void Info(const std::string& m) const {
    if (log_) log_(false, m);
  }
  void Warn(const std::string& m) const {
    if (log_) log_(true, m);
  }
  void LogIssues(const std::string& source, const ImportIssues& issues) const;
  absl::Status Fingerprint(absl::string_view role, const std::string& path);
  absl::Status ImportRoads();
  absl::Status ImportStations();
  std::string MetaText(const NetworkBuildStats& stats, const PaperEnergyModel& energy) const;
  absl::Status Precompute(const RoadNetwork& network, DataSetWriter* writer);

  const PrepareOptions& o_;
  const PrepareLog& log_;
  const ProgressCallback& progress_;
  Profile profile_;
  std::string fingerprint_text_, meta_inputs_;
  RoadInput roads_;
  std::vector<StationInput> stations_;
  int64_t stations_rows_ = 0, stations_filtered_ = 0, stations_invalid_ = 0;
};

void Pipeline::LogIssues(const std::string& source, const ImportIssues& issues) const {
  if (issues.count() == 0) return;
  Warn(absl::StrCat(source, ": ", issues.count(), " problem(s) in the input; the first:"));
  for (const std::string& m : issues.first_messages()) Warn(absl::StrCat("  ", m));
}

// Every input file's hash goes into the data set's fingerprint, so a changed input means a
// different data set.
absl::Status Pipeline::Fingerprint(absl::string_view role, const std::string& path) {
  absl::StatusOr<uint64_t> h = HashFile(path);
  if (!h.ok()) return absl::NotFoundError(absl::StrCat(role, " file ", path, ": cannot read"));
  absl::StrAppendFormat(&fingerprint_text_, "%s %016x\n", role, *h);
  absl::StrAppendFormat(&meta_inputs_, "input %s: %s (xxh3 %016x)\n", role,
                        std::filesystem::path(path).filename().string(), *h);
  return absl::OkStatus();
}

absl::Status Pipeline::ImportRoads() {
  OsmImporter osm_roads(profile_, &roads_);
  for (const std::string& path : o_.roads) {
    if (absl::Status s = Fingerprint("roads", path); !s.ok()) return s;
    const int64_t kept_before = roads_.ways_read - roads_.ways_skipped;
    absl::Status status;
    if (IsOsmFile(path)) {
      status = osm_roads.ImportFile(path, progress_);
    } else if (absl::EndsWith(path, ".graphml")) {
      status = ImportGraphMlFile(path, profile_, &roads_);
    } else {
      status = absl::InvalidArgumentError(
          absl::StrCat(path, ": unknown road file format (expected .osm.pbf, .osm, .osm.gz, .osm.bz2 or .graphml)"));
    }
    if (!status.ok()) return status;
    const int64_t kept = roads_.ways_read - roads_.ways_skipped - kept_before;
    Info(absl::StrCat(path, ": ", kept, " road ways kept"));
    if (kept == 0) Warn(absl::StrCat(path, ": no roads matching profile '", profile_.name, "'"));
  }
  Info(absl::StrCat("roads: ", roads_.ways_read, " ways read, ", roads_.ways_skipped,
                    " skipped by the profile or unusable"));
  LogIssues("roads", roads_.issues);
  return absl::OkStatus();
}

absl::Status Pipeline::ImportStations() {
  for (const std::string& path : o_.stations) {
    if (absl::Status s = Fingerprint("stations", path); !s.ok()) return s;
    absl::StatusOr<StationImport> imported;
    if (IsOsmFile(path)) {
      if (!o_.filter.commissioned_before.empty()) {
        return absl::InvalidArgumentError(absl::StrCat(
            path, ": OSM stations have no commissioning dates: --commissioned-before needs a BNetzA register"));
      }
      StationImport from_osm;
      OsmImporter osm_stations(profile_, nullptr, &from_osm, o_.filter);
      if (absl::Status s = osm_stations.ImportFile(path, progress_); !s.ok()) return s;
      imported = std::move(from_osm);
    } else {
      imported = ImportStationsFile(path, o_.filter);
    }
    if (!imported.ok()) return imported.status();
    Info(absl::StrCat(path, ": ", imported->rows_read, " rows, ", imported->stations.size(), " stations, ",
                      imported->rows_filtered, " filtered out, ", imported->rows_invalid, " invalid"));
    LogIssues(path, imported->issues);
    stations_rows_ += imported->rows_read;
    stations_filtered_ += imported->rows_filtered;
    stations_invalid_ += imported->rows_invalid;
    for (StationInput& s : imported->stations) stations_.push_back(std::move(s));
    // Every source is checked on its own; together they must fit too.
    if (stations_.size() > kMaxStations) return TooManyStations();
  }
  uint64_t points = 0;
  for (const StationInput& s : stations_) points += s.points;
  if (points > kMaxTotalStationPoints) {
    return absl::InvalidArgumentError(absl::StrCat("the stations have ", points, " charge points in all; at most ",
                                                   kMaxTotalStationPoints, " are supported"));
  }
  return absl::OkStatus();
}

std::string Pipeline::MetaText(const NetworkBuildStats& stats, const PaperEnergyModel& energy) const {
  std::string meta = absl::StrCat("format version: ", kDataSetFormatVersion, "\ncreated by: evr-prepare ", o_.version,
                                  "\nprofile: ", profile_.name, "\nenergy model: ", energy.Describe(),
                                  "\nmax snap km: ", o_.max_snap_km, "\n");
  absl::StrAppend(&meta, meta_inputs_);
  absl::StrAppendFormat(&meta,
                        "segments read: %d\nstrongly connected components: %d\nlargest component nodes: %d\n"
                        "largest component arcs: %d\nnodes after chain compression: %d\n"
                        "station rows read: %d\nstation rows filtered out: %d\nstation rows invalid: %d\n"
                        "stations read: %d\nstations attached: %d\nstations left out: %d\n",
                        stats.input_arcs, stats.components, stats.scc_nodes, stats.scc_arcs, stats.compressed_nodes,
                        stations_rows_, stations_filtered_, stations_invalid_, stats.stations_read,
                        stats.stations_attached, stats.stations_left_out);
  return meta;
}

absl::Status Pipeline::Precompute(const RoadNetwork& network, DataSetWriter* writer) {
  const std::vector<float> level_caps = SpeedLevelCaps(profile_);
  if (level_caps.size() > 4) {
    return absl::InvalidArgumentError(absl::StrCat("profile '", profile_.name, "' has ", level_caps.size(),
                                                   " speed levels; the station table encodes at most 4"));
  }
  RoutingPrecomputeStats routing;
  PrecomputeRouting(View(network), level_caps, o_.routing, writer, &routing, progress_);
  Info(absl::StrFormat("CH time: %d shortcuts in %.2f s; CH energy: %d shortcuts in %.2f s", routing.ch_time.shortcuts,
                       routing.ch_time.seconds, routing.ch_energy.shortcuts, routing.ch_energy.seconds));
  for (size_t level = 0; level < routing.pareto_ch.size(); ++level) {
    const ParetoChBuildStats& ps = routing.pareto_ch[level];
    Info(absl::StrFormat("Pareto CH level %d (%g km/h cap): %d shortcut labels, core %d nodes / %d arcs, %.2f s", level,
                         level_caps[level], ps.shortcut_labels, ps.core_nodes, ps.core_arcs, ps.seconds));
  }
  if (o_.routing.trees) {
    const double per_pair =
        routing.table_pairs ? static_cast<double>(routing.table_bytes) / static_cast<double>(routing.table_pairs) : 0.0;
    Info(absl::StrFormat(
        "station trees (%.0f kWh): %d labels in %.2f s; table: %d pairs, %d bytes (%.1f B per pair) in %.2f s",
        static_cast<double>(routing.tree_budget_mwh) / 1e6, routing.tree_labels, routing.trees_seconds,
        routing.table_pairs, routing.table_bytes, per_pair, routing.table_seconds));
  }
  if (o_.routing.pair_budget_mwh > 0) {
    Info(absl::StrFormat("station pairs (%.0f kWh): %d labels swept, %d pairs, %d points, %d bytes in %.2f s",
                         static_cast<double>(o_.routing.pair_budget_mwh) / 1e6, routing.pairs.labels,
                         routing.pairs_count, routing.pairs.points, routing.pairs_bytes, routing.pairs.seconds));
  }
  return absl::OkStatus();
}

absl::Status Pipeline::Run() {
  absl::StatusOr<Profile> profile = LoadProfile(o_.profile);
  if (!profile.ok()) return profile.status();
  profile_ = *std::move(profile);
  fingerprint_text_ =
      absl::StrCat("format ", kDataSetFormatVersion, "\n", profile_.ToText(), "max_snap_km ", o_.max_snap_km,
                   "\nstation_type ", static_cast<int>(o_.filter.type), "\nmin_kw ", o_.filter.min_kw, "\n");
  // Only when set, so that the data sets made before the filter existed keep their fingerprint.
  if (!o_.filter.commissioned_before.empty()) {
    absl::StrAppend(&fingerprint_text_, "commissioned_before ", o_.filter.commissioned_before, "\n");
  }
  if (absl::Status s = ImportRoads(); !s.ok()) return s;
  if (absl::Status s = ImportStations(); !s.ok()) return s;

  const PaperEnergyModel energy;
  NetworkBuildStats stats;
  absl::StatusOr<RoadNetwork> network =
      BuildNetwork(roads_, stations_, profile_, energy, {.max_snap_km = o_.max_snap_km}, &stats, progress_);
  if (!network.ok()) {
    return absl::Status(network.status().code(), absl::StrCat("no usable network: ", network.status().message()));
  }
  for (const std::string& e : stats.left_out_examples) Info(absl::StrCat("station left out: ", e));

  DataSetWriter writer;
  writer.set_fingerprint(Hash64(fingerprint_text_.data(), fingerprint_text_.size()));
  writer.AddText("meta", MetaText(stats, energy));
  writer.AddText("profile", profile_.ToText());
  AddNetworkSections(*network, &writer);
  if (absl::Status s = Precompute(*network, &writer); !s.ok()) return s;
  return writer.Write(o_.out);
}

}  // namespace

bool IsOsmFile(const std::string& path) {
  for (const char* ext : {".osm.pbf", ".pbf", ".osm", ".osm.gz", ".osm.bz2", ".opl"}) {
    if (absl::EndsWith(path, ext)) return true;
  }
  return false;
}

absl::Status PrepareDataSet(const PrepareOptions& options, const PrepareLog& log, const ProgressCallback& progress) {
  return Pipeline(options, log, progress).Run();
}

}  // namespace evr
