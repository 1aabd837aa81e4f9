#ifndef EVROUTE_ROUTER_SEARCH_STATION_TABLE_H_
#define EVROUTE_ROUTER_SEARCH_STATION_TABLE_H_

#include <cstdint>
#include <span>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "router/base/progress.h"
#include "router/search/station_trees.h"

namespace evr {

// Pareto sets between all pairs of charging stations reachable within the trees' energy budget,
// merged over the speed levels, stored compactly: per pair a varint count, then the labels
// sorted by time, the first absolute and the rest as deltas ((dt << 2 | level), falling energy).
// Resolution 1 s and 1 Wh, rounded to nearest; points that rounding makes dominated are
// dropped, so the stored set is the exact set rounded, then Pareto-filtered.
struct TableLabel {
  uint32_t time_s = 0;
  uint32_t energy_wh = 0;
  uint32_t level = 0;
  auto operator<=>(const TableLabel&) const = default;
};

struct StationTableData {
  std::vector<uint32_t> first_pair;   // station count + 1, into pair_target
  std::vector<uint32_t> pair_target;  // sorted per source station
  std::vector<uint64_t> first_byte;   // pair count + 1, into bytes
  std::vector<uint8_t> bytes;
};

struct StationTableView {
  std::span<const uint32_t> first_pair, pair_target;
  std::span<const uint64_t> first_byte;
  std::span<const uint8_t> bytes;

  uint32_t station_count() const { return first_pair.empty() ? 0 : static_cast<uint32_t>(first_pair.size() - 1); }
  uint64_t pair_count() const { return pair_target.size(); }
  // The labels from station `from` to station `to` (empty when not within the budget).
  std::vector<TableLabel> Lookup(uint32_t from, uint32_t to) const;
};

// Rounds exact (time ms, energy mWh, level) points as the table does and Pareto-filters them.
std::vector<TableLabel> RoundForTable(std::vector<std::tuple<Cost, uint32_t>> points);

// Appends one pair's labels (sorted by time, Pareto-filtered) in the encoding Lookup reads.
void EncodeTableLabels(const std::vector<TableLabel>& labels, std::vector<uint8_t>* out);

StationTableView View(const StationTableData& table);
}  // namespace evr

#endif  // EVROUTE_ROUTER_SEARCH_STATION_TABLE_H_
