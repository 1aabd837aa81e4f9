#ifndef EVROUTE_ROUTER_BASE_PARETO_H_
#define EVROUTE_ROUTER_BASE_PARETO_H_

#include <algorithm>
#include <cstdint>
#include <vector>

namespace evr {

// A (time, energy) cost; sums over paths fit in 64 bits with room to spare.
struct Cost {
  uint64_t time_ms = 0;
  uint64_t energy_mwh = 0;
  auto operator<=>(const Cost&) const = default;
  Cost operator+(const Cost& o) const { return {time_ms + o.time_ms, energy_mwh + o.energy_mwh}; }
};

// a is no worse than b in both criteria.
inline bool WeaklyDominates(const Cost& a, const Cost& b) {
  return a.time_ms <= b.time_ms && a.energy_mwh <= b.energy_mwh;
}

// a covers b within a factor (1 + epsilon) in both criteria (epsilon = 0: weak dominance).
inline bool Covers(const Cost& a, const Cost& b, double epsilon) {
  if (epsilon == 0) return WeaklyDominates(a, b);
  const double f = 1 + epsilon;
  return static_cast<double>(a.time_ms) <= f * static_cast<double>(b.time_ms) &&
         static_cast<double>(a.energy_mwh) <= f * static_cast<double>(b.energy_mwh);
}

// One step of a path: an arc of the network and the alternative (speed) it is driven at.
struct PathStep {
  uint32_t arc = 0;
  uint32_t alternative = 0;  // index into the network's alternative arrays
  auto operator<=>(const PathStep&) const = default;
};

struct ParetoPath {
  Cost cost;
  std::vector<PathStep> steps;
};

// Keeps the non-dominated points of `costs`, sorted by time ascending (so energy descending);
// duplicates collapse to one.
inline void ParetoFilter(std::vector<Cost>* costs) {
  std::sort(costs->begin(), costs->end());
  std::vector<Cost> kept;
  for (const Cost& c : *costs) {
    if (kept.empty() || c.energy_mwh < kept.back().energy_mwh) kept.push_back(c);
  }
  *costs = std::move(kept);
}

}  // namespace evr

#endif  // EVROUTE_ROUTER_BASE_PARETO_H_
