#include "client/experiments_grid.h"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "spdlog/spdlog.h"

namespace evr {
namespace fs = std::filesystem;

std::string RunName(const std::string& strategy, double penetration, int seed, bool statistics) {
  const double percent = penetration * 100.0;
  const double rounded = std::round(percent);
  std::string p = std::fabs(percent - rounded) < 1e-6 ? absl::StrFormat("%03d", static_cast<int>(rounded))
                                                      : absl::StrFormat("%05.1f", percent);
  // CSDB scenario names allow only a-z, 0-9, '-' and '_' (and the name is part of one).
  std::replace(p.begin(), p.end(), '.', '_');
  return absl::StrCat(strategy, "-p", p, "-s", seed, statistics ? "-stats" : "");
}

absl::StatusOr<std::vector<RunSpec>> ExpandGrid(const ExperimentConfig& config) {
  std::vector<RunSpec> sources;  // runs without statistics
  std::vector<RunSpec> fed;      // runs that load a source's statistics
  std::map<std::string, RunSpec> by_name;
  auto add = [&](const RunSpec& spec) -> absl::Status {
    auto [it, inserted] = by_name.emplace(spec.name, spec);
    if (inserted) {
      (spec.statistics ? fed : sources).push_back(spec);
    } else if (std::fabs(it->second.penetration - spec.penetration) > 1e-9) {
      return absl::InvalidArgumentError(absl::StrCat("penetrations ", it->second.penetration, " and ", spec.penetration,
                                                     " give the same run name ", spec.name));
    }
    return absl::OkStatus();
  };
  auto plain = [](const std::string& strategy, double p, int seed) {
    return RunSpec{RunName(strategy, p, seed, false), strategy, p, seed, false, ""};
  };
  auto with_statistics = [](const std::string& strategy, double p, int seed) {
    // Statistics come from the adaptive day of the same penetration and seed, as the paper
    // generated them "from the simulation runs of the first experiment".
    return RunSpec{RunName(strategy, p, seed, true), strategy, p, seed, true, RunName("adaptive", p, seed, false)};
  };
  std::vector<double> stat_pens = config.statistics_penetrations;
  if (stat_pens.empty()) {
    for (double p : config.penetrations) {
      if (p > 0) stat_pens.push_back(p);
    }
  }
  for (int k = 0; k < config.seeds; ++k) {
    const int seed = config.first_seed + k;
    if (config.penetration_experiment) {
      for (double p : config.penetrations) {
        if (absl::Status s = add(plain("adaptive", p, seed)); !s.ok()) return s;
      }
    }
    if (config.statistics_experiment) {
      for (double p : stat_pens) {
        if (absl::Status s = add(plain("adaptive", p, seed)); !s.ok()) return s;
        if (absl::Status s = add(with_statistics("adaptive", p, seed)); !s.ok()) return s;
      }
    }
    for (double p : config.strategy_penetrations) {
      for (const std::string& strategy : config.strategies) {
        if (config.strategy_statistics) {
          if (absl::Status s = add(plain("adaptive", p, seed)); !s.ok()) return s;
          if (absl::Status s = add(with_statistics(strategy, p, seed)); !s.ok()) return s;
        } else {
          if (absl::Status s = add(plain(strategy, p, seed)); !s.ok()) return s;
        }
      }
    }
  }
  std::vector<RunSpec> out = std::move(sources);
  out.insert(out.end(), fed.begin(), fed.end());
  return out;
}

std::string RunDir(const std::string& out_dir, const std::string& name) {
  return (fs::path(out_dir) / "runs" / name).string();
}

bool RunIsDone(const std::string& out_dir, const std::string& name) {
  std::error_code ec;
  return fs::is_regular_file(fs::path(RunDir(out_dir, name)) / "summary.json", ec);
}

std::vector<std::string> FleetCommand(const RunSpec& run, const ExperimentConfig& config, const std::string& out_dir) {
  std::vector<std::string> argv = {config.fleet,
                                   "--router",
                                   config.router,
                                   "--csdb",
                                   config.csdb,
                                   "--vehicles",
                                   absl::StrCat(config.vehicles),
                                   "--penetration",
                                   absl::StrFormat("%.6g", run.penetration),
                                   "--strategy",
                                   run.strategy,
                                   "--seed",
                                   absl::StrCat(run.seed),
                                   "--scenario",
                                   absl::StrCat(config.scenario_prefix, "-", run.name),
                                   "--no-progress"};
  if (run.statistics) {
    argv.push_back("--statistics");
    argv.push_back((fs::absolute(RunDir(out_dir, run.statistics_source)) / "statistics.csv").string());
  }
  argv.push_back("--out");
  argv.push_back(fs::absolute(RunDir(out_dir, run.name)).string());
  if (config.trip_ends == "population") {
    argv.insert(argv.end(), {"--trip-ends", "population", "--places", fs::absolute(config.places).string()});
  }
  argv.insert(argv.end(), config.fleet_args.begin(), config.fleet_args.end());
  return argv;
}

std::string FindExecutable(const std::string& name) {
  if (name.empty()) return "";
  if (name.find('/') != std::string::npos) return access(name.c_str(), X_OK) == 0 ? name : "";
  const char* path = std::getenv("PATH");
  if (path == nullptr) return "";
  for (absl::string_view dir : absl::StrSplit(path, ':', absl::SkipEmpty())) {
    const std::string candidate = absl::StrCat(dir, "/", name);
    if (access(candidate.c_str(), X_OK) == 0) return candidate;
  }
  return "";
}

namespace {

// Starts `argv` and returns its pid, or -1.
pid_t Spawn(const std::vector<std::string>& argv, const std::string& cwd, const std::string& log_path) {
  std::vector<char*> cargv;
  for (const std::string& a : argv) cargv.push_back(const_cast<char*>(a.c_str()));
  cargv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid != 0) return pid;
  // Child: only async-signal-safe calls until exec.
  if (!log_path.empty()) {
    const int fd = open(log_path.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    if (fd < 0) _exit(126);
    dup2(fd, STDOUT_FILENO);
    dup2(fd, STDERR_FILENO);
    close(fd);
  }
  const int null_fd = open("/dev/null", O_RDONLY);
  if (null_fd >= 0) {
    dup2(null_fd, STDIN_FILENO);
    close(null_fd);
  }
  if (!cwd.empty() && chdir(cwd.c_str()) != 0) _exit(126);
  execv(cargv[0], cargv.data());
  _exit(127);
}

int ExitCode(int status) {
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return -1;
}

std::string DescribeExit(int code) {
  if (code == 127) return "evr-fleet could not be started (exit 127)";
  if (code > 128) return absl::StrCat("evr-fleet was killed by signal ", code - 128);
  return absl::StrCat("evr-fleet exited with status ", code);
}

void WriteText(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::trunc);
  out << text;
}

// OUT/grid.txt: the planned runs, one a line.
void WriteGridFile(const std::vector<RunSpec>& runs, const std::string& out_dir) {
  std::ostringstream grid;
  grid << "# name strategy penetration seed statistics statistics_source\n";
  for (const RunSpec& r : runs) {
    grid << r.name << ' ' << r.strategy << ' ' << absl::StrFormat("%.6g", r.penetration) << ' ' << r.seed << ' '
         << (r.statistics ? "true" : "false") << ' ' << (r.statistics_source.empty() ? "-" : r.statistics_source)
         << '\n';
  }
  WriteText(fs::path(out_dir) / "grid.txt", grid.str());
}

// RunGrid's state between its steps: which runs are done, failed, waiting and running, and the
// progress reported so far.
class GridRunner {
 public:
  GridRunner(const std::vector<RunSpec>& runs, const ExperimentConfig& config, const std::string& out_dir,
             const std::function<void(const GridProgress&)>& progress);

