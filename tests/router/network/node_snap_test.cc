#include "router/network/node_snap.h"

#include <cmath>
#include <random>

#include <catch2/catch.hpp>

#include "tests/map_fixtures.h"

namespace evr {
namespace {

// The nearest road node by looking at every node: the obviously right answer.
NodeSnapper::Result BruteForce(const RoadNetworkView& n, LatLon p) {
  std::vector<uint8_t> road(n.node_count(), 0);
  for (uint32_t u = 0; u < n.node_count(); ++u) {
    for (uint32_t a = n.first_out[u]; a < n.first_out[u + 1]; ++a) {
      if (n.road_class[a] != RoadClass::kStationAccess) road[u] = road[n.head[a]] = 1;
    }
  }
  NodeSnapper::Result best{0, INFINITY};
  for (uint32_t v = 0; v < n.node_count(); ++v) {
    const double d = HaversineM(p, FromFixed(n.node_coord[v]));
    if (road[v] && d < best.distance_m) best = {v, d};
  }
  return best;
}

TEST_CASE("Snap: the nearest road node, as a scan of all nodes finds it", "[snap]") {
  const RoadNetwork n = testing::RandomNetwork(3, 12, 10);
  const NodeSnapper snapper(View(n), 0.5);
  std::mt19937 rng(1);
  std::uniform_real_distribution<> lat(48.95, 49.2), lon(7.95, 8.25);
  for (int i = 0; i < 2000; ++i) {
    const LatLon p{lat(rng), lon(rng)};
    const NodeSnapper::Result want = BruteForce(View(n), p);
    absl::StatusOr<NodeSnapper::Result> got = snapper.Snap(p, 100'000);
    REQUIRE(got.ok());
    REQUIRE(got->distance_m == Approx(want.distance_m));
    for (uint32_t s = 0; s < n.station_count(); ++s) REQUIRE(got->node != n.station_node[s]);
  }
}

TEST_CASE("Snap: too far and invalid coordinates are clear errors", "[snap]") {
  const RoadNetwork n = testing::RandomNetwork(4, 6);
  const NodeSnapper snapper(View(n));
  absl::StatusOr<NodeSnapper::Result> far = snapper.Snap({52.5, 13.4}, 2000);
  CHECK(far.status().code() == absl::StatusCode::kNotFound);
  CHECK(std::string(far.status().message()).find("2.0 km") != std::string::npos);
  CHECK(snapper.Snap({std::nan(""), 8.0}, 2000).status().code() == absl::StatusCode::kInvalidArgument);
  CHECK(snapper.Snap({91, 8.0}, 2000).status().code() == absl::StatusCode::kInvalidArgument);
  const LatLon node0 = FromFixed(n.node_coord[0]);
  absl::StatusOr<NodeSnapper::Result> exact = snapper.Snap(node0, 1);
  REQUIRE(exact.ok());
  CHECK(exact->distance_m < 0.05);
}

// Counts its polls (one per ring of cells) and fires after `fire_after` of them.
class CountingInterrupt final : public Interrupt {
 public:
  explicit CountingInterrupt(int fire_after = 1 << 30) : fire_after_(fire_after) {}
  absl::Status Check() const override {
    if (++polls_ > fire_after_) return absl::DeadlineExceededError("deadline");
    return absl::OkStatus();
  }
  int polls() const { return polls_; }

 private:
  int fire_after_;
  mutable int polls_ = 0;
};

// Issue #20 item 2: (0, 0) with 1e308 m walked 4,096 rings of ever more empty cells (~16 s).
TEST_CASE("Snap: far points and huge limits cost only the network's cells, and an interrupt stops it", "[snap]") {
  const RoadNetwork n = testing::RandomNetwork(3, 12, 10);
  const NodeSnapper snapper(View(n), 0.5);
  // The network spans ~0.25 degrees, ~60 cells of 0.5 km either way.
  for (const LatLon p : {LatLon{0, 0}, LatLon{89.99, 8.1}, LatLon{-60, -170}, LatLon{49.05, 8.1}}) {
    CountingInterrupt counter;
    absl::StatusOr<NodeSnapper::Result> got = snapper.Snap(p, 1e308, &counter);
    REQUIRE(got.ok());
    CHECK(got->distance_m == Approx(BruteForce(View(n), p).distance_m));
    CHECK(counter.polls() <= 200);
  }
  // From far outside, the rings that meet the network are many more than two.
  CountingInterrupt fires(2);
  absl::StatusOr<NodeSnapper::Result> stopped = snapper.Snap({0, 0}, 1e308, &fires);
  CHECK(stopped.status().code() == absl::StatusCode::kDeadlineExceeded);
  CHECK(fires.polls() == 3);
}

}  // namespace
}  // namespace evr
