// evr-experiments: runs the paper's experiment grid with evr-fleet (one process per simulated
// day, several at once with --jobs) and writes OUT/report.md with the paper's five figures.
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "client/experiments_config.h"
#include "client/experiments_grid.h"
#include "client/experiments_report.h"
#include "client/experiments_results.h"
#include "router/tools/absl_fmt.h"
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
};


absl::StatusOr<Args> ParseArgs(int argc, char** argv) {
  Args a;
  // The config file first, wherever it stands, so that flags override it.
  for (int i = 1; i + 1 < argc; ++i) {
    if (std::string(argv[i]) != "--config") continue;
    std::string text;
    if (!ReadFile(argv[i + 1], text)) return absl::InvalidArgumentError(absl::StrCat("cannot read config ", argv[i + 1]));
    if (absl::Status s = ParseConfig(text, a.config); !s.ok()) {
      return absl::InvalidArgumentError(absl::StrCat(argv[i + 1], ": ", s.message()));
    }
  }
  for (int i = 1; i < argc; ++i) {
    std::string arg = argv[i];
    if (arg == "--report-only") {
      a.report_only = true;
    } else if (arg == "--dry-run") {
      a.dry_run = true;
    } else if (arg == "--no-progress") {
      a.progress = false;
    } else if (arg == "--help" || arg == "-h") {
      return absl::InvalidArgumentError("help");
    } else if (arg == "--penetration-experiment" || arg == "--statistics-experiment" ||
               arg == "--strategy-statistics") {
      if (absl::Status s = SetConfigValue(a.config, arg.substr(2), "true"); !s.ok()) return s;
    } else if (arg == "--no-penetration-experiment" || arg == "--no-statistics-experiment" ||
               arg == "--no-strategy-statistics") {
      if (absl::Status s = SetConfigValue(a.config, arg.substr(5), "false"); !s.ok()) return s;
    } else if (arg.rfind("--", 0) == 0) {
      if (i + 1 >= argc) return absl::InvalidArgumentError(absl::StrCat(arg, " needs a value"));
      const std::string value = argv[++i];
      if (arg == "--config") continue;
      if (arg == "--out") {
        a.out = value;
      } else if (arg == "--log-level") {
        a.log_level = value;
      } else if (absl::Status s = SetConfigValue(a.config, arg.substr(2), value); !s.ok()) {
        return absl::InvalidArgumentError(absl::StrCat(arg, ": ", s.message()));
      }
    } else {
      return absl::InvalidArgumentError(absl::StrCat("unexpected argument '", arg, "'"));
    }
  }
  if (a.out.empty()) return absl::InvalidArgumentError("need --out DIR");
  if (!a.report_only) {
    if (absl::Status s = ValidateConfig(a.config, !a.dry_run); !s.ok()) return s;
  }
  return a;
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
  std::printf("report: %s (%d runs, %d failed or unfinished; %d of 5 figures drawn)\n",
              outcome->report_path.c_str(), outcome->runs_ok + outcome->runs_failed, outcome->runs_failed, drawn);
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
  absl::StatusOr<evr::Args> args = evr::ParseArgs(argc, argv);
  if (!args.ok()) {
    const bool help = args.status().message() == "help";
    if (!help) std::fprintf(stderr, "evr-experiments: %s\n\n", std::string(args.status().message()).c_str());
    std::fprintf(help ? stdout : stderr, "%s%s", evr::kUsage, evr::ConfigKeysHelp().c_str());
    return help ? 0 : 2;
  }
  spdlog::set_level(spdlog::level::from_str(args->log_level));
  return evr::Main(*args);
}
