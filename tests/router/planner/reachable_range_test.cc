// Reachable range (issue #18 item 5) against a plain, obviously right reference: one single-source
// Dijkstra (reference_search.h) per level from the origin and from every station, and the stop
// rounds as sets (the stations usable within k stops, all of them sources again in every round).
#include "router/planner/reachable_range.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <vector>

#include <catch2/catch.hpp>

#include "router/import/profile.h"
#include "router/network/speed_levels.h"
#include "router/search/reference_search.h"
#include "tests/map_fixtures.h"

namespace evr {
namespace {

std::vector<float> Caps() { return SpeedLevelCaps(*BuiltinProfile("autobahn")); }

// The least energy from `source` to every node, one speed level for the whole drive.
class ReferenceEnergy {
 public:
  ReferenceEnergy(const RoadNetworkView& net, const std::vector<float>& caps, const Vehicle& car) : net_(net) {
    for (float cap : caps) {
      const LevelNetwork level(net, cap);
      std::vector<uint32_t>& w = weights_.emplace_back();
      for (uint32_t a = 0; a < net.arc_count(); ++a) {
        const uint64_t e = car.AdjustedEnergyMwh(level.view().energy_mwh[a], level.view().time_ms[a]);
        REQUIRE(e < kInfWeight);
        w.push_back(static_cast<uint32_t>(e));
      }
    }
  }
  std::vector<uint64_t> From(uint32_t source) const {
    std::vector<uint64_t> best(net_.node_count(), kInfDistance);
    for (const std::vector<uint32_t>& w : weights_) {
      const std::vector<uint64_t> d = DijkstraDistances(net_, w, source);
      for (uint32_t v = 0; v < net_.node_count(); ++v) best[v] = std::min(best[v], d[v]);
    }
    return best;
  }

