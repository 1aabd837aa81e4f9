#include "router/storage/dataset.h"

#include <cstdio>
#include <filesystem>
#include <fstream>

#include <catch2/catch.hpp>

#include "router/build/network_build.h"
#include "router/storage/network_io.h"
#include "tests/test_data.h"

namespace evr {
namespace {

std::string TempPath(const std::string& name) { return testing::TempPath("evr_dataset_test_" + name); }

RoadNetwork SmallNetwork() {
  //   a <-> b <-> c, with a station next to b; autobahn profile for alternatives
  RoadInput in;
  const uint32_t a = in.AddNode({49.0, 8.0}), b = in.AddNode({49.0, 8.1}), c = in.AddNode({49.1, 8.1});
  in.AddWay({a, b}, RoadClass::kMotorway, Direction::kBoth, 130);
  in.AddWay({b, c}, RoadClass::kPrimary, Direction::kBoth, 80);
  StationInput s{"bnetza:7", "Station B", "Op", {49.001, 8.1}, 4, 150};
  PaperEnergyModel energy;
  absl::StatusOr<RoadNetwork> n = BuildNetwork(in, {s}, *BuiltinProfile("autobahn"), energy, {}, nullptr);
  REQUIRE(n.ok());
  return *std::move(n);
}

void WriteNetwork(const RoadNetwork& n, const std::string& path, uint64_t fingerprint = 0x1234) {
  DataSetWriter w;
  w.set_fingerprint(fingerprint);
  w.AddText("meta", "hello\n");
  AddNetworkSections(n, &w);
  REQUIRE(w.Write(path).ok());
}

template <typename A, typename B>
bool SameElements(const A& a, const B& b) {
  return std::equal(a.begin(), a.end(), b.begin(), b.end());
}

TEST_CASE("Data set: write then load gives the same network", "[dataset]") {
  const RoadNetwork n = SmallNetwork();
  const std::string path = TempPath("roundtrip.evr");
  WriteNetwork(n, path);
  absl::StatusOr<DataSet> ds = DataSet::Open(path);
  REQUIRE(ds.ok());
  CHECK(ds->fingerprint() == 0x1234);
  CHECK(ds->version() == kDataSetFormatVersion);
  CHECK(*ds->GetText("meta") == "hello\n");
  absl::StatusOr<RoadNetworkView> v = NetworkFromDataSet(*ds);
  REQUIRE(v.ok());
  const RoadNetworkView o = View(n);
  CHECK(SameElements(v->first_out, o.first_out));
  CHECK(SameElements(v->head, o.head));
  CHECK(SameElements(v->length_m, o.length_m));
  CHECK(SameElements(v->time_ms, o.time_ms));
  CHECK(SameElements(v->energy_mwh, o.energy_mwh));
  CHECK(SameElements(v->road_class, o.road_class));
  CHECK(SameElements(v->alternative_time_ms, o.alternative_time_ms));
  CHECK(SameElements(v->alternative_energy_mwh, o.alternative_energy_mwh));
  CHECK(SameElements(v->node_coord, o.node_coord));
  CHECK(SameElements(v->geometry, o.geometry));
  CHECK(SameElements(v->station_node, o.station_node));
  REQUIRE(v->station_count() == 1);
  CHECK(v->station_name[0] == "Station B");
  CHECK(v->station_source_id[0] == "bnetza:7");
  CHECK(v->station_points[0] == 4);
  CHECK(v->alternative_time_ms.size() > v->arc_count());  // speed choice made it through
  // Arrays are used in place from the mapping.
  CHECK(reinterpret_cast<uintptr_t>(v->head.data()) % 64 == 0);
  std::filesystem::remove(path);
}

void FlipByte(const std::string& path, uint64_t offset) {
  std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
  f.seekg(static_cast<std::streamoff>(offset));
  char c = 0;
  f.read(&c, 1);
  c = static_cast<char>(c ^ 0x5a);
  f.seekp(static_cast<std::streamoff>(offset));
  f.write(&c, 1);
}

TEST_CASE("Data set: a flipped byte in a section is rejected naming the section", "[dataset]") {
  const RoadNetwork n = SmallNetwork();
  const std::string path = TempPath("corrupt.evr");
  WriteNetwork(n, path);
  uint64_t head_offset = 0;
  {
    absl::StatusOr<DataSet> ds = DataSet::Open(path);
    REQUIRE(ds.ok());
    for (const SectionInfo& s : ds->sections()) {
      if (s.name == "network.head") head_offset = s.offset;
    }
  }
  REQUIRE(head_offset > 0);
  FlipByte(path, head_offset + 1);
  absl::StatusOr<DataSet> ds = DataSet::Open(path);
  REQUIRE_FALSE(ds.ok());
  CHECK(ds.status().code() == absl::StatusCode::kDataLoss);
  CHECK(std::string(ds.status().message()).find("'network.head'") != std::string::npos);
  std::filesystem::remove(path);
}

TEST_CASE("Data set: header damage, other versions and truncation are rejected", "[dataset]") {
  const RoadNetwork n = SmallNetwork();
  const std::string path = TempPath("header.evr");

  WriteNetwork(n, path);
  FlipByte(path, 20);  // inside the fingerprint
  CHECK(std::string(DataSet::Open(path).status().message()).find("section table corrupt") != std::string::npos);

  WriteNetwork(n, path);
  {
    std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(8);
    const uint32_t other_version = kDataSetFormatVersion + 1;
    f.write(reinterpret_cast<const char*>(&other_version), sizeof(other_version));
  }
  absl::StatusOr<DataSet> versioned = DataSet::Open(path);
  CHECK(versioned.status().code() == absl::StatusCode::kFailedPrecondition);
  CHECK(std::string(versioned.status().message()).find("version") != std::string::npos);

  WriteNetwork(n, path);
  std::filesystem::resize_file(path, std::filesystem::file_size(path) - 100);
  absl::StatusOr<DataSet> truncated = DataSet::Open(path);
  CHECK(truncated.status().code() == absl::StatusCode::kDataLoss);
  CHECK(std::string(truncated.status().message()).find("truncated") != std::string::npos);

  WriteNetwork(n, path);
  FlipByte(path, 0);
  CHECK(std::string(DataSet::Open(path).status().message()).find("bad magic") != std::string::npos);

  std::ofstream(path, std::ios::trunc) << "tiny";
  CHECK(DataSet::Open(path).status().code() == absl::StatusCode::kDataLoss);
  CHECK(DataSet::Open(TempPath("does-not-exist.evr")).status().code() == absl::StatusCode::kNotFound);
  std::filesystem::remove(path);
}

TEST_CASE("Data set: a section of the wrong element type is refused", "[dataset]") {
  const std::string path = TempPath("types.evr");
  DataSetWriter w;
  w.Add("numbers", std::vector<uint32_t>{1, 2, 3});
  REQUIRE(w.Write(path).ok());
  absl::StatusOr<DataSet> ds = DataSet::Open(path);
  REQUIRE(ds.ok());
  CHECK(ds->Get<uint32_t>("numbers")->size() == 3);
  CHECK(ds->Get<uint64_t>("numbers").status().code() == absl::StatusCode::kDataLoss);
  CHECK(ds->Get<uint32_t>("missing").status().code() == absl::StatusCode::kNotFound);
  CHECK(NetworkFromDataSet(*ds).status().code() == absl::StatusCode::kNotFound);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace evr
