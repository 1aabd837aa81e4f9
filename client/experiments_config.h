#ifndef EVROUTE_CLIENT_EXPERIMENTS_CONFIG_H_
#define EVROUTE_CLIENT_EXPERIMENTS_CONFIG_H_

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"

namespace evr {

// The six charging and routing strategies of the paper's third experiment, in its order.
inline const std::vector<std::string>& PaperStrategies() {
  static const std::vector<std::string> kAll = {"adaptive",    "min-charge", "charge-80",
                                                "full-charge", "fastest",    "economic"};
  return kAll;
}

// What evr-experiments runs and how. The defaults are the paper's grid (penetration 0..100 % in
// 10 % steps, 10 seeds, the six strategies, with/without statistics at L3).
struct ExperimentConfig {
  std::string router;  // evr-fleet --router
  std::string csdb;    // evr-fleet --csdb
  std::string fleet;   // the evr-fleet binary; empty = next to evr-experiments
  int64_t vehicles = 5000;
  int first_seed = 1;
  int seeds = 10;  // seeds first_seed .. first_seed + seeds - 1
  // Experiment 1 (adaptive, no statistics). Shares 0..1.
  bool penetration_experiment = true;
  std::vector<double> penetrations = {0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0};
  // Experiment 2: adaptive with statistics, each fed the statistics.csv of the experiment-1 run
  // of the same penetration and seed.
  bool statistics_experiment = true;
  // Empty = `penetrations` above 0 (at 0 % no vehicle is at level 3).
  std::vector<double> statistics_penetrations;
  // Experiment 3: the strategies at these penetrations, with statistics as in the paper when
  // `strategy_statistics` (fed like experiment 2).
  std::vector<std::string> strategies = PaperStrategies();
  std::vector<double> strategy_penetrations = {0.5};
  bool strategy_statistics = true;
  // The report's peak-hour utilization figure shows these penetrations (those that were run).
  std::vector<double> utilization_penetrations = {0, 0.5, 1.0};
  int jobs = 1;                         // evr-fleet processes at once
  std::string scenario_prefix = "exp";  // CSDB scenario = prefix + "-" + run name
  std::vector<std::string> fleet_args;  // passed to every evr-fleet as is
  // Which network scripts/experiments prepares and serves (issue #16): "skeleton" (the ETISplus
  // Autobahn graph, the default) or "germany-like" (evr-synth grown from the real skeleton, towns
  // and motorway nodes). evr-experiments itself does not use it.
  std::string network = "skeleton";
  // evr-fleet --trip-ends: "uniform" (node pairs) or "population" (at the towns of `places`).
  std::string trip_ends = "uniform";
  std::string places;               // evr-fleet --places, a towns CSV with populations
  std::string gnuplot = "gnuplot";  // a name looked up in PATH, or a path
};

// Sets one key (the config file's key, or a flag's name without "--") from its text value.
// Lists are comma-separated; penetrations are shares (0.5) or percentages ("50%").
absl::Status SetConfigValue(ExperimentConfig& config, std::string_view key, std::string_view value);

// Reads "key = value" lines; '#' starts a comment; blank lines are ignored. Errors name the line
// ("line 3: unknown key 'vehicle'").
absl::Status ParseConfig(std::string_view text, ExperimentConfig& config);

// Checks what only the whole config can tell (a run needs router and csdb, lists not empty, ...).
absl::Status ValidateConfig(const ExperimentConfig& config, bool need_servers);

// The documented keys, one per line with its default, for --help.
std::string ConfigKeysHelp();

// The keys of ConfigKeysHelp(), in its order: each is also a flag of evr-experiments.
std::vector<std::string> ConfigKeys();

}  // namespace evr

#endif  // EVROUTE_CLIENT_EXPERIMENTS_CONFIG_H_