  bool has_pending() const { return !pending_.empty(); }
  // Starts and waits for runs until every run has finished or failed.
  absl::StatusOr<GridOutcome> Run();

 private:
  void StartReady();
  void FailOrphans();
  absl::Status WaitForOne();
  void Report(const std::string& last, bool failed);
  void Fail(const RunSpec& r, const std::string& why);

  const ExperimentConfig& config_;
  const std::string& out_dir_;
  const std::function<void(const GridProgress&)>& progress_;
  GridOutcome outcome_;
  std::set<std::string> ok_;      // runs whose summary.json exists
  std::set<std::string> broken_;  // runs that failed now
  std::vector<const RunSpec*> pending_;
  std::map<pid_t, const RunSpec*> running_;
  std::chrono::steady_clock::time_point start_;
  GridProgress state_;
  int finished_here_ = 0;
};

// Runs done earlier count as skipped; the rest wait.
GridRunner::GridRunner(const std::vector<RunSpec>& runs, const ExperimentConfig& config, const std::string& out_dir,
                       const std::function<void(const GridProgress&)>& progress)
    : config_(config), out_dir_(out_dir), progress_(progress) {
  outcome_.total = static_cast<int>(runs.size());
  for (const RunSpec& r : runs) {
    if (RunIsDone(out_dir, r.name)) {
      ok_.insert(r.name);
      ++outcome_.skipped;
    } else {
      pending_.push_back(&r);
    }
  }
}

absl::StatusOr<GridOutcome> GridRunner::Run() {
  start_ = std::chrono::steady_clock::now();
  state_.total = outcome_.total;
  state_.skipped = outcome_.skipped;
  state_.done = outcome_.skipped;
  Report("", false);
  while (!pending_.empty() || !running_.empty()) {
    StartReady();
    state_.running = static_cast<int>(running_.size());
    if (running_.empty()) {
      if (!pending_.empty()) FailOrphans();
      break;
    }
    if (absl::Status s = WaitForOne(); !s.ok()) return s;
  }
  return outcome_;
}

// Starts what can start, up to config_.jobs at once; a run waits for its statistics source.
void GridRunner::StartReady() {
  for (auto it = pending_.begin(); it != pending_.end() && static_cast<int>(running_.size()) < config_.jobs;) {
    const RunSpec& r = **it;
    if (r.statistics && broken_.count(r.statistics_source) > 0) {
      Fail(r, absl::StrCat("its statistics source ", r.statistics_source, " failed"));
      Report(r.name, true);
      it = pending_.erase(it);
      continue;
    }
    if (r.statistics && ok_.count(r.statistics_source) == 0) {
      ++it;
      continue;
    }
    const fs::path dir = RunDir(out_dir_, r.name);
    std::error_code e;
    fs::create_directories(dir, e);
    fs::remove(dir / "failed.txt", e);
    const std::vector<std::string> argv = FleetCommand(r, config_, out_dir_);
    WriteText(dir / "command.txt", absl::StrJoin(argv, " ") + "\n");
    fs::remove(dir / "fleet.log", e);
    const pid_t pid = Spawn(argv, "", (dir / "fleet.log").string());
    if (pid < 0) {
      Fail(r, "fork failed");
      Report(r.name, true);
    } else {
      running_.emplace(pid, &r);
      spdlog::debug("started {} (pid {})", r.name, pid);
    }
    it = pending_.erase(it);
  }
}

// Only runs whose sources are neither done nor running are left: cannot happen with ExpandGrid's
// order, but a hand-made list could; fail them instead of spinning.
void GridRunner::FailOrphans() {
  for (const RunSpec* r : pending_) {
    Fail(*r, absl::StrCat("its statistics source ", r->statistics_source, " is not in the grid"));
  }
  pending_.clear();
  Report("", true);
}

// Waits for one child; one of ours counts as succeeded only with its summary.json.
absl::Status GridRunner::WaitForOne() {
  int status = 0;
  const pid_t pid = waitpid(-1, &status, 0);
  if (pid < 0) {
    if (errno == EINTR) return absl::OkStatus();
    return absl::InternalError("waitpid failed");
  }
  const auto it = running_.find(pid);
  if (it == running_.end()) return absl::OkStatus();  // not one of ours
  const RunSpec& r = *it->second;
  running_.erase(it);
  state_.running = static_cast<int>(running_.size());
  const int code = ExitCode(status);
  if (code != 0) {
    Fail(r, DescribeExit(code) + "; see fleet.log");
    Report(r.name, true);
  } else if (!RunIsDone(out_dir_, r.name)) {
    Fail(r, "evr-fleet exited 0 but wrote no summary.json");
    Report(r.name, true);
  } else {
    ok_.insert(r.name);
    ++outcome_.succeeded;
    ++state_.done;
    ++finished_here_;
    Report(r.name, false);
  }
  return absl::OkStatus();
}

void GridRunner::Report(const std::string& last, bool failed) {
  state_.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  state_.last = last;
  state_.last_failed = failed;
  const int remaining = state_.total - state_.done;
  // Runs in flight finish in parallel, so the rate is runs per wall second, not per run.
  state_.eta_s = finished_here_ > 0 ? state_.elapsed_s / finished_here_ * remaining : -1;
  if (progress_) progress_(state_);
}

// Records the failure in the outcome and in the run's failed.txt.
void GridRunner::Fail(const RunSpec& r, const std::string& why) {
  broken_.insert(r.name);
  outcome_.failed.emplace_back(r.name, why);
  std::error_code e;
  fs::create_directories(RunDir(out_dir_, r.name), e);
  WriteText(fs::path(RunDir(out_dir_, r.name)) / "failed.txt", why + "\n");
  spdlog::warn("run {} failed: {}", r.name, why);
  ++state_.failed;
  ++state_.done;
  ++finished_here_;
}

}  // namespace

int RunProcess(const std::vector<std::string>& argv, const std::string& cwd, const std::string& log_path) {
  if (argv.empty()) return -1;
  const pid_t pid = Spawn(argv, cwd, log_path);
  if (pid < 0) return -1;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return -1;
  }
  return ExitCode(status);
}

absl::StatusOr<GridOutcome> RunGrid(const std::vector<RunSpec>& runs, const ExperimentConfig& config,
                                    const std::string& out_dir,
                                    const std::function<void(const GridProgress&)>& progress) {
  std::error_code ec;
  fs::create_directories(fs::path(out_dir) / "runs", ec);
  if (ec) return absl::FailedPreconditionError(absl::StrCat("cannot create ", out_dir, "/runs: ", ec.message()));
  WriteGridFile(runs, out_dir);
  GridRunner runner(runs, config, out_dir, progress);
  if (runner.has_pending() && access(config.fleet.c_str(), X_OK) != 0) {
    return absl::FailedPreconditionError(absl::StrCat("evr-fleet not found or not executable: '", config.fleet,
                                                      "' (give fleet = PATH or --fleet PATH)"));
  }
  return runner.Run();
}

}  // namespace evr
