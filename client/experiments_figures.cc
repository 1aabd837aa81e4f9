#include "client/experiments_figures.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_replace.h"
#include "client/experiments_config.h"
#include "client/experiments_grid.h"

namespace evr {
namespace fs = std::filesystem;

std::string PercentLabel(double share) {
  const double percent = share * 100.0;
  if (std::fabs(percent - std::round(percent)) < 1e-6)
    return absl::StrFormat("%d %%", static_cast<int>(std::round(percent)));
  return absl::StrFormat("%.1f %%", percent);
}

namespace {

template <typename F>
Stat Over(const std::vector<const RunResult*>& runs, F value) {
  std::vector<double> v;
  for (const RunResult* r : runs) v.push_back(value(*r));
  return Summarize(v);
}

bool Near(double a, double b) { return std::fabs(a - b) < 1e-6; }

UtilizationCurve Curve(const std::vector<RunResult>& results, double p) {
  UtilizationCurve c;
  c.penetration = p;
  const std::vector<const RunResult*> runs = SelectRuns(results, "adaptive", p, false);
  c.runs = static_cast<int>(runs.size());
  std::map<std::string, double> sum;
  for (const RunResult* r : runs) {
    for (const auto& [station, u] : r->peak_utilization) sum[station] += u;
  }
  // A station absent from one run's file counts as idle there: divide by the run count.
  for (const auto& [station, total] : sum) c.stations.emplace_back(station, total / c.runs);
  std::stable_sort(c.stations.begin(), c.stations.end(),
                   [](const auto& a, const auto& b) { return a.second > b.second; });

  std::map<std::string, StationDay> days;
  for (const RunResult* r : runs) {
    for (const auto& [station, day] : r->station_days) {
      if (day.sessions <= 0) continue;
      StationDay& d = days[station];
      d.sessions += day.sessions / c.runs;
      d.waiting_s += day.waiting_s / c.runs;
      d.points = day.points;
      d.max_kw = day.max_kw;
    }
  }
  for (const auto& [station, day] : days) c.waiting.push_back({station, day});
  std::stable_sort(c.waiting.begin(), c.waiting.end(),
                   [](const StationWaiting& a, const StationWaiting& b) { return a.day.waiting_s > b.day.waiting_s; });
  return c;
}

}  // namespace

ReportData BuildReportData(const std::vector<RunResult>& results, const std::vector<double>& utilization_penetrations) {
  ReportData data;
  const std::vector<double> plain = Penetrations(results, "adaptive", false);
  for (double p : plain) {
    const std::vector<const RunResult*> runs = SelectRuns(results, "adaptive", p, false);
    LevelPoint point;
    point.penetration = p;
    for (size_t level = 0; level < 4; ++level) {
      std::vector<const RunResult*> with_level;
      for (const RunResult* r : runs) {
        if (r->levels[level].vehicles > 0) with_level.push_back(r);
      }
      point.waiting[level] = Over(with_level, [&](const RunResult& r) { return r.levels[level].mean_waiting_s; });
    }
    point.waiting_all = Over(runs, [](const RunResult& r) { return r.mean_waiting_s; });
    point.driving = Over(runs, [](const RunResult& r) { return r.mean_driving_s; });
    point.charging = Over(runs, [](const RunResult& r) { return r.mean_charging_s; });
    point.total = Over(runs, [](const RunResult& r) { return r.mean_total_s; });
    point.unreachable = Over(runs, [](const RunResult& r) { return r.unreachable; });
    data.levels.push_back(point);
  }

  std::vector<double> curves;
  for (double p : utilization_penetrations) {
    if (std::any_of(plain.begin(), plain.end(), [&](double q) { return Near(p, q); })) curves.push_back(p);
  }
  if (curves.empty() && !plain.empty()) {
    curves.push_back(plain.front());
    if (!Near(plain.back(), plain.front())) curves.push_back(plain.back());
  }
  for (double p : curves) data.utilization.push_back(Curve(results, p));

  for (double p : Penetrations(results, "adaptive", true)) {
    auto l3 = [](const std::vector<const RunResult*>& runs) {
      std::vector<const RunResult*> out;
      for (const RunResult* r : runs) {
        if (r->levels[3].vehicles > 0) out.push_back(r);
      }
      return Over(out, [](const RunResult& r) { return r.levels[3].mean_waiting_s; });
    };
    StatisticsPoint point;
    point.penetration = p;
    point.with = l3(SelectRuns(results, "adaptive", p, true));
    point.without = l3(SelectRuns(results, "adaptive", p, false));
    if (point.with.n > 0) data.statistics.push_back(point);
  }

  // Strategy groups: every (penetration, statistics) at which a strategy other than adaptive ran.
  std::vector<std::pair<double, bool>> groups;
  for (const RunResult& r : results) {
    if (!r.ok || r.strategy == "adaptive") continue;
    const bool known = std::any_of(groups.begin(), groups.end(), [&](const auto& g) {
      return Near(g.first, r.penetration) && g.second == r.statistics;
    });
    if (!known) groups.emplace_back(r.penetration, r.statistics);
  }
  std::sort(groups.begin(), groups.end());
  for (const auto& [p, statistics] : groups) {
    for (const std::string& strategy : PaperStrategies()) {
      const std::vector<const RunResult*> runs = SelectRuns(results, strategy, p, statistics);
      if (runs.empty()) continue;
      StrategyBar bar;
      bar.strategy = strategy;
      bar.penetration = p;
      bar.statistics = statistics;
      bar.driving = Over(runs, [](const RunResult& r) { return r.mean_driving_s; });
      bar.charging = Over(runs, [](const RunResult& r) { return r.mean_charging_s; });
      bar.waiting = Over(runs, [](const RunResult& r) { return r.mean_waiting_s; });
      bar.total = Over(runs, [](const RunResult& r) { return r.mean_total_s; });
      data.strategies.push_back(bar);
    }
  }
  return data;
}

namespace {

constexpr char kTerminal[] = "set terminal svg size 860,520 dynamic enhanced font 'sans,12' background rgb 'white'\n";

std::string Hours(double seconds) { return absl::StrFormat("%.4f", seconds / 3600.0); }

// mean sd min max in hours, or '?' (gnuplot's missing value) when no run had the value.
std::string StatColumns(const Stat& s) {
  if (s.n == 0) return "? ? ? ?";
  return absl::StrCat(Hours(s.mean), " ", Hours(s.sd), " ", Hours(s.min), " ", Hours(s.max));
}

std::string Pct(double share) { return absl::StrFormat("%g", share * 100.0); }

void Write(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::trunc);
  out << text;
}

std::string Header(const std::string& stem, const std::string& title) {
  return absl::StrCat("# ", title, "\n# Re-plot: gnuplot ", stem, ".gp (in this directory)\n", kTerminal,
                      "set output '", stem, ".svg'\nset datafile missing '?'\nset title '", title,
                      "'\nset grid ytics\nset border 3\nset tics nomirror\n");
}

Figure Figure1(const ReportData& data, const fs::path& dir) {
  Figure f{"fig1_waiting_by_level", "Average waiting time per vehicle by CSDB level", false, false, ""};
  if (data.levels.empty()) return f;
  f.has_data = true;
  std::ostringstream dat;
  dat << "# penetration_pct, then per level L0..L3: mean sd min max waiting (h) over seeds\n";
  for (const LevelPoint& p : data.levels) {
    dat << Pct(p.penetration);
    for (const Stat& s : p.waiting) dat << ' ' << StatColumns(s);
    dat << '\n';
  }
  Write(dir / (f.stem + ".dat"), dat.str());
  std::ostringstream gp;
  gp << Header(f.stem, f.title)
     << "set xlabel 'CSDB penetration rate (%)'\nset ylabel 'waiting time (h)'\nset xrange [-5:105]\n"
        "set yrange [0:*]\nset key top right\n"
        "$paper << EOD\n";
  // Third column: the level's line colour, so each circle matches its level's curve.
  for (size_t l = 0; l < 4; ++l) gp << "10 " << kPaperWaitAt10H[l] << ' ' << l + 1 << '\n';
  gp << "EOD\nplot ";
  for (int l = 0; l < 4; ++l) {
    const int c = 2 + 4 * l;
    gp << absl::StrFormat("'%s.dat' using ($1+%.1f):%d:%d:%d with yerrorlines lw 2 title 'Level %d', \\\n     ", f.stem,
                          (l - 1.5) * 0.6, c, c + 2, c + 3, l);
  }
  gp << "$paper using 1:2:3 with points pt 6 ps 1.8 lw 2 lc variable title 'the paper at 10 %'\n";
  Write(dir / (f.stem + ".gp"), gp.str());
  return f;
}

Figure Figure2(const ReportData& data, const fs::path& dir) {
  Figure f{"fig2_time_composition", "Composition of the average trip time by penetration", false, false, ""};
  if (data.levels.empty()) return f;
  f.has_data = true;
  std::ostringstream dat;
  dat << "# penetration_pct driving_h charging_h waiting_h (means over seeds)\n";
  for (const LevelPoint& p : data.levels) {
    dat << '"' << Pct(p.penetration) << "\" " << Hours(p.driving.mean) << ' ' << Hours(p.charging.mean) << ' '
        << Hours(p.waiting_all.mean) << '\n';
  }
  Write(dir / (f.stem + ".dat"), dat.str());
  const std::string gp =
      absl::StrCat(Header(f.stem, f.title),
                   "set xlabel 'CSDB penetration rate (%)'\nset ylabel 'time per vehicle (h)'\nset yrange [0:*]\n"
                   "set style data histograms\nset style histogram rowstacked\nset style fill solid 0.85 border -1\n"
                   "set boxwidth 0.75\nset key outside top center horizontal\n",
                   "plot '", f.stem,
                   ".dat' using 2:xtic(1) title 'Driving time', '' using 3 title 'Charging time', "
                   "'' using 4 title 'Waiting time'\n");
  Write(dir / (f.stem + ".gp"), gp);
  return f;
}

Figure Figure3(const ReportData& data, const fs::path& dir) {
  Figure f{"fig3_peak_utilization", "Peak-hour (15-18 h) utilization per station, sorted", false, false, ""};
  size_t rows = 0;
  for (const UtilizationCurve& c : data.utilization) rows = std::max(rows, c.stations.size());
  if (rows == 0) return f;
  f.has_data = true;
  std::ostringstream dat;
  dat << "# rank, then per penetration (";
  for (const UtilizationCurve& c : data.utilization) dat << ' ' << Pct(c.penetration) << '%';
  dat << " ): mean peak-hour utilization of the rank-th busiest station\n";
  for (size_t i = 0; i < rows; ++i) {
    dat << i + 1;
    for (const UtilizationCurve& c : data.utilization) {
      if (i < c.stations.size()) {
        dat << ' ' << absl::StrFormat("%.5f", c.stations[i].second);
      } else {
        dat << " ?";
      }
    }
    dat << '\n';
  }
  Write(dir / (f.stem + ".dat"), dat.str());
  std::ostringstream gp;
  gp << Header(f.stem, f.title)
     << "set xlabel 'charging station (sorted by utilization)'\nset ylabel 'utilization'\n"
        "set yrange [0:1.05]\nset xrange [1:"
     << std::max<size_t>(rows, 2) << "]\nset key top right\nplot ";
  for (size_t k = 0; k < data.utilization.size(); ++k) {
    if (k > 0) gp << ", \\\n     ";
    gp << "'" << f.stem << ".dat' using 1:" << k + 2 << " with lines lw 2 title '"
       << absl::StrReplaceAll(PercentLabel(data.utilization[k].penetration), {{" %", "%"}}) << " penetration'";
  }
  gp << '\n';
  Write(dir / (f.stem + ".gp"), gp.str());
  return f;
}

Figure Figure4(const ReportData& data, const fs::path& dir) {
  Figure f{"fig4_statistics_l3", "Level 3 waiting time with and without statistics", false, false, ""};
  if (data.statistics.empty()) return f;
  f.has_data = true;
  std::ostringstream dat;
  dat << "# penetration_pct, without statistics: mean sd min max (h), with statistics: mean sd min max (h)\n";
  for (const StatisticsPoint& p : data.statistics) {
    dat << Pct(p.penetration) << ' ' << StatColumns(p.without) << ' ' << StatColumns(p.with) << '\n';
  }
  Write(dir / (f.stem + ".dat"), dat.str());
  const std::string gp = absl::StrCat(
      Header(f.stem, f.title),
      "set xlabel 'CSDB penetration rate (%)'\nset ylabel 'waiting time, level 3 (h)'\nset xrange [-5:105]\n"
      "set yrange [0:*]\nset key top right\n",
      "plot '", f.stem, ".dat' using ($1-0.4):2:4:5 with yerrorlines lw 2 title 'Without statistics', \\\n",
      "     '' using ($1+0.4):6:8:9 with yerrorlines lw 2 title 'With statistics', \\\n", "     '' using 1:($2*",
      kPaperStatisticsFactor,
      ") with lines dt 2 lc rgb 'gray40' title 'half of without (the paper: statistics about halve it)'\n");
  Write(dir / (f.stem + ".gp"), gp);
  return f;
}

Figure Figure5(const ReportData& data, const fs::path& dir) {
  Figure f{"fig5_strategies", "Trip time composition of the six strategies", false, false, ""};
  if (data.strategies.empty()) return f;
  f.has_data = true;
  std::ostringstream dat;
  dat << "# label driving_h charging_h waiting_h total_h (means over seeds)\n";
  for (const StrategyBar& b : data.strategies) {
    dat << '"' << b.strategy << ' ' << Pct(b.penetration) << '%' << (b.statistics ? " +stats" : "") << "\" "
        << Hours(b.driving.mean) << ' ' << Hours(b.charging.mean) << ' ' << Hours(b.waiting.mean) << ' '
        << Hours(b.total.mean) << '\n';
  }
  Write(dir / (f.stem + ".dat"), dat.str());
  const std::string gp =
      absl::StrCat(Header(f.stem, f.title),
                   "set ylabel 'time per vehicle (h)'\nset yrange [0:*]\nset xtics rotate by -30 left\n"
                   "set bmargin 7\nset rmargin 12\nset style data histograms\nset style histogram rowstacked\n"
                   "set style fill solid 0.85 border -1\nset boxwidth 0.75\nset key outside top center horizontal\n",
                   "plot '", f.stem,
                   ".dat' using 2:xtic(1) title 'Driving time', '' using 3 title 'Charging time', "
                   "'' using 4 title 'Waiting time'\n");
  Write(dir / (f.stem + ".gp"), gp);
  return f;
}

std::vector<std::string> SeriesTitles(const Figure& f, const ReportData& data) {
  // Gnuplot leaves a series without any valid point out of the key: expect only those with data.
  if (f.stem == "fig1_waiting_by_level") {
    std::vector<std::string> t;
    for (size_t l = 0; l < 4; ++l) {
      if (std::any_of(data.levels.begin(), data.levels.end(),
                      [&](const LevelPoint& p) { return p.waiting[l].n > 0; })) {
        t.push_back(absl::StrCat("Level ", l));
      }
    }
    return t;
  }
  if (f.stem == "fig4_statistics_l3") {
    std::vector<std::string> t;
    auto any = [&](auto member) {
      return std::any_of(data.statistics.begin(), data.statistics.end(),
                         [&](const StatisticsPoint& p) { return (p.*member).n > 0; });
    };
    if (any(&StatisticsPoint::without)) t.push_back("Without statistics");
    if (any(&StatisticsPoint::with)) t.push_back("With statistics");
    return t;
  }
  if (f.stem == "fig3_peak_utilization") {
    std::vector<std::string> t;
    for (const UtilizationCurve& c : data.utilization) {
      t.push_back(absl::StrReplaceAll(PercentLabel(c.penetration), {{" %", "%"}}) + " penetration");
    }
    return t;
  }
  return {"Driving time", "Charging time", "Waiting time"};
}

}  // namespace

