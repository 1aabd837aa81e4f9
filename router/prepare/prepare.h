#ifndef EVROUTE_ROUTER_PREPARE_PREPARE_H_
#define EVROUTE_ROUTER_PREPARE_PREPARE_H_

#include <functional>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "router/base/progress.h"
#include "router/import/station_import.h"
#include "router/precompute/precompute_routing.h"

namespace evr {

// The whole offline pipeline behind evr-prepare: roads and station lists in, one data set file
// out. The main parses flags and prints; everything else happens here, so that tests and other
// tools run the same steps.
struct PrepareOptions {
  std::vector<std::string> roads;     // .osm.pbf / .osm / .osm.gz / .osm.bz2 / .opl / .graphml
  std::vector<std::string> stations;  // BNetzA CSV, our CSV, or an OSM file
  std::string profile = "paper";      // built-in name or profile file
  double max_snap_km = 2;
  StationFilter filter;
  RoutingPrecomputeOptions routing;
  std::string out;
  std::string version = "unknown";  // written into the data set's meta text
};

// Messages as the pipeline goes: `warning` for problems in the input, else information.
using PrepareLog = std::function<void(bool warning, const std::string& message)>;

// True for the file names the OSM importer reads.
bool IsOsmFile(const std::string& path);

// Runs the pipeline and writes `options.out`. Errors name the file or the step that failed.
absl::Status PrepareDataSet(const PrepareOptions& options, const PrepareLog& log = {},
                            const ProgressCallback& progress = {});

}  // namespace evr

#endif  // EVROUTE_ROUTER_PREPARE_PREPARE_H_
