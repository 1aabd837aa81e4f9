// Plugs (issue #18): a vehicle stops only where a charge point fits it, and charges at that
// point's power under its AC/DC caps; a vehicle that takes every point plans as before.

#include <random>

#include <catch2/catch.hpp>

#include "router/model/charging_model.h"
#include "router/network/speed_levels.h"
#include "router/planner/planner.h"
#include "tests/map_fixtures.h"
#include "tests/router/planner/plan_compare.h"
#include "tests/routing_fixture.h"

namespace evr {
namespace {

const std::vector<float>& Caps() {
  static const std::vector<float> caps = SpeedLevelCaps(*BuiltinProfile("autobahn"));
  return caps;
}

StationInput Station(const char* name, LatLon at, std::vector<ChargePointInput> plugs) {
  StationInput s;
  s.source_id = name;
  s.name = name;
  s.position = at;
  s.points = 0;
  for (const ChargePointInput& p : plugs) {
    s.points += p.count;
    s.max_kw = std::max(s.max_kw, p.kw);
  }
  s.plugs = std::move(plugs);
  return s;
}

uint32_t NodeNear(const RoadNetworkView& n, LatLon p) {
  uint32_t best = 0;
  double best_d = 1e300;
  for (uint32_t v = 0; v < n.node_count(); ++v) {
    const LatLon q = FromFixed(n.node_coord[v]);
    const double d = (q.lat - p.lat) * (q.lat - p.lat) + (q.lon - p.lon) * (q.lon - p.lon);
    if (d < best_d) best_d = d, best = v;
  }
  return best;
}

uint32_t StationNamed(const RoadNetworkView& n, absl::string_view name) {
  for (uint32_t s = 0; s < n.station_count(); ++s) {
    if (n.station_name[s] == name) return s;
  }
  FAIL("no station " << name);
  return 0;
}

// A ~73 km trip that needs one stop with 9 kWh.
PlanRequest Trip(const RoadNetworkView& n, Vehicle car) {
  PlanRequest req;
  req.origin = NodeNear(n, {49.0, 8.0});
  req.destination = NodeNear(n, {49.0, 9.0});
  req.departure_s = 1000;
  req.vehicle = std::move(car);
  return req;
}

Vehicle Car(ConnectorMask connectors, double max_ac_kw = Vehicle::kUncappedKw,
            double max_dc_kw = Vehicle::kUncappedKw) {
  Vehicle v = GenericVehicle(9);
  v.connectors = connectors;
  v.max_ac_kw = max_ac_kw;
  v.max_dc_kw = max_dc_kw;
  return v;
}

// The one stop of the plan, its charging time checked against the charging model at `kw`.
const PlanStop& OneStop(const absl::StatusOr<Plan>& plan, const Vehicle& car, double kw) {
  REQUIRE(plan.ok());
  REQUIRE(plan->status == PlanStatus::kOk);
  REQUIRE(plan->stops.size() == 1);
  const PlanStop& stop = plan->stops[0];
  CHECK(stop.power_kw == Approx(kw));
  const ChargingModel model = *ChargingModel::Create(car);
  CHECK(stop.charge_s == Approx(model.SecondsToCharge(stop.soc_in, stop.soc_out, kw)).margin(1e-6));
  return stop;
}

TEST_CASE("Vehicle::PointKw: fit and AC/DC caps", "[planner][plugs]") {
  const Vehicle any = GenericVehicle(40);
  CHECK(any.PointKw(kConnectorCcs, 150) == 150);
  CHECK(any.PointKw(kAnyConnector, 150) == 150);
  const Vehicle leaf = Car(kConnectorChademo | kConnectorType2, 6.6, 46);
  CHECK(leaf.PointKw(kConnectorCcs, 150) < 0);
  CHECK(leaf.PointKw(kConnectorChademo, 50) == 46);
  CHECK(leaf.PointKw(kConnectorType2, 22) == Approx(6.6));
  CHECK(leaf.PointKw(kConnectorCcs | kConnectorChademo | kConnectorType2, 50) == 46);  // the DC cable
  CHECK(leaf.PointKw(kAnyConnector, 100) == 46);  // unknown connectors: the larger cap
  // Caps without connectors: any point fits, by its kind.
  const Vehicle capped = Car(kAnyConnector, 11, 50);
  CHECK(capped.PointKw(kConnectorType2, 22) == 11);
  CHECK(capped.PointKw(kConnectorCcs, 300) == 50);
  CHECK(capped.PointKw(kConnectorCcs | kConnectorType2, 300) == 50);
  CHECK(!capped.TakesEveryPoint());
  CHECK(any.TakesEveryPoint());
  Vehicle bad = any;
  bad.max_dc_kw = 0;
  CHECK(ValidateVehicle(bad).code() == absl::StatusCode::kInvalidArgument);
  bad.max_dc_kw = std::nan("");
  CHECK(ValidateVehicle(bad).code() == absl::StatusCode::kInvalidArgument);
}

TEST_CASE("Vehicle presets list their connectors", "[planner][plugs]") {
  CHECK(VehicleFromPreset("renault-zoe-ze50")->connectors == (kConnectorCcs | kConnectorType2));
  CHECK((VehicleFromPreset("nissan-leaf-40")->connectors & kConnectorChademo) != 0);
  CHECK((VehicleFromPreset("nissan-leaf-40")->connectors & kConnectorCcs) == 0);
  CHECK(VehicleFromPreset("renault-zoe-ze40")->connectors == kConnectorType2);
  CHECK(VehicleFromPreset("generic-40kwh")->TakesEveryPoint());
}

TEST_CASE("Planner: a car stops only where a point fits, at that point's power", "[planner][plugs]") {
  const RoadNetwork network =
      testing::MotorwayLine({Station("ccs", {49.001, 8.5}, {{kConnectorCcs, 150, 2}}),
                             Station("mixed", {48.999, 8.5}, {{kConnectorChademo, 50, 1}, {kConnectorType2, 22, 1}})});
  auto f = testing::PrepareRouting(network, Caps(), "planner_plugs_fit");
  REQUIRE(f != nullptr);
  const RoadNetworkView& n = f->data.network;
  REQUIRE(n.has_plugs());  // stored and read back
  const uint32_t ccs = StationNamed(n, "ccs"), mixed = StationNamed(n, "mixed");
  Planner planner(f->data);

  SECTION("every point fits the paper's car: the faster station") {
    const Vehicle car = GenericVehicle(9);
    CHECK(OneStop(planner.PlanTrip(Trip(n, car), ZeroOracle()), car, 150).station == ccs);
  }
  SECTION("CCS takes the CCS station") {
    const Vehicle car = Car(kConnectorCcs);
    CHECK(OneStop(planner.PlanTrip(Trip(n, car), ZeroOracle()), car, 150).station == ccs);
  }
  SECTION("CHAdeMO skips the CCS-only station and charges at its DC cap") {
    const Vehicle car = Car(kConnectorChademo | kConnectorType2, 6.6, 46);
    CHECK(OneStop(planner.PlanTrip(Trip(n, car), ZeroOracle()), car, 46).station == mixed);
  }
  SECTION("Type 2 only: the AC point, under the AC cap") {
    const Vehicle car = Car(kConnectorType2, 11);
    CHECK(OneStop(planner.PlanTrip(Trip(n, car), ZeroOracle()), car, 11).station == mixed);
  }
  SECTION("a DC cap on a car that takes every point") {
    const Vehicle car = Car(kAnyConnector, Vehicle::kUncappedKw, 40);
    const absl::StatusOr<Plan> plan = planner.PlanTrip(Trip(n, car), ZeroOracle());
    const PlanStop& stop = OneStop(plan, car, 40);
    CHECK((stop.station == ccs || stop.station == mixed));
  }
  SECTION("no point fits: unreachable, as without stations") {
    const absl::StatusOr<Plan> plan = planner.PlanTrip(Trip(n, Car(kConnectorTesla)), ZeroOracle());
    REQUIRE(plan.ok());
    CHECK(plan->status == PlanStatus::kUnreachable);
    CHECK(!plan->reason.empty());
  }
  SECTION("standing at a station that does not fit: it drives on to one that does") {
    PlanRequest req = Trip(n, Car(kConnectorChademo));
    req.origin_station = ccs;
    req.vehicle.initial_soc = 0.5;
    const absl::StatusOr<Plan> plan = planner.PlanTrip(req, ZeroOracle());
    REQUIRE(plan.ok());
    REQUIRE(plan->status == PlanStatus::kOk);
    for (const PlanStop& stop : plan->stops) CHECK(stop.station != ccs);
  }
}

TEST_CASE("CheckNetwork: plug groups must fit their stations", "[planner][plugs]") {
  RoadNetwork n =
      testing::MotorwayLine({Station("a", {49.001, 8.5}, {{kConnectorCcs, 150, 2}, {kConnectorType2, 22, 3}})});
  REQUIRE(n.plug_points.size() == 2);
  CHECK(CheckNetwork(View(n)).empty());
  RoadNetwork bad = n;
  bad.plug_points[1] = 2;
  CHECK_THAT(CheckNetwork(View(bad)), Catch::Contains("4 points in plug groups, 5 in all"));
  bad = n;
  bad.plug_kw[1] = 151;
  CHECK_THAT(CheckNetwork(View(bad)), Catch::Contains("plug group of 151 kW"));
  bad = n;
  bad.station_first_plug.back() = 1;
  CHECK_THAT(CheckNetwork(View(bad)), Catch::Contains("station_first_plug"));
  bad = n;
  bad.plug_kw.pop_back();
  CHECK_THAT(CheckNetwork(View(bad)), Catch::Contains("plug arrays differ in size"));
  bad = n;
  bad.station_first_plug.clear();
  CHECK_THAT(CheckNetwork(View(bad)), Catch::Contains("without station_first_plug"));
  const std::vector<StationPlug> groups = StationPlugs(View(n), 0);
  REQUIRE(groups.size() == 2);
  CHECK(groups[1].connectors == kConnectorType2);
  CHECK(groups[1].points == 3);
}

TEST_CASE("Planner: points of unknown connectors fit every car", "[planner][plugs]") {
  StationInput unknown = Station("unknown", {49.001, 8.5}, {});
  unknown.points = 2;
  unknown.max_kw = 50;
  auto f = testing::PrepareRouting(testing::MotorwayLine({unknown}), Caps(), "planner_plugs_unknown");
  REQUIRE(f != nullptr);
  Planner planner(f->data);
  const Vehicle car = Car(kConnectorChademo, 6.6, 46);
  OneStop(planner.PlanTrip(Trip(f->data.network, car), ZeroOracle()), car, 46);
}

// Plug groups whose best point is each station's max_kw: the paper's car must plan exactly as on
// the same network without plug sections (a data set written before them).
TEST_CASE("Planner: plans of a car that takes every point do not depend on plug data", "[planner][plugs]") {
  for (uint32_t seed = 1; seed <= 3; ++seed) {
    INFO("seed " << seed);
    RoadNetwork with = testing::RandomNetwork(seed, 10, 8);
    std::mt19937 rng(seed);
    with.station_first_plug = {0};
    with.plug_connectors.clear();
    with.plug_kw.clear();
    with.plug_points.clear();
    for (uint32_t s = 0; s < with.station_count(); ++s) {
      // One point at max_kw with a random connector, the others slower and of another.
      const uint32_t points = with.station_points[s];
      if (points == 0) {
        with.station_first_plug.push_back(static_cast<uint32_t>(with.plug_kw.size()));
        continue;
      }
      with.plug_connectors.push_back(static_cast<ConnectorMask>(1u << (rng() % 8)));
      with.plug_kw.push_back(with.station_max_kw[s]);
      with.plug_points.push_back(1);
      if (points > 1) {
        with.plug_connectors.push_back(kConnectorType2);
        with.plug_kw.push_back(with.station_max_kw[s] / 2);
        with.plug_points.push_back(points - 1);
      }
      with.station_first_plug.push_back(static_cast<uint32_t>(with.plug_kw.size()));
    }
    RoadNetwork without = with;
    without.station_first_plug.clear();
    without.plug_connectors.clear();
    without.plug_kw.clear();
    without.plug_points.clear();
    auto a = testing::PrepareRouting(with, Caps(), "planner_plugs_with" + std::to_string(seed));
    auto b = testing::PrepareRouting(without, Caps(), "planner_plugs_without" + std::to_string(seed));
    REQUIRE(a != nullptr);
    REQUIRE(b != nullptr);
    CHECK(a->data.network.has_plugs());
    CHECK(!b->data.network.has_plugs());
    Planner pa(a->data), pb(b->data);
    const testing::HashOracle oracle;
    for (int trip = 0; trip < 10; ++trip) {
      PlanRequest req;
      req.origin = static_cast<uint32_t>(rng() % a->data.network.node_count());
      req.destination = static_cast<uint32_t>(rng() % a->data.network.node_count());
      req.vehicle = GenericVehicle(static_cast<double>(2 + rng() % 6));
      req.vehicle.initial_soc = 0.6;
      testing::CheckSamePlan(pa.PlanTrip(req, oracle), pb.PlanTrip(req, oracle));
    }
  }
}

}  // namespace
}  // namespace evr
