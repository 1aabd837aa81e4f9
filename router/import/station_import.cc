#include "router/import/station_import.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <system_error>
#include <tuple>
#include <utility>

#include "absl/container/flat_hash_map.h"
#include "absl/status/status.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "router/base/connectors.h"
#include "router/base/csv.h"
#include "router/network/road_network.h"

namespace evr {
namespace {

constexpr std::string_view kOurHeader = "id,name,lat,lon,points,kw";
constexpr std::string_view kBnetzaHeaderHint =
    "the BNetzA Ladesäulenregister header (';'-separated, with \"Betreiber\", \"Breitengrad\", "
    "\"Längengrad\", \"Art der Ladeeinrichtung\", \"Anzahl Ladepunkte\", \"P1 [kW]\"..)";
// More would be a data error, not a charging site (road_network.h has the limits).
constexpr double kMaxPointsPerRow = kMaxStationPoints;

// Debian's Abseil (20220623) has its own absl::string_view rather than an alias of
// std::string_view, so absl::StrCat does not take ours; Cat() converts. Builds with either.
absl::string_view Piece(std::string_view s) { return {s.data(), s.size()}; }
template <typename T>
const T& Piece(const T& value) {
  return value;
}
template <typename... Parts>
std::string Cat(const Parts&... parts) {
  return absl::StrCat(Piece(parts)...);
}

// "latitude is missing", "latitude 'abc' is not a number".
std::string Describe(std::string_view what, std::string_view cell, const char* error) {
  cell = TrimCsvField(cell);
  if (cell.empty()) return Cat(what, " is missing");
  return Cat(what, " '", cell, "' ", error);
}

// Why a position is unusable, or nullopt when `position` was set.
std::optional<std::string> ReadPosition(std::string_view lat_cell, std::string_view lon_cell, LatLon& position) {
  const CsvNumber lat = ParseCsvNumber(lat_cell);
  if (lat.error != nullptr) return Describe("latitude", lat_cell, lat.error);
  const CsvNumber lon = ParseCsvNumber(lon_cell);
  if (lon.error != nullptr) return Describe("longitude", lon_cell, lon.error);
  // One coordinate at a time, so that the message names the bad one.
  if (!IsValidLatLon({lat.value, 0})) {
    return Describe("latitude", lat_cell, "is out of range [-90, 90]");
  }
  if (!IsValidLatLon({0, lon.value})) {
    return Describe("longitude", lon_cell, "is out of range [-180, 180]");
  }
  // Exports write 0,0 for "unknown"; a charger in the Gulf of Guinea is never meant.
  if (lat.value == 0 && lon.value == 0) return std::string("coordinates are 0,0 (no location)");
  position = {lat.value, lon.value};
  return std::nullopt;
}

std::string LineIssue(int64_t line, std::string_view what) { return Cat("line ", line, ": ", what); }

std::string FieldCountIssue(size_t got, size_t want) { return Cat(got, " fields where the header has ", want); }

// BNetzA exports use ';', but a re-export through another tool may well use ','.
char SniffDelimiter(std::string_view header_line) {
  return header_line.find(';') != std::string_view::npos ? ';' : ',';
}

// The first record, trimmed; `format` names the expected format in the error.
absl::StatusOr<std::vector<std::string>> ReadHeader(CsvReader& reader, std::string_view format) {
  CsvRecord record;
  if (reader.Next(record)) return TrimCsvFields(record.fields);
  if (!reader.status().ok()) return reader.status();
  return absl::InvalidArgumentError(Cat(format, " is empty (no header line)"));
}

// Found by prefix, because BNetzA's names change between releases in suffix ("Breitengrad [DG]")
// and even spelling ("Art der Ladeeinrichung"); positions change too (2019 has longitude first).
struct BnetzaColumns {
  size_t operator_name = 0;
  size_t lat = 0;
  size_t lon = 0;
  size_t type = 0;
  size_t points = 0;
  std::vector<size_t> point_kw;                    // P1..P4 [kW], those present
  std::vector<std::optional<size_t>> point_types;  // Steckertypen1..4, beside point_kw's
  std::optional<size_t> connection_kw;             // "Anschlussleistung": the fallback power
  std::optional<size_t> place;                     // "Ort" (2022) or "Postleitzahl Ort" (2019)
  std::optional<size_t> commissioned;              // "Inbetriebnahmedatum"
};

absl::StatusOr<BnetzaColumns> FindBnetzaColumns(const std::vector<std::string>& header) {
  BnetzaColumns c;
  std::vector<std::string> missing;
  auto require = [&](std::string_view prefix, size_t& index) {
    if (std::optional<size_t> i = FindCsvColumnByPrefix(header, prefix)) {
      index = *i;
    } else {
      missing.push_back(Cat("\"", prefix, "\""));
    }
  };
  require("Betreiber", c.operator_name);
  require("Breitengrad", c.lat);
  require("Längengrad", c.lon);
  require("Art der Ladeeinrich", c.type);
  require("Anzahl Ladepunkte", c.points);
  for (int k = 1; k <= 4; ++k) {
    if (std::optional<size_t> i = FindCsvColumnByPrefix(header, Cat("P", k, " [kW]"))) {
      c.point_kw.push_back(*i);
      c.point_types.push_back(FindCsvColumn(header, Cat("Steckertypen", k)));
    }
  }
  c.connection_kw = FindCsvColumnByPrefix(header, "Anschlussleistung");
  c.commissioned = FindCsvColumnByPrefix(header, "Inbetriebnahmedatum");
  if (c.point_kw.empty() && !c.connection_kw) {
    missing.push_back("\"P1 [kW]\"..\"P4 [kW]\" or \"Anschlussleistung\"");
  }
  if (!missing.empty()) {
    return absl::InvalidArgumentError(Cat("BNetzA CSV: missing column ", absl::StrJoin(missing, ", ")));
  }
  // Exact, because "Postleitzahl" alone (2022) is a prefix of the 2019 name.
  c.place = FindCsvColumn(header, "Ort");
  if (!c.place) c.place = FindCsvColumn(header, "Postleitzahl Ort");
  return c;
}

enum class BnetzaType { kNormal, kFast, kUnknown };

BnetzaType ClassifyType(std::string_view cell) {
  cell = TrimCsvField(cell);
  if (cell.starts_with("Schnell")) return BnetzaType::kFast;
  if (cell.starts_with("Normal")) return BnetzaType::kNormal;
  return BnetzaType::kUnknown;
}

// `type` is known here, so "not fast" means normal.
bool TypeWanted(StationFilter::Type wanted, BnetzaType type) {
  return wanted == StationFilter::Type::kAll || (wanted == StationFilter::Type::kFast) == (type == BnetzaType::kFast);
}

// A bad count still stands for a real charger, so it counts as one point rather than dropping
// the row.
uint32_t ReadPointCount(std::string_view cell, int64_t line, ImportIssues& issues) {
  const CsvNumber n = ParseCsvNumber(cell);
  if (n.error == nullptr && n.value >= 1 && n.value <= kMaxPointsPerRow && n.value == std::floor(n.value)) {
    return static_cast<uint32_t>(n.value);
  }
  const std::string expected = Cat("is not a count in 1..", kMaxStationPoints);
  issues.Add(LineIssue(line, Cat(Describe("\"Anzahl Ladepunkte\"", cell, expected.c_str()), "; counted as 1")));
  return 1;
}

// The row's power: the best of its charge points P1..P4; only when it lists none, its
// "Anschlussleistung", which is the whole device's connection power (the sum over its points)
// and so overstates a single point. Decided per row, so that a row without P values still
// contributes to its group.
double ReadRowKw(const std::vector<std::string>& fields, const std::vector<std::string>& header, const BnetzaColumns& c,
                 int64_t line, ImportIssues& issues) {
  auto read = [&](size_t column) -> std::optional<double> {
    if (TrimCsvField(fields[column]).empty()) return std::nullopt;  // unused charge point
    const CsvNumber n = ParseCsvNumber(fields[column]);
    if (n.error == nullptr && n.value > 0 && n.value <= kMaxStationKw) return n.value;
    const std::string expected = Cat("is not in (0, ", kMaxStationKw, "] kW");
    issues.Add(LineIssue(
        line, Cat(Describe(Cat("\"", header[column], "\""), fields[column], n.error ? n.error : expected.c_str()),
                  "; ignored")));
    return std::nullopt;
  };
  std::optional<double> best;
  for (size_t column : c.point_kw) {
    if (std::optional<double> kw = read(column)) best = std::max(best.value_or(0), *kw);
  }
  if (!best && c.connection_kw) best = read(*c.connection_kw);
  return best.value_or(0);
}

// The row's charge points by kind: point k has the connectors of "Steckertypen<k>" and the power
// P<k> (the row's power when that cell is empty or bad; ReadRowKw reported it). The register
// gives each point its own columns, so a row has `points` of them; a row listing more types
// than points merges the extra ones into its last point, and points beyond the typed columns
// (more than four, or untyped) are left to take any connector (AddPlugGroups).
std::vector<ChargePointInput> RowPlugs(const std::vector<std::string>& fields, const BnetzaColumns& c, uint32_t points,
                                       double row_kw) {
  std::vector<ChargePointInput> plugs;
  for (size_t k = 0; k < c.point_kw.size(); ++k) {
    const ConnectorMask connectors = c.point_types[k] ? ParseBnetzaConnectors(fields[*c.point_types[k]]) : 0;
    const CsvNumber n = ParseCsvNumber(fields[c.point_kw[k]]);
    const bool has_kw = n.error == nullptr && n.value > 0 && n.value <= kMaxStationKw;
    if (connectors == kAnyConnector && !has_kw) continue;  // an unused point column
    const double kw = has_kw ? n.value : row_kw;
    if (plugs.size() == points) {
      plugs.back().connectors |= connectors;
      plugs.back().kw = std::max(plugs.back().kw, kw);
    } else {
      plugs.push_back({connectors, kw, 1});
    }
  }
  return plugs;
}

// After grouping, because a site is chosen for its best charger; its slower points still count.
void DropBelowMinKw(double min_kw, const std::vector<int64_t>& rows_per_station, StationImport& out) {
  size_t kept = 0;
  for (size_t i = 0; i < out.stations.size(); ++i) {
    if (out.stations[i].max_kw < min_kw) {
      out.rows_filtered += rows_per_station[i];
      continue;
    }
    if (kept != i) out.stations[kept] = std::move(out.stations[i]);
    ++kept;
  }
  out.stations.resize(kept);
}

// Our CSV's optional "plugs" cell: groups "TYPES[:KW[:COUNT]]" separated by ';', TYPES being
// connector names joined by '+' ("ccs+chademo:50:2;type2:22:4"). KW defaults to the row's kw
// and may not exceed it; COUNT to 1. The counts may not exceed the row's points; the rest take
// any connector. The reason when the cell is bad, else nullopt.
std::optional<std::string> ParsePlugsCell(std::string_view cell, uint32_t points, double row_kw,
                                          std::vector<ChargePointInput>& plugs) {
  auto view = [](absl::string_view s) { return std::string_view(s.data(), s.size()); };
  uint32_t total = 0;
  for (absl::string_view group : absl::StrSplit(Piece(TrimCsvField(cell)), ';', absl::SkipWhitespace())) {
    const std::vector<absl::string_view> parts = absl::StrSplit(group, ':');
    if (parts.size() > 3) return Cat("plugs group '", group, "' is not TYPES[:KW[:COUNT]]");
    ChargePointInput p{0, row_kw, 1};
    for (absl::string_view name : absl::StrSplit(parts[0], '+')) {
      const std::optional<Connector> c = ParseConnectorName(view(name));
      if (!c) {
        return Cat("plugs: unknown connector '", TrimCsvField(view(name)),
                   "' (known: type2, ccs, chademo, tesla, schuko, type1, cee, other)");
      }
      p.connectors |= *c;
    }
    if (parts.size() >= 2) {
      const CsvNumber kw = ParseCsvNumber(view(parts[1]));
      if (kw.error != nullptr || !(kw.value > 0 && kw.value <= row_kw)) {
        return Cat("plugs group '", group, "': kW is not in (0, ", row_kw, "] (the row's kw)");
      }
      p.kw = kw.value;
    }
    if (parts.size() == 3 && (!absl::SimpleAtoi(Piece(TrimCsvField(view(parts[2]))), &p.count) || p.count < 1)) {
      return Cat("plugs group '", group, "': count is not an integer >= 1");
    }
    total += std::min(p.count, kMaxStationPoints + 1);
    if (total > points) return Cat("plugs: more points (", total, ") than the row has (", points, ")");
    plugs.push_back(p);
  }
  return std::nullopt;
}

// Our format is recognised by its coordinate columns; the rest is checked on import, so that a
// file with a typo in "points" gets a message naming that column, not "unknown format".
bool HasLatLonColumns(std::string_view header_line) {
  CsvReader reader(header_line, ',');
  CsvRecord header;
  if (!reader.Next(header)) return false;
  const std::vector<std::string> cells = TrimCsvFields(header.fields);
  return FindCsvColumn(cells, "lat") && FindCsvColumn(cells, "lon");
}

}  // namespace

absl::Status TooManyStations() {
  return absl::InvalidArgumentError(Cat("more than ", kMaxStations, " stations; that is the most a data set may have"));
}

namespace {

absl::Status WithPath(const absl::Status& status, const std::string& path) {
  return absl::Status(status.code(), Cat(path, ": ", status.message()));
}

}  // namespace

bool LooksLikeBnetza(std::string_view first_line) {
  return first_line.find("Betreiber") != std::string_view::npos &&
         first_line.find("Ladepunkte") != std::string_view::npos;
}

absl::StatusOr<StationImport> ImportBnetzaCsv(std::string_view csv_text, const StationFilter& filter) {
  CsvReader reader(csv_text, SniffDelimiter(FirstLine(csv_text)));
  absl::StatusOr<std::vector<std::string>> header_or = ReadHeader(reader, "BNetzA CSV");
  if (!header_or.ok()) return header_or.status();
  const std::vector<std::string>& header = *header_or;
  absl::StatusOr<BnetzaColumns> columns = FindBnetzaColumns(header);
  if (!columns.ok()) return columns.status();
  const BnetzaColumns& c = *columns;
  if (!filter.commissioned_before.empty() && !c.commissioned) {
    return absl::InvalidArgumentError(
        "BNetzA CSV: a commissioning-date filter needs the column \"Inbetriebnahmedatum\"");
  }

  CsvRecord record;
  StationImport out;
  std::vector<int64_t> rows_per_station;
  // The register lists each charging device with its own coordinates, often a few metres apart
  // at one site; rounded to 1e-4 degrees (about 11 m x 7 m) they meet, and a driver sees one
  // station. This is also the resolution at which the register has 3,219 distinct fast sites.
  constexpr double kSiteResolution = 1e4;  // cells per degree
  using GroupKey = std::tuple<int64_t, int64_t, std::string>;
  absl::flat_hash_map<GroupKey, size_t> station_of;

  while (reader.Next(record)) {
    ++out.rows_read;
    const std::vector<std::string>& f = record.fields;
    auto reject = [&](std::string_view why) {
      ++out.rows_invalid;
      out.issues.Add(LineIssue(record.line, why));
    };
    // A shifted row (an unquoted delimiter inside a field) would put values in wrong columns.
    if (f.size() != header.size()) {
      reject(FieldCountIssue(f.size(), header.size()));
      continue;
    }
    // The type filter comes first: a row the caller does not want is not worth a complaint.
    const BnetzaType type = ClassifyType(f[c.type]);
    if (type == BnetzaType::kUnknown) {
      reject(Describe(Cat("\"", header[c.type], "\""), f[c.type], "is neither Normal- nor Schnellladeeinrichtung"));
      continue;
    }
    if (!TypeWanted(filter.type, type)) {
      ++out.rows_filtered;
      continue;
    }
    if (!filter.commissioned_before.empty()) {
      const std::optional<std::string> date = ParseCommissioningDate(f[*c.commissioned]);
      if (!date) {
        reject(Describe("\"Inbetriebnahmedatum\"", f[*c.commissioned], "is not a date"));
        continue;
      }
      if (*date >= filter.commissioned_before) {
        ++out.rows_filtered;
        continue;
      }
    }
    LatLon position;
    if (std::optional<std::string> why = ReadPosition(f[c.lat], f[c.lon], position)) {
      reject(*why);
      continue;
    }
    const uint32_t points = ReadPointCount(f[c.points], record.line, out.issues);
    const double kw = ReadRowKw(f, header, c, record.line, out.issues);

    const std::string_view operator_name = TrimCsvField(f[c.operator_name]);
    const auto [it, inserted] =
        station_of.try_emplace(GroupKey{std::lround(position.lat * kSiteResolution),
                                        std::lround(position.lon * kSiteResolution), std::string(operator_name)},
                               out.stations.size());
    if (inserted) {
      StationInput& s = out.stations.emplace_back();
      s.source_id = Cat("bnetza:", record.line);
      s.operator_name = std::string(operator_name);
      const std::string_view place = c.place ? TrimCsvField(f[*c.place]) : std::string_view();
      s.name = operator_name.empty() || place.empty() ? Cat(operator_name, place) : Cat(operator_name, ", ", place);
      s.position = position;
      s.points = 0;
      rows_per_station.push_back(0);
    }
    StationInput& s = out.stations[it->second];
    if (s.points + points > kMaxStationPoints) {
      reject(Cat("the site of ", s.source_id, " would have more than ", kMaxStationPoints,
                 " charge points; the row is left out"));
      continue;
    }
    const std::vector<ChargePointInput> plugs = RowPlugs(f, c, points, kw);
    // The row's untyped points stay "any" at the row's power, not at the site's best.
    uint32_t typed = 0;
    for (const ChargePointInput& p : plugs) typed += p.count;
    s.plugs.insert(s.plugs.end(), plugs.begin(), plugs.end());
    if (typed < points) s.plugs.push_back({kAnyConnector, kw, points - typed});
    s.points += points;
    s.max_kw = std::max(s.max_kw, kw);
    ++rows_per_station[it->second];
    if (out.stations.size() > kMaxStations) return TooManyStations();
  }
  if (!reader.status().ok()) return reader.status();
  DropBelowMinKw(filter.min_kw, rows_per_station, out);
  return out;
}

std::optional<std::string> ParseCommissioningDate(std::string_view cell) {
  const std::string_view t = TrimCsvField(cell);
  auto digits = [&](size_t from, size_t n) {
    for (size_t i = from; i < from + n; ++i) {
      if (i >= t.size() || t[i] < '0' || t[i] > '9') return -1;
    }
    int v = 0;
    for (size_t i = from; i < from + n; ++i) v = v * 10 + (t[i] - '0');
    return v;
  };
  int y = -1, m = -1, d = -1;
  if (t.size() == 10 && t[4] == '-' && t[7] == '-') {
    y = digits(0, 4), m = digits(5, 2), d = digits(8, 2);
  } else if (t.size() == 10 && t[2] == '.' && t[5] == '.') {
    d = digits(0, 2), m = digits(3, 2), y = digits(6, 4);
  }
  if (y < 0 || m < 1 || m > 12 || d < 1) return std::nullopt;
  const bool leap = (y % 4 == 0 && y % 100 != 0) || y % 400 == 0;
  constexpr int kDays[] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  if (d > kDays[m - 1] + (m == 2 && leap ? 1 : 0)) return std::nullopt;
  return absl::StrFormat("%04d-%02d-%02d", y, m, d);
}

absl::StatusOr<StationImport> ImportStationCsv(std::string_view csv_text, const StationFilter& filter) {
  if (!filter.commissioned_before.empty()) {
    return absl::InvalidArgumentError(
        "our station CSV has no commissioning dates: --commissioned-before needs a BNetzA register");
  }
  CsvReader reader(csv_text, ',');
  absl::StatusOr<std::vector<std::string>> header_or =
      ReadHeader(reader, Cat("station CSV (header \"", kOurHeader, "\")"));
  if (!header_or.ok()) return header_or.status();
  const std::vector<std::string>& header = *header_or;
  enum Column { kId, kName, kLat, kLon, kPoints, kKw, kColumnCount };
  constexpr std::string_view kNames[kColumnCount] = {"id", "name", "lat", "lon", "points", "kw"};
  size_t index[kColumnCount] = {};
  std::vector<std::string> missing;
  for (int k = 0; k < kColumnCount; ++k) {
    if (std::optional<size_t> i = FindCsvColumn(header, kNames[k])) {
      index[k] = *i;
    } else {
      missing.push_back(Cat("\"", kNames[k], "\""));
    }
  }
  if (!missing.empty()) {
    return absl::InvalidArgumentError(Cat("station CSV: missing column ", absl::StrJoin(missing, ", "),
                                          " (header must have \"", kOurHeader, "\", in any order)"));
  }

  const std::optional<size_t> plugs_column = FindCsvColumn(header, "plugs");
  StationImport out;
  // Ids identify stations across data sets, so a repeated one is an error, not a second station.
  absl::flat_hash_map<std::string, int64_t> line_of_id;
  CsvRecord record;
  while (reader.Next(record)) {
    ++out.rows_read;
    const std::vector<std::string>& f = record.fields;
    auto reject = [&](std::string_view why) {
      ++out.rows_invalid;
      out.issues.Add(LineIssue(record.line, why));
    };
    if (f.size() != header.size()) {
      reject(FieldCountIssue(f.size(), header.size()));
      continue;
    }
    const std::string_view id = TrimCsvField(f[index[kId]]);
    if (id.empty()) {
      reject("id is missing");
      continue;
    }
    LatLon position;
    if (std::optional<std::string> why = ReadPosition(f[index[kLat]], f[index[kLon]], position)) {
      reject(*why);
      continue;
    }
    uint32_t points = 0;
    if (!absl::SimpleAtoi(Piece(TrimCsvField(f[index[kPoints]])), &points) || points < 1 ||
        points > kMaxStationPoints) {
      reject(Describe("points", f[index[kPoints]], Cat("is not an integer in 1..", kMaxStationPoints).c_str()));
      continue;
    }
    const CsvNumber kw = ParseCsvNumber(f[index[kKw]]);
    if (kw.error != nullptr || kw.value <= 0 || kw.value > kMaxStationKw) {
      reject(Describe("kw", f[index[kKw]], kw.error ? kw.error : Cat("is not in (0, ", kMaxStationKw, "]").c_str()));
      continue;
    }
    std::vector<ChargePointInput> plugs;
    if (plugs_column) {
      if (std::optional<std::string> why = ParsePlugsCell(f[*plugs_column], points, kw.value, plugs)) {
        reject(*why);
        continue;
      }
    }
    const auto [it, inserted] = line_of_id.try_emplace(std::string(id), record.line);
    if (!inserted) {
      reject(Cat("id '", id, "' already used on line ", it->second));
      continue;
    }
    StationInput& s = out.stations.emplace_back();
    s.plugs = std::move(plugs);
    s.source_id = std::string(id);
    s.name = std::string(TrimCsvField(f[index[kName]]));
    s.position = position;
    s.points = points;
    s.max_kw = kw.value;
    if (out.stations.size() > kMaxStations) return TooManyStations();
  }
  if (!reader.status().ok()) return reader.status();
  DropBelowMinKw(filter.min_kw, std::vector<int64_t>(out.stations.size(), 1), out);
  return out;
}

absl::StatusOr<StationImport> ImportStationsFile(const std::string& path, const StationFilter& filter) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    return absl::NotFoundError(Cat("cannot read station file '", path, "': it is a directory"));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) return absl::NotFoundError(Cat("cannot read station file '", path, "'"));
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) return absl::NotFoundError(Cat("cannot read station file '", path, "'"));

  const std::string_view first_line = FirstLine(text);
  if (TrimCsvField(first_line).empty()) {
    return absl::InvalidArgumentError(Cat("station file '", path, "' is empty"));
  }
  absl::StatusOr<StationImport> result;
  if (LooksLikeBnetza(first_line)) {
    result = ImportBnetzaCsv(text, filter);
  } else if (HasLatLonColumns(first_line)) {
    result = ImportStationCsv(text, filter);
  } else {
    return absl::InvalidArgumentError(Cat("unknown station file format in '", path, "': expected ", kBnetzaHeaderHint,
                                          " or our header \"", kOurHeader, "\"; the first line is '",
                                          first_line.substr(0, 120), first_line.size() > 120 ? "..." : "", "'"));
  }
  if (!result.ok()) return WithPath(result.status(), path);
  return result;
}

}  // namespace evr
