#include "server/csdb_stations.h"

#include "absl/strings/str_cat.h"
#include "router/storage/dataset.h"
#include "router/storage/network_io.h"

namespace evr::server {

absl::StatusOr<std::vector<csdb::Station>> LoadStationsFromDataSet(const std::string& path) {
  absl::StatusOr<DataSet> ds = DataSet::Open(path);
  if (!ds.ok()) return ds.status();
  absl::StatusOr<RoadNetworkView> view = NetworkFromDataSet(*ds);
  if (!view.ok()) return view.status();
  std::vector<csdb::Station> out(view->station_count());
  for (uint32_t i = 0; i < view->station_count(); ++i) {
    csdb::Station& s = out[i];
    s.id = csdb::StationId(i);
    s.source_id = std::string(view->station_source_id[i]);
    s.name = std::string(view->station_name[i]);
    const LatLon p = FromFixed(view->station_coord[i]);
    s.lat = p.lat;
    s.lon = p.lon;
    s.points.assign(view->station_points[i], csdb::ChargePoint{static_cast<double>(view->station_max_kw[i])});
  }
  return out;
}

absl::StatusOr<std::vector<csdb::Station>> LoadStationsFromFile(const std::string& path, const StationFilter& filter) {
  absl::StatusOr<StationImport> imported = ImportStationsFile(path, filter);
  if (!imported.ok()) return imported.status();
  std::vector<csdb::Station> out;
  out.reserve(imported->stations.size());
  for (const StationInput& in : imported->stations) {
    csdb::Station s;
    s.id = csdb::StationId(static_cast<uint32_t>(out.size()));
    s.source_id = in.source_id;
    s.name = in.name;
    s.lat = in.position.lat;
    s.lon = in.position.lon;
    s.points.assign(in.points, csdb::ChargePoint{in.max_kw});
    out.push_back(std::move(s));
  }
  if (out.empty()) return absl::InvalidArgumentError(absl::StrCat(path, ": no stations passed the filter"));
  return out;
}

}  // namespace evr::server
