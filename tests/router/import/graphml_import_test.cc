#include "router/import/graphml_import.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include <catch2/catch.hpp>

#include "router/import/profile.h"
#include "router/import/road_input.h"
#include "tests/test_data.h"

namespace evr {
namespace {

Profile Builtin(const char* name) {
  absl::StatusOr<Profile> p = BuiltinProfile(name);
  REQUIRE(p.ok());
  return *p;
}

std::vector<uint32_t> WayNodes(const RoadInput& in, size_t way) {
  const RoadInput::Way& w = in.ways[way];
  return {in.way_nodes.begin() + w.first_node, in.way_nodes.begin() + w.first_node + w.node_count};
}

bool Contains(const absl::Status& s, const std::string& part) {
  return std::string(s.message().data(), s.message().size()).find(part) != std::string::npos;
}

// OSMnx writes a MultiDiGraph: every drivable direction is an edge of its own.
//
//   1 (13.00 52.00) --primary, curved via (13.05 52.02)--> 2 (13.10 52.00)
//   2 --residential (excluded by "paper")--> 3 (13.10 52.10)
//   3 --motorway, no length--> 1
constexpr char kOsmnx[] = R"(<?xml version='1.0' encoding='utf-8'?>
<graphml xmlns="http://graphml.graphdrawing.org/xmlns">
  <key id="d4" for="node" attr.name="y" attr.type="string" />
  <key id="d5" for="node" attr.name="x" attr.type="string" />
  <key id="d10" for="edge" attr.name="highway" attr.type="string" />
  <key id="d11" for="edge" attr.name="maxspeed" attr.type="string" />
  <key id="d12" for="edge" attr.name="oneway" attr.type="string" />
  <key id="d14" for="edge" attr.name="length" attr.type="string" />
  <key id="d15" for="edge" attr.name="geometry" attr.type="string" />
  <key id="d16" for="edge" attr.name="name" attr.type="string" />
  <graph edgedefault="directed">
    <node id="1"><data key="d4">52.0</data><data key="d5">13.0</data></node>
    <node id="2"><data key="d4">52.0</data><data key="d5">13.1</data></node>
    <node id="3"><data key="d4">52.1</data><data key="d5">13.1</data></node>
    <edge source="1" target="2" id="0">
      <data key="d10">['primary', 'secondary']</data>
      <data key="d11">['70', '50']</data>
      <data key="d12">False</data>
      <data key="d14">1&#50;34.5</data>
      <data key="d15">LINESTRING (13.0 52.0, 13.05 52.02, 13.1 52.0)</data>
      <data key="d16">Stra&#223;e</data>
    </edge>
    <edge source="2" target="3" id="0">
      <data key="d10">residential</data>
      <data key="d14">11119.5</data>
    </edge>
    <edge source="3" target="1" id="0">
      <data key="d10">motorway</data>
      <data key="d11">none</data>
    </edge>
  </graph>
</graphml>
)";

void CheckOsmnx(const RoadInput& in) {
  CHECK(in.ways_read == 3);
  CHECK(in.ways_skipped == 1);
  REQUIRE(in.ways.size() == 2);
  REQUIRE(in.node_coords.size() == 4);  // three nodes plus the geometry's interior point
  const RoadInput::Way& curved = in.ways[0];
  CHECK(curved.road_class == RoadClass::kPrimary);  // first of the highway list
  CHECK(curved.direction == Direction::kForward);   // directed graph: oneway=False is irrelevant
  CHECK(curved.speed_kmh == 50);                    // lowest of the maxspeed list
  CHECK(curved.length_m == 1234.5);                 // text split by a character reference
  REQUIRE(WayNodes(in, 0) == std::vector<uint32_t>{0, 3, 1});
  CHECK(in.node_coords[3].lat == Approx(52.02));
  CHECK(in.node_coords[3].lon == Approx(13.05));
  const RoadInput::Way& motorway = in.ways[1];
  CHECK(motorway.road_class == RoadClass::kMotorway);
  CHECK(motorway.speed_kmh == 130);  // "none": the class cap
  CHECK(std::isnan(motorway.length_m));
  CHECK(WayNodes(in, 1) == std::vector<uint32_t>{2, 0});
  CHECK(in.issues.count() == 0);
}

TEST_CASE("GraphML: OSMnx style with lists, geometry and metres", "[graphml]") {
  RoadInput in;
  REQUIRE(ImportGraphMlText(kOsmnx, Builtin("paper"), &in).ok());
  CheckOsmnx(in);
}

TEST_CASE("GraphML: file import equals text import; missing file is NotFound", "[graphml]") {
  const std::filesystem::path path = testing::TempPath("evr_graphml_import_test.graphml");
  std::ofstream(path) << kOsmnx;
  RoadInput in;
  const absl::Status s = ImportGraphMlFile(path.string(), Builtin("paper"), &in);
  std::filesystem::remove(path);
  REQUIRE(s.ok());
  CheckOsmnx(in);

  const absl::Status missing = ImportGraphMlFile("/nonexistent/x.graphml", Builtin("paper"), &in);
  CHECK(missing.code() == absl::StatusCode::kNotFound);
  CHECK(Contains(missing, "/nonexistent/x.graphml"));
  // A directory opens but cannot be read.
  CHECK(!ImportGraphMlFile(std::filesystem::temp_directory_path().string(), Builtin("paper"), &in).ok());
}

TEST_CASE("GraphML: ETISplus style with position_x/y and distance in km", "[graphml]") {
  constexpr char kXml[] = R"(<graphml xmlns="http://graphml.graphdrawing.org/xmlns">
  <key id="d2" for="edge" attr.name="distance" attr.type="double" />
  <key id="d1" for="node" attr.name="position_y" attr.type="double" />
  <key id="d0" for="node" attr.name="position_x" attr.type="double" />
  <graph edgedefault="directed">
    <node id="a"><data key="d0">7.0</data><data key="d1">49.2</data></node>
    <node id="b"><data key="d0">7.1</data><data key="d1">49.1</data></node>
    <edge source="a" target="b"><data key="d2">12.5</data></edge>
    <edge source="b" target="a"><data key="d2">12.5</data></edge>
  </graph>
</graphml>)";
  RoadInput in;
  in.AddNode({1, 1});  // the import appends
  REQUIRE(ImportGraphMlText(kXml, Builtin("autobahn"), &in).ok());
  REQUIRE(in.ways.size() == 2);
  for (const RoadInput::Way& w : in.ways) {
    CHECK(w.road_class == RoadClass::kMotorway);  // no highway: the profile's default class
    CHECK(w.direction == Direction::kForward);
    CHECK(w.length_m == 12500);
    CHECK(w.speed_kmh == 130);
  }
  CHECK(WayNodes(in, 0) == std::vector<uint32_t>{1, 2});
  CHECK(in.node_coords[1].lon == 7.0);
  CHECK(in.node_coords[1].lat == 49.2);
}

