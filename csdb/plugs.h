#ifndef EVROUTE_CSDB_PLUGS_H_
#define EVROUTE_CSDB_PLUGS_H_

#include <cstdint>
#include <span>

#include "absl/container/flat_hash_map.h"
#include "csdb/station.h"
#include "csdb/time.h"
#include "csdb/timeline.h"

namespace evr::csdb {

// The paper's FCFS estimate restricted to the points a car can use (issue #18 "Plugs"), run from
// scratch over a Timeline's stops. Point p has connectors point_connectors[p] and is free at
// free_at[p] (as Timeline::SetFreeTimes takes them). The stops are taken in (arrival, order)
// order; a stop whose order is in `stop_connectors` takes only points fitting those connectors,
// every other stop (statistical ones, and cars that take every point) any point. Each stop goes to
// the fitting point free soonest on its arrival, max(arrival, free), ties to the lowest point
// index (the points are in group order); a stop that fits no point of the station occupies none.
// The profile is what a car taking `car` sees: t_start(t) = max(t, the soonest free point fitting
// `car` after the stops with arrival < t); not in service when no fitting point is in service.
//
// With every mask "any" this is Timeline::Profile exactly (the multiset of free times, clamped to
// the arrival, evolves alike whichever of the tied points a stop takes); the Scenario uses
// Timeline itself then and this only where a mask restricts the choice. O(stops * points).
WaitProfile MaskedProfile(const Timeline& line, std::span<const Connectors> point_connectors,
                          std::span<const TimeMs> free_at,
                          const absl::flat_hash_map<uint64_t, Connectors>& stop_connectors, Connectors car,
                          TimeMs until);

// Whether `car` may not use some point of `point_connectors` (then the estimate needs MaskedProfile).
bool Restricts(Connectors car, std::span<const Connectors> point_connectors);
// Whether `car` can use any point of `point_connectors`.
bool AnyFits(Connectors car, std::span<const Connectors> point_connectors);

}  // namespace evr::csdb

#endif  // EVROUTE_CSDB_PLUGS_H_
