#ifndef EVROUTE_ROUTER_SEARCH_STATION_PAIRS_H_
#define EVROUTE_ROUTER_SEARCH_STATION_PAIRS_H_

#include <cstdint>
#include <span>
#include <vector>

#include "router/base/pareto.h"

namespace evr {

// The exact Pareto sets between all ordered pairs of charging stations joined within an energy
// budget, merged over the speed levels: the paper's station-to-station precomputation for every
// leg a battery can drive. Made by one-to-all Pareto sweeps (pareto_sweep.h) from every station
// (precompute/station_pairs_build.h). Unlike the station table (1 s, 1 Wh) the costs are exact,
// in ms and mWh, so a lookup answers what the reference search answers.
//
// Per pair: a varint count, then the points sorted by time, the first absolute and the rest as
// deltas: ((dt << 2) | level) and the fall in energy, each a varint.
struct StationPairsData {
  std::vector<uint32_t> first_pair;   // station count + 1, into pair_target
  std::vector<uint32_t> pair_target;  // sorted per source station
  std::vector<uint64_t> first_byte;   // pair count + 1, into bytes
  std::vector<uint8_t> bytes;
  std::vector<uint64_t> budget_mwh;  // one value
};

// One point of a pair's set: its cost and the speed level it is driven at.
struct PairPoint {
  Cost cost;
  uint32_t level = 0;
  auto operator<=>(const PairPoint&) const = default;
};

struct StationPairsView {
  std::span<const uint32_t> first_pair, pair_target;
  std::span<const uint64_t> first_byte;
  std::span<const uint8_t> bytes;
  std::span<const uint64_t> budget_mwh;

  uint32_t station_count() const { return first_pair.empty() ? 0 : static_cast<uint32_t>(first_pair.size() - 1); }
  uint64_t pair_count() const { return pair_target.size(); }
  uint64_t budget() const { return budget_mwh.empty() ? 0 : budget_mwh[0]; }
  // The set from station `from` to station `to`, sorted by time (empty: not joined within the
  // budget, or from == to).
  std::vector<PairPoint> Lookup(uint32_t from, uint32_t to) const;
};

// Appends one pair's points (sorted by time, energy falling, level < 4) in Lookup's encoding.
void EncodePairPoints(std::span<const PairPoint> points, std::vector<uint8_t>* out);

StationPairsView View(const StationPairsData& pairs);

}  // namespace evr

#endif  // EVROUTE_ROUTER_SEARCH_STATION_PAIRS_H_
