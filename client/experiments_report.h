#ifndef EVROUTE_CLIENT_EXPERIMENTS_REPORT_H_
#define EVROUTE_CLIENT_EXPERIMENTS_REPORT_H_

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "client/experiments_figures.h"
#include "client/experiments_results.h"

namespace evr {

struct ReportOptions {
  std::string gnuplot = "gnuplot";
  std::vector<double> utilization_penetrations = {0, 0.5, 1.0};
};

struct ReportOutcome {
  std::string report_path;  // OUT/report.md
  std::vector<Figure> figures;
  int runs_ok = 0;
  int runs_failed = 0;  // failed, unfinished or planned but not started
};

// Renders OUT/report.md and the figures beside it from the runs read by LoadResults(out_dir).
absl::StatusOr<ReportOutcome> WriteReport(const std::vector<RunResult>& results, const std::string& out_dir,
                                          const ReportOptions& options);

// The Markdown text alone (figures as given), for tests and for WriteReport.
std::string RenderReportMarkdown(const std::vector<RunResult>& results, const ReportData& data,
                                 const std::vector<Figure>& figures);

// "6:03 h" for 21780 s (rounded to the minute).
std::string FormatHoursMinutes(double seconds);

}  // namespace evr

#endif  // EVROUTE_CLIENT_EXPERIMENTS_REPORT_H_