TEST_CASE("GraphML: undirected graph follows oneway", "[graphml]") {
  constexpr char kXml[] = R"(<graphml>
  <key id="x" for="node" attr.name="x"/><key id="y" for="node" attr.name="y"/>
  <key id="o" for="edge" attr.name="oneway"/>
  <graph edgedefault="undirected">
    <node id="1"><data key="x">8.0</data><data key="y">50.0</data></node>
    <node id="2"><data key="x">8.1</data><data key="y">50.0</data></node>
    <edge source="1" target="2"><data key="o">True</data></edge>
    <edge source="1" target="2"><data key="o">-1</data></edge>
    <edge source="1" target="2"><data key="o">no</data></edge>
    <edge source="1" target="2"/>
    <edge source="1" target="2"><data key="o">maybe</data></edge>
    <edge source="1" target="2" directed="true"/>
  </graph>
</graphml>)";
  RoadInput in;
  REQUIRE(ImportGraphMlText(kXml, Builtin("paper"), &in).ok());
  REQUIRE(in.ways.size() == 6);
  CHECK(in.ways[0].direction == Direction::kForward);
  CHECK(in.ways[1].direction == Direction::kBackward);
  CHECK(in.ways[2].direction == Direction::kBoth);
  CHECK(in.ways[3].direction == Direction::kBoth);
  CHECK(in.ways[4].direction == Direction::kBoth);     // not understood: an issue, two-way
  CHECK(in.ways[5].direction == Direction::kForward);  // the edge's own directed attribute
  REQUIRE(in.issues.count() == 1);
  CHECK(in.issues.first_messages()[0].find("line 11") != std::string::npos);
  CHECK(in.issues.first_messages()[0].find("maybe") != std::string::npos);
}

