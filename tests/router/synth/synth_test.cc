// The synthetic country generator: its proximity graphs against brute force, and a small
// generated country read back through the real import path (OsmImporter + BuildNetwork).
#include "router/synth/synth.h"

#include <filesystem>
#include <random>
#include <set>

#include <catch2/catch.hpp>
#include <unistd.h>

#include "router/build/network_build.h"
#include "router/import/osm_import.h"
#include "router/model/energy_model.h"
#include "router/network/network_summary.h"
#include "router/storage/dataset.h"

namespace evr {
namespace {

using internal::PlanePoint;

double D2(PlanePoint a, PlanePoint b) { return (a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y); }

// The definitions, checked against every other point: O(n^3), obviously right.
std::vector<std::pair<uint32_t, uint32_t>> SlowGraph(const std::vector<PlanePoint>& p, bool relative) {
  std::vector<std::pair<uint32_t, uint32_t>> edges;
  for (uint32_t a = 0; a < p.size(); ++a) {
    for (uint32_t b = a + 1; b < p.size(); ++b) {
      const PlanePoint m{(p[a].x + p[b].x) / 2, (p[a].y + p[b].y) / 2};
      bool empty = true;
      for (uint32_t c = 0; c < p.size() && empty; ++c) {
        if (c == a || c == b) continue;
        empty = relative ? !(D2(p[c], p[a]) < D2(p[a], p[b]) && D2(p[c], p[b]) < D2(p[a], p[b]))
                         : !(D2(p[c], m) < D2(p[a], p[b]) / 4);
      }
      if (empty) edges.emplace_back(a, b);
    }
  }
  return edges;
}

TEST_CASE("Synth: Gabriel and relative neighbourhood graphs match brute force", "[synth]") {
  std::mt19937_64 rng(42);
  for (int round = 0; round < 40; ++round) {
    const size_t n = 2 + static_cast<size_t>(rng() % 300);
    std::uniform_real_distribution<double> coord(-100, 100), cluster(-0.5, 0.5);
    std::vector<PlanePoint> points;
    // Half the rounds clustered (many points in few grid cells, long empty stretches between).
    for (size_t i = 0; i < n; ++i) {
      if (round % 2 == 0 || i % 10 == 0) {
        points.push_back({coord(rng), coord(rng)});
      } else {
        points.push_back({points[i - i % 10].x + cluster(rng), points[i - i % 10].y + cluster(rng)});
      }
    }
    DYNAMIC_SECTION("round " << round << ", " << n << " points") {
      CHECK(internal::GabrielGraph(points) == SlowGraph(points, false));
      CHECK(internal::RelativeNeighbourhoodGraph(points) == SlowGraph(points, true));
    }
  }
}

std::string TempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / (name + "-" + std::to_string(::getpid()) + ".osm.pbf")).string();
}

SynthOptions SmallCountry() {
  SynthOptions o;
  o.seed = 7;
  o.width_km = 120;
  o.height_km = 90;
  o.target_nodes = 60000;
  o.stations = 40;
  return o;
}

