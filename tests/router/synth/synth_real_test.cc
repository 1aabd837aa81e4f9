// The real-data mode of the generator on a small area: a few skeleton links and towns written to
// files here, the network read back through the real import path.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include <catch2/catch.hpp>
#include <unistd.h>

#include "router/base/geo.h"
#include "router/build/network_build.h"
#include "router/import/osm_import.h"
#include "router/model/energy_model.h"
#include "router/network/network_summary.h"
#include "router/storage/dataset.h"
#include "router/synth/synth.h"

namespace evr {
namespace {

// Junctions (lat, lon): A-B-C a line west to east, D south of C, E 1 km from B (one interchange
// with B). Links A-B, B-C, C-D, B-D, B-E.
constexpr LatLon kJunctions[] = {{50.00, 8.00}, {50.00, 8.60}, {50.02, 9.10}, {49.70, 9.05}, {50.009, 8.60}};
constexpr int kLinks[][2] = {{0, 1}, {1, 2}, {2, 3}, {1, 3}, {1, 4}};

// The "real" motorway of a link: bowed to its left by up to 1.5 km, zero at both junctions.
LatLon RealPoint(int link, double t) {
  const LatLon a = kJunctions[kLinks[link][0]], b = kJunctions[kLinks[link][1]];
  const double km_lat = 111.2, km_lon = 111.2 * std::cos(50.0 * std::numbers::pi / 180);
  const double dx = (b.lon - a.lon) * km_lon, dy = (b.lat - a.lat) * km_lat, len = std::hypot(dx, dy);
  const double bow = 1.5 * std::sin(std::numbers::pi * t);
  return {a.lat + t * (b.lat - a.lat) + bow * dx / len / km_lat, a.lon + t * (b.lon - a.lon) - bow * dy / len / km_lon};
}

struct Files {
  std::filesystem::path dir;
  std::string skeleton, places, nodes;
};

Files WriteFiles() {
  Files f;
  f.dir = std::filesystem::temp_directory_path() / ("evr-synth-real-" + std::to_string(::getpid()));
  std::filesystem::create_directories(f.dir / "nodes");
  f.skeleton = (f.dir / "skeleton.graphml").string();
  f.places = (f.dir / "places.csv").string();
  f.nodes = (f.dir / "nodes").string();
  std::ofstream g(f.skeleton);
  g << R"(<?xml version="1.0"?><graphml><key id="x" for="node" attr.name="position_x" attr.type="double"/>)"
    << R"(<key id="y" for="node" attr.name="position_y" attr.type="double"/>)"
    << R"(<key id="d" for="edge" attr.name="distance" attr.type="double"/><graph edgedefault="directed">)";
  for (size_t i = 0; i < std::size(kJunctions); ++i) {
    g << "<node id=\"" << i << "\"><data key=\"x\">" << kJunctions[i].lon << "</data><data key=\"y\">"
      << kJunctions[i].lat << "</data></node>";
  }
  for (const auto& l : kLinks) {
    for (int dir = 0; dir < 2; ++dir) {
      g << "<edge source=\"" << l[dir] << "\" target=\"" << l[1 - dir] << "\"><data key=\"d\">50</data></edge>";
    }
  }
  g << "</graph></graphml>\n";
  std::ofstream p(f.places);
  p << "geonames_id,name,lat,lon,population,feature_code\n"
    << "1,\"Westheim\",50.03,8.02,250000,PPLA2\n"
    << "2,\"Westheim-Nord\",50.05,8.03,40000,PPLX\n"  // a district: left out
    << "3,\"Mittelstadt\",50.05,8.62,120000,PPL\n"
    << "4,\"Oststadt\",50.00,9.13,80000,PPL\n"
    << "5,\"Südheim\",49.72,9.00,30000,PPL\n"
    << "6,\"Dorf, am Bach\",49.85,8.30,2500,PPL\n"
    << "7,\"Weiler\",49.90,8.80,1200,PPL\n"
    << "8,\"Hügel\",50.15,8.40,5000,PPL\n"
    << "9,\"Tal\",49.80,8.60,8000,PPL\n"
    << "10,\"Au\",50.10,8.90,3000,PPL\n"
    << "11,\"Westheim-Süd\",50.031,8.021,1500,PPL\n";  // inside Westheim's built-up area
  // Real motorway nodes every 50 m along each link but B-E, split over two files.
  for (int file = 0; file < 2; ++file) {
    std::ofstream n(f.dir / "nodes" / (file == 0 ? "a_motorway.csv" : "b_motorway.csv"));
    n << "lat,lon\n";
    for (int link = file; link < 4; link += 2) {
      for (int k = 0; k <= 1000; ++k) {
        const LatLon q = RealPoint(link, k / 1000.0);
        n.precision(9);
        n << q.lat << "," << q.lon << "\n";
      }
    }
  }
  return f;
}

SynthOptions RealOptions(const Files& f) {
  SynthOptions o;
  o.seed = 3;
  o.skeleton_path = f.skeleton;
  o.places_path = f.places;
  o.motorway_nodes_dir = f.nodes;
  o.target_nodes = 40000;
  return o;
}

// Share of the motorway nodes (beyond 3 km of a junction) within 150 m of the real motorway.
double ShareOnRealMotorway(const RoadInput& roads) {
  std::vector<LatLon> real;
  for (int link = 0; link < 4; ++link) {
    for (int k = 0; k <= 1000; ++k) real.push_back(RealPoint(link, k / 1000.0));
  }
  int64_t near = 0, total = 0;
  for (const RoadInput::Way& w : roads.ways) {
    if (w.road_class != RoadClass::kMotorway) continue;
    for (uint32_t i = 0; i < w.node_count; ++i) {
      const LatLon p = roads.node_coords[roads.way_nodes[w.first_node + i]];
      bool by_junction = false;
      for (const LatLon& j : kJunctions) by_junction |= HaversineM(p, j) < 3000;
      if (by_junction) continue;
      double best = 1e18;
      for (const LatLon& q : real) best = std::min(best, HaversineM(p, q));
      ++total;
      near += best < 150;
    }
  }
  return total == 0 ? 0 : static_cast<double>(near) / static_cast<double>(total);
}

TEST_CASE("Synth real: skeleton links and towns make one network, motorways bent onto the real ones", "[synth]") {
  const Files files = WriteFiles();
  const SynthOptions options = RealOptions(files);
  const std::string path = (files.dir / "real.osm.pbf").string();
  absl::StatusOr<SynthSummary> summary = GenerateSyntheticNetwork(options, path);
  REQUIRE(summary.ok());
  CHECK(summary->skeleton_junctions == 5);
  CHECK(summary->skeleton_links == 5);
  CHECK(summary->interchange_hubs == 4);  // E merged into B
  CHECK(summary->motorway_lines == 4);    // B-E lies inside that interchange
  CHECK(summary->real_motorway_nodes == 4 * 1001);
  CHECK(summary->places_read == 11);
  CHECK(summary->places_left_out == 2);  // the district, and the town inside Westheim
  CHECK(summary->places == 9);
  CHECK(summary->population == Approx(250000 + 120000 + 80000 + 30000 + 2500 + 1200 + 5000 + 8000 + 3000));
  CHECK(summary->motorway_points_bent > summary->motorway_points / 2);
  CHECK(summary->service_area_stations + summary->place_stations == 0);  // stations come from a register
  CHECK(summary->exits > 0);
  CHECK(summary->interchanges > 0);

  const Profile profile = *BuiltinProfile("paper");
  RoadInput roads;
  StationImport stations;
  OsmImporter importer(profile, &roads, &stations, {.type = StationFilter::Type::kAll});
  REQUIRE(importer.ImportFile(path).ok());
  CHECK(stations.stations.empty());
  CHECK(static_cast<int64_t>(roads.node_coords.size()) == summary->road_nodes);
  CHECK(summary->road_nodes == Approx(options.target_nodes).epsilon(0.02));
  CHECK(ShareOnRealMotorway(roads) > 0.9);

  NetworkBuildStats stats;
  absl::StatusOr<RoadNetwork> network = BuildNetwork(roads, {}, profile, PaperEnergyModel(), {}, &stats);
  REQUIRE(network.ok());
  CHECK(stats.components == 1);
  CHECK(stats.scc_nodes == stats.input_nodes);
  const NetworkFigures figures = ComputeFigures(View(*network));
  for (RoadClass c : {RoadClass::kMotorway, RoadClass::kMotorwayLink, RoadClass::kTrunk, RoadClass::kPrimary,
                      RoadClass::kSecondary}) {
    INFO(RoadClassName(c));
    CHECK(figures.km_by_class[static_cast<size_t>(Index(c))] > 0);
  }

  SECTION("without the real nodes the links stay straight, off the bowed motorway") {
    SynthOptions straight = options;
    straight.motorway_nodes_dir.clear();
    const std::string p2 = (files.dir / "straight.osm.pbf").string();
    absl::StatusOr<SynthSummary> s2 = GenerateSyntheticNetwork(straight, p2);
    REQUIRE(s2.ok());
    CHECK(s2->motorway_points_bent == 0);
    RoadInput straight_roads;
    OsmImporter straight_importer(profile, &straight_roads);
    REQUIRE(straight_importer.ImportFile(p2).ok());
    CHECK(ShareOnRealMotorway(straight_roads) < 0.3);
  }
  SECTION("the same seed writes the same file") {
    const std::string p2 = (files.dir / "again.osm.pbf").string();
    REQUIRE(GenerateSyntheticNetwork(options, p2).ok());
    const absl::StatusOr<uint64_t> a = HashFile(path), b = HashFile(p2);
    REQUIRE((a.ok() && b.ok()));
    CHECK(*a == *b);
  }
  std::filesystem::remove_all(files.dir);
}

TEST_CASE("Synth real: a missing places file or skeleton is an error", "[synth]") {
  const Files files = WriteFiles();
  SynthOptions options = RealOptions(files);
  options.places_path = (files.dir / "none.csv").string();
  CHECK_FALSE(GenerateSyntheticNetwork(options, (files.dir / "x.osm.pbf").string()).ok());
  options = RealOptions(files);
  options.places_path.clear();
  CHECK_FALSE(GenerateSyntheticNetwork(options, (files.dir / "x.osm.pbf").string()).ok());
  options = RealOptions(files);
  options.skeleton_path = (files.dir / "none.graphml").string();
  CHECK_FALSE(GenerateSyntheticNetwork(options, (files.dir / "x.osm.pbf").string()).ok());
  std::filesystem::remove_all(files.dir);
}

}  // namespace
}  // namespace evr
