#ifndef EVROUTE_TESTS_MAP_FIXTURES_H_
#define EVROUTE_TESTS_MAP_FIXTURES_H_

#include <cmath>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "router/base/geo.h"
#include "router/base/pareto.h"
#include "router/build/network_build.h"
#include "router/import/graphml_import.h"
#include "router/import/osm_import.h"
#include "router/import/profile.h"
#include "router/import/station_import.h"
#include "tests/test_data.h"

namespace evr::testing {

// The real maps the routing tests run on: the name, the file under EVR_DATA_DIR, the profile.
struct RealMap {
  const char* name;
  const char* file;
  const char* profile;
};
inline constexpr RealMap kRealMaps[] = {
    {"heidelberg", "osm/heidelberg-ors.osm.pbf", "paper"},
    {"heidelberg car", "osm/heidelberg-ors.osm.pbf", "car"},
    {"isle of man", "osm/isle-of-man-2020-03-14.osm.pbf", "paper"},
    {"andorra", "osm/andorra.osm.pbf", "paper"},
    {"germany skeleton", "roads/de-etisplus-impact-graph.graphml", "autobahn"},
};

// Builds the network of a real map (with BNetzA 2022 fast chargers when the register is there);
// nullopt when the map file is missing.
inline std::optional<RoadNetwork> LoadRealMap(const RealMap& map) {
  const std::optional<std::string> path = DataFile(map.file);
  if (!path) return std::nullopt;
  const Profile profile = *BuiltinProfile(map.profile);
  RoadInput roads;
  if (std::string(map.file).ends_with(".graphml")) {
    if (!ImportGraphMlFile(*path, profile, &roads).ok()) return std::nullopt;
  } else {
    OsmImporter importer(profile, &roads);
    if (!importer.ImportFile(*path).ok()) return std::nullopt;
  }
  std::vector<StationInput> stations;
  if (const std::optional<std::string> csv = DataFile("charging/bnetza-ladesaeulenregister-2022-01-01.csv")) {
    absl::StatusOr<StationImport> imported = ImportStationsFile(*csv, {});
    if (imported.ok()) stations = imported->stations;
  }
  const PaperEnergyModel energy;
  absl::StatusOr<RoadNetwork> network = BuildNetwork(roads, stations, profile, energy, {}, nullptr);
  if (!network.ok()) return std::nullopt;
  return *std::move(network);
}

// A random strongly connected-ish network drawn in code: a grid with random gaps, one-ways,
// parallel arcs and speed choice, so that time and energy conflict.
inline RoadNetwork RandomNetwork(uint32_t seed, int side = 10, int stations = 0) {
  std::mt19937 rng(seed);
  Profile profile = *BuiltinProfile("autobahn");
  profile.rule(RoadClass::kPrimary).speed_choices_kmh = {70, 50};
  RoadInput in;
  std::uniform_real_distribution<> jitter(0, 0.4);
  for (int y = 0; y < side; ++y) {
    for (int x = 0; x < side; ++x) in.AddNode({49.0 + 0.01 * (y + jitter(rng)), 8.0 + 0.015 * (x + jitter(rng))});
  }
  std::uniform_int_distribution<> pick(0, 9);
  const RoadClass classes[] = {RoadClass::kMotorway, RoadClass::kPrimary, RoadClass::kSecondary};
  const float speeds[] = {130, 100, 80, 60};
  for (int y = 0; y < side; ++y) {
    for (int x = 0; x < side; ++x) {
      const uint32_t u = static_cast<uint32_t>(y * side + x);
      for (uint32_t v : {x + 1 < side ? u + 1 : u, y + 1 < side ? u + static_cast<uint32_t>(side) : u}) {
        const int r = pick(rng);
        if (v == u || r < 2) continue;
        const Direction d = r == 2 ? Direction::kForward : r == 3 ? Direction::kBackward : Direction::kBoth;
        const RoadClass c = classes[pick(rng) % 3];
        in.AddWay({u, v}, c, d, speeds[pick(rng) % 4]);
        if (r == 9) in.AddWay({u, v}, c, Direction::kBoth, speeds[pick(rng) % 4]);  // a parallel road
      }
    }
  }
  std::vector<StationInput> station_inputs;
  for (int i = 0; i < stations; ++i) {
    station_inputs.push_back({"s" + std::to_string(i),
                              "",
                              "",
                              {49.0 + 0.01 * side * jitter(rng) * 2.5, 8.0 + 0.015 * side * jitter(rng) * 2.5},
                              2,
                              50});
  }
  const PaperEnergyModel energy;
  absl::StatusOr<RoadNetwork> network = BuildNetwork(in, station_inputs, profile, energy, {}, nullptr);
  return *std::move(network);
}

// A motorway west to east at latitude 49 from lon 8.0 (A) over 8.5 (B) to 9.0 (C, ~73 km), under
// the autobahn profile, with the given stations: the planner tests' smallest trip.
inline RoadNetwork MotorwayLine(const std::vector<StationInput>& stations) {
  RoadInput in;
  const uint32_t a = in.AddNode({49.0, 8.0}), b = in.AddNode({49.0, 8.5}), c = in.AddNode({49.0, 9.0});
  in.AddWay({a, b}, RoadClass::kMotorway, Direction::kBoth, 130);
  in.AddWay({b, c}, RoadClass::kMotorway, Direction::kBoth, 130);
  absl::StatusOr<RoadNetwork> n =
      BuildNetwork(in, stations, *BuiltinProfile("autobahn"), PaperEnergyModel(), {}, nullptr);
  REQUIRE(n.ok());
  return *std::move(n);
}

// The road node (not a station's) nearest to p.
inline uint32_t RoadNodeNear(const RoadNetworkView& n, LatLon p) {
  std::vector<bool> is_station(n.node_count(), false);
  for (uint32_t s : n.station_node) is_station[s] = true;
  const FixedLatLon fp = ToFixed(p);
  uint32_t best = 0;
  double best_d = HUGE_VAL;
  for (uint32_t v = 0; v < n.node_count(); ++v) {
    const double dlat = n.node_coord[v].lat - fp.lat, dlon = n.node_coord[v].lon - fp.lon;
    if (const double d = dlat * dlat + dlon * dlon; !is_station[v] && d < best_d) best_d = d, best = v;
  }
  return best;
}

// The cost of a path re-summed along its arcs and alternatives, checking on the way that it is
// connected and runs from source to target.
inline Cost ResumPath(const RoadNetworkView& n, const std::vector<uint32_t>& tails, const std::vector<PathStep>& steps,
                      uint32_t source, uint32_t target) {
  Cost c;
  uint32_t at = source;
  for (const PathStep& s : steps) {
    REQUIRE(tails[s.arc] == at);
    REQUIRE(s.alternative >= n.first_alternative[s.arc]);
    REQUIRE(s.alternative < n.first_alternative[s.arc + 1]);
    c = c + Cost{n.alternative_time_ms[s.alternative], n.alternative_energy_mwh[s.alternative]};
    at = n.head[s.arc];
  }
  REQUIRE(at == target);
  return c;
}

// The costs of paths, in their order.
inline std::vector<Cost> PathCosts(const std::vector<ParetoPath>& paths) {
  std::vector<Cost> c;
  for (const ParetoPath& p : paths) c.push_back(p.cost);
  return c;
}

// Runs `check(map, network)` on every real map that is present, one DYNAMIC_SECTION each; a map
// whose file is missing is a warning, not a failure.
template <typename Fn>
void ForEachRealMap(Fn&& check) {
  for (const RealMap& map : kRealMaps) {
    DYNAMIC_SECTION(map.name) {
      const std::optional<RoadNetwork> n = LoadRealMap(map);
      if (!n) {
        WARN("skipped: " << map.file << " not found under EVR_DATA_DIR");
        continue;
      }
      check(map, *n);
    }
  }
}

}  // namespace evr::testing

#endif  // EVROUTE_TESTS_MAP_FIXTURES_H_
