#include "router/import/osm_import.h"

#include <catch2/catch.hpp>

#include "osmium/builder/attr.hpp"
#include "osmium/memory/buffer.hpp"

namespace evr {
namespace {

using namespace osmium::builder::attr;  // NOLINT: the builder's attribute DSL, test file only

// Ten nodes on a line of latitude 49.0, 0.001 degrees apart (~73 m).
void AddLineNodes(osmium::memory::Buffer& buffer) {
  for (int i = 1; i <= 10; ++i) {
    osmium::builder::add_node(buffer, _id(i), _location(8.0 + 0.001 * i, 49.0));
  }
}

struct Imported {
  RoadInput roads;
  StationImport stations;
};

template <typename AddWays>
Imported Import(const char* profile_name, AddWays add_ways) {
  osmium::memory::Buffer buffer(1 << 16, osmium::memory::Buffer::auto_grow::yes);
  AddLineNodes(buffer);
  add_ways(buffer);
  Imported out;
  const Profile profile = *BuiltinProfile(profile_name);
  OsmImporter importer(profile, &out.roads, &out.stations);
  importer.ImportBuffer(buffer);
  return out;
}

TEST_CASE("OSM import: the profile filters highway classes and access", "[osm]") {
  auto ways = [](osmium::memory::Buffer& b) {
    osmium::builder::add_way(b, _id(100), _nodes({1, 2}), _tag("highway", "primary"));
    osmium::builder::add_way(b, _id(101), _nodes({2, 3}), _tag("highway", "residential"));
    osmium::builder::add_way(b, _id(102), _nodes({3, 4}), _tag("highway", "footway"));
    osmium::builder::add_way(b, _id(103), _nodes({4, 5}), _tag("highway", "secondary"), _tag("area", "yes"));
    osmium::builder::add_way(b, _id(104), _nodes({5, 6}), _tag("highway", "secondary"), _tag("access", "no"));
    osmium::builder::add_way(b, _id(105), _nodes({6, 7}), _tag("highway", "secondary"), _tag("access", "no"),
                             _tag("motor_vehicle", "yes"));
    osmium::builder::add_way(b, _id(106), _nodes({7, 8}), _tag("highway", "trunk"), _tag("motorcar", "private"));
    osmium::builder::add_way(b, _id(107), _nodes({8, 9}), _tag("building", "yes"));
  };
  const Imported paper = Import("paper", ways);
  REQUIRE(paper.roads.ways.size() == 2);  // 100 and 105
  CHECK(paper.roads.ways[0].road_class == RoadClass::kPrimary);
  CHECK(paper.roads.ways[1].road_class == RoadClass::kSecondary);
  CHECK(paper.roads.ways_read == 7);  // every way with a highway tag
  CHECK(paper.roads.ways_skipped == 5);
  const Imported car = Import("car", ways);
  CHECK(car.roads.ways.size() == 3);  // residential too
}

TEST_CASE("OSM import: oneway forms, implied oneway and reversible", "[osm]") {
  const Imported in = Import("paper", [](osmium::memory::Buffer& b) {
    osmium::builder::add_way(b, _id(1), _nodes({1, 2}), _tag("highway", "primary"), _tag("oneway", "yes"));
    osmium::builder::add_way(b, _id(2), _nodes({2, 3}), _tag("highway", "primary"), _tag("oneway", "-1"));
    osmium::builder::add_way(b, _id(3), _nodes({3, 4}), _tag("highway", "primary"), _tag("oneway", "reversible"));
    osmium::builder::add_way(b, _id(4), _nodes({4, 5}), _tag("highway", "motorway"));
    osmium::builder::add_way(b, _id(5), _nodes({5, 6}), _tag("highway", "motorway"), _tag("oneway", "no"));
    osmium::builder::add_way(b, _id(6), _nodes({6, 7}), _tag("highway", "primary"), _tag("junction", "roundabout"));
    osmium::builder::add_way(b, _id(7), _nodes({7, 8}), _tag("highway", "primary"), _tag("oneway", "true"));
    osmium::builder::add_way(b, _id(8), _nodes({8, 9}), _tag("highway", "primary"), _tag("oneway", "1"));
    osmium::builder::add_way(b, _id(9), _nodes({9, 10}), _tag("highway", "primary"));
    osmium::builder::add_way(b, _id(10), _nodes({9, 10}), _tag("highway", "primary"), _tag("oneway", "alternating"));
  });
  REQUIRE(in.roads.ways.size() == 8);
  const std::vector<Direction> expected = {Direction::kForward, Direction::kBackward, Direction::kForward,
                                           Direction::kBoth,    Direction::kForward,  Direction::kForward,
                                           Direction::kForward, Direction::kBoth};
  for (size_t i = 0; i < expected.size(); ++i) {
    INFO("way " << i);
    CHECK(in.roads.ways[i].direction == expected[i]);
  }
}

TEST_CASE("OSM import: maxspeed forms become speeds; bad ones are reported", "[osm]") {
  const Imported in = Import("paper", [](osmium::memory::Buffer& b) {
    osmium::builder::add_way(b, _id(1), _nodes({1, 2}), _tag("highway", "primary"), _tag("maxspeed", "70"));
    osmium::builder::add_way(b, _id(2), _nodes({2, 3}), _tag("highway", "primary"), _tag("maxspeed", "30 mph"));
    osmium::builder::add_way(b, _id(3), _nodes({3, 4}), _tag("highway", "primary"), _tag("maxspeed", "DE:urban"));
    osmium::builder::add_way(b, _id(4), _nodes({4, 5}), _tag("highway", "motorway"), _tag("maxspeed", "none"));
    osmium::builder::add_way(b, _id(5), _nodes({5, 6}), _tag("highway", "primary"), _tag("maxspeed", "nan"));
    osmium::builder::add_way(b, _id(6), _nodes({6, 7}), _tag("highway", "primary"));
    osmium::builder::add_way(b, _id(7), _nodes({7, 8}), _tag("highway", "secondary"), _tag("maxspeed", "DE:rural"));
    osmium::builder::add_way(b, _id(8), _nodes({8, 9}), _tag("highway", "motorway"), _tag("maxspeed", "signals"));
  });
  REQUIRE(in.roads.ways.size() == 8);
  const std::vector<double> expected = {70, 48.28032, 50, 130, 80, 80, 100, 130};
  for (size_t i = 0; i < expected.size(); ++i) {
    INFO("way " << i);
    CHECK(in.roads.ways[i].speed_kmh == Approx(expected[i]));
  }
  REQUIRE(in.roads.issues.count() == 1);
  CHECK(in.roads.issues.first_messages()[0].find("way 5") != std::string::npos);
}

TEST_CASE("OSM import: maxspeed:forward/backward split a two-way road", "[osm]") {
  const Imported in = Import("paper", [](osmium::memory::Buffer& b) {
    osmium::builder::add_way(b, _id(1), _nodes({1, 2, 3}), _tag("highway", "primary"), _tag("maxspeed", "100"),
                             _tag("maxspeed:backward", "70"));
  });
  REQUIRE(in.roads.ways.size() == 2);
  CHECK(in.roads.ways[0].direction == Direction::kForward);
  CHECK(in.roads.ways[0].speed_kmh == Approx(100));
  CHECK(in.roads.ways[1].direction == Direction::kBackward);
  CHECK(in.roads.ways[1].speed_kmh == Approx(70));
  CHECK(in.roads.ways_read - in.roads.ways_skipped == 1);
}

TEST_CASE("OSM import: ways share nodes by OSM id; missing locations are dropped", "[osm]") {
  const Imported in = Import("paper", [](osmium::memory::Buffer& b) {
    osmium::builder::add_way(b, _id(1), _nodes({1, 2, 3}), _tag("highway", "primary"));
    osmium::builder::add_way(b, _id(2), _nodes({3, 4, 999}), _tag("highway", "primary"));  // 999 absent
    osmium::builder::add_way(b, _id(3), _nodes({5, 998}), _tag("highway", "primary"));     // < 2 nodes left
  });
  REQUIRE(in.roads.ways.size() == 2);
  CHECK(in.roads.node_coords.size() == 4);
  CHECK(in.roads.way_nodes[2] == in.roads.way_nodes[3]);  // node 3 is shared
  CHECK(in.roads.ways[1].node_count == 2);
  CHECK(in.roads.ways_skipped == 1);
}

TEST_CASE("OSM import: charging stations from nodes and ways", "[osm]") {
  const Imported in = Import("paper", [](osmium::memory::Buffer& b) {
    osmium::builder::add_node(b, _id(50), _location(8.5, 49.5), _tag("amenity", "charging_station"),
                              _tag("capacity", "4"), _tag("socket:type2_combo:output", "150 kW"),
                              _tag("socket:type2:output", "22 kW"), _tag("name", "Rastplatz"));
    osmium::builder::add_way(b, _id(60), _nodes({1, 2, 3}), _tag("amenity", "charging_station"),
                             _tag("socket:chademo:output", "50000 W"), _tag("operator", "EnBW"));
    osmium::builder::add_node(b, _id(51), _location(8.6, 49.5), _tag("amenity", "charging_station"),
                              _tag("capacity", "many"));
  });
  REQUIRE(in.stations.stations.size() == 3);
  const StationInput& node_station = in.stations.stations[0];
  CHECK(node_station.source_id == "osm:n50");
  CHECK(node_station.points == 4);
  CHECK(node_station.max_kw == Approx(150));
  CHECK(node_station.name == "Rastplatz");
  CHECK(node_station.position.lat == Approx(49.5));
  const StationInput& way_station = in.stations.stations[1];
  CHECK(way_station.source_id == "osm:w60");
  CHECK(way_station.max_kw == Approx(50));
  CHECK(way_station.position.lon == Approx(8.002));  // centroid of nodes 1..3
  CHECK(way_station.name == "EnBW");
  CHECK(in.stations.issues.count() == 1);  // capacity "many"
}

TEST_CASE("OSM import: socket power values", "[osm]") {
  CHECK(ParseOsmPowerKw("50 kW") == Approx(50));
  CHECK(ParseOsmPowerKw("22kW") == Approx(22));
  CHECK(ParseOsmPowerKw("11000 W") == Approx(11));
  CHECK(ParseOsmPowerKw("150") == Approx(150));
  CHECK(ParseOsmPowerKw("3700") == Approx(3.7));
  CHECK(ParseOsmPowerKw("0.35 MW") == Approx(350));
  CHECK(ParseOsmPowerKw("fast") == 0);
  CHECK(ParseOsmPowerKw("nan") == 0);
}

TEST_CASE("OSM import: a missing or broken file is a clear error", "[osm]") {
  RoadInput roads;
  const Profile profile = *BuiltinProfile("paper");
  OsmImporter importer(profile, &roads);
  absl::Status missing = importer.ImportFile("/nonexistent/map.osm.pbf");
  CHECK(missing.code() == absl::StatusCode::kNotFound);
  const std::string broken = std::string(EVR_SOURCE_DIR) + "/tests/data/broken.osm.pbf";
  absl::Status bad = importer.ImportFile(broken);
  CHECK(bad.code() == absl::StatusCode::kInvalidArgument);
  CHECK(std::string(bad.message()).find("broken.osm.pbf") != std::string::npos);
}

}  // namespace
}  // namespace evr
