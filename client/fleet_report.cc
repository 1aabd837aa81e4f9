#include "client/fleet_report.h"

#include <array>
#include <filesystem>
#include <fstream>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_replace.h"
#include "fmt/format.h"

namespace evr::fleet {

namespace {

struct Means {
  uint32_t vehicles = 0;  // of the level (any status)
  uint32_t ok = 0;
  double waiting = 0, driving = 0, charging = 0, total = 0;
  void Add(const VehicleResult& v) {
    ++vehicles;
    if (v.status != VehicleStatus::kOk) return;
    ++ok;
    waiting += v.waiting_s;
    driving += v.driving_s;
    charging += v.charging_s;
    total += v.total_s();
  }
  double Mean(double sum) const { return ok == 0 ? 0 : sum / ok; }
};

struct Tally {
  Means all;
  std::array<Means, 4> level;
  uint32_t unreachable = 0, failed = 0;
};

Tally Count(const SimResult& result) {
  Tally t;
  for (const VehicleResult& v : result.vehicles) {
    t.all.Add(v);
    t.level[static_cast<size_t>(v.trip.level)].Add(v);
    if (v.status == VehicleStatus::kUnreachable) ++t.unreachable;
    if (v.status == VehicleStatus::kFailed) ++t.failed;
  }
  return t;
}

std::string Quoted(const std::string& s) { return absl::StrCat("\"", absl::StrReplaceAll(s, {{"\"", "\"\""}}), "\""); }

absl::Status WriteFile(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  out.close();
  if (!out) return absl::InternalError(absl::StrCat("cannot write ", path.string()));
  return absl::OkStatus();
}

std::string Hours(double s) { return fmt::format("{:.2f} h", s / 3600); }

std::string MeansJson(const Means& m) {
  return fmt::format(
      R"("vehicles":{},"mean_waiting_s":{:.3f},"mean_driving_s":{:.3f},"mean_charging_s":{:.3f},"mean_total_s":{:.3f})",
      m.vehicles, m.Mean(m.waiting), m.Mean(m.driving), m.Mean(m.charging), m.Mean(m.total));
}

}  // namespace

std::string StatisticsCsv(const SimResult& result, const std::vector<StationSpec>& stations) {
  std::string out = "station,weekday,hour,utilization\n";
  for (size_t s = 0; s < result.stations.size() && s < stations.size(); ++s) {
    for (size_t h = 0; h < 24; ++h) {
      out += fmt::format("{},0,{},{:.6f}\n", s, h, Utilization(result.stations[s][h], stations[s].points));
    }
  }
  return out;
}

std::string SummaryMarkdown(const RunInfo& info, const SimResult& result,
                            const std::vector<LatencyRecorder::Summary>& latency) {
  const Tally t = Count(result);
  const double n = static_cast<double>(result.vehicles.size());
  std::string md = "# evr-fleet: one simulated day (Monday 2022-01-03 UTC)\n\n| | |\n|---|---|\n";
  md += fmt::format("| vehicles | {} |\n| penetration | {:.0f} % |\n| strategy | {} |\n| seed | {} |\n",
                    result.vehicles.size(), info.penetration * 100, info.strategy, info.seed);
  md += fmt::format("| statistics | {} |\n", info.statistics ? "yes" : "no");
  if (info.distance_scaled) {
    md += fmt::format(
        "| trip distance | {:.0f} km +- 10 % (scaled: the map's estimated diameter is {:.0f} km, below "
        "the requested {:.0f} km; 60 % of it) |\n",
        info.distance_km, info.diameter_km, info.requested_km);
  } else {
    md += fmt::format("| trip distance | {:.0f} km +- 10 % |\n", info.distance_km);
  }
  md += fmt::format("| ok / unreachable / failed | {} / {} / {} |\n", t.all.ok, t.unreachable, t.failed);
  md += fmt::format("| plans / re-plans after Watch events | {} / {} |\n", result.counters.plans,
                    result.counters.watch_replans);
  md += fmt::format("| wall | {:.1f} s ({:.2f} ms per vehicle) |\n", info.wall_s, n > 0 ? info.wall_s * 1000 / n : 0);
  md += fmt::format("| CPU of evr-fleet | {:.1f} s ({:.2f} ms per vehicle) |\n\n", info.cpu_s,
                    n > 0 ? info.cpu_s * 1000 / n : 0);
  md += "| level | vehicles | mean waiting | mean driving | mean charging | mean total |\n|---|---|---|---|---|---|\n";
  auto row = [&](const std::string& name, const Means& m) {
    md += fmt::format("| {} | {} | {} | {} | {} | {} |\n", name, m.vehicles, Hours(m.Mean(m.waiting)),
                      Hours(m.Mean(m.driving)), Hours(m.Mean(m.charging)), Hours(m.Mean(m.total)));
  };
  for (size_t l = 0; l < 4; ++l) {
    if (t.level[l].vehicles > 0) row(absl::StrCat(l), t.level[l]);
  }
  row("all", t.all);
  md += "\n| RPC | calls | errors | p50 ms | p90 ms | p99 ms | max ms |\n|---|---|---|---|---|---|---|\n";
  for (const LatencyRecorder::Summary& s : latency) {
    md += fmt::format("| {} | {} | {} | {:.3f} | {:.3f} | {:.3f} | {:.3f} |\n", s.method, s.calls, s.errors, s.p50_ms,
                      s.p90_ms, s.p99_ms, s.max_ms);
  }
  return md;
}

absl::Status WriteOutputs(const std::string& dir, const RunInfo& info, const SimResult& result,
                          const std::vector<StationSpec>& stations,
                          const std::vector<LatencyRecorder::Summary>& latency) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return absl::InternalError(absl::StrCat("cannot create ", dir, ": ", ec.message()));
  const std::filesystem::path d(dir);

