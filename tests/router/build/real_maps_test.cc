// Imports of the real OSM extracts in EVR_DATA_DIR, checked against counts computed independently
// (osmium-tool + a Python script, see tests/data/osm_reference_counts.md).
#include <algorithm>

#include <catch2/catch.hpp>

#include "router/build/network_build.h"
#include "router/import/graphml_import.h"
#include "router/import/osm_import.h"
#include "router/import/station_import.h"
#include "router/network/network_summary.h"
#include "tests/test_data.h"

namespace evr {
namespace {

struct Reference {
  const char* file;
  const char* profile;
  int64_t ways_kept;
  int64_t nodes;
  int64_t arcs;
  int64_t scc_nodes;
  int64_t scc_arcs;
  double scc_km;
};

// From tests/data/osm_reference_counts.md.
constexpr Reference kReferences[] = {
    {"osm/heidelberg-ors.osm.pbf", "paper", 2479, 11946, 18709, 8717, 14318, 244.159},
    {"osm/heidelberg-ors.osm.pbf", "car", 9883, 57234, 108703, 50639, 97611, 1101.064},
    {"osm/isle-of-man-2020-03-14.osm.pbf", "paper", 1071, 13619, 26782, 13610, 26771, 494.971},
    {"osm/isle-of-man-2020-03-14.osm.pbf", "car", 5928, 39981, 80433, 39632, 79849, 1200.838},
    {"osm/andorra.osm.pbf", "paper", 469, 10839, 20469, 10752, 20335, 272.031},
    {"osm/andorra.osm.pbf", "car", 1159, 16480, 31585, 16384, 31445, 406.044},
};

TEST_CASE("Real maps: OSM imports match the independent counts", "[real][osm]") {
  for (const Reference& ref : kReferences) {
    DYNAMIC_SECTION(ref.file << " " << ref.profile) {
      EVR_REQUIRE_DATA_FILE(path, ref.file);
      const Profile profile = *BuiltinProfile(ref.profile);
      RoadInput roads;
      OsmImporter importer(profile, &roads);
      REQUIRE(importer.ImportFile(path).ok());
      CHECK(roads.ways_read - roads.ways_skipped == ref.ways_kept);
      CHECK(static_cast<int64_t>(roads.node_coords.size()) == ref.nodes);

      const PaperEnergyModel energy;
      NetworkBuildStats stats;
      absl::StatusOr<RoadNetwork> network = BuildNetwork(roads, {}, profile, energy, {}, &stats);
      REQUIRE(network.ok());
      CHECK(stats.input_arcs == ref.arcs);
      CHECK(stats.scc_nodes == ref.scc_nodes);
      CHECK(stats.scc_arcs == ref.scc_arcs);
      const NetworkFigures figures = ComputeFigures(View(*network));
      // Chain compression keeps every metre; opposite one-way ways over the same nodes would
      // count as one two-way road here, hence the small tolerance.
      CHECK(figures.km_total == Approx(ref.scc_km).epsilon(1e-3));
      CHECK(figures.nodes < ref.scc_nodes);  // compression removed the geometry nodes
      CHECK(CheckNetwork(View(*network)).empty());
    }
  }
}

TEST_CASE("Real maps: OSM XML and gzipped XML import through the same path", "[real][osm]") {
  // PROVENANCE.md: Bautzen is a ~1 x 1 km excerpt at an A 4 junction; north of Bayreuth has the A 9.
  for (const char* file : {"osm/bautzen.osm", "osm/north-bayreuth.osm.gz"}) {
    DYNAMIC_SECTION(file) {
      EVR_REQUIRE_DATA_FILE(path, file);
      const Profile profile = *BuiltinProfile("paper");
      RoadInput roads;
      OsmImporter importer(profile, &roads);
      REQUIRE(importer.ImportFile(path).ok());
      CHECK(roads.ways.size() > 10);
      const PaperEnergyModel energy;
      NetworkBuildStats stats;
      absl::StatusOr<RoadNetwork> network = BuildNetwork(roads, {}, profile, energy, {}, &stats);
      REQUIRE(network.ok());
      // The motorway carriageways are cut at the extract's edge, so they are one-way dead ends
      // and fall out with the strongly connected component; they must have been read, though.
      CHECK(std::any_of(roads.ways.begin(), roads.ways.end(),
                        [](const RoadInput::Way& w) { return w.road_class == RoadClass::kMotorway; }));
      CHECK(stats.scc_nodes > 20);
      CHECK(stats.components > 1);
    }
  }
}

TEST_CASE("Real maps: the ETISplus Autobahn skeleton with BNetzA 2022 fast chargers", "[real][graphml]") {
  EVR_REQUIRE_DATA_FILE(graph, "roads/de-etisplus-impact-graph.graphml");
  EVR_REQUIRE_DATA_FILE(register_csv, "charging/bnetza-ladesaeulenregister-2022-01-01.csv");
  const Profile profile = *BuiltinProfile("autobahn");
  RoadInput roads;
  REQUIRE(ImportGraphMlFile(graph, profile, &roads).ok());
  absl::StatusOr<StationImport> stations = ImportStationsFile(register_csv, {});
  REQUIRE(stations.ok());
  const PaperEnergyModel energy;
  NetworkBuildStats stats;
  absl::StatusOr<RoadNetwork> network =
      BuildNetwork(roads, stations->stations, profile, energy, {.max_snap_km = 2}, &stats);
  REQUIRE(network.ok());
  CHECK(stats.components == 1);
  CHECK(stats.scc_nodes == 419);
  CHECK(stats.scc_arcs == 1090);
  const NetworkFigures figures = ComputeFigures(View(*network));
  CHECK(figures.km_total == Approx(14119).margin(1));
  CHECK(figures.km_by_class[Index(RoadClass::kMotorway)] == Approx(figures.km_total));
  // 3,225 fast sites (see station_import_test.cc); 1,233 lie within 2 km of a skeleton link. The
  // issue expected about 1,229: our grouping has 6 more sites (two operators at one site) and
  // a few of them are near the skeleton.
  CHECK(stats.stations_read == 3225);
  CHECK(stats.stations_attached == 1233);
  CHECK(stats.stations_left_out == 3225 - 1233);
  CHECK(figures.max_snap_m <= 2000);
  // Speed choice: every skeleton arc offers 130, 110 and 90 km/h.
  for (uint32_t arc = 0; arc < network->arc_count(); ++arc) {
    if (network->road_class[arc] != RoadClass::kMotorway) continue;
    REQUIRE(network->first_alternative[arc + 1] - network->first_alternative[arc] == 3);
  }
  CHECK(CheckNetwork(View(*network)).empty());
}

}  // namespace
}  // namespace evr