std::string CheckSvg(const std::string& path, const std::vector<std::string>& titles) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return "no SVG was written";
  std::ostringstream ss;
  ss << in.rdbuf();
  const std::string svg = ss.str();
  if (svg.empty()) return "the SVG is empty";
  if (svg.find("<svg") == std::string::npos || svg.find("</svg>") == std::string::npos) return "the SVG is not closed";
  // A series that was drawn has its key entry as text; its <title> alone is written even when
  // gnuplot skipped the series for lack of valid points.
  for (const std::string& t : titles) {
    if (svg.find(absl::StrCat(">", t, "</tspan>")) == std::string::npos) {
      return absl::StrCat("the SVG lacks the series '", t, "'");
    }
  }
  // Every series draws at least one path; an SVG with only axes has lost its data.
  size_t paths = 0;
  for (size_t pos = svg.find("<path"); pos != std::string::npos; pos = svg.find("<path", pos + 1)) ++paths;
  if (paths < titles.size()) return "the SVG has fewer paths than series";
  return "";
}

std::vector<Figure> WriteFigures(const ReportData& data, const std::string& out_dir, const std::string& gnuplot) {
  const fs::path dir(out_dir);
  std::vector<Figure> figures = {Figure1(data, dir), Figure2(data, dir), Figure3(data, dir), Figure4(data, dir),
                                 Figure5(data, dir)};
  const std::string binary = FindExecutable(gnuplot);
  for (Figure& f : figures) {
    std::error_code ec;
    fs::remove(dir / (f.stem + ".svg"), ec);  // a stale figure must not pass for a new one
    if (!f.has_data) {
      f.problem = "no runs for this figure";
      continue;
    }
    if (binary.empty()) {
      f.problem = absl::StrCat("gnuplot ('", gnuplot, "') not found; run `gnuplot ", f.stem, ".gp` here");
      continue;
    }
    const int code = RunProcess({binary, f.stem + ".gp"}, out_dir, (dir / "gnuplot.log").string());
    if (code != 0) {
      f.problem = absl::StrCat("gnuplot exited with status ", code, " (see gnuplot.log)");
      continue;
    }
    f.problem = CheckSvg((dir / (f.stem + ".svg")).string(), SeriesTitles(f, data));
    f.rendered = f.problem.empty();
  }
  return figures;
}

}  // namespace evr