  std::string vehicles =
      "vehicle,level,battery_kwh,origin_node,destination_node,distance_km,departure_time,arrival_time,stops,replans,"
      "driving_s,waiting_s,charging_s,total_s,status,reason\n";
  for (const VehicleResult& v : result.vehicles) {
    vehicles += fmt::format("{},{},{:.3f},{},{},{:.3f},{:.3f},{:.3f},{},{},{:.3f},{:.3f},{:.3f},{:.3f},{},{}\n",
                            v.trip.vehicle, v.trip.level, v.trip.battery_kwh, v.trip.origin, v.trip.destination,
                            v.trip.distance_km, v.trip.departure_time, v.arrival_time, v.stops, v.replans, v.driving_s,
                            v.waiting_s, v.charging_s, v.total_s(), VehicleStatusName(v.status), Quoted(v.reason));
  }
  if (absl::Status s = WriteFile(d / "vehicles.csv", vehicles); !s.ok()) return s;

  std::string hourly = "station,hour,utilization,charge_points,sessions,mean_wait_s,max_kw\n";
  for (size_t s = 0; s < result.stations.size() && s < stations.size(); ++s) {
    for (size_t h = 0; h < 24; ++h) {
      const StationHour& x = result.stations[s][h];
      hourly += fmt::format("stations/{},{},{:.6f},{},{},{:.3f},{:g}\n", s, h, Utilization(x, stations[s].points),
                            stations[s].points, x.sessions, x.sessions > 0 ? x.wait_sum_s / x.sessions : 0.0,
                            stations[s].max_kw);
    }
  }
  if (absl::Status s = WriteFile(d / "stations_hourly.csv", hourly); !s.ok()) return s;
  if (absl::Status s = WriteFile(d / "statistics.csv", StatisticsCsv(result, stations)); !s.ok()) return s;

  std::string rpc = "method,calls,errors,p50_ms,p90_ms,p99_ms,max_ms,mean_ms\n";
  for (const LatencyRecorder::Summary& m : latency) {
    rpc += fmt::format("{},{},{},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f}\n", m.method, m.calls, m.errors, m.p50_ms, m.p90_ms,
                       m.p99_ms, m.max_ms, m.mean_ms);
  }
  if (absl::Status s = WriteFile(d / "rpc_latency.csv", rpc); !s.ok()) return s;
  std::string histogram = "method,le_ms,calls\n";
  for (const LatencyRecorder::Summary& m : latency) {
    for (size_t i = 0; i < m.histogram.size(); ++i) {
      const bool last = i == LatencyRecorder::kHistogramUpperMs.size();
      histogram += last ? fmt::format("{},inf,{}\n", m.method, m.histogram[i])
                        : fmt::format("{},{},{}\n", m.method, LatencyRecorder::kHistogramUpperMs[i], m.histogram[i]);
    }
  }
  if (absl::Status s = WriteFile(d / "rpc_latency_histogram.csv", histogram); !s.ok()) return s;

  const Tally t = Count(result);
  const double n = static_cast<double>(result.vehicles.size());
  std::string json = fmt::format(
      R"({{"vehicles":{},"penetration":{},"strategy":"{}","seed":{},"statistics":{},"distance_km":{:.3f},)"
      R"("wall_s":{:.3f},"cpu_s":{:.3f},"wall_ms_per_vehicle":{:.3f},"cpu_ms_per_vehicle":{:.3f},)"
      R"("unreachable":{},"failed":{},"mean_waiting_s":{:.3f},"mean_driving_s":{:.3f},"mean_charging_s":{:.3f},)"
      R"("mean_total_s":{:.3f},"by_level":{{)",
      result.vehicles.size(), info.penetration, info.strategy, info.seed, info.statistics ? "true" : "false",
      info.distance_km, info.wall_s, info.cpu_s, n > 0 ? info.wall_s * 1000 / n : 0, n > 0 ? info.cpu_s * 1000 / n : 0,
      t.unreachable, t.failed, t.all.Mean(t.all.waiting), t.all.Mean(t.all.driving), t.all.Mean(t.all.charging),
      t.all.Mean(t.all.total));
  for (size_t l = 0; l < 4; ++l) json += fmt::format(R"({}"{}":{{{}}})", l == 0 ? "" : ",", l, MeansJson(t.level[l]));
  json += fmt::format(
      R"(}},"requested_distance_km":{:.3f},"distance_scaled":{},"diameter_km":{:.3f},"scenario":"{}",)"
      R"("plans":{},"plan_errors":{},"watch_events":{},"watch_replans":{},"csdb_writes":{},"sim_end_time":{:.3f}}})"
      "\n",
      info.requested_km, info.distance_scaled ? "true" : "false", info.diameter_km, info.scenario,
      result.counters.plans, result.counters.plan_errors, result.counters.watch_events, result.counters.watch_replans,
      result.counters.writes, result.end_time);
  if (absl::Status s = WriteFile(d / "summary.json", json); !s.ok()) return s;
  return WriteFile(d / "summary.md", SummaryMarkdown(info, result, latency));
}

}  // namespace evr::fleet
