#ifndef EVROUTE_CLIENT_FLEET_TRIPS_H_
#define EVROUTE_CLIENT_FLEET_TRIPS_H_

// Drawing the fleet: origin/destination pairs of a given road distance, batteries, departure times
// from the paper's weekday distribution, and CSDB levels by penetration rate. Deterministic for a
// seed: every vehicle draws from its own random stream.

#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/statusor.h"
#include "client/fleet_sim.h"
#include "router/base/geo.h"

namespace evr::fleet {

struct TripDrawOptions {
  uint32_t vehicles = 5000;
  double penetration = 0;  // 0..1: that share uses the CSDB, split equally over levels 1, 2, 3
  double distance_km = 500;
  double tolerance = 0.1;  // accepted: distance * (1 +- tolerance)
  double battery_min_kwh = 20;
  double battery_max_kwh = 40;
  uint64_t seed = 1;
  uint32_t origins_per_vehicle = 50;       // origins tried before giving up
  uint32_t destinations_per_origin = 200;  // destinations tried per origin
  // Connectors by share (issue #18 "Plugs"): each vehicle takes mix[i].first with probability
  // mix[i].second, the rest every point. Shares in (0, 1], summing to at most 1. Empty (default):
  // every vehicle takes every point, and nothing else is drawn differently.
  std::vector<std::pair<Connectors, double>> connector_mix;
};

// "ccs+type2:0.6,chademo:0.1" (connector names as router/base/connectors.h reads them, '+' joining
// the types one car takes) into TripDrawOptions::connector_mix; INVALID_ARGUMENT naming the part.
absl::StatusOr<std::vector<std::pair<Connectors, double>>> ParseConnectorMix(const std::string& text);

struct DrawnTrips {
  std::vector<TripSpec> trips;
  double requested_km = 0;
  double distance_km = 0;  // as used (scaled on small maps)
  double diameter_km = 0;  // estimated: the longest fastest route among sampled pairs
  bool scaled = false;
};

// Fastest route's length in km from a to b; negative or infinite when b cannot be reached.
using RouteKm = std::function<double(uint32_t, uint32_t)>;

// Origins are drawn from `nodes`, then destinations from `nodes` until the route length fits.
// Uniformly when `weights` is empty (the same draws as before weights existed); otherwise node i
// with probability weights[i] / sum (e.g. a town's population at its nearest node). A map whose
// estimated diameter is below the distance gets 60 % of its diameter instead.
absl::StatusOr<DrawnTrips> DrawTrips(std::span<const uint32_t> nodes, const RouteKm& route_km,
                                     const TripDrawOptions& options, std::span<const double> weights = {});

// Trip ends where people live: each town of a places file ("lat", "lon", "population" columns,
// e.g. GeoNames; PPLX rows in a "feature_code" column are city districts that overlap their city
// and are left out) at the nearest of `nodes` (positions in `coords`, by node id), weighted by
// its population; towns at the same node add up. Nodes in ascending order.
struct WeightedNodes {
  std::vector<uint32_t> nodes;
  std::vector<double> weights;
  int64_t towns = 0;           // towns used
  double farthest_snap_m = 0;  // the largest town-to-node distance
};
absl::StatusOr<WeightedNodes> TownNodes(const std::string& places_csv_text, std::span<const uint32_t> nodes,
                                        std::span<const FixedLatLon> coords);

// The paper's departure-time distribution (0-9 h 2.67 %/h, 9-12 h 5 %/h, 12-17 h 7.8 %/h,
// 17-19 h 7 %/h, 19-24 h 1.6 %/h), uniform within the hour: seconds after midnight for a
// uniform u in [0, 1).
double DepartureSecondOfDay(double u_hour, double u_within);

// Random streams: SplitMix64, and a uniform double in [0, 1) from its next value.
uint64_t Mix(uint64_t a, uint64_t b);
class Rng {
 public:
  explicit Rng(uint64_t seed) : state_(seed) {}
  uint64_t Next();
  double Uniform() { return static_cast<double>(Next() >> 11) * 0x1.0p-53; }

 private:
  uint64_t state_;
};

// A prepared data set opened read-only for drawing: road nodes that are not station nodes, and
// fastest-route lengths by the time CH.
class DatasetDistances {
 public:
  static absl::StatusOr<std::unique_ptr<DatasetDistances>> Open(const std::string& path);
  ~DatasetDistances();
  const std::vector<uint32_t>& nodes() const;
  double RouteKm(uint32_t from, uint32_t to);
  std::vector<StationSpec> Stations() const;
  std::span<const FixedLatLon> node_coords() const;

 private:
  struct Impl;
  explicit DatasetDistances(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace evr::fleet

#endif  // EVROUTE_CLIENT_FLEET_TRIPS_H_
