#include "router/search/station_table.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <mutex>
#include <thread>
#include <tuple>

#include "absl/strings/str_cat.h"
#include "router/base/varint.h"

namespace evr {

void EncodeTableLabels(const std::vector<TableLabel>& labels, std::vector<uint8_t>* out) {
  PutVarint(labels.size(), out);
  for (size_t i = 0; i < labels.size(); ++i) {
    const uint64_t dt = i == 0 ? labels[i].time_s : labels[i].time_s - labels[i - 1].time_s;
    const uint64_t de = i == 0 ? labels[i].energy_wh : labels[i - 1].energy_wh - labels[i].energy_wh;
    PutVarint(dt << 2 | labels[i].level, out);
    PutVarint(de, out);
  }
}

std::vector<TableLabel> RoundForTable(std::vector<std::tuple<Cost, uint32_t>> points) {
  std::vector<TableLabel> rounded;
  for (const auto& [c, level] : points) {
    rounded.push_back(
        {static_cast<uint32_t>((c.time_ms + 500) / 1000), static_cast<uint32_t>((c.energy_mwh + 500) / 1000), level});
  }
  std::sort(rounded.begin(), rounded.end());
  std::vector<TableLabel> kept;
  for (const TableLabel& l : rounded) {
    if (kept.empty() || l.energy_wh < kept.back().energy_wh) kept.push_back(l);
  }
  return kept;
}

std::vector<TableLabel> StationTableView::Lookup(uint32_t from, uint32_t to) const {
  if (from >= station_count()) return {};
  const auto begin = pair_target.begin() + first_pair[from], end = pair_target.begin() + first_pair[from + 1];
  const auto it = std::lower_bound(begin, end, to);
  if (it == end || *it != to) return {};
  const size_t pair = static_cast<size_t>(it - pair_target.begin());
  std::span<const uint8_t> data = bytes.subspan(first_byte[pair], first_byte[pair + 1] - first_byte[pair]);
  size_t pos = 0;
  // Each label takes at least two bytes, so a corrupt count cannot make us allocate more.
  std::vector<TableLabel> labels(std::min<uint64_t>(GetVarint(data, &pos), data.size() / 2));
  for (size_t i = 0; i < labels.size(); ++i) {
    const uint64_t packed = GetVarint(data, &pos), de = GetVarint(data, &pos);
    labels[i].level = static_cast<uint32_t>(packed & 3);
    labels[i].time_s = static_cast<uint32_t>((i == 0 ? 0 : labels[i - 1].time_s) + (packed >> 2));
    labels[i].energy_wh = static_cast<uint32_t>(i == 0 ? de : labels[i - 1].energy_wh - de);
  }
  return labels;
}

StationTableView View(const StationTableData& t) {
  StationTableView v;
  v.first_pair = t.first_pair;
  v.pair_target = t.pair_target;
  v.first_byte = t.first_byte;
  v.bytes = t.bytes;
  return v;
}

}  // namespace evr
