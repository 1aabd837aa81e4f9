#include "router/prepare/prepare.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "catch2/catch.hpp"
#include "router/storage/dataset.h"
#include "router/storage/routing_sections.h"
#include "tests/test_data.h"

namespace evr {
namespace {

// A two-way triangle of primary roads near (49, 8) and one station beside its first node.
constexpr char kTriangle[] = R"(<graphml>
  <key id="x" for="node" attr.name="x"/><key id="y" for="node" attr.name="y"/>
  <key id="h" for="edge" attr.name="highway"/>
  <graph edgedefault="undirected">
    <node id="1"><data key="x">8.0</data><data key="y">49.0</data></node>
    <node id="2"><data key="x">8.1</data><data key="y">49.0</data></node>
    <node id="3"><data key="x">8.05</data><data key="y">49.1</data></node>
    <edge source="1" target="2"><data key="h">primary</data></edge>
    <edge source="2" target="3"><data key="h">primary</data></edge>
    <edge source="3" target="1"><data key="h">primary</data></edge>
  </graph>
</graphml>)";

const std::string& WriteFile(const testing::ScopedTempPath& file, const std::string& text) {
  std::ofstream(file.path()) << text;
  return file.path();
}

TEST_CASE("PrepareDataSet writes a data set the router can load, and logs what it did", "[prepare]") {
  const testing::ScopedTempPath roads("evr_prepare_test.graphml"), stations("evr_prepare_test.csv"),
      out("evr_prepare_test.evr");
  PrepareOptions o;
  o.roads = {WriteFile(roads, kTriangle)};
  o.stations = {WriteFile(stations, "id,name,lat,lon,points,kw\nnear,Near,49.001,8.0,4,150\n")};
  o.out = out.path();
  o.version = "test";
  std::vector<std::string> info, warnings;
  const PrepareLog log = [&](bool warning, const std::string& m) { (warning ? warnings : info).push_back(m); };
  REQUIRE(PrepareDataSet(o, log).ok());
  CHECK(warnings.empty());
  CHECK(std::find_if(info.begin(), info.end(),
                     [](const std::string& m) { return m.find("road ways kept") != m.npos; }) != info.end());

  absl::StatusOr<DataSet> ds = DataSet::Open(o.out);
  REQUIRE(ds.ok());
  absl::StatusOr<RoutingData> data = LoadRoutingData(*ds);
  REQUIRE(data.ok());
  CHECK(data->network.node_count() >= 3);
  CHECK(data->network.station_count() == 1);
  absl::StatusOr<absl::string_view> meta = ds->GetText("meta");
  REQUIRE(meta.ok());
  CHECK(meta->find("created by: evr-prepare test") != absl::string_view::npos);
}

TEST_CASE("PrepareDataSet names the file it cannot read and writes nothing", "[prepare]") {
  const testing::ScopedTempPath out("evr_prepare_missing.evr"), text("evr_prepare_test.txt");
  PrepareOptions o;
  o.roads = {"/nonexistent/roads.graphml"};
  o.out = out.path();
  const absl::Status s = PrepareDataSet(o);
  CHECK(s.code() == absl::StatusCode::kNotFound);
  CHECK(std::string(s.message()).find("/nonexistent/roads.graphml") != std::string::npos);
  CHECK(!std::filesystem::exists(o.out));

  o.roads = {WriteFile(text, "not roads")};
  const absl::Status format = PrepareDataSet(o);
  CHECK(format.code() == absl::StatusCode::kInvalidArgument);
  CHECK(std::string(format.message()).find("unknown road file format") != std::string::npos);
}

}  // namespace
}  // namespace evr
