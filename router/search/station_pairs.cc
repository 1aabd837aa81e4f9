#include "router/search/station_pairs.h"

#include <algorithm>

#include "router/base/varint.h"

namespace evr {

void EncodePairPoints(std::span<const PairPoint> points, std::vector<uint8_t>* out) {
  PutVarint(points.size(), out);
  for (size_t i = 0; i < points.size(); ++i) {
    const Cost& c = points[i].cost;
    const uint64_t dt = i == 0 ? c.time_ms : c.time_ms - points[i - 1].cost.time_ms;
    const uint64_t de = i == 0 ? c.energy_mwh : points[i - 1].cost.energy_mwh - c.energy_mwh;
    PutVarint(dt << 2 | points[i].level, out);
    PutVarint(de, out);
  }
}

std::vector<PairPoint> StationPairsView::Lookup(uint32_t from, uint32_t to) const {
  if (from >= station_count()) return {};
  const auto begin = pair_target.begin() + first_pair[from], end = pair_target.begin() + first_pair[from + 1];
  const auto it = std::lower_bound(begin, end, to);
  if (it == end || *it != to) return {};
  const size_t pair = static_cast<size_t>(it - pair_target.begin());
  const std::span<const uint8_t> data = bytes.subspan(first_byte[pair], first_byte[pair + 1] - first_byte[pair]);
  size_t pos = 0;
  // Each point takes at least two bytes, so a corrupt count cannot make us allocate more.
  std::vector<PairPoint> points(std::min<uint64_t>(GetVarint(data, &pos), data.size() / 2));
  for (size_t i = 0; i < points.size(); ++i) {
    const uint64_t packed = GetVarint(data, &pos), de = GetVarint(data, &pos);
    points[i].level = static_cast<uint32_t>(packed & 3);
    points[i].cost.time_ms = (i == 0 ? 0 : points[i - 1].cost.time_ms) + (packed >> 2);
    points[i].cost.energy_mwh = i == 0 ? de : points[i - 1].cost.energy_mwh - de;
  }
  return points;
}

StationPairsView View(const StationPairsData& p) {
  StationPairsView v;
  v.first_pair = p.first_pair;
  v.pair_target = p.pair_target;
  v.first_byte = p.first_byte;
  v.bytes = p.bytes;
  v.budget_mwh = p.budget_mwh;
  return v;
}

}  // namespace evr