constexpr char kHighwayHead[] = R"(<graphml>
  <key id="x" for="node" attr.name="x"/><key id="y" for="node" attr.name="y"/>
  <key id="h" for="edge" attr.name="highway"/><key id="m" for="edge" attr.name="maxspeed"/>
  <key id="l" for="edge" attr.name="length"/>
  <graph edgedefault="directed">
    <node id="1"><data key="x">8.0</data><data key="y">50.0</data></node>
    <node id="2"><data key="x">8.1</data><data key="y">50.0</data></node>
)";

TEST_CASE("GraphML: excluded and unknown classes are skipped and counted", "[graphml]") {
  const std::string xml = std::string(kHighwayHead) + R"(
    <edge source="1" target="2"><data key="h">residential</data></edge>
    <edge source="1" target="2"><data key="h">footway</data></edge>
    <edge source="1" target="2"><data key="h">secondary</data></edge>
  </graph></graphml>)";
  RoadInput in;
  REQUIRE(ImportGraphMlText(xml, Builtin("paper"), &in).ok());
  CHECK(in.ways_read == 3);
  CHECK(in.ways_skipped == 2);
  REQUIRE(in.ways.size() == 1);
  CHECK(in.ways[0].road_class == RoadClass::kSecondary);

  RoadInput car;
  REQUIRE(ImportGraphMlText(xml, Builtin("car"), &car).ok());
  CHECK(car.ways.size() == 2);

  const std::string none_left = std::string(kHighwayHead) + R"(
    <edge source="1" target="2"><data key="h">residential</data></edge>
  </graph></graphml>)";
  RoadInput empty;
  const absl::Status s = ImportGraphMlText(none_left, Builtin("paper"), &empty);
  CHECK(s.code() == absl::StatusCode::kInvalidArgument);
  CHECK(Contains(s, "after filtering"));
}

TEST_CASE("GraphML: bad values of an edge become issues, not silent values", "[graphml]") {
  const std::string xml = std::string(kHighwayHead) + R"(
    <edge source="1" target="2"><data key="h">primary</data><data key="m">fast</data></edge>
    <edge source="1" target="2"><data key="h">primary</data><data key="l">nan</data></edge>
    <edge source="1" target="2"><data key="h">primary</data><data key="l">-5</data></edge>
    <edge source="1" target="1"><data key="h">primary</data></edge>
    <edge source="1" target="2"><data key="m">['fast', '90']</data></edge>
  </graph></graphml>)";
  RoadInput in;
  REQUIRE(ImportGraphMlText(xml, Builtin("paper"), &in).ok());
  CHECK(in.ways_read == 5);
  CHECK(in.ways_skipped == 1);  // the self-loop
  REQUIRE(in.ways.size() == 4);
  CHECK(in.ways[0].speed_kmh == 80);  // invalid maxspeed: the primary default
  CHECK(std::isnan(in.ways[1].length_m));
  CHECK(std::isnan(in.ways[2].length_m));
  CHECK(in.ways[3].speed_kmh == 90);  // the parseable item of the list
  REQUIRE(in.issues.count() == 4);
  const std::vector<std::string>& m = in.issues.first_messages();
  CHECK(m[0].find("line 9") != std::string::npos);
  CHECK(m[0].find("fast") != std::string::npos);
  CHECK(m[1].find("line 10") != std::string::npos);
  CHECK(m[2].find("line 11") != std::string::npos);
  CHECK(m[3].find("line 12") != std::string::npos);
  CHECK(m[3].find("self-loop") != std::string::npos);
}

TEST_CASE("GraphML: malformed XML names the line", "[graphml]") {
  constexpr char kXml[] = R"(<graphml>
  <key id="x" for="node" attr.name="x"/><key id="y" for="node" attr.name="y"/>
  <graph edgedefault="directed">
    <node id="1"><data key="x">8.0</data><data key="y">50.0</data>
  </graph>
</graphml>)";
  RoadInput in;
  in.AddNode({1, 1});
  const absl::Status s = ImportGraphMlText(kXml, Builtin("paper"), &in);
  CHECK(s.code() == absl::StatusCode::kInvalidArgument);
  CHECK(Contains(s, "line 5"));
  CHECK(Contains(s, "XML"));
  CHECK(in.node_coords.size() == 1);  // a failed import takes back what it added

  CHECK(ImportGraphMlText("", Builtin("paper"), &in).code() == absl::StatusCode::kInvalidArgument);
}

