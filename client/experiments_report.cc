#include "client/experiments_report.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"

namespace evr {
namespace fs = std::filesystem;

std::string FormatHoursMinutes(double seconds) {
  const long minutes = std::lround(seconds / 60.0);
  return absl::StrFormat("%d:%02d h", minutes / 60, minutes % 60);
}

namespace {

constexpr char kNone[] = "—";

std::string H(double seconds) { return absl::StrFormat("%.2f", seconds / 3600.0); }

// "5.70 ± 0.12 [5.50–5.90]" in hours; one seed: just the mean.
std::string HourStat(const Stat& s) {
  if (s.n == 0) return kNone;
  if (s.n == 1) return H(s.mean);
  return absl::StrCat(H(s.mean), " ± ", H(s.sd), " [", H(s.min), "–", H(s.max), "]");
}

std::string Plain(const Stat& s, const char* format) {
  if (s.n == 0) return kNone;
  std::string out = absl::StrFormat(format, s.mean);
  if (s.n > 1) absl::StrAppend(&out, " [", absl::StrFormat(format, s.min), "–", absl::StrFormat(format, s.max), "]");
  return out;
}

std::string Seeds(int n) { return n == 1 ? "1 seed" : absl::StrCat(n, " seeds"); }

const LevelPoint* LevelsAt(const ReportData& d, double p) {
  for (const LevelPoint& l : d.levels) {
    if (std::fabs(l.penetration - p) < 1e-6) return &l;
  }
  return nullptr;
}

// Strategy groups (penetration, statistics) in the order of data.strategies.
std::vector<std::vector<const StrategyBar*>> StrategyGroups(const ReportData& d) {
  std::vector<std::vector<const StrategyBar*>> groups;
  for (const StrategyBar& b : d.strategies) {
    if (groups.empty() || std::fabs(groups.back().front()->penetration - b.penetration) > 1e-6 ||
        groups.back().front()->statistics != b.statistics) {
      groups.emplace_back();
    }
    groups.back().push_back(&b);
  }
  return groups;
}

std::vector<const StrategyBar*> RankedByTotal(std::vector<const StrategyBar*> group) {
  std::stable_sort(group.begin(), group.end(),
                   [](const StrategyBar* a, const StrategyBar* b) { return a->total.mean < b->total.mean; });
  return group;
}

void PaperComparison(std::ostringstream& md, const std::vector<RunResult>& results, const ReportData& d) {
  md << "## Our numbers next to the paper's\n\n"
     << "| quantity | paper | ours |\n|---|---|---|\n";
  const LevelPoint* at0 = LevelsAt(d, 0.0);
  const LevelPoint* at100 = LevelsAt(d, 1.0);
  const LevelPoint* at10 = LevelsAt(d, 0.1);
  auto wait = [](const LevelPoint* p) {
    return p == nullptr ? std::string("not run")
                        : absl::StrCat(FormatHoursMinutes(p->waiting_all.mean), " (", Seeds(p->waiting_all.n), ")");
  };
  md << "| average waiting time per vehicle, 0 % penetration | " << FormatHoursMinutes(kPaperWaitAt0S) << " | "
     << wait(at0) << " |\n";
  md << "| average waiting time per vehicle, 100 % penetration | " << FormatHoursMinutes(kPaperWaitAt100S) << " | "
     << wait(at100) << " |\n";
  std::string reduction = "not run";
  if (at0 != nullptr && at100 != nullptr) {
    reduction = at0->waiting_all.mean > 0
                    ? absl::StrFormat("%.0f %%", 100.0 * (1.0 - at100->waiting_all.mean / at0->waiting_all.mean))
                    : std::string("none (no waiting at 0 %)");
  }
  md << "| reduction of waiting, 0 % → 100 % | "
     << absl::StrFormat("%.0f %%", 100.0 * (1.0 - kPaperWaitAt100S / kPaperWaitAt0S)) << " | " << reduction << " |\n";
  for (size_t l = 0; l < 4; ++l) {
    md << "| waiting at 10 % penetration, level " << l << " | " << absl::StrFormat("%.1f h", kPaperWaitAt10H[l])
       << " | ";
    if (at10 == nullptr || at10->waiting[l].n == 0) {
      md << "not run";
    } else {
      md << absl::StrFormat("%.2f h", at10->waiting[l].mean / 3600.0);
    }
    md << " |\n";
  }
  std::vector<double> ratios;
  for (const StatisticsPoint& p : d.statistics) {
    if (p.with.n > 0 && p.without.n > 0 && p.without.mean > 0) ratios.push_back(p.with.mean / p.without.mean);
  }
  const Stat ratio = Summarize(ratios);
  md << "| level 3 waiting with / without statistics | ≈ " << kPaperStatisticsFactor << " (\"approximately halves\") | "
     << (ratio.n == 0 ? std::string("not run") : absl::StrCat(Plain(ratio, "%.2f"), " over ", ratio.n, " penetrations"))
     << " |\n";
  const auto groups = StrategyGroups(d);
  if (groups.empty()) {
    md << "| strategy ranking by total trip time | adaptive best, min-charge close second, economic worst | not run "
          "|\n";
  } else {
    for (const auto& g : groups) {
      std::vector<std::string> names;
      for (const StrategyBar* b : RankedByTotal(g)) names.push_back(b->strategy);
      md << "| strategy ranking by total trip time (" << PercentLabel(g.front()->penetration)
         << (g.front()->statistics ? ", with statistics" : "") << "), best first"
         << " | adaptive, min-charge (close), …, economic last | " << absl::StrJoin(names, ", ") << " |\n";
    }
  }
  std::vector<double> wall, cpu;
  for (const RunResult& r : results) {
    if (!r.ok) continue;
    wall.push_back(r.wall_ms_per_vehicle);
    cpu.push_back(r.cpu_ms_per_vehicle);
  }
  md << "| simulation cost per vehicle-day | " << kPaperSecondsPerVehicle << " s (mostly 1 thread) | "
     << (wall.empty() ? std::string(kNone)
                      : absl::StrCat(Plain(Summarize(wall), "%.2f"), " ms wall, ", Plain(Summarize(cpu), "%.2f"),
                                     " ms CPU (client)"))
     << " |\n\n";
}

void RunCosts(std::ostringstream& md, const std::vector<RunResult>& results) {
  std::vector<double> wall, cpu, wall_s, vehicles;
  std::map<std::string, std::vector<const RpcRow*>> rpc;
  for (const RunResult& r : results) {
    if (!r.ok) continue;
    wall.push_back(r.wall_ms_per_vehicle);
    cpu.push_back(r.cpu_ms_per_vehicle);
    wall_s.push_back(r.wall_s);
    vehicles.push_back(r.vehicles);
    for (const RpcRow& row : r.rpc) rpc[row.method].push_back(&row);
  }
  if (wall.empty()) return;
  md << "## Run costs\n\n"
     << "Wall and CPU time are evr-fleet's own (the client process; the servers' CPU is not in them). "
     << "Means over " << wall.size() << " runs [min–max].\n\n"
     << "| vehicles per run | wall s per run | wall ms per vehicle | CPU ms per vehicle |\n|---|---|---|---|\n"
     << "| " << Plain(Summarize(vehicles), "%.0f") << " | " << Plain(Summarize(wall_s), "%.1f") << " | "
     << Plain(Summarize(wall), "%.2f") << " | " << Plain(Summarize(cpu), "%.2f") << " |\n\n";
  if (rpc.empty()) return;
  md << "RPC latency from each run's rpc_latency.csv. Percentiles of different runs cannot be merged exactly, "
        "so p50/p90/p99 are the means of the runs' percentiles [min–max]; max is the largest of all runs.\n\n"
     << "| method | runs | calls | errors | p50 ms | p90 ms | p99 ms | max ms |\n|---|---|---|---|---|---|---|---|\n";
  for (const auto& [method, rows] : rpc) {
    std::vector<double> p50, p90, p99;
    double calls = 0, errors = 0, max_ms = 0;
    for (const RpcRow* row : rows) {
      calls += row->calls;
      errors += row->errors;
      max_ms = std::max(max_ms, row->max_ms);
      p50.push_back(row->p50_ms);
      p90.push_back(row->p90_ms);
      p99.push_back(row->p99_ms);
    }
    md << "| " << method << " | " << rows.size() << " | " << absl::StrFormat("%.0f", calls) << " | "
       << absl::StrFormat("%.0f", errors) << " | " << Plain(Summarize(p50), "%.2f") << " | "
       << Plain(Summarize(p90), "%.2f") << " | " << Plain(Summarize(p99), "%.2f") << " | "
       << absl::StrFormat("%.2f", max_ms) << " |\n";
  }
  md << '\n';
}

// The share of all waiting at the first n stations of a curve's waiting list.
std::string WaitingShare(const UtilizationCurve& c, size_t n, double total_s) {
  double top = 0;
  for (size_t i = 0; i < c.waiting.size() && i < n; ++i) top += c.waiting[i].day.waiting_s;
  return total_s > 0 ? absl::StrFormat("%.0f %%", 100 * top / total_s) : std::string(kNone);
}

// Figure 3's companion: queues gather at few stations, so the report names them with their power.
void WaitingByStation(std::ostringstream& md, const ReportData& d) {
  md << "Where the waiting is (the same runs, per simulated day, averaged over seeds): the stations that "
        "charged a car, the share of all waiting at the busiest 1, 5 and 50 of them, and the three where "
        "cars waited longest in sum (power × charge points: cars charged, their mean wait).\n\n"
     << "| penetration | seeds | stations charging | cars charged | waiting at the busiest 1 / 5 / 50 | "
        "busiest by waiting |\n|---|---|---|---|---|---|\n";
  for (const UtilizationCurve& c : d.utilization) {
    double cars = 0, total_s = 0;
    for (const StationWaiting& w : c.waiting) {
      cars += w.day.sessions;
      total_s += w.day.waiting_s;
    }
    std::vector<std::string> top;
    for (size_t i = 0; i < c.waiting.size() && i < 3 && c.waiting[i].day.waiting_s > 0; ++i) {
      const StationDay& day = c.waiting[i].day;
      const std::string kw = day.max_kw > 0 ? absl::StrFormat("%.0f kW", day.max_kw) : "? kW";
      top.push_back(absl::StrFormat("%s (%s × %.0f: %.0f cars, %.0f min)", c.waiting[i].station, kw, day.points,
                                    day.sessions, day.waiting_s / day.sessions / 60));
    }
    md << "| " << PercentLabel(c.penetration) << " | " << c.runs << " | " << c.waiting.size() << " | "
       << absl::StrFormat("%.0f", cars) << " | " << WaitingShare(c, 1, total_s) << " / " << WaitingShare(c, 5, total_s)
       << " / " << WaitingShare(c, 50, total_s) << " | "
       << (top.empty() ? std::string(kNone) : absl::StrJoin(top, ", ")) << " |\n";
  }
  md << '\n';
}

void FigureHeading(std::ostringstream& md, int number, const Figure& f, const std::string& caption) {
  md << "## Figure " << number << ": " << f.title << "\n\n";
  if (f.rendered) {
    md << "![" << f.title << "](" << f.stem << ".svg)\n\n";
  } else {
    md << "*Figure not drawn: " << f.problem << ".*\n\n";
  }
  md << caption << "\n\n";
}

}  // namespace

std::string RenderReportMarkdown(const std::vector<RunResult>& results, const ReportData& d,
                                 const std::vector<Figure>& figures) {
  int ok = 0;
  for (const RunResult& r : results) ok += r.ok ? 1 : 0;
  const int bad = static_cast<int>(results.size()) - ok;
  std::ostringstream md;
  md << "# evroute experiments: the paper's five figures\n\n"
     << results.size() << " runs: " << ok << " finished, " << bad << " failed or unfinished"
     << (bad > 0 ? " (listed at the end)" : "") << ". "
     << "All times are per vehicle and in hours unless marked. Each value is the mean over seeds; "
        "`±` is the sample standard deviation and `[a–b]` the range over seeds (error bars in the "
        "figures show the range). The paper averaged 10 runs of 5,000 vehicles each.\n\n";
  PaperComparison(md, results, d);
  RunCosts(md, results);

  FigureHeading(md, 1, figures[0],
                "Adaptive strategy, no statistics. Level 0 does not use the CSDB; levels 1–3 split the "
                "penetration equally. Circles: the paper's values at 10 %.");
  if (!d.levels.empty()) {
    md << "| penetration | level 0 | level 1 | level 2 | level 3 | all vehicles | unreachable vehicles |\n"
       << "|---|---|---|---|---|---|---|\n";
    for (const LevelPoint& p : d.levels) {
      md << "| " << PercentLabel(p.penetration);
      for (const Stat& s : p.waiting) md << " | " << HourStat(s);
      md << " | " << HourStat(p.waiting_all) << " | " << Plain(p.unreachable, "%.0f") << " |\n";
    }
    md << '\n';
  }

  FigureHeading(md, 2, figures[1],
                "Mean driving, charging and waiting time of all vehicles (adaptive, no statistics).");
  if (!d.levels.empty()) {
    md << "| penetration | seeds | driving | charging | waiting | total |\n|---|---|---|---|---|---|\n";
    for (const LevelPoint& p : d.levels) {
      md << "| " << PercentLabel(p.penetration) << " | " << p.total.n << " | " << HourStat(p.driving) << " | "
         << HourStat(p.charging) << " | " << HourStat(p.waiting_all) << " | " << HourStat(p.total) << " |\n";
    }
    md << '\n';
  }

  FigureHeading(md, 3, figures[2],
                "Each station's utilization averaged over the hours 15, 16 and 17 and over seeds, stations "
                "sorted by it (each curve sorted on its own), adaptive without statistics.");
  if (!d.utilization.empty()) {
    md << "| penetration | seeds | stations | mean | highest | stations ≥ 0.9 | stations ≤ 0.1 | busiest |\n"
       << "|---|---|---|---|---|---|---|---|\n";
    for (const UtilizationCurve& c : d.utilization) {
      double sum = 0;
      int high = 0, low = 0;
      for (const auto& [station, u] : c.stations) {
        sum += u;
        high += u >= 0.9 ? 1 : 0;
        low += u <= 0.1 ? 1 : 0;
      }
      std::vector<std::string> top;
      for (size_t i = 0; i < c.stations.size() && i < 3; ++i) {
        top.push_back(absl::StrFormat("%s (%.2f)", c.stations[i].first, c.stations[i].second));
      }
      const double n = static_cast<double>(c.stations.size());
      md << "| " << PercentLabel(c.penetration) << " | " << c.runs << " | " << c.stations.size() << " | "
         << absl::StrFormat("%.3f", n > 0 ? sum / n : 0.0) << " | "
         << absl::StrFormat("%.3f", c.stations.empty() ? 0.0 : c.stations.front().second) << " | " << high << " | "
         << low << " | " << absl::StrJoin(top, ", ") << " |\n";
    }
    md << '\n';
    WaitingByStation(md, d);
  }

  FigureHeading(md, 4, figures[3],
                "Level 3 vehicles, adaptive. \"With\" runs load the statistics.csv recorded by the run of the "
                "same penetration and seed without statistics (the paper took its statistics from the first "
                "experiment's runs). Dashed: half of \"without\", the paper's effect.");
  if (!d.statistics.empty()) {
    md << "| penetration | without statistics | with statistics | with / without |\n|---|---|---|---|\n";
    for (const StatisticsPoint& p : d.statistics) {
      md << "| " << PercentLabel(p.penetration) << " | " << HourStat(p.without) << " | " << HourStat(p.with) << " | "
         << (p.without.n > 0 && p.without.mean > 0 ? absl::StrFormat("%.2f", p.with.mean / p.without.mean)
                                                   : std::string(kNone))
         << " |\n";
    }
    md << '\n';
  }

  FigureHeading(md, 5, figures[4],
                "The six strategies, all vehicles (levels split as above). The paper ran them at level 3 "
                "with statistics and showed 30 % and 70 %.");
  if (!d.strategies.empty()) {
    md << "| strategy | penetration | statistics | seeds | driving | charging | waiting | total | rank |\n"
       << "|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& group : StrategyGroups(d)) {
      const auto ranked = RankedByTotal(group);
      for (const StrategyBar* b : group) {
        const size_t rank = static_cast<size_t>(std::find(ranked.begin(), ranked.end(), b) - ranked.begin()) + 1;
        md << "| " << b->strategy << " | " << PercentLabel(b->penetration) << " | " << (b->statistics ? "yes" : "no")
           << " | " << b->total.n << " | " << HourStat(b->driving) << " | " << HourStat(b->charging) << " | "
           << HourStat(b->waiting) << " | " << HourStat(b->total) << " | " << rank << " |\n";
      }
    }
    md << '\n';
  }

