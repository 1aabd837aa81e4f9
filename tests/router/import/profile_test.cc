#include "router/import/profile.h"

#include <cmath>

#include <catch2/catch.hpp>

namespace evr {
namespace {

using Kind = MaxspeedValue::Kind;

TEST_CASE("Profile: maxspeed forms", "[profile]") {
  CHECK(ParseMaxspeed("50").kind == Kind::kSpeed);
  CHECK(ParseMaxspeed("50").kmh == Approx(50));
  CHECK(ParseMaxspeed("50 km/h").kmh == Approx(50));
  CHECK(ParseMaxspeed("30 mph").kmh == Approx(48.28032));
  CHECK(ParseMaxspeed("30mph").kmh == Approx(48.28032));
  CHECK(ParseMaxspeed("10 knots").kmh == Approx(18.52));
  CHECK(ParseMaxspeed("none").kind == Kind::kNoLimit);
  CHECK(ParseMaxspeed("signals").kind == Kind::kUseDefault);
  CHECK(ParseMaxspeed("variable").kind == Kind::kUseDefault);
  CHECK(ParseMaxspeed("walk").kmh == Approx(7));
  CHECK(ParseMaxspeed("DE:urban").kmh == Approx(50));
  CHECK(ParseMaxspeed("DE:rural").kmh == Approx(100));
  CHECK(ParseMaxspeed("de:rural").kmh == Approx(100));
  CHECK(ParseMaxspeed("DE:motorway").kind == Kind::kNoLimit);
  CHECK(ParseMaxspeed("DE:zone30").kmh == Approx(30));
  CHECK(ParseMaxspeed("GB:nsl_single").kmh == Approx(96.56));
  CHECK(ParseMaxspeed("XX:whatever").kind == Kind::kUseDefault);
  // A list (as on Andorra's way with alternating limits) takes the lowest.
  CHECK(ParseMaxspeed("90;30;90;30").kmh == Approx(30));
  CHECK(ParseMaxspeed("").kind == Kind::kUseDefault);
}

TEST_CASE("Profile: unusable maxspeed values are invalid, never a speed", "[profile]") {
  for (const char* bad : {"nan", "NaN", "inf", "-50", "0", "abc", "50 furlongs", "1e9", "401"}) {
    INFO(bad);
    CHECK(ParseMaxspeed(bad).kind == Kind::kInvalid);
  }
  CHECK(ParseMaxspeed("50;nan").kind == Kind::kInvalid);
}

TEST_CASE("Profile: speeds resolve to class default and cap", "[profile]") {
  const Profile p = *BuiltinProfile("paper");
  bool invalid = false;
  CHECK(ResolveSpeedKmh(p, RoadClass::kMotorway, "", &invalid) == Approx(130));
  CHECK_FALSE(invalid);
  CHECK(ResolveSpeedKmh(p, RoadClass::kMotorway, "none", &invalid) == Approx(130));
  CHECK(ResolveSpeedKmh(p, RoadClass::kMotorway, "200", &invalid) == Approx(130));  // capped
  CHECK(ResolveSpeedKmh(p, RoadClass::kPrimary, "none", &invalid) == Approx(80));   // class default
  CHECK(ResolveSpeedKmh(p, RoadClass::kPrimary, "70", &invalid) == Approx(70));
  CHECK(ResolveSpeedKmh(p, RoadClass::kPrimary, "nan", &invalid) == Approx(80));
  CHECK(invalid);
}

TEST_CASE("Profile: built-ins include the right classes", "[profile]") {
  const Profile paper = *BuiltinProfile("paper");
  const Profile car = *BuiltinProfile("car");
  for (RoadClass c : {RoadClass::kMotorway, RoadClass::kSecondaryLink}) {
    CHECK(paper.rule(c).included);
    CHECK(car.rule(c).included);
  }
  for (RoadClass c : {RoadClass::kTertiary, RoadClass::kResidential, RoadClass::kService}) {
    CHECK_FALSE(paper.rule(c).included);
    CHECK(car.rule(c).included);
  }
  CHECK_FALSE(car.rule(RoadClass::kStationAccess).included);
  const Profile autobahn = *BuiltinProfile("autobahn");
  CHECK(SpeedAlternatives(autobahn, RoadClass::kMotorway, 130) == std::vector<double>{130, 110, 90});
  CHECK(SpeedAlternatives(autobahn, RoadClass::kMotorway, 100) == std::vector<double>{100, 90});
  CHECK(SpeedAlternatives(paper, RoadClass::kMotorway, 130) == std::vector<double>{130});
  CHECK_FALSE(BuiltinProfile("bike").ok());
}

TEST_CASE("Profile: file format parses, round-trips and reports errors with lines", "[profile]") {
  const absl::StatusOr<Profile> p = ParseProfile(
      "# my profile\nname mine\nbase paper\nclass motorway speed 120 max 120 choices 100 80\n"
      "exclude secondary_link\nclass tertiary speed 55\nstation_access 1.5 40\n");
  REQUIRE(p.ok());
  CHECK(p->name == "mine");
  CHECK(p->rule(RoadClass::kMotorway).default_speed_kmh == Approx(120));
  CHECK(p->rule(RoadClass::kMotorway).speed_choices_kmh == std::vector<double>{100, 80});
  CHECK_FALSE(p->rule(RoadClass::kSecondaryLink).included);
  CHECK(p->rule(RoadClass::kTertiary).included);
  CHECK(p->station_detour_factor == Approx(1.5));
  const absl::StatusOr<Profile> again = ParseProfile(p->ToText());
  REQUIRE(again.ok());
  CHECK(again->ToText() == p->ToText());

  absl::StatusOr<Profile> bad = ParseProfile("name x\nclass motorway speed fast\n");
  REQUIRE_FALSE(bad.ok());
  CHECK(std::string(bad.status().message()).find("line 2") != std::string::npos);
  CHECK_FALSE(ParseProfile("class highway_to_hell\n").ok());
  CHECK_FALSE(ParseProfile("name nothing\n").ok());  // no class included
  CHECK_FALSE(LoadProfile("/nonexistent/profile.txt").ok());
}

}  // namespace
}  // namespace evr
