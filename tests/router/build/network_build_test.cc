#include "router/build/network_build.h"

#include <cmath>
#include <limits>
#include <queue>
#include <random>

#include <catch2/catch.hpp>

#include "router/network/network_summary.h"

namespace evr {
namespace {

// Grid coordinates: x, y in units of 0.01 degrees around (49.0 N, 8.0 E).
LatLon At(double x, double y) { return {49.0 + 0.01 * y, 8.0 + 0.01 * x}; }

struct Fixture {
  Profile profile = *BuiltinProfile("paper");
  PaperEnergyModel energy;
  RoadInput input;
  NetworkBuildStats stats;

  RoadNetwork Build(const std::vector<StationInput>& stations = {}, double max_snap_km = 2) {
    absl::StatusOr<RoadNetwork> n = BuildNetwork(input, stations, profile, energy, {max_snap_km}, &stats);
    REQUIRE(n.ok());
    REQUIRE(CheckNetwork(View(*n)).empty());
    return *std::move(n);
  }
};

uint32_t NodeAt(const RoadNetwork& n, LatLon p) {
  const FixedLatLon f = ToFixed(p);
  for (uint32_t v = 0; v < n.node_count(); ++v) {
    if (n.node_coord[v] == f) return v;
  }
  return ~uint32_t{0};
}

double TotalArcLengthM(const RoadNetwork& n) {
  double sum = 0;
  for (float l : n.length_m) sum += static_cast<double>(l);
  return sum;
}

TEST_CASE("Network: degree-2 chains compress, junctions stay, geometry is kept", "[network]") {
  //   a ---- b ---- c ---- d        one two-way primary road a..d (ways a-b-c and c-d)
  //                 |
  //                 e               a two-way secondary c-e
  Fixture f;
  const uint32_t a = f.input.AddNode(At(0, 0)), b = f.input.AddNode(At(1, 0)), c = f.input.AddNode(At(2, 0));
  const uint32_t d = f.input.AddNode(At(3, 0)), e = f.input.AddNode(At(2, 1));
  f.input.AddWay({a, b, c}, RoadClass::kPrimary, Direction::kBoth, 80);
  f.input.AddWay({c, d}, RoadClass::kPrimary, Direction::kBoth, 80);
  f.input.AddWay({c, e}, RoadClass::kSecondary, Direction::kBoth, 70);
  const RoadNetwork n = f.Build();
  CHECK(n.node_count() == 4);  // b became geometry
  CHECK(n.arc_count() == 6);
  CHECK(NodeAt(n, At(1, 0)) == ~uint32_t{0});
  const double raw = 2 * (HaversineM(At(0, 0), At(1, 0)) + HaversineM(At(1, 0), At(2, 0)) +
                          HaversineM(At(2, 0), At(3, 0)) + HaversineM(At(2, 0), At(2, 1)));
  CHECK(TotalArcLengthM(n) == Approx(raw).epsilon(1e-6));
  // The a -> c arc runs through b.
  const uint32_t na = NodeAt(n, At(0, 0));
  REQUIRE(n.first_out[na + 1] - n.first_out[na] == 1);
  const uint32_t arc = n.first_out[na];
  CHECK(n.head[arc] == NodeAt(n, At(2, 0)));
  REQUIRE(n.first_geometry[arc + 1] - n.first_geometry[arc] == 1);
  CHECK(n.geometry[n.first_geometry[arc]] == ToFixed(At(1, 0)));
  CHECK(n.time_ms[arc] == ArcTimeMs(n.length_m[arc], 80));
}

TEST_CASE("Network: a change of speed or class stops compression", "[network]") {
  Fixture f;
  const uint32_t a = f.input.AddNode(At(0, 0)), b = f.input.AddNode(At(1, 0)), c = f.input.AddNode(At(2, 0));
  f.input.AddWay({a, b}, RoadClass::kPrimary, Direction::kBoth, 80);
  f.input.AddWay({b, c}, RoadClass::kPrimary, Direction::kBoth, 50);
  const RoadNetwork n = f.Build();
  CHECK(n.node_count() == 3);
  CHECK(n.arc_count() == 4);
}

TEST_CASE("Network: one-way chains compress along their direction", "[network]") {
  //   a -> b -> c -> d -> a   a one-way ring of primary road, with a two-way spur a - e
  Fixture f;
  const uint32_t a = f.input.AddNode(At(0, 0)), b = f.input.AddNode(At(1, 0)), c = f.input.AddNode(At(1, 1));
  const uint32_t d = f.input.AddNode(At(0, 1)), e = f.input.AddNode(At(-1, 0));
  f.input.AddWay({a, b, c, d, a}, RoadClass::kPrimary, Direction::kForward, 50);
  f.input.AddWay({a, e}, RoadClass::kSecondary, Direction::kBoth, 50);
  const RoadNetwork n = f.Build();
  CHECK(n.node_count() == 2);  // a and e; the ring is one arc a -> a with 3 geometry points
  CHECK(n.arc_count() == 3);
  const uint32_t na = NodeAt(n, At(0, 0));
  bool found_ring = false;
  for (uint32_t arc = n.first_out[na]; arc < n.first_out[na + 1]; ++arc) {
    if (n.head[arc] == na) {
      found_ring = true;
      CHECK(n.first_geometry[arc + 1] - n.first_geometry[arc] == 3);
    }
  }
  CHECK(found_ring);
}

TEST_CASE("Network: only the largest strongly connected component is kept", "[network]") {
  //   a <-> b <-> c -> x        x is a one-way dead end: reachable, but no way back
  //   p <-> q                   a separate island
  Fixture f;
  const uint32_t a = f.input.AddNode(At(0, 0)), b = f.input.AddNode(At(1, 0)), c = f.input.AddNode(At(2, 0));
  const uint32_t x = f.input.AddNode(At(3, 0)), p = f.input.AddNode(At(0, 5)), q = f.input.AddNode(At(1, 5));
  f.input.AddWay({a, b}, RoadClass::kPrimary, Direction::kBoth, 80);
  f.input.AddWay({b, c}, RoadClass::kSecondary, Direction::kBoth, 80);
  f.input.AddWay({c, x}, RoadClass::kPrimary, Direction::kForward, 80);
  f.input.AddWay({p, q}, RoadClass::kPrimary, Direction::kBoth, 80);
  const RoadNetwork n = f.Build();
  CHECK(f.stats.scc_nodes == 3);
  CHECK(f.stats.components == 3);  // {a, b, c}, {x}, {p, q}
  CHECK(NodeAt(n, At(3, 0)) == ~uint32_t{0});
  CHECK(NodeAt(n, At(0, 5)) == ~uint32_t{0});
  CHECK(n.node_count() == 3);
}

TEST_CASE("Network: speed choice gives Pareto alternatives per arc", "[network]") {
  Fixture f;
  f.profile = *BuiltinProfile("autobahn");
  const uint32_t a = f.input.AddNode(At(0, 0)), b = f.input.AddNode(At(10, 0));
  f.input.AddWay({a, b}, RoadClass::kMotorway, Direction::kBoth, 130);
  const RoadNetwork n = f.Build();
  REQUIRE(n.arc_count() == 2);
  REQUIRE(n.first_alternative[1] - n.first_alternative[0] == 3);
  const double km = static_cast<double>(n.length_m[0]) / 1000.0;
  for (uint32_t k = 0; k < 3; ++k) {
    const double v = n.alternative_speed_kmh[k];
    CHECK(n.alternative_energy_mwh[k] == std::lround(km * (0.05 + v * v / 90000 + 2 / v) * 1e6));
    if (k > 0) {
      CHECK(n.alternative_time_ms[k] > n.alternative_time_ms[k - 1]);
      CHECK(n.alternative_energy_mwh[k] < n.alternative_energy_mwh[k - 1]);
    }
  }
  CHECK(n.alternative_speed_kmh[2] == Approx(90));
}

TEST_CASE("Network: stations split the nearest arc and get an access leg", "[network]") {
  //   a ------------ b        two-way primary, 1 km grid units; s1 300 m north of its middle,
  //         s1   s2           s2 near b's end, s3 far away
  Fixture f;
  const uint32_t a = f.input.AddNode(At(0, 0)), b = f.input.AddNode(At(4, 0));
  f.input.AddWay({a, b}, RoadClass::kPrimary, Direction::kBoth, 80);
  StationInput s1{"s1", "one", "op", {49.0027, 8.02}, 4, 150};
  StationInput s2{"s2", "two", "op", {49.0, 8.04}, 2, 50};   // exactly on b
  StationInput s3{"s3", "three", "op", {49.5, 8.0}, 2, 50};  // 55 km away
  const RoadNetwork n = f.Build({s1, s2, s3}, 2);
  CHECK(f.stats.stations_attached == 2);
  CHECK(f.stats.stations_left_out == 1);
  REQUIRE(n.station_count() == 2);
  CHECK(n.node_count() == 5);  // a, b, split point, two station nodes
  const uint32_t split = NodeAt(n, At(2, 0));
  REQUIRE(split != ~uint32_t{0});
  const uint32_t st = n.station_node[0];
  CHECK(n.first_out[st + 1] - n.first_out[st] == 1);
  CHECK(n.head[n.first_out[st]] == split);
  CHECK(n.road_class[n.first_out[st]] == RoadClass::kStationAccess);
  const double snap = HaversineM(s1.position, At(2, 0));
  CHECK(n.station_snap_m[0] == Approx(snap).epsilon(1e-3));
  CHECK(n.length_m[n.first_out[st]] == Approx(snap * 1.3).epsilon(1e-3));
  CHECK(n.time_ms[n.first_out[st]] == ArcTimeMs(snap * 1.3, 50));
  // s2 hangs on b itself, with the minimum leg.
  CHECK(n.head[n.first_out[n.station_node[1]]] == NodeAt(n, At(4, 0)));
  // The road is still the same length in both directions.
  const NetworkFigures figures = ComputeFigures(View(n));
  CHECK(figures.km_by_class[Index(RoadClass::kPrimary)] == Approx(HaversineM(At(0, 0), At(4, 0)) / 1000).epsilon(1e-6));
  CHECK(figures.charge_points == 6);
  CHECK(f.stats.left_out_examples.size() == 1);
  CHECK(f.stats.left_out_examples[0].find("s3") != std::string::npos);
}

TEST_CASE("Network: several stations on one arc split it in order", "[network]") {
  Fixture f;
  const uint32_t a = f.input.AddNode(At(0, 0)), b = f.input.AddNode(At(0.5, 0)), c = f.input.AddNode(At(4, 0));
  f.input.AddWay({a, b, c}, RoadClass::kPrimary, Direction::kForward, 80);
  const uint32_t d = f.input.AddNode(At(2, -3));
  f.input.AddWay({c, d, a}, RoadClass::kSecondary, Direction::kForward, 60);  // closes the loop
  std::vector<StationInput> stations;
  for (double x : {3.0, 1.0, 2.0}) stations.push_back({"s", "", "", At(x, 0.01), 1, 50});
  const RoadNetwork n = f.Build(stations, 2);
  CHECK(n.station_count() == 3);
  const double before = HaversineM(At(0, 0), At(0.5, 0)) + HaversineM(At(0.5, 0), At(4, 0));
  double primary = 0;
  for (uint32_t arc = 0; arc < n.arc_count(); ++arc) {
    if (n.road_class[arc] == RoadClass::kPrimary) primary += static_cast<double>(n.length_m[arc]);
  }
  CHECK(primary == Approx(before).epsilon(1e-6));
  // Walk the primary road from a: split points in x order 1, 2, 3 then c; b stays geometry.
  uint32_t v = NodeAt(n, At(0, 0));
  std::vector<FixedLatLon> visited;
  for (int step = 0; step < 4; ++step) {
    uint32_t next = ~uint32_t{0};
    for (uint32_t arc = n.first_out[v]; arc < n.first_out[v + 1]; ++arc) {
      if (n.road_class[arc] == RoadClass::kPrimary) next = n.head[arc];
    }
    REQUIRE(next != ~uint32_t{0});
    visited.push_back(n.node_coord[next]);
    v = next;
  }
  CHECK(visited.back() == ToFixed(At(4, 0)));
  CHECK(visited[0].lon < visited[1].lon);
  CHECK(visited[1].lon < visited[2].lon);
}

// Dijkstra on lengths over a plain adjacency list, as the slow reference.
std::vector<double> Distances(uint32_t n, const std::vector<std::tuple<uint32_t, uint32_t, double>>& arcs,
                              uint32_t source) {
  std::vector<std::vector<std::pair<uint32_t, double>>> adj(n);
  for (const auto& [u, v, w] : arcs) adj[u].emplace_back(v, w);
  std::vector<double> dist(n, INFINITY);
  using Item = std::pair<double, uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  dist[source] = 0;
  queue.emplace(0, source);
  while (!queue.empty()) {
    auto [d, u] = queue.top();
    queue.pop();
    if (d > dist[u]) continue;
    for (auto [v, w] : adj[u]) {
      if (d + w < dist[v]) queue.emplace(dist[v] = d + w, v);
    }
  }
  return dist;
}

TEST_CASE("Network: compression and SCC keep shortest distances on random grids", "[network]") {
  std::mt19937 rng(42);
  for (int round = 0; round < 20; ++round) {
    Fixture f;
    constexpr int kSide = 12;
    for (int y = 0; y < kSide; ++y) {
      for (int x = 0; x < kSide; ++x) f.input.AddNode(At(x + 0.3 * std::uniform_real_distribution<>(0, 1)(rng), y));
    }
    std::vector<std::tuple<uint32_t, uint32_t, double>> raw;
    std::uniform_int_distribution<> pick(0, 9);
    for (int y = 0; y < kSide; ++y) {
      for (int x = 0; x < kSide; ++x) {
        const uint32_t u = static_cast<uint32_t>(y * kSide + x);
        for (uint32_t v : {x + 1 < kSide ? u + 1 : u, y + 1 < kSide ? u + kSide : u}) {
          const int r = pick(rng);
          if (v == u || r < 3) continue;  // 30 % of grid edges missing
          const Direction d = r == 3 ? Direction::kForward : r == 4 ? Direction::kBackward : Direction::kBoth;
          // Few speeds, so that chains of equal speed exist and compress.
          const float speed = r < 8 ? 80.f : 50.f;
          f.input.AddWay({u, v}, RoadClass::kPrimary, d, speed);
          const double len = HaversineM(f.input.node_coords[u], f.input.node_coords[v]);
          if (d != Direction::kBackward) raw.emplace_back(u, v, len);
          if (d != Direction::kForward) raw.emplace_back(v, u, len);
        }
      }
    }
    const RoadNetwork n = f.Build();
    std::vector<std::tuple<uint32_t, uint32_t, double>> built;
    for (uint32_t u = 0; u < n.node_count(); ++u) {
      for (uint32_t arc = n.first_out[u]; arc < n.first_out[u + 1]; ++arc) {
        built.emplace_back(u, n.head[arc], static_cast<double>(n.length_m[arc]));
      }
    }
    // Every built node is an input node; pairwise distances agree with the raw graph.
    std::vector<uint32_t> input_of(n.node_count());
    for (uint32_t v = 0; v < n.node_count(); ++v) {
      input_of[v] = ~uint32_t{0};
      for (uint32_t i = 0; i < f.input.node_coords.size(); ++i) {
        if (ToFixed(f.input.node_coords[i]) == n.node_coord[v]) input_of[v] = i;
      }
      REQUIRE(input_of[v] != ~uint32_t{0});
    }
    for (uint32_t s = 0; s < n.node_count(); s += 3) {
      const std::vector<double> got = Distances(n.node_count(), built, s);
      const std::vector<double> want = Distances(static_cast<uint32_t>(f.input.node_coords.size()), raw, input_of[s]);
      for (uint32_t t = 0; t < n.node_count(); ++t) {
        REQUIRE(std::isfinite(got[t]));  // strongly connected
        REQUIRE(got[t] == Approx(want[input_of[t]]).epsilon(1e-5));
      }
    }
    CHECK(f.stats.compressed_nodes <= f.stats.scc_nodes);
  }
}

TEST_CASE("Network: bad input is rejected with a reason", "[network]") {
  Fixture f;
  PaperEnergyModel energy;
  CHECK(BuildNetwork(f.input, {}, f.profile, energy, {}, nullptr).status().code() ==
        absl::StatusCode::kInvalidArgument);  // empty
  const uint32_t a = f.input.AddNode(At(0, 0)), b = f.input.AddNode(At(1, 0));
  f.input.AddWay({a, b}, RoadClass::kPrimary, Direction::kForward, 80);
  absl::StatusOr<RoadNetwork> oneway = BuildNetwork(f.input, {}, f.profile, energy, {}, nullptr);
  CHECK_FALSE(oneway.ok());  // a single one-way arc has no strongly connected part
  f.input.ways[0].speed_kmh = std::nanf("");
  absl::StatusOr<RoadNetwork> nan_speed = BuildNetwork(f.input, {}, f.profile, energy, {}, nullptr);
  REQUIRE_FALSE(nan_speed.ok());
  CHECK(std::string(nan_speed.status().message()).find("speed") != std::string::npos);
}

// A 12-million-km GraphML edge made the double -> uint32 conversion undefined (fuzz_graphml_import):
// weights now saturate, and ordinary ones round as before.
TEST_CASE("Network: arc weights saturate beyond 32 bits and never reach 0", "[network]") {
  PaperEnergyModel energy;
  constexpr uint32_t kMax = std::numeric_limits<uint32_t>::max();
  CHECK(ArcTimeMs(1.2e13, 50) == kMax);
  CHECK(ArcEnergyMwh(1.2e13, 50, energy) == kMax);
  CHECK(ArcTimeMs(std::nan(""), 50) == kMax);
  CHECK(ArcTimeMs(0, 50) == 1);
  CHECK(ArcTimeMs(0.001, 50) == 1);       // 0.07 ms
  CHECK(ArcTimeMs(0.1, 50) == 7);         // 7.2 ms
  CHECK(ArcTimeMs(1000, 36) == 100'000);  // 1 km at 36 km/h: 100 s
  CHECK(ArcTimeMs(1000.0049, 36) == 100'000);
  CHECK(ArcTimeMs(1000.0051, 36) == 100'001);
  const double kwh_per_km = energy.KwhPerKm(50);
  CHECK(ArcEnergyMwh(1000, 50, energy) == static_cast<uint32_t>(std::round(kwh_per_km * 1e6)));
}

}  // namespace
}  // namespace evr
