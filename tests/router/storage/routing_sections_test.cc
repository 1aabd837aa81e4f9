// Data sets whose checksums are valid but whose indices are not are refused at load, with the
// section named (the two cases: a tree's label offset, a Pareto CH arc's network arc).
#include "router/storage/routing_sections.h"

#include <filesystem>
#include <functional>
#include <string>

#include <catch2/catch.hpp>

#include "router/network/metric.h"
#include "router/precompute/ch_build.h"
#include "router/precompute/pareto_ch_build.h"
#include "router/precompute/station_trees_build.h"
#include "router/storage/network_io.h"
#include "tests/map_fixtures.h"

namespace evr {
namespace {

struct Parts {
  RoadNetwork network;
  ChData ch;
  ParetoChData pch;
  StationTreesData trees;
};

Parts MakeParts() {
  Parts p{testing::RandomNetwork(12, 12, 6), {}, {}, {}};
  const RoadNetworkView n = View(p.network);
  p.ch = BuildContractionHierarchy(n.node_count(), n.ComputeTails(), n.head, ArcWeights(n, Metric::kTime));
  p.pch = BuildParetoCh(n);
  p.trees = BuildStationTrees(View(p.pch), n.station_node, 100'000'000, 1);
  return p;
}

// Writes the parts as a data set and loads it back: the load's status.
absl::Status WriteAndLoad(const Parts& p) {
  const std::string path = (std::filesystem::temp_directory_path() / "evr_routing_sections_test.evr").string();
  DataSetWriter writer;
  AddNetworkSections(p.network, &writer);
  writer.Add("network.speed_levels", std::vector<float>{0});
  AddChSections(p.ch, "ch.time", &writer);
  AddChSections(p.ch, "ch.energy", &writer);
  AddParetoChSections(p.pch, "pch.0", &writer);
  AddStationTreesSections(p.trees, "trees.0", &writer);
  if (absl::Status s = writer.Write(path); !s.ok()) return s;
  absl::StatusOr<DataSet> ds = DataSet::Open(path);
  std::filesystem::remove(path);
  if (!ds.ok()) return ds.status();
  return LoadRoutingData(*ds).status();
}

void CheckRefused(const std::function<void(Parts&)>& corrupt, const std::string& section) {
  Parts p = MakeParts();
  REQUIRE(WriteAndLoad(p).ok());
  corrupt(p);
  const absl::Status s = WriteAndLoad(p);
  CHECK(s.code() == absl::StatusCode::kDataLoss);
  CHECK(std::string(s.message()).find(section) != std::string::npos);
}

TEST_CASE("Routing sections: a tree's label offset out of range is refused, naming the trees", "[storage]") {
  CheckRefused([](Parts& p) { p.trees.first_label[p.trees.first_label.size() / 2] = 0xBF800000; }, "trees.0");
}

TEST_CASE("Routing sections: a tree's parent or CH arc out of range is refused", "[storage]") {
  CheckRefused([](Parts& p) { p.trees.parent[p.trees.parent.size() / 2] = 0x7fffffff; }, "trees.0");
  CheckRefused([](Parts& p) { p.trees.arc[p.trees.arc.size() / 2] = 0x7fffffff; }, "trees.0");
  CheckRefused([](Parts& p) { p.trees.node_rank[p.trees.node_rank.size() / 2] = 0x7fffffff; }, "trees.0");
}

TEST_CASE("Routing sections: a Pareto CH arc naming no network arc is refused, naming the CH", "[storage]") {
  CheckRefused(
      [](Parts& p) {
        for (size_t i = 0; i < p.pch.unpack_first.size(); ++i) {
          if (p.pch.unpack_second[i] == kNoParetoArc) {
            p.pch.unpack_first[i] = 0xFFFFFFFF;
            return;
          }
        }
        FAIL("no original arc in the Pareto CH");
      },
      "pch.0");
  CheckRefused(
      [](Parts& p) {
        for (size_t i = 0; i < p.pch.unpack_first.size(); ++i) {
          if (p.pch.unpack_second[i] == kNoParetoArc) p.pch.unpack_alternative[i] = 0xFFFFFFF0;
        }
      },
      "pch.0");
}

}  // namespace
}  // namespace evr
