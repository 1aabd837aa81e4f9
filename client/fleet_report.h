#ifndef EVROUTE_CLIENT_FLEET_REPORT_H_
#define EVROUTE_CLIENT_FLEET_REPORT_H_

// The files one fleet run writes (the contract with evr-experiments, see docs/fleet.md):
// vehicles.csv, stations_hourly.csv, statistics.csv, rpc_latency.csv, summary.json, summary.md.

#include <string>
#include <vector>

#include "absl/status/status.h"
#include "client/fleet_api.h"
#include "client/fleet_sim.h"

namespace evr::fleet {

struct RunInfo {
  double penetration = 0;
  std::string strategy = "adaptive";
  uint64_t seed = 1;
  bool statistics = false;
  double distance_km = 500;
  double requested_km = 500;
  bool distance_scaled = false;
  double diameter_km = 0;
  double wall_s = 0;
  double cpu_s = 0;
  std::string scenario;
  std::string router, csdb;
};

// "station,weekday,hour,utilization" (station: the numeric id): the day's hourly utilization as Monday (weekday 0),
// every station and hour; the format ImportStatistics reads (feed it to --statistics).
std::string StatisticsCsv(const SimResult& result, const std::vector<StationSpec>& stations);

// The human summary (Markdown tables), as printed on stdout and written to summary.md.
std::string SummaryMarkdown(const RunInfo& info, const SimResult& result,
                            const std::vector<LatencyRecorder::Summary>& latency);

// Writes all six files into `dir` (created if missing).
absl::Status WriteOutputs(const std::string& dir, const RunInfo& info, const SimResult& result,
                          const std::vector<StationSpec>& stations,
                          const std::vector<LatencyRecorder::Summary>& latency);

}  // namespace evr::fleet

#endif  // EVROUTE_CLIENT_FLEET_REPORT_H_
