// Vehicle.energy over gRPC: the router's energies come from the data set's precomputed arcs, so
// only the data set's own B(v) is accepted (restated in full or in part); any other coefficients
// are INVALID_ARGUMENT naming the data set's B(v), never a plan that silently ignores them.
#include <string>

#include <catch2/catch.hpp>
#include <grpcpp/grpcpp.h>

#include "proto/router.grpc.pb.h"
#include "tests/router_server_fixture.h"

namespace evr::server {
namespace {

namespace pb = ::evr::router::v1;
using testing::DeadlineContext;
using testing::InProcessRouter;

constexpr char kDataSetModel[] = "B(v) = 0.05 + v^2/90000 + 2/v kWh/km";  // what evr-prepare uses

TEST_CASE("Vehicle.energy: the data set's B(v) is accepted, any other is INVALID_ARGUMENT", "[router_server]") {
  EVR_REQUIRE_ROUTER_DATASET(path, "germany", "");
  InProcessRouter r(path);

  pb::DatasetInfo info;
  REQUIRE(r.stub->GetDatasetInfo(DeadlineContext().get(), pb::GetDatasetInfoRequest(), &info).ok());
  REQUIRE(info.has_energy_model());
  CHECK(info.energy_model().constant_kwh_per_km() == 0.05);
  CHECK(info.energy_model().drag_divisor() == 90000);
  CHECK(info.energy_model().speed_numerator() == 2);

  pb::PlanChargingRouteResponse unset;
  REQUIRE(r.stub->PlanChargingRoute(DeadlineContext().get(), testing::HamburgMunichWithoutWaits(), &unset).ok());
  REQUIRE(unset.totals().energy_kwh() > 0);

  SECTION("the data set's coefficients, in full or in part, plan the same trip") {
    pb::PlanChargingRouteRequest full = testing::HamburgMunichWithoutWaits();
    *full.mutable_vehicle()->mutable_energy() = info.energy_model();
    pb::PlanChargingRouteRequest part = testing::HamburgMunichWithoutWaits();
    part.mutable_vehicle()->mutable_energy()->set_drag_divisor(90000);
    pb::PlanChargingRouteRequest empty = testing::HamburgMunichWithoutWaits();
    empty.mutable_vehicle()->mutable_energy();  // present, every field unset
    for (const pb::PlanChargingRouteRequest* req : {&full, &part, &empty}) {
      pb::PlanChargingRouteResponse resp;
      const grpc::Status s = r.stub->PlanChargingRoute(DeadlineContext().get(), *req, &resp);
      INFO(s.error_message());
      REQUIRE(s.ok());
      CHECK(resp.totals().energy_kwh() == unset.totals().energy_kwh());
      CHECK(resp.totals().total_s() == unset.totals().total_s());
      CHECK(resp.stops_size() == unset.stops_size());
    }
  }

  SECTION("other coefficients are refused with the data set's B(v) in the message") {
    pb::EnergyCoefficients tiny_drag, huge_constant, half_constant, more_numerator;
    tiny_drag.set_drag_divisor(1e-300);
    huge_constant.set_constant_kwh_per_km(1e300);
    half_constant.set_constant_kwh_per_km(0.5);
    more_numerator.set_speed_numerator(2.5);
    for (const pb::EnergyCoefficients* e : {&tiny_drag, &huge_constant, &half_constant, &more_numerator}) {
      CAPTURE(e->ShortDebugString());
      pb::PlanChargingRouteRequest req = testing::HamburgMunichWithoutWaits();
      *req.mutable_vehicle()->mutable_energy() = *e;
      pb::PlanChargingRouteResponse resp;
      const grpc::Status s = r.stub->PlanChargingRoute(DeadlineContext().get(), req, &resp);
      CHECK(s.error_code() == grpc::StatusCode::INVALID_ARGUMENT);
      CHECK(s.error_message().find(kDataSetModel) != std::string::npos);
      CHECK(s.error_message().find("vehicle.energy") != std::string::npos);
    }
  }
}

}  // namespace
}  // namespace evr::server
