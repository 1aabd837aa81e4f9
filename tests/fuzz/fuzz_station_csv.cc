// libFuzzer target: the station importers (our CSV and the BNetzA register) on any text. They
// must answer a status or stations within the documented limits, never crash or hang.
#include <cstdint>
#include <cstdlib>

#include "router/import/station_import.h"
#include "router/network/road_network.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text = evr::fuzz::Text(data, size);
  for (const auto& import : {evr::ImportStationCsv, evr::ImportBnetzaCsv}) {
    for (const evr::StationFilter::Type type : {evr::StationFilter::Type::kFast, evr::StationFilter::Type::kAll}) {
      absl::StatusOr<evr::StationImport> out = import(text, evr::StationFilter{type, 0});
      if (!out.ok()) continue;
      if (out->stations.size() > evr::kMaxStations) std::abort();
      for (const evr::StationInput& s : out->stations) {
        if (s.points < 1 || s.points > evr::kMaxStationPoints || !(s.max_kw >= 0 && s.max_kw <= evr::kMaxStationKw)) {
          std::abort();
        }
      }
    }
  }
  return 0;
}
