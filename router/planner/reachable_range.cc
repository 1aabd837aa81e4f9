#include "router/planner/reachable_range.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <queue>
#include <utility>

#include "absl/strings/str_cat.h"
#include "router/network/metric.h"
#include "router/network/speed_levels.h"

namespace evr {
namespace {

constexpr double kMwhPerKwh = 1e6;

// The energy that may be spent from `soc` down to `floor_soc`, in whole mWh (as the planner
// rounds its budgets); negative when the car starts below the floor.
int64_t BudgetMwh(const Vehicle& car, double soc, double floor_soc) {
  if (soc < floor_soc) return -1;
  return static_cast<int64_t>(std::floor((soc - floor_soc) * car.battery_kwh * kMwhPerKwh));
}

// Each level's arc weights: the level's alternative with the car's extras.
std::vector<std::vector<uint64_t>> LevelWeights(const RoadNetworkView& network, std::span<const float> level_caps,
                                                const Vehicle& car) {
  std::vector<float> caps(level_caps.begin(), level_caps.end());
  if (caps.empty()) caps.push_back(0);  // one level at free flow
  std::vector<std::vector<uint64_t>> weights;
  for (float cap : caps) {
    const LevelNetwork level(network, cap);
    const RoadNetworkView& v = level.view();
    std::vector<uint64_t>& w = weights.emplace_back(v.arc_count());
    for (uint32_t a = 0; a < v.arc_count(); ++a) {
      w[a] = car.HasConsumptionExtras() ? car.AdjustedEnergyMwh(v.energy_mwh[a], v.time_ms[a]) : v.energy_mwh[a];
    }
  }
  return weights;
}

// One round's multi-source Dijkstra on one level, every source at 0, nothing beyond `bound`;
// lowers `best` (per node, over the levels) where this level is cheaper.
absl::Status LevelRound(const RoadNetworkView& network, std::span<const uint64_t> weights,
                        std::span<const uint32_t> sources, uint64_t bound, const Interrupt* interrupt,
                        std::vector<uint64_t>& dist, std::vector<uint64_t>& best, uint64_t* settled) {
  using Entry = std::pair<uint64_t, uint32_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> heap;
  std::vector<uint32_t> touched;
  for (uint32_t s : sources) {
    if (dist[s] != 0) {
      if (dist[s] == kInfDistance) touched.push_back(s);
      dist[s] = 0;
      heap.push({0, s});
    }
  }
  absl::Status status;
  while (!heap.empty()) {
    const auto [d, u] = heap.top();
    heap.pop();
    if (d != dist[u]) continue;
    best[u] = std::min(best[u], d);
    if (++*settled % kInterruptPollSteps == 0 && interrupt != nullptr) {
      status = interrupt->Check();
      if (!status.ok()) break;
    }
    for (uint32_t a = network.first_out[u]; a < network.first_out[u + 1]; ++a) {
      const uint64_t nd = d + weights[a];
      const uint32_t v = network.head[a];
      if (nd > bound || nd >= dist[v]) continue;
      if (dist[v] == kInfDistance) touched.push_back(v);
      dist[v] = nd;
      heap.push({nd, v});
    }
  }
  for (uint32_t v : touched) dist[v] = kInfDistance;  // ready for the next search, in O(touched)
  return status;
}

absl::Status CheckRequest(const RoadNetworkView& network, const RangeRequest& request) {
  if (request.origin >= network.node_count()) {
    return absl::InvalidArgumentError(
        absl::StrCat("origin node ", request.origin, " is not in the network (", network.node_count(), " nodes)"));
  }
  if (request.max_stops > kMaxRangeStops) {
    return absl::InvalidArgumentError(
        absl::StrCat("max_stops must be at most ", kMaxRangeStops, ", got ", request.max_stops));
  }
  if (!request.station_excluded.empty() && request.station_excluded.size() != network.station_count()) {
    return absl::InvalidArgumentError(absl::StrCat("station_excluded has ", request.station_excluded.size(),
                                                   " flags for ", network.station_count(), " stations"));
  }
  if (absl::Status s = ValidateVehicle(request.vehicle); !s.ok()) {
    return absl::InvalidArgumentError(absl::StrCat("vehicle: ", s.message()));
  }
  const Vehicle& car = request.vehicle;
  if (car.initial_soc < car.ArrivalFloorSoc(false)) {
    return absl::FailedPreconditionError(absl::StrCat("initial_soc ", car.initial_soc, " is below the arrival floor ",
                                                      car.ArrivalFloorSoc(false),
                                                      " (the larger of reserve_soc and min_arrival_soc)"));
  }
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<RangeResult> ComputeReachableRange(const RoadNetworkView& network, std::span<const float> level_caps,
                                                  const RangeRequest& request) {
  if (absl::Status s = CheckRequest(network, request); !s.ok()) return s;
  const Vehicle& car = request.vehicle;
  const uint32_t n = network.node_count();
  const std::vector<std::vector<uint64_t>> weights = LevelWeights(network, level_caps, car);
  RangeResult result;
  result.stops.assign(n, kNotReached);
  result.arrival_soc.assign(n, 0.0);
  std::vector<uint64_t> dist(n, kInfDistance), best(n, kInfDistance);
  std::vector<bool> was_stop(network.station_count(), false);
  std::vector<uint32_t> sources = {request.origin};
  double start_soc = car.initial_soc;
  for (uint32_t round = 0; round <= request.max_stops && !sources.empty(); ++round) {
    const int64_t to_node = BudgetMwh(car, start_soc, car.ArrivalFloorSoc(false));
    const int64_t to_stop = BudgetMwh(car, start_soc, car.ArrivalFloorSoc(true));
    if (std::max(to_node, to_stop) < 0) break;  // end_soc below both floors: charging leads nowhere
    const uint64_t bound = static_cast<uint64_t>(std::max(to_node, to_stop));
    ++result.rounds;
    std::fill(best.begin(), best.end(), kInfDistance);
    for (const std::vector<uint64_t>& w : weights) {
      if (absl::Status s = LevelRound(network, w, sources, bound, request.interrupt, dist, best, &result.settled);
          !s.ok()) {
        return s;
      }
    }
    for (uint32_t v = 0; v < n; ++v) {
      if (result.stops[v] == kNotReached && to_node >= 0 && best[v] <= static_cast<uint64_t>(to_node)) {
        result.stops[v] = static_cast<uint8_t>(round);
        result.arrival_soc[v] = start_soc - car.SocOfKwh(static_cast<double>(best[v]) / kMwhPerKwh);
        ++result.reached_nodes;
      }
    }
    sources.clear();
    if (round == request.max_stops) break;
    for (uint32_t s = 0; s < network.station_count(); ++s) {
      const uint32_t node = network.station_node[s];
      if (was_stop[s] || (!request.station_excluded.empty() && request.station_excluded[s]) ||
          !(network.station_max_kw[s] > 0) || to_stop < 0 || best[node] > static_cast<uint64_t>(to_stop)) {
        continue;
      }
      was_stop[s] = true;
      ++result.stop_stations;
      sources.push_back(node);
    }
    start_soc = car.end_soc;
  }
  for (uint32_t s = 0; s < network.station_count(); ++s) {
    if (result.stops[network.station_node[s]] != kNotReached) ++result.reached_stations;
  }
  return result;
}

std::vector<LatLon> RangeOutline(const RoadNetworkView& network, std::span<const uint8_t> stops, uint32_t origin,
                                 uint32_t sectors) {
  sectors = std::clamp(sectors, kMinOutlineSectors, kMaxOutlineSectors);
  const LatLon o = FromFixed(network.node_coord[origin]);
  // Metres per degree in the equirectangular plane at the origin.
  const double m_per_deg_lat = kEarthRadiusM * std::numbers::pi / 180;
  const double m_per_deg_lon = std::max(1.0, m_per_deg_lat * std::cos(o.lat * std::numbers::pi / 180));
  const double width = 2 * std::numbers::pi / sectors;
  std::vector<double> radius(sectors, 0.0);
  for (uint32_t v = 0; v < stops.size(); ++v) {
    if (stops[v] == kNotReached) continue;
    const LatLon p = FromFixed(network.node_coord[v]);
    const double x = (p.lon - o.lon) * m_per_deg_lon, y = (p.lat - o.lat) * m_per_deg_lat;
    const double r = std::hypot(x, y);
    if (r == 0) continue;
    double angle = std::atan2(y, x);
    if (angle < 0) angle += 2 * std::numbers::pi;
    const uint32_t k = std::min(sectors - 1, static_cast<uint32_t>(angle / width));
    radius[k] = std::max(radius[k], r);
  }
  // Every point of the sector within r lies inside the triangle (origin, two corners at R).
  const double circumscribe = 1 / std::cos(width / 2);
  std::vector<LatLon> ring;
  const auto add = [&](double angle, double r) {
    const LatLon p{o.lat + r * std::sin(angle) / m_per_deg_lat, o.lon + r * std::cos(angle) / m_per_deg_lon};
    if (ring.empty() || ring.back().lat != p.lat || ring.back().lon != p.lon) ring.push_back(p);
  };
  for (uint32_t k = 0; k < sectors; ++k) {
    const double r = radius[k] * circumscribe + 1.0;
    add(k * width, r);
    add(k + 1 == sectors ? 0 : (k + 1) * width, r);  // exactly the first corner's angle at the end
  }
  if (ring.size() > 1 && ring.back().lat == ring.front().lat && ring.back().lon == ring.front().lon) ring.pop_back();
  ring.push_back(ring.front());
  return ring;
}

}  // namespace evr
