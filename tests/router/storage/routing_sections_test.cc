// Data sets whose checksums are valid but whose indices are not are refused at load, with the
// section named (the two cases: a tree's label offset, a Pareto CH arc's network arc; then
// one index of every other section: offsets, parent loops, ids beyond their counts).
#include "router/storage/routing_sections.h"

#include <filesystem>
#include <functional>
#include <string>

#include <catch2/catch.hpp>

#include "router/network/metric.h"
#include "router/precompute/ch_build.h"
#include "router/precompute/pareto_ch_build.h"
#include "router/precompute/station_pairs_build.h"
#include "router/precompute/station_table_build.h"
#include "router/precompute/station_trees_build.h"
#include "router/storage/network_io.h"
#include "tests/map_fixtures.h"
#include "tests/test_data.h"

namespace evr {
namespace {

struct Parts {
  RoadNetwork network;
  ChData ch;
  ParetoChData pch;
  StationTreesData trees;
  StationTableData table;
  StationPairsData pairs;
};

Parts MakeParts() {
  Parts p{testing::RandomNetwork(12, 12, 6), {}, {}, {}, {}, {}};
  const RoadNetworkView n = View(p.network);
  p.ch = BuildContractionHierarchy(n.node_count(), n.ComputeTails(), n.head, ArcWeights(n, Metric::kTime));
  p.pch = BuildParetoCh(n);
  p.trees = BuildStationTrees(View(p.pch), n.station_node, 100'000'000, 1);
  const StationTreesView levels[] = {View(p.trees)};
  p.table = BuildStationTable(levels, 1);
  const float level_caps[] = {0};
  p.pairs = BuildStationPairs(n, level_caps, 100'000'000, 1);
  return p;
}

// Writes the parts as a data set and loads it back: the load's status.
absl::Status WriteAndLoad(const Parts& p) {
  const std::string path = testing::TempPath("evr_routing_sections_test.evr");
  DataSetWriter writer;
  AddNetworkSections(p.network, &writer);
  writer.Add("network.speed_levels", std::vector<float>{0});
  AddChSections(p.ch, "ch.time", &writer);
  AddChSections(p.ch, "ch.energy", &writer);
  AddParetoChSections(p.pch, "pch.0", &writer);
  AddStationTreesSections(p.trees, "trees.0", &writer);
  AddStationTableSections(p.table, &writer);
  AddStationPairsSections(p.pairs, &writer);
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

// The middle one of a CSR offset array set past its end: every later row would start there.
void BreakOffsets(auto& first) { first[first.size() / 2] = 0x7fffffff; }

TEST_CASE("Routing sections: offsets that fall are refused, naming the section", "[storage]") {
  CheckRefused([](Parts& p) { BreakOffsets(p.ch.first_up); }, "ch.time");
  CheckRefused([](Parts& p) { BreakOffsets(p.ch.first_down); }, "ch.time");
  CheckRefused([](Parts& p) { BreakOffsets(p.pch.first_up); }, "pch.0");
  CheckRefused([](Parts& p) { BreakOffsets(p.pch.first_down); }, "pch.0");
  CheckRefused([](Parts& p) { BreakOffsets(p.pch.first_core); }, "pch.0");
  CheckRefused([](Parts& p) { BreakOffsets(p.trees.first_node); }, "trees.0");
  CheckRefused([](Parts& p) { BreakOffsets(p.trees.first_cost); }, "trees.0");
  CheckRefused([](Parts& p) { BreakOffsets(p.table.first_pair); }, "table.");
  CheckRefused([](Parts& p) { BreakOffsets(p.table.first_byte); }, "table.");
  CheckRefused([](Parts& p) { BreakOffsets(p.pairs.first_pair); }, "pairs.");
  CheckRefused([](Parts& p) { BreakOffsets(p.pairs.first_byte); }, "pairs.");
}

TEST_CASE("Routing sections: a tree whose parents loop is refused", "[storage]") {
  // Parents in range but in a cycle: unpacking a path from such a label would never end.
  CheckRefused(
      [](Parts& p) {
        const StationTreesData& t = p.trees;
        for (size_t tree = 0; tree + 1 < t.first_cost.size(); ++tree) {
          const uint32_t c0 = t.first_cost[tree];
          for (uint32_t c = c0; c < t.first_cost[tree + 1]; ++c) {
            if (t.parent[c] == kNoParetoArc) continue;
            // The label's parent now points back at the label: parent -> label -> parent.
            p.trees.parent[c0 + t.parent[c]] = c - c0;
            return;
          }
        }
        FAIL("no tree with a label below its root");
      },
      "trees.0");
  CheckRefused(
      [](Parts& p) {
        // The last label its own parent.
        const uint32_t c0 = p.trees.first_cost[p.trees.first_cost.size() - 2];
        p.trees.parent.back() = static_cast<uint32_t>(p.trees.parent.size() - 1 - c0);
      },
      "trees.0");
}

TEST_CASE("Routing sections: table and pair targets beyond the stations are refused", "[storage]") {
  CheckRefused([](Parts& p) { p.table.pair_target[p.table.pair_target.size() / 2] = 0x7fffffff; }, "table.");
  CheckRefused([](Parts& p) { p.pairs.pair_target[p.pairs.pair_target.size() / 2] = 0x7fffffff; }, "pairs.");
}

}  // namespace
}  // namespace evr