  md << "## Runs\n\n";
  std::map<std::string, int> settings;
  for (const RunResult& r : results) {
    if (r.ok)
      ++settings[absl::StrCat(r.strategy, " at ", PercentLabel(r.penetration), r.statistics ? ", statistics" : "")];
  }
  md << ok << " finished runs in " << settings.size() << " settings.";
  if (bad > 0) {
    md << " Failed or unfinished (their settings are averaged over the seeds that finished):\n\n"
       << "| run | why |\n|---|---|\n";
    for (const RunResult& r : results) {
      if (!r.ok) md << "| " << r.name << " | " << r.error << " |\n";
    }
  }
  md << "\n";
  std::vector<std::string> warnings;
  for (const RunResult& r : results) {
    for (const std::string& w : r.warnings) warnings.push_back(absl::StrCat(r.name, ": ", w));
  }
  if (!warnings.empty()) {
    md << "\nIncomplete runs (their other numbers are used):\n\n";
    for (const std::string& w : warnings) md << "- " << w << '\n';
  }
  md << "\nTo re-plot, run `gnuplot figN_*.gp` in this directory; the numbers are in the `.dat` files beside "
        "the scripts. `evr-experiments --report-only --out DIR` re-renders this report.\n";
  return md.str();
}

absl::StatusOr<ReportOutcome> WriteReport(const std::vector<RunResult>& results, const std::string& out_dir,
                                          const ReportOptions& options) {
  ReportOutcome outcome;
  const ReportData data = BuildReportData(results, options.utilization_penetrations);
  std::error_code ec;
  fs::remove(fs::path(out_dir) / "gnuplot.log", ec);
  outcome.figures = WriteFigures(data, out_dir, options.gnuplot);
  for (const RunResult& r : results) (r.ok ? outcome.runs_ok : outcome.runs_failed)++;
  outcome.report_path = (fs::path(out_dir) / "report.md").string();
  std::ofstream out(outcome.report_path, std::ios::trunc);
  out << RenderReportMarkdown(results, data, outcome.figures);
  out.close();
  if (!out) return absl::InternalError(absl::StrCat("cannot write ", outcome.report_path));
  return outcome;
}

}  // namespace evr
