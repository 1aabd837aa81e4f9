#ifndef EVROUTE_CLIENT_EXPERIMENTS_GRID_H_
#define EVROUTE_CLIENT_EXPERIMENTS_GRID_H_

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/statusor.h"
#include "client/experiments_config.h"

namespace evr {

// One evr-fleet day of the grid. Its directory is OUT/runs/<name>/.
struct RunSpec {
  std::string name;  // e.g. "adaptive-p050-s3-stats"
  std::string strategy;
  double penetration = 0;
  int seed = 0;
  bool statistics = false;
  // The run whose statistics.csv this run loads (--statistics); empty without statistics.
  std::string statistics_source;
};

// "<strategy>-p<percent, 3 digits>-s<seed>[-stats]"; a non-integer percent keeps one decimal
// after a '_' (12.5 % -> "p012_5"), since the name is also part of a CSDB scenario name.
std::string RunName(const std::string& strategy, double penetration, int seed, bool statistics);

// Expands the config into runs, each once (experiments share runs: experiment 1's adaptive runs
// are experiment 2's sources and experiment 3's "adaptive" without statistics). A run comes after
// the run it reads statistics from.
absl::StatusOr<std::vector<RunSpec>> ExpandGrid(const ExperimentConfig& config);

// The evr-fleet command line of one run (argv[0] = the fleet binary).
std::vector<std::string> FleetCommand(const RunSpec& run, const ExperimentConfig& config, const std::string& out_dir);

std::string RunDir(const std::string& out_dir, const std::string& name);

// A run counts as done when its summary.json exists (evr-fleet writes it last), so an
// interrupted grid resumes where it stopped.
bool RunIsDone(const std::string& out_dir, const std::string& name);

struct GridProgress {
  int total = 0;
  int done = 0;  // finished now or earlier (skipped), failed included
  int failed = 0;
  int skipped = 0;  // already done before this invocation
  int running = 0;
  double elapsed_s = 0;
  double eta_s = -1;  // unknown until a run has finished
  std::string last;   // the run that just finished ("" on the first call)
  bool last_failed = false;
};

struct GridOutcome {
  int total = 0;
  int skipped = 0;
  int succeeded = 0;
  std::vector<std::pair<std::string, std::string>> failed;  // run name, why
};

// Runs every run not done yet, up to config.jobs evr-fleet processes at once; each writes its
// stdout and stderr to runs/<name>/fleet.log. A failed run (exit status, signal, or no
// summary.json) is recorded in runs/<name>/failed.txt and in the outcome; the grid goes on, and
// runs that would read its statistics fail as well. Writes OUT/grid.txt (the planned runs) first.
// Errors only when nothing can start (no fleet binary, unwritable OUT).
absl::StatusOr<GridOutcome> RunGrid(const std::vector<RunSpec>& runs, const ExperimentConfig& config,
                                    const std::string& out_dir,
                                    const std::function<void(const GridProgress&)>& progress);

// Runs `argv` with its working directory `cwd` (empty = ours) and stdout+stderr appended to
// `log_path` (empty = ours); returns the exit status, 128 + signal, or -1 when it could not start.
int RunProcess(const std::vector<std::string>& argv, const std::string& cwd, const std::string& log_path);

// `name` if it contains a '/', else its first match in PATH; empty when not found.
std::string FindExecutable(const std::string& name);

}  // namespace evr

#endif  // EVROUTE_CLIENT_EXPERIMENTS_GRID_H_
