// evr-experiments: runs the paper's experiment grid with evr-fleet (one process per simulated
// day, several at once with --jobs) and writes OUT/report.md with the paper's five figures.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iterator>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <unistd.h>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "client/experiments_config.h"
#include "client/experiments_grid.h"
#include "client/experiments_report.h"
#include "client/experiments_results.h"
#include "router/tools/absl_fmt.h"
#include "router/tools/flags.h"
#include "spdlog/sinks/stdout_color_sinks.h"
#include "spdlog/spdlog.h"

namespace evr {
namespace {

constexpr char kUsage[] = R"(usage:
  evr-experiments [--config FILE] [--KEY VALUE ...] --out DIR     run the grid, then write the report
  evr-experiments --report-only --out DIR                          re-render DIR/report.md only
  evr-experiments [--config FILE] [--KEY VALUE ...] --dry-run --out DIR   list the runs, run nothing

Every config key is also a flag (--penetrations 0,0.5,1 --seeds 3 --jobs 2 ...; '_' or '-'); flags
override the file. Boolean keys as flags: --statistics-experiment / --no-statistics-experiment,
--penetration-experiment / --no-penetration-experiment, --strategy-statistics / --no-strategy-statistics.
Other flags: --log-level debug|info|warn|error, --no-progress.

Runs go to DIR/runs/<name>/ (name = strategy-pPCT-sSEED[-stats]); a run whose summary.json exists is
skipped, so the same command resumes. --report-only also accepts a single evr-fleet output directory
(DIR/summary.json) and writes DIR/report.md for that one run.
Exit status: 0 all runs finished and the report was written, 3 the report was written but some runs
failed, 1 error, 2 bad command line.

Config file: "key = value" lines, '#' comments. Keys and defaults (the paper's grid):
)";

struct Args {
  ExperimentConfig config;
  std::string out;
  bool report_only = false;
  bool dry_run = false;
  bool progress = true;
  std::string log_level = "info";
  std::string config_file;
  // Config keys given as flags ("--KEY", value), applied over the file's values once it is read.
  std::vector<std::pair<std::string, std::string>> overrides;
};

// The boolean keys, which are also flags without a value: --KEY-WITH-DASHES / --no-KEY-WITH-DASHES.
constexpr const char* kBooleanKeys[] = {"penetration_experiment", "statistics_experiment", "strategy_statistics"};

// Every config key is a flag, with '_' or '-'; for a boolean key the dashed form is a switch.
void AddConfigKeyFlags(Flags& flags, Args& a) {
  for (const std::string& key : ConfigKeys()) {
    std::string dashed = key;
    std::replace(dashed.begin(), dashed.end(), '_', '-');
    const bool boolean = std::find(std::begin(kBooleanKeys), std::end(kBooleanKeys), key) != std::end(kBooleanKeys);
    std::string names = "--" + key;
    if (boolean) {
      for (const bool on : {true, false}) {
        flags.Action(absl::StrCat(on ? "--" : "--no-", dashed), absl::StrCat(on ? "" : "no ", key),
                     [&a, key, on] { a.overrides.emplace_back("--" + key, on ? "true" : "false"); });
      }
    } else if (dashed != key) {
      names += ",--" + dashed;
    }
    flags.Value(names, "VALUE", "config key " + key, [&a, key](const std::string& v) {
      a.overrides.emplace_back("--" + key, v);
      return absl::OkStatus();
    });
  }
}

void AddFlags(Flags& flags, Args& a) {
  flags.String("--config", "FILE", &a.config_file, "\"key = value\" lines; flags override them");
  flags.String("--out", "DIR", &a.out, "where the runs and the report go (required)");
  flags.String("--log-level", "LEVEL", &a.log_level, "debug, info, warn or error (default info)");
  flags.Switch("--report-only", &a.report_only, true, "re-render DIR/report.md only");
  flags.Switch("--dry-run", &a.dry_run, true, "list the runs, run nothing");
  flags.Switch("--no-progress", &a.progress, false, "no progress line");
  AddConfigKeyFlags(flags, a);
}

// The config file first, then the flags' keys over it; then what only the whole config tells.
absl::Status Configure(Args& a) {
  if (!a.config_file.empty()) {
    std::string text;
    if (!ReadFile(a.config_file, text)) {
      return absl::InvalidArgumentError(absl::StrCat("cannot read config ", a.config_file));
    }
    if (absl::Status s = ParseConfig(text, a.config); !s.ok()) {
      return absl::InvalidArgumentError(absl::StrCat(a.config_file, ": ", s.message()));
    }
  }
  for (const auto& [flag, value] : a.overrides) {
    if (absl::Status s = SetConfigValue(a.config, flag.substr(2), value); !s.ok()) {
      return absl::InvalidArgumentError(absl::StrCat(flag, ": ", s.message()));
    }
  }
  if (a.out.empty()) return absl::InvalidArgumentError("need --out DIR");
  if (!a.report_only) {
    if (absl::Status s = ValidateConfig(a.config, !a.dry_run); !s.ok()) return s;
  }
  return absl::OkStatus();
}

// evr-fleet beside this binary (both are built into build*/client/).
std::string DefaultFleet() {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return "evr-fleet";
  return (self.parent_path() / "evr-fleet").string();
}

std::string Clock(double seconds) {
  if (seconds < 0) return "?";
  const long s = static_cast<long>(seconds);
  return absl::StrFormat("%d:%02d:%02d", s / 3600, (s / 60) % 60, s % 60);
}

int Report(const Args& args) {
  absl::StatusOr<std::vector<RunResult>> results = LoadResults(args.out);
  if (!results.ok()) {
    spdlog::error("{}", results.status().message());
    return 1;
  }
  ReportOptions options;
  options.gnuplot = args.config.gnuplot;
  options.utilization_penetrations = args.config.utilization_penetrations;
  absl::StatusOr<ReportOutcome> outcome = WriteReport(*results, args.out, options);
  if (!outcome.ok()) {
    spdlog::error("{}", outcome.status().message());
    return 1;
  }
  int drawn = 0;
  for (const Figure& f : outcome->figures) {
    if (f.rendered) {
      ++drawn;
    } else {
      spdlog::log(f.has_data ? spdlog::level::warn : spdlog::level::info, "figure {}: {}", f.stem, f.problem);
    }
  }
  std::printf("report: %s (%d runs, %d failed or unfinished; %d of 5 figures drawn)\n", outcome->report_path.c_str(),
              outcome->runs_ok + outcome->runs_failed, outcome->runs_failed, drawn);
  return outcome->runs_failed > 0 ? 3 : 0;
}

int Main(Args& args) {
  if (args.report_only) return Report(args);
  if (args.config.fleet.empty()) args.config.fleet = DefaultFleet();
  absl::StatusOr<std::vector<RunSpec>> runs = ExpandGrid(args.config);
  if (!runs.ok()) {
    spdlog::error("{}", runs.status().message());
    return 1;
  }
  if (args.dry_run) {
    for (const RunSpec& r : *runs) {
      std::printf("%s%s\n", RunIsDone(args.out, r.name) ? "[done] " : "",
                  absl::StrJoin(FleetCommand(r, args.config, args.out), " ").c_str());
    }
    std::printf("%zu runs\n", runs->size());
    return 0;
  }
  spdlog::info("{} runs, {} at a time, into {}/runs", runs->size(), args.config.jobs, args.out);
  const bool tty = isatty(STDERR_FILENO) != 0;
  auto progress = [&](const GridProgress& p) {
    if (!args.progress) return;
    const std::string line =
        absl::StrFormat("runs %d/%d (%d failed, %d skipped, %d running) elapsed %s ETA %s", p.done, p.total, p.failed,
                        p.skipped, p.running, Clock(p.elapsed_s), Clock(p.eta_s));
    if (tty) {
      std::fprintf(stderr, "\r%s%s\033[K", line.c_str(), p.last.empty() ? "" : (" last: " + p.last).c_str());
      if (p.done == p.total) std::fprintf(stderr, "\n");
    } else if (!p.last.empty()) {
      spdlog::info("{}{}: {}", p.last, p.last_failed ? " FAILED" : " done", line);
    }
  };
  absl::StatusOr<GridOutcome> outcome = RunGrid(*runs, args.config, args.out, progress);
  if (!outcome.ok()) {
    spdlog::error("{}", outcome.status().message());
    return 1;
  }
  spdlog::info("grid: {} runs, {} finished now, {} already done, {} failed", outcome->total, outcome->succeeded,
               outcome->skipped, outcome->failed.size());
  for (const auto& [name, why] : outcome->failed) spdlog::warn("failed: {}: {}", name, why);
  return Report(args);
}

}  // namespace
}  // namespace evr

int main(int argc, char** argv) {
  spdlog::set_default_logger(spdlog::stderr_color_mt("evr-experiments"));
  evr::Args args;
  evr::Flags flags("evr-experiments", absl::StrCat(evr::kUsage, evr::ConfigKeysHelp()));
  evr::AddFlags(flags, args);
  if (std::optional<int> rc = flags.Parse(argc, argv)) return *rc;
  if (absl::Status s = evr::Configure(args); !s.ok()) return flags.UsageError(s.message());
  spdlog::set_level(spdlog::level::from_str(args.log_level));
  return evr::Main(args);
}