TEST_CASE("GraphML: nodes without coordinates are errors", "[graphml]") {
  const std::string missing_y = R"(<graphml>
  <key id="x" for="node" attr.name="x"/><key id="y" for="node" attr.name="y"/>
  <graph edgedefault="directed">
    <node id="n17"><data key="x">8.0</data></node>
  </graph></graphml>)";
  RoadInput in;
  absl::Status s = ImportGraphMlText(missing_y, Builtin("paper"), &in);
  CHECK(s.code() == absl::StatusCode::kInvalidArgument);
  CHECK(Contains(s, "n17"));
  CHECK(Contains(s, "line 4"));

  const std::string no_keys = R"(<graphml>
  <key id="d0" for="node" attr.name="lon"/>
  <graph edgedefault="directed"><node id="1"><data key="d0">8.0</data></node></graph>
</graphml>)";
  s = ImportGraphMlText(no_keys, Builtin("paper"), &in);
  CHECK(s.code() == absl::StatusCode::kInvalidArgument);
  CHECK(Contains(s, "coordinate keys"));
}

TEST_CASE("GraphML: NaN or out-of-range coordinates are errors", "[graphml]") {
  for (const char* bad : {"nan", "inf", "abc", "200", ""}) {
    const std::string xml = std::string(R"(<graphml>
  <key id="x" for="node" attr.name="x"/><key id="y" for="node" attr.name="y"/>
  <graph edgedefault="directed">
    <node id="bad1"><data key="x">)") +
                            bad + R"(</data><data key="y">50</data></node>
  </graph></graphml>)";
    RoadInput in;
    const absl::Status s = ImportGraphMlText(xml, Builtin("paper"), &in);
    INFO(bad << ": " << s.ToString());
    CHECK(s.code() == absl::StatusCode::kInvalidArgument);
    CHECK(Contains(s, "bad1"));
  }
}

TEST_CASE("GraphML: edge naming an unknown node is an error; forward references are fine", "[graphml]") {
  const std::string unknown = std::string(kHighwayHead) + R"(
    <edge source="1" target="99"><data key="h">primary</data></edge>
  </graph></graphml>)";
  RoadInput in;
  const absl::Status s = ImportGraphMlText(unknown, Builtin("paper"), &in);
  CHECK(s.code() == absl::StatusCode::kInvalidArgument);
  CHECK(Contains(s, "'99'"));
  CHECK(Contains(s, "line 9"));
  CHECK(in.node_coords.empty());

  constexpr char kEdgeFirst[] = R"(<graphml>
  <key id="x" for="node" attr.name="x"/><key id="y" for="node" attr.name="y"/>
  <graph edgedefault="directed">
    <edge source="1" target="2"/>
    <node id="1"><data key="x">8.0</data><data key="y">50.0</data></node>
    <node id="2"><data key="x">8.1</data><data key="y">50.0</data></node>
  </graph></graphml>)";
  REQUIRE(ImportGraphMlText(kEdgeFirst, Builtin("paper"), &in).ok());
  CHECK(WayNodes(in, 0) == std::vector<uint32_t>{0, 1});
}

TEST_CASE("GraphML: the ETISplus Germany motorway graph", "[graphml][data]") {
  EVR_REQUIRE_DATA_FILE(path, "roads/de-etisplus-impact-graph.graphml");
  RoadInput in;
  const absl::Status s = ImportGraphMlFile(path, Builtin("autobahn"), &in);
  INFO(s.ToString());
  REQUIRE(s.ok());
  // Counted independently with Python's xml.etree: 419 <node>, 1,090 <edge>, every node used by
  // an edge, no self-loops, each edge's reverse present, and the "distance" values (km) summing
  // to 28,237.154 km, i.e. 14,118.6 km of motorway in each direction.
  CHECK(in.node_coords.size() == 419);
  std::set<uint32_t> used(in.way_nodes.begin(), in.way_nodes.end());
  CHECK(used.size() == 419);
  CHECK(in.ways_read == 1090);
  CHECK(in.ways_skipped == 0);
  CHECK(in.ways.size() == 1090);
  CHECK(in.issues.count() == 0);
  double total_m = 0;
  for (const RoadInput::Way& w : in.ways) {
    CHECK(w.direction == Direction::kForward);
    CHECK(w.road_class == RoadClass::kMotorway);
    CHECK(w.node_count == 2);
    total_m += w.length_m;
  }
  CHECK(total_m / 1000 == Approx(28237.154).margin(2));
}

}  // namespace
}  // namespace evr