 private:
  const RoadNetworkView& net_;
  std::vector<std::vector<uint32_t>> weights_;
};

double Budget(const Vehicle& car, double soc, double floor_soc) {
  return soc < floor_soc ? -1 : std::floor((soc - floor_soc) * car.battery_kwh * 1e6);
}

// stops[v] and the most SOC at v with that many stops, by the sets of usable stations.
void ReferenceRange(const RoadNetworkView& net, const std::vector<float>& caps, const RangeRequest& req,
                    std::vector<uint8_t>* stops, std::vector<double>* soc) {
  const Vehicle& car = req.vehicle;
  const ReferenceEnergy energy(net, caps, car);
  stops->assign(net.node_count(), kNotReached);
  soc->assign(net.node_count(), 0.0);
  std::set<uint32_t> usable;  // stations usable as stops with the stops made so far
  for (uint32_t k = 0; k <= req.max_stops; ++k) {
    const double start = k == 0 ? car.initial_soc : car.end_soc;
    const double to_node = Budget(car, start, car.ArrivalFloorSoc(false));
    const double to_stop = Budget(car, start, car.ArrivalFloorSoc(true));
    std::vector<uint32_t> sources;
    if (k == 0) {
      sources.push_back(req.origin);
    } else {
      for (uint32_t s : usable) sources.push_back(net.station_node[s]);
    }
    std::set<uint32_t> next = usable;
    for (uint32_t source : sources) {
      const std::vector<uint64_t> d = energy.From(source);
      for (uint32_t v = 0; v < net.node_count(); ++v) {
        if (d[v] == kInfDistance || static_cast<double>(d[v]) > to_node) continue;
        const double arrival = start - car.SocOfKwh(static_cast<double>(d[v]) / 1e6);
        if ((*stops)[v] == kNotReached) (*stops)[v] = static_cast<uint8_t>(k);
        if ((*stops)[v] == k) (*soc)[v] = std::max((*soc)[v], arrival);
      }
      for (uint32_t s = 0; s < net.station_count(); ++s) {
        const uint64_t ds = d[net.station_node[s]];
        const bool allowed = req.station_excluded.empty() || !req.station_excluded[s];
        if (allowed && net.station_max_kw[s] > 0 && ds != kInfDistance && static_cast<double>(ds) <= to_stop) {
          next.insert(s);
        }
      }
    }
    usable = next;
  }
}

void CheckAgainstReference(const RoadNetworkView& net, const std::vector<float>& caps, const RangeRequest& req) {
  absl::StatusOr<RangeResult> got = ComputeReachableRange(net, caps, req);
  REQUIRE(got.ok());
  std::vector<uint8_t> stops;
  std::vector<double> soc;
  ReferenceRange(net, caps, req, &stops, &soc);
  uint32_t reached = 0, mismatches = 0;
  for (uint32_t v = 0; v < net.node_count(); ++v) {
    if (stops[v] != kNotReached) ++reached;
    if (got->stops[v] != stops[v] || std::abs(got->arrival_soc[v] - soc[v]) > 1e-12) {
      if (++mismatches <= 5) {
        UNSCOPED_INFO("node " << v << ": stops " << int(got->stops[v]) << " / " << int(stops[v]) << ", soc "
                              << got->arrival_soc[v] << " / " << soc[v]);
      }
    }
  }
  CHECK(mismatches == 0);
  CHECK(got->reached_nodes == reached);
  CHECK(got->stops[req.origin] == 0);
}

Vehicle Car(double kwh, double initial_soc) {
  Vehicle car = GenericVehicle(kwh);
  car.initial_soc = initial_soc;
  return car;
}

TEST_CASE("Range: the same nodes, stops and SOCs as the reference on random networks", "[planner][range]") {
  const std::vector<float> caps = Caps();
  uint32_t with_stops_larger = 0;
  for (uint32_t seed = 1; seed <= 24; ++seed) {
    INFO("seed " << seed);
    const RoadNetwork network = testing::RandomNetwork(seed, 10, 8);
    const RoadNetworkView net = View(network);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<> unit(0, 1);
    RangeRequest req;
    req.origin = static_cast<uint32_t>(rng() % net.node_count());
    req.vehicle = Car(0.5 + 2 * unit(rng), 0.3 + 0.7 * unit(rng));
    req.vehicle.reserve_soc = seed % 3 == 0 ? 0.1 : 0;
    req.vehicle.min_arrival_soc = seed % 4 == 0 ? 0.2 : 0;
    req.vehicle.min_charger_arrival_soc = seed % 5 == 0 ? 0.15 : 0;
    req.vehicle.end_soc = seed % 2 == 0 ? 0.8 : 0.99;
    if (seed % 3 == 1) {
      req.vehicle.aux_power_kw = 2.5;
      req.vehicle.consumption_factor = 1.2;
    }
    if (seed % 6 == 5) req.station_excluded = {true, false, true, false, true, false, true, false};
    req.station_excluded.resize(seed % 6 == 5 ? net.station_count() : 0, false);
    uint32_t previous = 0;
    for (uint32_t n : {0u, 1u, 3u}) {
      INFO("max_stops " << n);
      req.max_stops = n;
      CheckAgainstReference(net, caps, req);
      const uint32_t reached = ComputeReachableRange(net, caps, req)->reached_nodes;
      CHECK(reached >= previous);  // more stops never lose a node
      if (n > 0 && reached > previous) ++with_stops_larger;
      previous = reached;
    }
  }
  CHECK(with_stops_larger > 5);  // the stops matter on some of these networks
}

TEST_CASE("Range: the same as the reference on real maps", "[planner][range][real]") {
  for (const testing::RealMap& map : testing::kRealMaps) {
    const std::string name = map.name;
    if (name != "germany skeleton" && name != "heidelberg car") continue;
    DYNAMIC_SECTION(name) {
      const std::optional<RoadNetwork> network = testing::LoadRealMap(map);
      if (!network) {
        WARN("skipped: " << map.file << " not found under EVR_DATA_DIR");
        continue;
      }
      const RoadNetworkView net = View(*network);
      const std::vector<float> caps = SpeedLevelCaps(*BuiltinProfile(map.profile));
      const bool germany = name == "germany skeleton";
      RangeRequest req;
      req.origin = net.node_count() / 3;
      req.vehicle = Car(germany ? 30 : 3, 0.9);
      req.vehicle.end_soc = 0.8;
      req.vehicle.reserve_soc = 0.05;
      for (uint32_t n : {0u, 2u}) {
        INFO("max_stops " << n);
        req.max_stops = n;
        req.vehicle.aux_power_kw = n == 2 ? 1.5 : 0;
        CheckAgainstReference(net, caps, req);
        if (n == 2 && net.station_count() > 0) CHECK(ComputeReachableRange(net, caps, req)->stop_stations > 0);
      }
    }
  }
}

// Even-odd ray casting in the lon/lat plane; a point on the boundary may go either way, so the
// polygon keeps a margin (RangeOutline adds 1 m).
bool Inside(const std::vector<LatLon>& ring, LatLon p) {
  bool in = false;
  for (size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++) {
    const LatLon a = ring[i], b = ring[j];
    if ((a.lat > p.lat) != (b.lat > p.lat) && p.lon < (b.lon - a.lon) * (p.lat - a.lat) / (b.lat - a.lat) + a.lon) {
      in = !in;
    }
  }
  return in;
}

TEST_CASE("Range: the outline holds every reached node and is a closed counterclockwise ring", "[planner][range]") {
  const std::vector<float> caps = Caps();
  for (uint32_t seed = 1; seed <= 6; ++seed) {
    const RoadNetwork network = testing::RandomNetwork(seed, 12, 8);
    const RoadNetworkView net = View(network);
    RangeRequest req;
    req.origin = (seed * 37) % net.node_count();
    req.vehicle = Car(1.0, 0.8);
    req.max_stops = seed % 2;
    const absl::StatusOr<RangeResult> r = ComputeReachableRange(net, caps, req);
    REQUIRE(r.ok());
    for (uint32_t sectors : {kMinOutlineSectors, kDefaultOutlineSectors, kMaxOutlineSectors}) {
      INFO("seed " << seed << ", sectors " << sectors);
      const std::vector<LatLon> ring = RangeOutline(net, r->stops, req.origin, sectors);
      REQUIRE(ring.size() >= 4);
      CHECK(ring.size() <= 2 * sectors + 1);
      CHECK(ring.front().lat == ring.back().lat);
      CHECK(ring.front().lon == ring.back().lon);
      double area2 = 0;  // the shoelace sum: positive when counterclockwise
      for (size_t i = 0; i + 1 < ring.size(); ++i) {
        area2 += ring[i].lon * ring[i + 1].lat - ring[i + 1].lon * ring[i].lat;
      }
      CHECK(area2 > 0);
      uint32_t outside = 0;
      for (uint32_t v = 0; v < net.node_count(); ++v) {
        if (r->stops[v] != kNotReached && !Inside(ring, FromFixed(net.node_coord[v]))) ++outside;
      }
      CHECK(outside == 0);
    }
  }
}

TEST_CASE("Range: the outline stays at the origin where nothing is reached", "[planner][range]") {
  // Nodes only to the east of the origin: the west half of the outline stays within 1 m.
  RoadInput in;
  const uint32_t o = in.AddNode({49.0, 8.0}), a = in.AddNode({49.0, 8.1}), b = in.AddNode({49.05, 8.1});
  in.AddWay({o, a}, RoadClass::kPrimary, Direction::kBoth, 80);
  in.AddWay({a, b}, RoadClass::kPrimary, Direction::kBoth, 80);
  const RoadNetwork network = *BuildNetwork(in, {}, *BuiltinProfile("paper"), PaperEnergyModel(), {}, nullptr);
  const RoadNetworkView net = View(network);
  RangeRequest req;
  req.vehicle = Car(40, 1.0);
  uint32_t origin = 0;
  for (uint32_t v = 0; v < net.node_count(); ++v) {
    if (FromFixed(net.node_coord[v]).lon < 8.05) origin = v;
  }
  req.origin = origin;
  const absl::StatusOr<RangeResult> r = ComputeReachableRange(net, {}, req);
  REQUIRE(r.ok());
  CHECK(r->reached_nodes == net.node_count());
  for (const LatLon& p : RangeOutline(net, r->stops, origin, 72)) {
    if (p.lon < 8.0) CHECK(HaversineM(p, {49.0, 8.0}) < 1.5);  // the empty west stays at the origin
  }
}

TEST_CASE("Range: bad requests are refused with the reason", "[planner][range]") {
  const RoadNetwork network = testing::RandomNetwork(1, 6, 2);
  const RoadNetworkView net = View(network);
  const std::vector<float> caps = Caps();
  const auto code = [&](const RangeRequest& req) { return ComputeReachableRange(net, caps, req).status().code(); };
  RangeRequest ok;
  ok.vehicle = Car(1, 0.5);
  REQUIRE(code(ok) == absl::StatusCode::kOk);
  RangeRequest req = ok;
  req.origin = net.node_count();
  CHECK(code(req) == absl::StatusCode::kInvalidArgument);
  req = ok;
  req.max_stops = kMaxRangeStops + 1;
  CHECK(code(req) == absl::StatusCode::kInvalidArgument);
  req = ok;
  req.station_excluded = {true};
  CHECK(code(req) == absl::StatusCode::kInvalidArgument);
  for (double soc : {std::nan(""), -0.1, 1.1, std::numeric_limits<double>::infinity()}) {
    req = ok;
    req.vehicle.initial_soc = soc;
    CHECK(code(req) == absl::StatusCode::kInvalidArgument);
  }
  req = ok;
  req.vehicle.reserve_soc = 0.6;  // above the SOC the car has
  CHECK(code(req) == absl::StatusCode::kFailedPrecondition);
}

TEST_CASE("Range: the search stops at the interrupt", "[planner][range]") {
  const RoadNetwork network = testing::RandomNetwork(2, 60, 0);  // more nodes than one poll interval
  const RoadNetworkView net = View(network);
  DeadlineInterrupt interrupt;
  interrupt.cancel();
  RangeRequest req;
  req.vehicle = Car(100, 1.0);
  req.interrupt = &interrupt;
  const absl::StatusOr<RangeResult> r = ComputeReachableRange(net, Caps(), req);
  CHECK(r.status().code() == absl::StatusCode::kCancelled);
}

}  // namespace
}  // namespace evr
