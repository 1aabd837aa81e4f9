#ifndef EVROUTE_CLIENT_EXPERIMENTS_FIGURES_H_
#define EVROUTE_CLIENT_EXPERIMENTS_FIGURES_H_

#include <array>
#include <string>
#include <vector>

#include "client/experiments_results.h"

namespace evr {

// The paper's published results (Performance Evaluation section), shown beside ours.
inline constexpr double kPaperWaitAt0S = 6 * 3600 + 3 * 60;                     // 6:03 h average wait at 0 %
inline constexpr double kPaperWaitAt100S = 11 * 60;                             // 11 min at 100 %
inline constexpr std::array<double, 4> kPaperWaitAt10H = {5.7, 5.4, 2.1, 1.7};  // L0..L3 at 10 %
inline constexpr double kPaperStatisticsFactor = 0.5;    // statistics "approximately halve" L3 waits
inline constexpr double kPaperSecondsPerVehicle = 13.4;  // simulation cost without the CSDB

// The numbers behind the paper's five figures, averaged over seeds (one Stat per setting: its n
// is the number of seeds that finished). Times in seconds.
struct LevelPoint {  // figures 1 and 2: adaptive, no statistics
  double penetration = 0;
  std::array<Stat, 4> waiting;  // per level; n = 0 when no run had vehicles of that level
  Stat waiting_all, driving, charging, total, unreachable;
};
struct StationWaiting {
  std::string station;
  StationDay day;  // per day: the runs' days averaged
};
struct UtilizationCurve {  // figure 3
  double penetration = 0;
  int runs = 0;
  // Mean peak-hour utilization per station over the runs, sorted descending, with the station.
  std::vector<std::pair<std::string, double>> stations;
  // Where the waiting is: every station that charged a car, by waiting per day, most first.
  std::vector<StationWaiting> waiting;
};
struct StatisticsPoint {  // figure 4: level 3, adaptive
  double penetration = 0;
  Stat without, with;
};
struct StrategyBar {  // figure 5
  std::string strategy;
  double penetration = 0;
  bool statistics = false;
  Stat driving, charging, waiting, total;
};
struct ReportData {
  std::vector<LevelPoint> levels;
  std::vector<UtilizationCurve> utilization;
  std::vector<StatisticsPoint> statistics;
  std::vector<StrategyBar> strategies;  // grouped by (penetration, statistics), paper order inside
};

// `utilization_penetrations`: the curves of figure 3, those of them that were run; when none
// was, the lowest and the highest penetration that was.
ReportData BuildReportData(const std::vector<RunResult>& results, const std::vector<double>& utilization_penetrations);

struct Figure {
  std::string stem;   // "fig1_waiting_by_level": .dat, .gp and .svg share it
  std::string title;  // for the report
  bool has_data = false;
  bool rendered = false;  // the .svg exists and passed the checks
  std::string problem;    // why not rendered
};

// Writes each figure's .dat and .gp into out_dir and runs `gnuplot` (name or path) on them
// there. A figure without data gets neither; a missing gnuplot leaves the scripts to run later.
std::vector<Figure> WriteFigures(const ReportData& data, const std::string& out_dir, const std::string& gnuplot);

// Checks an SVG gnuplot wrote: non-empty, closed, and naming every series in `titles` (gnuplot
// writes each plot's title into the file), so a figure that lost its data is caught.
std::string CheckSvg(const std::string& path, const std::vector<std::string>& titles);

// "50 %" for 0.5.
std::string PercentLabel(double share);

}  // namespace evr

#endif  // EVROUTE_CLIENT_EXPERIMENTS_FIGURES_H_
