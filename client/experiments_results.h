#ifndef EVROUTE_CLIENT_EXPERIMENTS_RESULTS_H_
#define EVROUTE_CLIENT_EXPERIMENTS_RESULTS_H_

#include <array>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "absl/status/statusor.h"

namespace evr {

// The paper's peak hours, 15-18 h: the hours starting at 15, 16 and 17.
inline constexpr int kPeakFirstHour = 15;
inline constexpr int kPeakEndHour = 18;

struct LevelResult {
  double vehicles = 0;
  double mean_waiting_s = 0;
  double mean_driving_s = 0;
  double mean_charging_s = 0;
  double mean_total_s = 0;
};

// One station's simulated day, summed over its hours.
struct StationDay {
  double sessions = 0;   // cars charged
  double waiting_s = 0;  // their waits, summed
  double points = 0;
  double max_kw = 0;  // 0: not in the file (evr-fleet wrote it from session 11 on)
};

struct RpcRow {
  std::string method;
  double calls = 0;
  double errors = 0;
  double p50_ms = 0;
  double p90_ms = 0;
  double p99_ms = 0;
  double max_ms = 0;
  double mean_ms = 0;
};

// What the report needs from one evr-fleet output directory.
struct RunResult {
  std::string name;  // the directory's name
  std::string dir;
  bool ok = false;    // summary.json was read
  std::string error;  // why not (failed.txt, missing or bad summary.json), when !ok
  // summary.json
  std::string strategy = "adaptive";
  double penetration = 0;
  int seed = 0;
  bool statistics = false;
  double vehicles = 0;
  double wall_s = 0;
  double cpu_s = 0;
  double wall_ms_per_vehicle = 0;
  double cpu_ms_per_vehicle = 0;
  double unreachable = 0;
  double failed_vehicles = 0;
  double mean_waiting_s = 0;
  double mean_driving_s = 0;
  double mean_charging_s = 0;
  double mean_total_s = 0;
  std::array<LevelResult, 4> levels;  // by_level "0".."3"; vehicles 0 when absent
  // stations_hourly.csv: the mean utilization over the peak hours per station.
  std::map<std::string, double> peak_utilization;
  // stations_hourly.csv: each station's day (stations that charged no car included).
  std::map<std::string, StationDay> station_days;
  // rpc_latency.csv
  std::vector<RpcRow> rpc;
  std::vector<std::string> warnings;  // files that were missing or malformed, besides summary.json
};

// Reads one run directory. Never fails: a run that cannot be read comes back with ok = false and
// the reason, so that the report lists it.
RunResult LoadRun(const std::string& dir);

// The runs under OUT: OUT itself when it holds a summary.json (one evr-fleet directory), else
// every OUT/runs/*/ in name order, plus the runs OUT/grid.txt planned that have no directory.
absl::StatusOr<std::vector<RunResult>> LoadResults(const std::string& out_dir);

// Mean, sample standard deviation, min and max of values (n = 0: all zero).
struct Stat {
  int n = 0;
  double mean = 0;
  double sd = 0;
  double min = 0;
  double max = 0;
};
Stat Summarize(const std::vector<double>& values);

// The readable runs of one setting (penetration compared to 1e-6).
std::vector<const RunResult*> SelectRuns(const std::vector<RunResult>& results, const std::string& strategy,
                                         double penetration, bool statistics);

// The distinct penetrations of the readable runs of a strategy and statistics flag, ascending.
std::vector<double> Penetrations(const std::vector<RunResult>& results, const std::string& strategy, bool statistics);

// The whole file into `out`; false when it cannot be opened.
bool ReadFile(const std::filesystem::path& path, std::string& out);

}  // namespace evr

#endif  // EVROUTE_CLIENT_EXPERIMENTS_RESULTS_H_
