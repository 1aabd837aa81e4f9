#include "client/experiments_results.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"
#include "client/experiments_json.h"
#include "router/base/csv.h"

namespace evr {
namespace fs = std::filesystem;
namespace {

// A CSV with a header, read into column-name -> value maps; `required` columns must exist.
absl::StatusOr<std::vector<std::map<std::string, std::string>>> ReadCsvTable(const fs::path& path,
                                                                             const std::vector<std::string>& required) {
  std::string text;
  if (!ReadFile(path, text)) return absl::NotFoundError(absl::StrCat(path.filename().string(), " is missing"));
  CsvReader reader(text, ',');
  CsvRecord record;
  if (!reader.Next(record)) return absl::InvalidArgumentError(absl::StrCat(path.filename().string(), " is empty"));
  const std::vector<std::string> header = TrimCsvFields(record.fields);
  for (const std::string& column : required) {
    if (!FindCsvColumn(header, column)) {
      return absl::InvalidArgumentError(absl::StrCat(path.filename().string(), " has no column '", column, "'"));
    }
  }
  std::vector<std::map<std::string, std::string>> rows;
  while (reader.Next(record)) {
    std::map<std::string, std::string> row;
    for (size_t i = 0; i < header.size() && i < record.fields.size(); ++i) {
      row[header[i]] = std::string(TrimCsvField(record.fields[i]));
    }
    rows.push_back(std::move(row));
  }
  if (!reader.status().ok()) {
    return absl::InvalidArgumentError(absl::StrCat(path.filename().string(), ": ", reader.status().message()));
  }
  return rows;
}

bool Number(const std::map<std::string, std::string>& row, const std::string& key, double& out) {
  const auto it = row.find(key);
  if (it == row.end()) return false;
  const CsvNumber n = ParseCsvNumber(it->second);
  if (n.error != nullptr) return false;
  out = n.value;
  return true;
}

void ReadSummary(const JsonValue& j, RunResult& r) {
  if (const JsonValue* s = j.Find("strategy"); s != nullptr && s->kind == JsonValue::Kind::kString) {
    r.strategy = s->string;
  }
  r.penetration = j.NumberOr("penetration", 0);
  if (r.penetration > 1.0) r.penetration /= 100.0;  // a percentage, as evr-fleet's flag allows
  r.seed = static_cast<int>(j.NumberOr("seed", 0));
  r.statistics = j.NumberOr("statistics", 0) != 0;
  r.vehicles = j.NumberOr("vehicles", 0);
  r.wall_s = j.NumberOr("wall_s", 0);
  r.cpu_s = j.NumberOr("cpu_s", 0);
  r.wall_ms_per_vehicle = j.NumberOr("wall_ms_per_vehicle", 0);
  r.cpu_ms_per_vehicle = j.NumberOr("cpu_ms_per_vehicle", 0);
  r.unreachable = j.NumberOr("unreachable", 0);
  r.failed_vehicles = j.NumberOr("failed", 0);
  r.mean_waiting_s = j.NumberOr("mean_waiting_s", 0);
  r.mean_driving_s = j.NumberOr("mean_driving_s", 0);
  r.mean_charging_s = j.NumberOr("mean_charging_s", 0);
  r.mean_total_s = j.NumberOr("mean_total_s", 0);
  if (const JsonValue* by_level = j.Find("by_level"); by_level != nullptr) {
    for (int level = 0; level < 4; ++level) {
      const JsonValue* l = by_level->Find(absl::StrCat(level));
      if (l == nullptr) continue;
      LevelResult& out = r.levels[static_cast<size_t>(level)];
      out.vehicles = l->NumberOr("vehicles", 0);
      out.mean_waiting_s = l->NumberOr("mean_waiting_s", 0);
      out.mean_driving_s = l->NumberOr("mean_driving_s", 0);
      out.mean_charging_s = l->NumberOr("mean_charging_s", 0);
      out.mean_total_s = l->NumberOr("mean_total_s", 0);
    }
  }
}

void ReadHourly(const fs::path& dir, RunResult& r) {
  auto rows = ReadCsvTable(dir / "stations_hourly.csv", {"station", "hour", "utilization"});
  if (!rows.ok()) {
    r.warnings.push_back(std::string(rows.status().message()));
    return;
  }
  std::map<std::string, double> sum;
  for (const auto& row : *rows) {
    double hour = 0;
    double utilization = 0;
    if (!Number(row, "hour", hour) || !Number(row, "utilization", utilization)) continue;
    const std::string& station = row.at("station");
    sum.emplace(station, 0.0);  // every station appears, peak use or not
    if (hour >= kPeakFirstHour && hour < kPeakEndHour) sum[station] += utilization;
    StationDay& day = r.station_days[station];
    double sessions = 0, mean_wait_s = 0;
    if (Number(row, "sessions", sessions) && Number(row, "mean_wait_s", mean_wait_s) && sessions > 0 &&
        mean_wait_s >= 0) {
      day.sessions += sessions;
      day.waiting_s += sessions * mean_wait_s;
    }
    Number(row, "charge_points", day.points);
    Number(row, "max_kw", day.max_kw);
  }
  // A station without a row for some peak hour was idle then: divide by the hour count.
  for (const auto& [station, total] : sum) r.peak_utilization[station] = total / (kPeakEndHour - kPeakFirstHour);
}

void ReadLatency(const fs::path& dir, RunResult& r) {
  auto rows = ReadCsvTable(dir / "rpc_latency.csv", {"method", "calls", "p50_ms", "p99_ms"});
  if (!rows.ok()) {
    r.warnings.push_back(std::string(rows.status().message()));
    return;
  }
  for (const auto& row : *rows) {
    RpcRow out;
    out.method = row.at("method");
    Number(row, "calls", out.calls);
    Number(row, "errors", out.errors);
    Number(row, "p50_ms", out.p50_ms);
    Number(row, "p90_ms", out.p90_ms);
    Number(row, "p99_ms", out.p99_ms);
    Number(row, "max_ms", out.max_ms);
    Number(row, "mean_ms", out.mean_ms);
    r.rpc.push_back(std::move(out));
  }
}

}  // namespace

RunResult LoadRun(const std::string& dir_in) {
  const fs::path dir(dir_in);
  RunResult r;
  r.dir = dir_in;
  r.name = dir.filename().string();
  if (r.name.empty() || r.name == ".") r.name = fs::absolute(dir).lexically_normal().parent_path().filename().string();
  std::string text;
  if (!ReadFile(dir / "summary.json", text)) {
    std::string failed;
    if (ReadFile(dir / "failed.txt", failed)) {
      r.error = std::string(absl::StripAsciiWhitespace(failed));
    } else {
      r.error = "no summary.json (not finished)";
    }
    return r;
  }
  absl::StatusOr<JsonValue> json = ParseJson(text);
  if (!json.ok() || json->kind != JsonValue::Kind::kObject) {
    r.error = absl::StrCat("summary.json is not a JSON object: ", json.ok() ? "" : json.status().message());
    return r;
  }
  ReadSummary(*json, r);
  r.ok = true;
  ReadHourly(dir, r);
  ReadLatency(dir, r);
  return r;
}

absl::StatusOr<std::vector<RunResult>> LoadResults(const std::string& out_dir) {
  const fs::path out(out_dir);
  std::error_code ec;
  if (!fs::is_directory(out, ec)) return absl::NotFoundError(absl::StrCat(out_dir, " is not a directory"));
  std::vector<RunResult> results;
  if (fs::is_regular_file(out / "summary.json", ec)) {
    results.push_back(LoadRun(out_dir));
    return results;
  }
  std::vector<std::string> names;
  if (fs::is_directory(out / "runs", ec)) {
    for (const auto& entry : fs::directory_iterator(out / "runs", ec)) {
      if (entry.is_directory()) names.push_back(entry.path().filename().string());
    }
  }
  std::sort(names.begin(), names.end());
  for (const std::string& name : names) results.push_back(LoadRun((out / "runs" / name).string()));
  std::string grid;
  if (ReadFile(out / "grid.txt", grid)) {
    const std::set<std::string> seen(names.begin(), names.end());
    for (absl::string_view line : absl::StrSplit(grid, '\n', absl::SkipEmpty())) {
      if (absl::StartsWith(line, "#")) continue;
      const std::string name(line.substr(0, line.find(' ')));
      if (seen.count(name) > 0) continue;
      RunResult missing;
      missing.name = name;
      missing.dir = (out / "runs" / name).string();
      missing.error = "planned in grid.txt but never started";
      results.push_back(std::move(missing));
    }
  }
  if (results.empty()) {
    return absl::NotFoundError(
        absl::StrCat(out_dir, " holds no runs: expected runs/*/summary.json or a summary.json of one evr-fleet run"));
  }
  return results;
}

Stat Summarize(const std::vector<double>& values) {
  Stat s;
  s.n = static_cast<int>(values.size());
  if (values.empty()) return s;
  double sum = 0;
  s.min = values.front();
  s.max = values.front();
  for (double v : values) {
    sum += v;
    s.min = std::min(s.min, v);
    s.max = std::max(s.max, v);
  }
  s.mean = sum / s.n;
  if (s.n > 1) {
    double sq = 0;
    for (double v : values) sq += (v - s.mean) * (v - s.mean);
    s.sd = std::sqrt(sq / (s.n - 1));
  }
  return s;
}

std::vector<const RunResult*> SelectRuns(const std::vector<RunResult>& results, const std::string& strategy,
                                         double penetration, bool statistics) {
  std::vector<const RunResult*> out;
  for (const RunResult& r : results) {
    if (r.ok && r.strategy == strategy && r.statistics == statistics && std::fabs(r.penetration - penetration) < 1e-6) {
      out.push_back(&r);
    }
  }
  return out;
}

std::vector<double> Penetrations(const std::vector<RunResult>& results, const std::string& strategy, bool statistics) {
  std::vector<double> out;
  for (const RunResult& r : results) {
    if (!r.ok || r.strategy != strategy || r.statistics != statistics) continue;
    const bool known =
        std::any_of(out.begin(), out.end(), [&](double p) { return std::fabs(p - r.penetration) < 1e-6; });
    if (!known) out.push_back(r.penetration);
  }
  std::sort(out.begin(), out.end());
  return out;
}

bool ReadFile(const std::filesystem::path& path, std::string& out) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::ostringstream ss;
  ss << in.rdbuf();
  out = ss.str();
  return true;
}

}  // namespace evr
