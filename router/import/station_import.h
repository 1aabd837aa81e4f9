#ifndef EVROUTE_ROUTER_IMPORT_STATION_IMPORT_H_
#define EVROUTE_ROUTER_IMPORT_STATION_IMPORT_H_

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "absl/status/statusor.h"
#include "router/import/import_issues.h"
#include "router/import/road_input.h"

namespace evr {

struct StationFilter {
  enum class Type { kFast, kNormal, kAll };
  Type type = Type::kFast;  // BNetzA "Art der Ladeeinrichtung"; other sources have no type
  double min_kw = 0;        // drop stations whose max power is below this
  // "YYYY-MM-DD": BNetzA rows commissioned on this day or later ("Inbetriebnahmedatum") are
  // filtered out, so that a later register gives the stations of an earlier day. Empty: all.
  // Only the BNetzA register has dates; other sources with it set are an error.
  std::string commissioned_before{};
};

// A commissioning date as ISO "YYYY-MM-DD", from that form or the German "DD.MM.YYYY";
// nullopt when the cell is neither (or not a calendar date).
std::optional<std::string> ParseCommissioningDate(std::string_view cell);

struct StationImport {
  std::vector<StationInput> stations;
  int64_t rows_read = 0;      // data rows (BNetzA: one per Ladeeinrichtung)
  int64_t rows_filtered = 0;  // dropped by the filter (type, min kW)
  int64_t rows_invalid = 0;   // malformed: missing/out-of-range coordinates, bad numbers
  ImportIssues issues;        // first few problems (malformed rows, bad cells), with line numbers
};

// Bundesnetzagentur Ladesäulenregister as ';'-separated CSV (UTF-8), either header variant
// (2019: "Längengrad [DG]", "Art der Ladeeinrichtung"; 2022: "Breitengrad", "Art der
// Ladeeinrichung"). Decimal commas are accepted. Rows at the same site (coordinates rounded to
// 1e-4 degrees, ~10 m) with the same operator form one station: points = sum of "Anzahl
// Ladepunkte", power = max of P1..P4 kW. Source id: "bnetza:<physical line of the first row>"
// (quoted fields may span lines). The type filter defaults to fast chargers.
absl::StatusOr<StationImport> ImportBnetzaCsv(std::string_view csv_text, const StationFilter& filter);

// Our own plain CSV, ',' separated, header "id,name,lat,lon,points,kw" (columns in any order,
// more columns ignored). Each row is one station.
absl::StatusOr<StationImport> ImportStationCsv(std::string_view csv_text, const StationFilter& filter);

// Reads a file and picks the format from its header line (BNetzA or ours).
absl::StatusOr<StationImport> ImportStationsFile(const std::string& path, const StationFilter& filter);

// The error of an import beyond kMaxStations (road_network.h), which every station source shares.
absl::Status TooManyStations();

// True when the first line looks like a BNetzA register header.
bool LooksLikeBnetza(std::string_view first_line);

}  // namespace evr

#endif  // EVROUTE_ROUTER_IMPORT_STATION_IMPORT_H_