TEST_CASE("Synth: a small country imports as one connected network with every class and station", "[synth]") {
  const SynthOptions options = SmallCountry();
  const std::string path = TempPath("evr-synth-test");
  absl::StatusOr<SynthSummary> summary = GenerateSyntheticNetwork(options, path);
  REQUIRE(summary.ok());

  const Profile profile = *BuiltinProfile("paper");
  RoadInput roads;
  StationImport stations;
  OsmImporter importer(profile, &roads, &stations, {.type = StationFilter::Type::kAll});
  REQUIRE(importer.ImportFile(path).ok());
  std::filesystem::remove(path);

  // Every way is of a class the paper keeps, and every way node is a road node.
  CHECK(roads.ways_read == summary->ways);
  CHECK(roads.ways_skipped == 0);
  CHECK(roads.issues.count() == 0);
  CHECK(static_cast<int64_t>(roads.node_coords.size()) == summary->road_nodes);
  CHECK(summary->road_nodes == Approx(options.target_nodes).epsilon(0.02));

  // Motorways are one-way carriageways; the other classes are mostly two-way.
  int64_t oneway_motorway = 0, motorway = 0, twoway = 0;
  for (const RoadInput::Way& w : roads.ways) {
    if (w.road_class == RoadClass::kMotorway) {
      ++motorway;
      oneway_motorway += w.direction == Direction::kForward;
    }
    twoway += w.direction == Direction::kBoth;
  }
  CHECK(motorway > 0);
  CHECK(oneway_motorway == motorway);
  CHECK(twoway > roads.ways_read / 2);

  const PaperEnergyModel energy;
  NetworkBuildStats stats;
  absl::StatusOr<RoadNetwork> network = BuildNetwork(roads, stations.stations, profile, energy, {}, &stats);
  REQUIRE(network.ok());
  CHECK(CheckNetwork(View(*network)).empty());
  // Connected: the whole network is one strongly connected component.
  CHECK(stats.components == 1);
  CHECK(stats.scc_nodes == stats.input_nodes);
  // Geometry nodes form degree-2 chains, as in OSM; compression removes most of them.
  CHECK(stats.compressed_nodes * 5 < stats.scc_nodes);
  CHECK(summary->junction_nodes > 0);
  CHECK(summary->crossings > 0);

  // Class mix: every class of the paper's filter but the minor links, in plausible shares.
  const NetworkFigures figures = ComputeFigures(View(*network));
  for (RoadClass c : {RoadClass::kMotorway, RoadClass::kMotorwayLink, RoadClass::kTrunk, RoadClass::kPrimary,
                      RoadClass::kSecondary}) {
    INFO(RoadClassName(c));
    CHECK(figures.km_by_class[static_cast<size_t>(Index(c))] > 0);
    // The importer measures the same road length the generator laid out.
    CHECK(figures.km_by_class[static_cast<size_t>(Index(c))] ==
          Approx(summary->km_by_class[static_cast<size_t>(Index(c))]).epsilon(0.01));
  }
  CHECK(figures.km_by_class[Index(RoadClass::kMotorway)] < 0.4 * figures.km_total);
  CHECK(figures.km_by_class[Index(RoadClass::kSecondary)] > 0.2 * figures.km_total);
  CHECK(figures.km_by_class[Index(RoadClass::kTertiary)] == 0);

  // Stations: all read with their tags, all on the network, a short way off a road.
  const int64_t station_count = summary->service_area_stations + summary->place_stations;
  CHECK(station_count == options.stations);
  CHECK(summary->service_area_stations > 0);
  CHECK(stats.stations_read == station_count);
  CHECK(stats.stations_attached == station_count);
  CHECK(figures.max_snap_m <= 201);
  const std::set<double> powers = {50, 75, 100, 150, 175, 300, 350};
  uint64_t points = 0;
  for (const StationInput& s : stations.stations) {
    CHECK(powers.count(s.max_kw) == 1);
    points += s.points;
  }
  CHECK(static_cast<int64_t>(points) == summary->charge_points);
  CHECK(figures.charge_points == points);
}

TEST_CASE("Synth: the same seed writes the same file, another seed another", "[synth]") {
  SynthOptions options = SmallCountry();
  options.target_nodes = 20000;
  const std::string a = TempPath("evr-synth-a"), b = TempPath("evr-synth-b"), c = TempPath("evr-synth-c");
  REQUIRE(GenerateSyntheticNetwork(options, a).ok());
  REQUIRE(GenerateSyntheticNetwork(options, b).ok());
  options.seed = 8;
  REQUIRE(GenerateSyntheticNetwork(options, c).ok());
  const absl::StatusOr<uint64_t> ha = HashFile(a), hb = HashFile(b), hc = HashFile(c);
  for (const std::string& p : {a, b, c}) std::filesystem::remove(p);
  REQUIRE((ha.ok() && hb.ok() && hc.ok()));
  CHECK(*ha == *hb);
  CHECK(*ha != *hc);
}

TEST_CASE("Synth: one-way pairs stay connected when every trunk road is one", "[synth]") {
  SynthOptions options = SmallCountry();
  options.target_nodes = 20000;
  options.dual_trunk_share = 1;
  const std::string path = TempPath("evr-synth-dual");
  REQUIRE(GenerateSyntheticNetwork(options, path).ok());
  const Profile profile = *BuiltinProfile("paper");
  RoadInput roads;
  OsmImporter importer(profile, &roads);
  REQUIRE(importer.ImportFile(path).ok());
  std::filesystem::remove(path);
  int64_t trunk = 0, oneway_trunk = 0;
  for (const RoadInput::Way& w : roads.ways) {
    if (w.road_class != RoadClass::kTrunk) continue;
    ++trunk;
    oneway_trunk += w.direction == Direction::kForward;
  }
  CHECK(trunk > 0);
  CHECK(oneway_trunk == trunk);
  NetworkBuildStats stats;
  REQUIRE(BuildNetwork(roads, {}, profile, PaperEnergyModel(), {}, &stats).ok());
  CHECK(stats.components == 1);
}

TEST_CASE("Synth: bad options are refused with a message", "[synth]") {
  SynthOptions options;
  options.width_km = 5;
  absl::StatusOr<SynthSummary> s = GenerateSyntheticNetwork(options, TempPath("evr-synth-bad"));
  REQUIRE_FALSE(s.ok());
  CHECK(s.status().code() == absl::StatusCode::kInvalidArgument);
  CHECK(std::string(s.status().message()).find("at least 20 km") != std::string::npos);
  options = SynthOptions();
  options.service_area_min_km = 70;  // above the maximum of 60
  CHECK_FALSE(GenerateSyntheticNetwork(options, TempPath("evr-synth-bad")).ok());
  options = SynthOptions();
  options.places = 2;
  CHECK_FALSE(GenerateSyntheticNetwork(options, TempPath("evr-synth-bad")).ok());
}

}  // namespace
}  // namespace evr
