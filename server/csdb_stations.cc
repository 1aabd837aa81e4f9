#include "server/csdb_stations.h"

#include "absl/strings/str_cat.h"
#include "router/network/road_network.h"
#include "router/storage/dataset.h"
#include "router/storage/network_io.h"

namespace evr::server {
namespace {

absl::Status CheckTotalPoints(const std::string& path, uint64_t total) {
  if (total <= kMaxTotalStationPoints) return absl::OkStatus();
  return absl::InvalidArgumentError(
      absl::StrCat(path, ": ", total, " charge points in all; at most ", kMaxTotalStationPoints, " are supported"));
}

}  // namespace

absl::StatusOr<std::vector<csdb::Station>> LoadStationsFromDataSet(const std::string& path) {
  absl::StatusOr<DataSet> ds = DataSet::Open(path);
  if (!ds.ok()) return ds.status();
  absl::StatusOr<RoadNetworkView> view = NetworkFromDataSet(*ds);
  if (!view.ok()) return view.status();
  // NetworkFromDataSet has checked the station limits (CheckNetwork); checked again here because
  // the points are allocated right below, and a count nobody checked would size that memory.
  uint64_t total_points = 0;
  for (uint32_t points : view->station_points) {
    if (points > kMaxStationPoints) {
      return absl::DataLossError(absl::StrCat(path, ": a station has ", points, " charge points (at most ",
                                              kMaxStationPoints, " are supported)"));
    }
    total_points += points;
  }
  if (absl::Status s = CheckTotalPoints(path, total_points); !s.ok()) return s;
  std::vector<csdb::Station> out(view->station_count());
  for (uint32_t i = 0; i < view->station_count(); ++i) {
    csdb::Station& s = out[i];
    s.id = csdb::StationId(i);
    s.source_id = std::string(view->station_source_id[i]);
    s.name = std::string(view->station_name[i]);
    const LatLon p = FromFixed(view->station_coord[i]);
    s.lat = p.lat;
    s.lon = p.lon;
    // The data set's plug groups (one "any" group of all points at max kW without plug sections).
    // csdb::Connectors has ConnectorMask's bits, so the mask passes as it is.
    static_assert(sizeof(csdb::Connectors) == sizeof(ConnectorMask));
    std::vector<csdb::PointGroup> groups;
    for (const StationPlug& g : StationPlugs(*view, i)) {
      groups.push_back({static_cast<csdb::Connectors>(g.connectors), static_cast<double>(g.kw), g.points});
    }
    s.points = csdb::PointsOfGroups(groups);
  }
  return out;
}

absl::StatusOr<std::vector<csdb::Station>> LoadStationsFromFile(const std::string& path, const StationFilter& filter,
                                                                ImportIssues* issues) {
  absl::StatusOr<StationImport> imported = ImportStationsFile(path, filter);
  if (!imported.ok()) return imported.status();
  if (issues != nullptr) *issues = imported->issues;
  uint64_t total_points = 0;
  for (const StationInput& in : imported->stations) total_points += in.points;
  if (absl::Status s = CheckTotalPoints(path, total_points); !s.ok()) return s;
  std::vector<csdb::Station> out;
  out.reserve(imported->stations.size());
  for (const StationInput& in : imported->stations) {
    csdb::Station s;
    s.id = csdb::StationId(static_cast<uint32_t>(out.size()));
    s.source_id = in.source_id;
    s.name = in.name;
    s.lat = in.position.lat;
    s.lon = in.position.lon;
    std::vector<csdb::PointGroup> groups;
    uint64_t grouped = 0;
    for (const ChargePointInput& g : in.plugs) {
      groups.push_back({static_cast<csdb::Connectors>(g.connectors), g.kw, g.count});
      grouped += g.count;
    }
    // The importers make the groups sum to the points; a source that tells none has one "any" group.
    if (grouped != in.points) groups = {{csdb::kAnyConnectors, in.max_kw, in.points}};
    s.points = csdb::PointsOfGroups(groups);
    out.push_back(std::move(s));
  }
  if (out.empty()) return absl::InvalidArgumentError(absl::StrCat(path, ": no stations passed the filter"));
  return out;
}

}  // namespace evr::server
