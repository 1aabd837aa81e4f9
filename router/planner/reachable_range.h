#ifndef EVROUTE_ROUTER_PLANNER_REACHABLE_RANGE_H_
#define EVROUTE_ROUTER_PLANNER_REACHABLE_RANGE_H_

#include <cstdint>
#include <span>
#include <vector>

#include "absl/status/statusor.h"
#include "router/base/geo.h"
#include "router/base/interrupt.h"
#include "router/model/vehicle.h"
#include "router/network/road_network.h"

namespace evr {

// Reachable range (issue #18 item 5): which nodes a car can drive to from one node with the SOC it
// has, without charging or with up to `max_stops` charging stops.
//
// The energy of an arc is the planner's: the B(v) energy of the arc's alternative at a speed
// level (speed_levels.h), with the vehicle's consumption extras (consumption_factor * E +
// aux_power_kw * T, rounded per arc to the mWh). The network's energies are unsigned (evr-prepare
// has no recuperation), so these weights are never negative and a label-setting Dijkstra is
// exact. As in the planner, a drive between two stops keeps one speed level: a node's energy is
// the least over the levels of that level's shortest distance.
//
// A node is reachable when the car arrives with at least the destination floor (the larger of
// reserve_soc and min_arrival_soc). A station is a possible stop when it is reached with at least
// the charger floor (reserve_soc, min_charger_arrival_soc), can charge (more than 0 kW) and is not
// excluded; there it charges to end_soc and drives on. Charging time and waits do not count: this
// is range, not a plan. Round k (1..max_stops) searches from every station that became a possible
// stop in round k - 1 at once (all start with end_soc, so one multi-source Dijkstra per level is
// exact); stations that were stops earlier add nothing new.
struct RangeRequest {
  uint32_t origin = 0;  // network node
  // battery_kwh, initial_soc (the SOC at the origin), reserve_soc, min_arrival_soc,
  // min_charger_arrival_soc, end_soc, aux_power_kw, consumption_factor. Checked by ValidateVehicle.
  Vehicle vehicle;
  uint32_t max_stops = 0;  // at most kMaxRangeStops
  // Empty: every station may be a stop; else one flag per station, true = never a stop.
  std::vector<bool> station_excluded;
  const Interrupt* interrupt = nullptr;  // polled every kInterruptPollSteps settled nodes
};

inline constexpr uint32_t kMaxRangeStops = 10;
inline constexpr uint8_t kNotReached = 0xff;

struct RangeResult {
  // Per node: the fewest charging stops it is reached with (0..max_stops), or kNotReached.
  std::vector<uint8_t> stops;
  // Per node reached: the most SOC it arrives with after stops[v] stops (0 where not reached).
  std::vector<double> arrival_soc;
  uint32_t reached_nodes = 0;
  uint32_t reached_stations = 0;  // stations whose node is reached
  uint32_t stop_stations = 0;     // stations that became possible stops (in rounds < max_stops + 1)
  uint32_t rounds = 0;            // searches from the origin (1) and from stop stations
  uint64_t settled = 0;           // nodes settled over all levels and rounds: the work done
};

// InvalidArgument: origin out of range, max_stops above kMaxRangeStops, station_excluded of the
// wrong size, an invalid vehicle (ValidateVehicle's message). FailedPrecondition: initial_soc below
// the destination floor (nothing, not even the origin, is reachable). DeadlineExceeded/Cancelled:
// from the interrupt. `level_caps`: the data set's (speed_levels.h); empty means one level at free
// flow.
absl::StatusOr<RangeResult> ComputeReachableRange(const RoadNetworkView& network, std::span<const float> level_caps,
                                                  const RangeRequest& request);

// The outline of a range around `origin`: a star polygon by angular sectors. The plane is the
// equirectangular projection at the origin (affine in lon/lat, so containment is the same in
// GeoJSON's lon/lat plane). Each of the `sectors` equal sectors reaches out to the farthest reached
// node in it, circumscribed (radius / cos(half sector) + 1 m), so that every reached node lies
// inside the polygon; an empty sector keeps 1 m. Unlike a convex hull it does not bridge bays,
// lakes or a coast between sectors; within a sector it covers everything out to that radius, so a
// point inside is not promised to be reachable. Returns the closed ring (first point repeated),
// counterclockwise as RFC 7946 asks. `sectors` in [kMinOutlineSectors, kMaxOutlineSectors].
inline constexpr uint32_t kMinOutlineSectors = 8;
inline constexpr uint32_t kMaxOutlineSectors = 720;
inline constexpr uint32_t kDefaultOutlineSectors = 72;
std::vector<LatLon> RangeOutline(const RoadNetworkView& network, std::span<const uint8_t> stops, uint32_t origin,
                                 uint32_t sectors);

}  // namespace evr

#endif  // EVROUTE_ROUTER_PLANNER_REACHABLE_RANGE_H_
