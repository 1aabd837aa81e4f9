#include "csdb/plugs.h"

#include <algorithm>
#include <cassert>
#include <vector>

namespace evr::csdb {

std::vector<ChargePoint> PointsOfGroups(const std::vector<PointGroup>& groups) {
  std::vector<ChargePoint> out;
  for (const PointGroup& g : groups) out.insert(out.end(), g.points, ChargePoint{g.power_kw, g.connectors});
  return out;
}

bool Restricts(Connectors car, std::span<const Connectors> point_connectors) {
  return std::any_of(point_connectors.begin(), point_connectors.end(),
                     [car](Connectors p) { return !ConnectorsFit(car, p); });
}

bool AnyFits(Connectors car, std::span<const Connectors> point_connectors) {
  return std::any_of(point_connectors.begin(), point_connectors.end(),
                     [car](Connectors p) { return ConnectorsFit(car, p); });
}

WaitProfile MaskedProfile(const Timeline& line, std::span<const Connectors> point_connectors,
                          std::span<const TimeMs> free_at,
                          const absl::flat_hash_map<uint64_t, Connectors>& stop_connectors, Connectors car,
                          TimeMs until) {
  assert(point_connectors.size() == free_at.size());
  const size_t n = free_at.size();
  std::vector<TimeMs> free(free_at.begin(), free_at.end());
  const auto soonest_for_car = [&] {
    TimeMs m = kNever;
    for (size_t p = 0; p < n; ++p) {
      if (ConnectorsFit(car, point_connectors[p])) m = std::min(m, free[p]);
    }
    return m;
  };
  WaitProfile out;
  out.initial = soonest_for_car();
  if (out.initial >= kNever) {
    out.in_service = false;
    out.initial = kNever;
    return out;
  }
  TimeMs last = out.initial;
  for (size_t k = 0; k < line.size(); ++k) {
    const Timeline::Stop s = line.stop(k);
    if (s.arrival >= until) break;
    const auto it = stop_connectors.find(s.order);
    const Connectors takes = it == stop_connectors.end() ? kAnyConnectors : it->second;
    size_t chosen = n;
    TimeMs chosen_start = kNever;
    for (size_t p = 0; p < n; ++p) {
      if (!ConnectorsFit(takes, point_connectors[p])) continue;
      const TimeMs start = std::max(s.arrival, free[p]);
      if (chosen == n || start < chosen_start) {
        chosen = p;
        chosen_start = start;
      }
    }
    if (chosen == n) continue;  // no point of this station fits that car
    free[chosen] = chosen_start >= kNever ? kNever : std::min(chosen_start + s.duration, kNever);
    const TimeMs m = soonest_for_car();
    if (m <= s.arrival || m == last) continue;
    if (!out.arrivals.empty() && out.arrivals.back() == s.arrival) {
      out.starts.back() = m;  // as Timeline::Profile: only the last stop of an arrival matters
    } else {
      out.arrivals.push_back(s.arrival);
      out.starts.push_back(m);
    }
    last = m;
  }
  return out;
}

}  // namespace evr::csdb
