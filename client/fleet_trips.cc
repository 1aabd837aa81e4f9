#include "client/fleet_trips.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "absl/strings/str_cat.h"
#include "router/search/contraction_hierarchy.h"
#include "router/search/routing_data.h"
#include "router/storage/dataset.h"
#include "router/storage/routing_sections.h"

namespace evr::fleet {

namespace {
// Purposes of the per-vehicle random streams.
constexpr uint64_t kStreamTrip = 1, kStreamLevels = 2, kStreamDiameter = 3;
}  // namespace

uint64_t Mix(uint64_t a, uint64_t b) {
  uint64_t z = a * 0x9E3779B97F4A7C15ULL + b + 0x632BE59BD9B4E019ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

uint64_t Rng::Next() {
  state_ += 0x9E3779B97F4A7C15ULL;
  uint64_t z = state_;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

double DepartureSecondOfDay(double u_hour, double u_within) {
  auto weight = [](int h) { return h < 9 ? 2.67 : h < 12 ? 5.0 : h < 17 ? 7.8 : h < 19 ? 7.0 : 1.6; };
  double total = 0;
  for (int h = 0; h < 24; ++h) total += weight(h);
  double acc = 0;
  int hour = 23;
  for (int h = 0; h < 24; ++h) {
    acc += weight(h) / total;
    if (u_hour < acc) {
      hour = h;
      break;
    }
  }
  return (static_cast<double>(hour) + std::clamp(u_within, 0.0, 1.0 - 1e-12)) * kSecondsPerHour;
}

absl::StatusOr<DrawnTrips> DrawTrips(std::span<const uint32_t> nodes, const RouteKm& route_km,
                                     const TripDrawOptions& options) {
  DrawnTrips out;
  out.requested_km = options.distance_km;
  out.distance_km = options.distance_km;
  if (options.vehicles == 0) return out;
  if (nodes.size() < 2) return absl::FailedPreconditionError("the network has fewer than two usable nodes");
  if (!(options.penetration >= 0 && options.penetration <= 1)) {
    return absl::InvalidArgumentError("penetration must be in [0, 1]");
  }
  if (!(options.distance_km > 0) || !(options.battery_min_kwh > 0) ||
      !(options.battery_max_kwh >= options.battery_min_kwh)) {
    return absl::InvalidArgumentError("distance and batteries must be positive, battery_min <= battery_max");
  }
  auto pick = [&](Rng& rng) { return nodes[static_cast<size_t>(rng.Next() % nodes.size())]; };
  // Diameter estimate: random pairs, then a second sweep from the far end of the longest.
  {
    Rng rng(Mix(options.seed, kStreamDiameter));
    uint32_t far_a = nodes[0];
    for (int i = 0; i < 256; ++i) {
      const uint32_t a = pick(rng), b = pick(rng);
      const double km = route_km(a, b);
      if (std::isfinite(km) && km > out.diameter_km) {
        out.diameter_km = km;
        far_a = b;
      }
    }
    for (int i = 0; i < 256; ++i) {
      const uint32_t b = pick(rng);
      const double km = std::max(route_km(far_a, b), route_km(b, far_a));
      if (std::isfinite(km) && km > out.diameter_km) out.diameter_km = km;
    }
  }
  if (out.diameter_km < options.distance_km * (1 + options.tolerance)) {
    out.distance_km = 0.6 * out.diameter_km;
    out.scaled = true;
  }
  const double lo = out.distance_km * (1 - options.tolerance), hi = out.distance_km * (1 + options.tolerance);
  // Levels: round(p * N) vehicles use the CSDB, picked by a seeded shuffle, levels 1, 2, 3 in turn.
  std::vector<int> level(options.vehicles, 0);
  {
    std::vector<uint32_t> order(options.vehicles);
    std::iota(order.begin(), order.end(), 0u);
    Rng rng(Mix(options.seed, kStreamLevels));
    for (size_t i = order.size(); i > 1; --i) std::swap(order[i - 1], order[static_cast<size_t>(rng.Next() % i)]);
    const auto users = static_cast<size_t>(std::llround(options.penetration * options.vehicles));
    for (size_t i = 0; i < users; ++i) level[order[i]] = 1 + static_cast<int>(i % 3);
  }
  out.trips.reserve(options.vehicles);
  for (uint32_t v = 0; v < options.vehicles; ++v) {
    Rng rng(Mix(Mix(options.seed, kStreamTrip), v));
    TripSpec t;
    t.vehicle = v;
    t.level = level[v];
    t.battery_kwh = options.battery_min_kwh + (options.battery_max_kwh - options.battery_min_kwh) * rng.Uniform();
    const double u_hour = rng.Uniform();
    t.departure_time = kDayStart + DepartureSecondOfDay(u_hour, rng.Uniform());
    bool found = false;
    for (uint32_t o = 0; o < options.origins_per_vehicle && !found; ++o) {
      t.origin = pick(rng);
      for (uint32_t d = 0; d < options.destinations_per_origin; ++d) {
        const uint32_t dest = pick(rng);
        if (dest == t.origin) continue;
        const double km = route_km(t.origin, dest);
        if (std::isfinite(km) && km >= lo && km <= hi) {
          t.destination = dest;
          t.distance_km = km;
          found = true;
          break;
        }
      }
    }
    if (!found) {
      return absl::FailedPreconditionError(absl::StrCat("no origin/destination pair of ", lo, "-", hi,
                                                        " km found for vehicle ", v, " (estimated diameter ",
                                                        out.diameter_km, " km)"));
    }
    out.trips.push_back(t);
  }
  return out;
}

struct DatasetDistances::Impl {
  DataSet dataset;
  RoutingData data;
  std::unique_ptr<ContractionHierarchyQuery> query;
  std::vector<uint32_t> nodes;
};

DatasetDistances::DatasetDistances(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
DatasetDistances::~DatasetDistances() = default;

absl::StatusOr<std::unique_ptr<DatasetDistances>> DatasetDistances::Open(const std::string& path) {
  absl::StatusOr<DataSet> dataset = DataSet::Open(path);
  if (!dataset.ok()) return dataset.status();
  auto impl = std::make_unique<Impl>(Impl{*std::move(dataset), {}, nullptr, {}});
  absl::StatusOr<RoutingData> data = LoadRoutingData(impl->dataset);
  if (!data.ok()) return data.status();
  impl->data = *std::move(data);
  impl->query = std::make_unique<ContractionHierarchyQuery>(impl->data.ch_time);
  const RoadNetworkView& net = impl->data.network;
  std::vector<bool> is_station(net.node_count(), false);
  for (uint32_t n : net.station_node) is_station[n] = true;
  for (uint32_t n = 0; n < net.node_count(); ++n) {
    if (!is_station[n] && net.first_out[n + 1] > net.first_out[n]) impl->nodes.push_back(n);
  }
  return std::unique_ptr<DatasetDistances>(new DatasetDistances(std::move(impl)));
}

const std::vector<uint32_t>& DatasetDistances::nodes() const { return impl_->nodes; }

double DatasetDistances::RouteKm(uint32_t from, uint32_t to) {
  if (impl_->query->Distance(from, to) == kInfDistance) return -1;
  double m = 0;
  for (uint32_t arc : impl_->query->PathArcs()) m += static_cast<double>(impl_->data.network.length_m[arc]);
  return m / 1000.0;
}

std::vector<StationSpec> DatasetDistances::Stations() const {
  const RoadNetworkView& net = impl_->data.network;
  std::vector<StationSpec> out(net.station_count());
  for (uint32_t s = 0; s < net.station_count(); ++s) {
    out[s] = {net.station_node[s], net.station_points[s], static_cast<double>(net.station_max_kw[s])};
  }
  return out;
}

}  // namespace evr::fleet
