#include "router/model/vehicle.h"

#include <cmath>
#include <functional>
#include <limits>
#include <set>
#include <string>

#include <catch2/catch.hpp>

#include "absl/status/statusor.h"
#include "router/model/energy_model.h"

namespace evr {
namespace {

std::string Message(const absl::Status& s) { return std::string(s.message()); }

TEST_CASE("Vehicle: defaults are the paper's car and valid", "[vehicle]") {
  const Vehicle v;
  CHECK(ValidateVehicle(v).ok());
  CHECK(v.protocol == ChargingProtocol::kCpCv);
  CHECK(v.initial_soc == 1.0);
  CHECK(v.reserve_soc == 0.0);
  CHECK(v.end_soc == 0.99);
  CHECK(std::isinf(v.max_charge_kw));
  // B(v) of the paper at 100 km/h: 0.05 + 1/9 + 0.02 kWh/km.
  CHECK(v.energy().KwhPerKm(100) == Approx(0.05 + 10000.0 / 90000 + 0.02));
}

TEST_CASE("Vehicle: validation names the bad field and value", "[vehicle]") {
  struct Case {
    const char* field;
    std::function<void(Vehicle&)> spoil;
  };
  const double nan = std::nan("");
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<Case> cases = {
      {"battery_kwh", [](Vehicle& v) { v.battery_kwh = 0; }},
      {"battery_kwh", [](Vehicle& v) { v.battery_kwh = -40; }},
      {"battery_kwh", [&](Vehicle& v) { v.battery_kwh = nan; }},
      {"battery_kwh", [&](Vehicle& v) { v.battery_kwh = inf; }},
      {"max_charge_kw", [](Vehicle& v) { v.max_charge_kw = 0; }},
      {"max_charge_kw", [&](Vehicle& v) { v.max_charge_kw = nan; }},
      {"initial_soc", [](Vehicle& v) { v.initial_soc = 1.01; }},
      {"initial_soc", [](Vehicle& v) { v.initial_soc = -0.1; }},
      {"initial_soc", [&](Vehicle& v) { v.initial_soc = nan; }},
      {"reserve_soc", [](Vehicle& v) { v.reserve_soc = 1.0; }},
      {"reserve_soc", [](Vehicle& v) { v.reserve_soc = -0.01; }},
      {"reserve_soc", [&](Vehicle& v) { v.reserve_soc = nan; }},
      {"reserve_soc", [](Vehicle& v) { v.reserve_soc = 0.995; }},  // at or above end_soc 0.99
      {"end_soc", [](Vehicle& v) { v.end_soc = 1.0; }},
      {"end_soc", [](Vehicle& v) { v.end_soc = 0; }},
      {"drag_divisor",
       [](Vehicle& v) {
         v.energy_model = PaperEnergyModel({0.05, 0, 2});
       }},
      {"constant_kwh_per_km",
       [](Vehicle& v) {
         v.energy_model = PaperEnergyModel({-0.05, 90000, 2});
       }},
      {"speed_numerator",
       [&](Vehicle& v) {
         v.energy_model = PaperEnergyModel({0.05, 90000, nan});
       }},
  };
  for (const Case& c : cases) {
    Vehicle v = GenericVehicle(30);
    c.spoil(v);
    const absl::Status s = ValidateVehicle(v);
    INFO(c.field << ": " << s);
    CHECK(s.code() == absl::StatusCode::kInvalidArgument);
    CHECK(Message(s).find(c.field) != std::string::npos);
    CHECK(Message(s).find("generic-30kwh") != std::string::npos);
  }
}

TEST_CASE("Vehicle: boundary values that are allowed", "[vehicle]") {
  Vehicle v = GenericVehicle(0.5);
  v.initial_soc = 0;
  v.reserve_soc = 0.5;
  v.end_soc = 0.6;
  v.max_charge_kw = 0.1;
  CHECK(ValidateVehicle(v).ok());
  v.initial_soc = 1;
  v.energy_model = PaperEnergyModel({0, 1, 0});
  CHECK(ValidateVehicle(v).ok());
}

TEST_CASE("Vehicle: the preset catalogue", "[vehicle]") {
  std::set<std::string> names;
  for (const VehiclePreset& p : VehiclePresets()) {
    INFO(p.name);
    CHECK(names.insert(p.name).second);  // unique
    absl::StatusOr<Vehicle> v = VehicleFromPreset(p.name);
    REQUIRE(v.ok());
    CHECK(ValidateVehicle(*v).ok());
    CHECK(v->name == p.name);
    CHECK(v->battery_kwh == p.battery_kwh);
    CHECK(v->max_charge_kw == p.max_charge_kw);
  }
  CHECK(names.size() == VehiclePresetNames().size());
  const absl::StatusOr<Vehicle> tesla = VehicleFromPreset("Tesla-Model-S-85");
  REQUIRE(tesla.ok());
  CHECK(tesla->battery_kwh == 85);
  CHECK(tesla->max_charge_kw == 120);
  const absl::StatusOr<Vehicle> missing = VehicleFromPreset("trabant");
  CHECK(missing.status().code() == absl::StatusCode::kNotFound);
  CHECK(Message(missing.status()).find("renault-zoe-ze50") != std::string::npos);
  // The paper's 20-40 kWh experiment cars have no cap of their own.
  for (const char* generic : {"generic-20kwh", "generic-30kwh", "generic-40kwh"}) {
    CHECK(std::isinf(VehicleFromPreset(generic)->max_charge_kw));
  }
}

TEST_CASE("Vehicle: generic cars, protocols, energy helpers", "[vehicle]") {
  const Vehicle v = GenericVehicle(27.5);
  CHECK(v.name == "generic-27.5kwh");
  CHECK(v.battery_kwh == 27.5);
  CHECK(ValidateVehicle(v).ok());
  CHECK(v.SocOfKwh(11) == Approx(0.4));
  CHECK(v.KwhOfSoc(0.4) == Approx(11));
  Vehicle r = v;
  r.reserve_soc = 0.1;
  CHECK(r.UsableKwh(0.5) == Approx(11));
  CHECK(r.UsableKwh(0.05) == 0);

  CHECK(*ParseChargingProtocol("CP-CV") == ChargingProtocol::kCpCv);
  CHECK(*ParseChargingProtocol("cccv") == ChargingProtocol::kCcCv);
  CHECK(ChargingProtocolName(ChargingProtocol::kCcCv) == "cc-cv");
  CHECK(*ParseChargingProtocol(ChargingProtocolName(ChargingProtocol::kCpCv)) == ChargingProtocol::kCpCv);
  const absl::StatusOr<ChargingProtocol> bad = ParseChargingProtocol("cv");
  CHECK(bad.status().code() == absl::StatusCode::kInvalidArgument);
  CHECK(Message(bad.status()).find("'cv'") != std::string::npos);
}

TEST_CASE("Energy model: Describe() and ParsePaperEnergyModel round-trip", "[vehicle]") {
  const PaperEnergyModel paper;
  CHECK(paper.Describe() == "B(v) = 0.05 + v^2/90000 + 2/v kWh/km");
  absl::StatusOr<PaperEnergyModel> parsed = ParsePaperEnergyModel(paper.Describe());
  REQUIRE(parsed.ok());
  CHECK(parsed->coefficients().constant_kwh_per_km == 0.05);
  CHECK(parsed->coefficients().drag_divisor == 90000);
  CHECK(parsed->coefficients().speed_numerator == 2);
  CHECK(SameEnergyModel(*parsed, paper));

  const PaperEnergyModel other(PaperEnergyModel::Coefficients{0.0712345678, 123456.789, 1.5});
  parsed = ParsePaperEnergyModel(other.Describe());
  REQUIRE(parsed.ok());
  CHECK(SameEnergyModel(*parsed, other));  // equal to the 6 digits recorded
  CHECK_FALSE(SameEnergyModel(*parsed, paper));
  CHECK_FALSE(SameEnergyModel(paper, PaperEnergyModel(PaperEnergyModel::Coefficients{0.05, 90000, 2.001})));

  for (const char* bad : {"", "B(v) = 0.05 + v^2/90000 kWh/km", "B(v) = x + v^2/90000 + 2/v kWh/km",
                          "B(v) = 0.05 + v^3/90000 + 2/v kWh/km", "0.05 + v^2/90000 + 2/v"}) {
    CAPTURE(bad);
    CHECK(ParsePaperEnergyModel(bad).status().code() == absl::StatusCode::kInvalidArgument);
  }
}

}  // namespace
}  // namespace evr
