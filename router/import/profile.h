#ifndef EVROUTE_ROUTER_IMPORT_PROFILE_H_
#define EVROUTE_ROUTER_IMPORT_PROFILE_H_

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "router/network/road_class.h"

namespace evr {

// Which roads to keep and how fast they are driven. Built-in profiles: "paper" (the default:
// motorway..secondary and links), "car" (adds tertiary..service), "autobahn" (paper + speed choice
// 130/110/90 km/h on motorways, for the ETISplus skeleton where every link is motorway).
struct Profile {
  struct ClassRule {
    bool included = false;
    double default_speed_kmh = 50;  // when the way has no usable maxspeed
    double max_speed_kmh = 130;     // cap on any speed of this class
    // Lower speeds a driver may choose on this class; each becomes a (time, energy) alternative
    // of the arc, beside the free-flow speed. Empty: no choice.
    std::vector<double> speed_choices_kmh;
  };

  std::string name;
  std::array<ClassRule, kRoadClassCount> classes;
  // Class of GraphML edges that carry no "highway" attribute.
  RoadClass graphml_default_class = RoadClass::kMotorway;
  // Access leg from the network to a charging station: straight line x factor, at this speed.
  double station_detour_factor = 1.3;
  double station_access_speed_kmh = 50;

  const ClassRule& rule(RoadClass c) const { return classes[static_cast<size_t>(Index(c))]; }
  ClassRule& rule(RoadClass c) { return classes[static_cast<size_t>(Index(c))]; }

  // The profile as text in the file format below; feeds the data set fingerprint.
  std::string ToText() const;
};

absl::StatusOr<Profile> BuiltinProfile(absl::string_view name);
std::vector<std::string> BuiltinProfileNames();

// Profile file format, one statement a line, '#' starts a comment:
//   name NAME
//   base paper|car|autobahn          (start from a built-in; default: an empty profile)
//   class CLASS [speed KMH] [max KMH] [choices KMH KMH ...]   (includes the class)
//   exclude CLASS
//   graphml_default_class CLASS
//   station_access FACTOR KMH
absl::StatusOr<Profile> ParseProfile(absl::string_view text);
// NAME of a built-in, else a path to a profile file.
absl::StatusOr<Profile> LoadProfile(absl::string_view name_or_path);

// Interpretation of an OSM maxspeed value for a way of class `c`.
struct MaxspeedValue {
  enum class Kind { kSpeed, kNoLimit, kUseDefault, kInvalid };
  Kind kind = Kind::kUseDefault;
  double kmh = 0;
};
// Numbers ("50", "50 km/h", "30 mph", "10 knots"), "none", "signals", "variable", "walk",
// and zone codes like "DE:urban", "DE:rural", "DE:motorway", "DE:zone30", "AT:rural", "GB:nsl_single".
// A list "50;70" takes the lowest. NaN, infinity, zero, negative and > 400 km/h are kInvalid.
MaxspeedValue ParseMaxspeed(absl::string_view value);

// Speed of a way of class `c` with the given maxspeed tag (empty: none given), after the profile's
// default and cap. "none" (no limit) gives the class default. `invalid` is set when the tag was present but unusable.
double ResolveSpeedKmh(const Profile& profile, RoadClass c, absl::string_view maxspeed, bool* invalid);

// The speeds an arc of class `c` can be driven at: its free-flow speed first, then the profile's
// lower choices.
std::vector<double> SpeedAlternatives(const Profile& profile, RoadClass c, double free_flow_kmh);

// Speed levels (network/speed_levels.h) for this profile.
// Level 0 is free flow (no cap); level k > 0 caps at the k-th fastest speed choice of the
// profile. Profiles without speed choice have one level.
std::vector<float> SpeedLevelCaps(const Profile& profile);  // 0 for "no cap", then descending km/h

}  // namespace evr

#endif  // EVROUTE_ROUTER_IMPORT_PROFILE_H_
