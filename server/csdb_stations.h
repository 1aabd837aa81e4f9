#ifndef EVROUTE_SERVER_CSDB_STATIONS_H_
#define EVROUTE_SERVER_CSDB_STATIONS_H_

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "csdb/station.h"
#include "router/import/station_import.h"

namespace evr::server {

// The CSDB's station table from a prepared data set: station i of the data set (the router's
// StationId i) is "stations/i". Its points are the data set's plug groups in order, each point with
// its group's connectors and power; a data set without plug sections gives every point "any"
// connector at the station's maximum power (the paper's model). The same from a file below.
absl::StatusOr<std::vector<csdb::Station>> LoadStationsFromDataSet(const std::string& path);

// From a station source as evr-prepare reads it (BNetzA register or our CSV), in file order,
// without snapping to a network. The rows it left out (malformed, beyond the station limits) are
// counted in `issues` with the first few messages, for the caller to log.
absl::StatusOr<std::vector<csdb::Station>> LoadStationsFromFile(const std::string& path, const StationFilter& filter,
                                                                ImportIssues* issues = nullptr);

}  // namespace evr::server

#endif  // EVROUTE_SERVER_CSDB_STATIONS_H_
