#include "client/fleet_trips.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>
#include <optional>

#include "absl/container/flat_hash_map.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "router/base/connectors.h"
#include "router/base/csv.h"
#include "router/search/contraction_hierarchy.h"
#include "router/search/routing_data.h"
#include "router/storage/dataset.h"
#include "router/storage/routing_sections.h"

namespace evr::fleet {

namespace {
// Debian's Abseil has its own string_view.
bool ParseDouble(std::string_view s, double* out) {
  return absl::SimpleAtod(absl::string_view(s.data(), s.size()), out);
}

// Purposes of the per-vehicle random streams.
constexpr uint64_t kStreamTrip = 1, kStreamLevels = 2, kStreamDiameter = 3, kStreamConnectors = 4;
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
                                     const TripDrawOptions& options, std::span<const double> weights) {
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
  if (!weights.empty() && weights.size() != nodes.size()) {
    return absl::InvalidArgumentError("one weight per node, or none");
  }
  std::vector<double> cumulative;
  double total = 0;
  for (double w : weights) {
    if (!(w >= 0) || !std::isfinite(w)) return absl::InvalidArgumentError("weights must be finite and >= 0");
    cumulative.push_back(total += w);
  }
  if (!weights.empty() && !(total > 0)) return absl::InvalidArgumentError("the weights sum to 0");
  auto pick = [&](Rng& rng) {
    if (cumulative.empty()) return nodes[static_cast<size_t>(rng.Next() % nodes.size())];
    const size_t i = static_cast<size_t>(std::upper_bound(cumulative.begin(), cumulative.end(), rng.Uniform() * total) -
                                         cumulative.begin());
    return nodes[std::min(i, nodes.size() - 1)];
  };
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
    if (!options.connector_mix.empty()) {
      // A stream of its own, so that the trips are those of a run without a mix.
      double u = Rng(Mix(Mix(options.seed, kStreamConnectors), v)).Uniform();
      for (const auto& [connectors, share] : options.connector_mix) {
        if (u < share) {
          t.connectors = connectors;
          break;
        }
        u -= share;
      }
    }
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

absl::StatusOr<WeightedNodes> TownNodes(const std::string& places_csv_text, std::span<const uint32_t> nodes,
                                        std::span<const FixedLatLon> coords) {
  if (nodes.empty()) return absl::FailedPreconditionError("no nodes to put towns on");
  CsvReader reader(places_csv_text, ',');
  CsvRecord record;
  if (!reader.Next(record)) return absl::InvalidArgumentError("places file: no header");
  const std::vector<std::string> header = TrimCsvFields(record.fields);
  const std::optional<size_t> lat = FindCsvColumn(header, "lat"), lon = FindCsvColumn(header, "lon"),
                              population = FindCsvColumn(header, "population"),
                              code = FindCsvColumn(header, "feature_code");
  if (!lat || !lon || !population) return absl::InvalidArgumentError("places file: need columns lat, lon, population");
  // Nearest node through a grid of 0.05 degree cells, searched ring by ring.
  constexpr double kCell = 0.05;
  auto key = [](LatLon p) {
    return std::pair<int64_t, int64_t>{static_cast<int64_t>(std::floor(p.lat / kCell)),
                                       static_cast<int64_t>(std::floor(p.lon / kCell))};
  };
  absl::flat_hash_map<std::pair<int64_t, int64_t>, std::vector<uint32_t>> grid;
  for (uint32_t n : nodes) grid[key(FromFixed(coords[n]))].push_back(n);
  absl::flat_hash_map<uint32_t, double> weight_of;
  WeightedNodes out;
  while (reader.Next(record)) {
    const std::vector<std::string>& f = record.fields;
    if (f.size() != header.size()) {
      return absl::InvalidArgumentError(absl::StrCat("places file: line ", record.line, ": wrong field count"));
    }
    if (code && TrimCsvField(f[*code]) == "PPLX") continue;
    LatLon p;
    double people = 0;
    if (!ParseDouble(TrimCsvField(f[*lat]), &p.lat) || !ParseDouble(TrimCsvField(f[*lon]), &p.lon) ||
        !ParseDouble(TrimCsvField(f[*population]), &people) || !IsValidLatLon(p) || !(people >= 0)) {
      return absl::InvalidArgumentError(
          absl::StrCat("places file: line ", record.line, ": bad position or population"));
    }
    const auto [cy, cx] = key(p);
    uint32_t best = nodes[0];
    double best_m = std::numeric_limits<double>::infinity();
    // Ring by ring; a node in ring r is at least (r - 1) cells away in latitude or longitude,
    // so the search stops when that bound (in the narrower longitude metres) passes the best.
    const double cell_m = kCell * 111195.0 * std::cos(std::min(89.0, std::abs(p.lat) + 1.0) * std::numbers::pi / 180);
    for (int64_t r = 0; r < 8000 && !(static_cast<double>(r - 1) * cell_m > best_m); ++r) {
      for (int64_t y = cy - r; y <= cy + r; ++y) {
        for (int64_t x = cx - r; x <= cx + r; x += (y == cy - r || y == cy + r) ? 1 : std::max<int64_t>(1, 2 * r)) {
          const auto it = grid.find({y, x});
          if (it == grid.end()) continue;
          for (uint32_t n : it->second) {
            const double m = HaversineM(p, FromFixed(coords[n]));
            if (m < best_m || (m == best_m && n < best)) best_m = m, best = n;
          }
        }
      }
    }
    weight_of[best] += people;
    out.farthest_snap_m = std::max(out.farthest_snap_m, best_m);
    ++out.towns;
  }
  if (!reader.status().ok()) return reader.status();
  for (const auto& [n, w] : weight_of) out.nodes.push_back(n);
  std::sort(out.nodes.begin(), out.nodes.end());
  for (uint32_t n : out.nodes) out.weights.push_back(weight_of[n]);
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

std::span<const FixedLatLon> DatasetDistances::node_coords() const { return impl_->data.network.node_coord; }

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

absl::StatusOr<std::vector<std::pair<Connectors, double>>> ParseConnectorMix(const std::string& text) {
  std::vector<std::pair<Connectors, double>> out;
  double total = 0;
  for (absl::string_view part : absl::StrSplit(text, ',', absl::SkipWhitespace())) {
    const std::vector<absl::string_view> kv = absl::StrSplit(part, ':');
    double share = 0;
    if (kv.size() != 2 || !absl::SimpleAtod(kv[1], &share) || !(share > 0 && share <= 1)) {
      return absl::InvalidArgumentError(
          absl::StrCat("connector mix: '", part, "' is not TYPE[+TYPE...]:SHARE with a share in (0, 1]"));
    }
    Connectors mask = 0;
    for (absl::string_view name : absl::StrSplit(kv[0], '+')) {
      const std::optional<Connector> c = ParseConnectorName(std::string_view(name.data(), name.size()));
      if (!c) return absl::InvalidArgumentError(absl::StrCat("connector mix: unknown connector '", name, "'"));
      mask = static_cast<Connectors>(mask | *c);
    }
    total += share;
    out.emplace_back(mask, share);
  }
  if (total > 1 + 1e-9) return absl::InvalidArgumentError(absl::StrCat("connector mix: shares sum to ", total, " > 1"));
  return out;
}

}  // namespace evr::fleet
