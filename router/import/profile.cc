#include "router/import/profile.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "absl/strings/ascii.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "absl/strings/string_view.h"
#include "absl/strings/strip.h"

namespace evr {
namespace {

constexpr double kMphToKmh = 1.609344;
constexpr double kKnotToKmh = 1.852;
constexpr double kMaxPlausibleKmh = 400;
constexpr double kWalkKmh = 7;

struct ClassDefault {
  RoadClass road_class;
  double speed_kmh;
};
// Typical speeds where OSM gives no maxspeed; near OSRM's car profile, motorway at the cap.
constexpr ClassDefault kDefaultSpeeds[] = {
    {RoadClass::kMotorway, 130},    {RoadClass::kMotorwayLink, 60},  {RoadClass::kTrunk, 100},
    {RoadClass::kTrunkLink, 50},    {RoadClass::kPrimary, 80},       {RoadClass::kPrimaryLink, 50},
    {RoadClass::kSecondary, 70},    {RoadClass::kSecondaryLink, 40}, {RoadClass::kTertiary, 60},
    {RoadClass::kTertiaryLink, 40}, {RoadClass::kUnclassified, 50},  {RoadClass::kResidential, 30},
    {RoadClass::kLivingStreet, 7},  {RoadClass::kService, 20},       {RoadClass::kStationAccess, 50},
};

Profile EmptyProfile() {
  Profile p;
  for (const ClassDefault& d : kDefaultSpeeds) {
    p.rule(d.road_class).default_speed_kmh = d.speed_kmh;
    p.rule(d.road_class).max_speed_kmh = 130;
  }
  return p;
}

Profile PaperProfile() {
  Profile p = EmptyProfile();
  p.name = "paper";
  for (RoadClass c : {RoadClass::kMotorway, RoadClass::kMotorwayLink, RoadClass::kTrunk, RoadClass::kTrunkLink,
                      RoadClass::kPrimary, RoadClass::kPrimaryLink, RoadClass::kSecondary, RoadClass::kSecondaryLink}) {
    p.rule(c).included = true;
  }
  return p;
}

Profile CarProfile() {
  Profile p = PaperProfile();
  p.name = "car";
  for (RoadClass c : {RoadClass::kTertiary, RoadClass::kTertiaryLink, RoadClass::kUnclassified, RoadClass::kResidential,
                      RoadClass::kLivingStreet, RoadClass::kService}) {
    p.rule(c).included = true;
  }
  return p;
}

Profile AutobahnProfile() {
  Profile p = PaperProfile();
  p.name = "autobahn";
  p.rule(RoadClass::kMotorway).speed_choices_kmh = {110, 90};
  return p;
}

// Implicit limits of the national "zone" codes that OSM uses in maxspeed (wiki: Speed limits by
// country). Only those frequent in our regions; others fall back to the class default.
struct ZoneLimit {
  absl::string_view code;
  double kmh;  // 0: no limit
};
constexpr ZoneLimit kZoneLimits[] = {
    {"DE:urban", 50},        {"DE:rural", 100},       {"DE:motorway", 0},   {"DE:living_street", 7},
    {"DE:bicycle_road", 30}, {"DE:zone30", 30},       {"DE:zone:30", 30},   {"DE:zone20", 20},
    {"DE:zone:20", 20},      {"DE:zone10", 10},       {"DE:zone:10", 10},   {"DE:trunk", 0},
    {"AT:urban", 50},        {"AT:rural", 100},       {"AT:motorway", 130}, {"AT:trunk", 100},
    {"CH:urban", 50},        {"CH:rural", 80},        {"CH:trunk", 100},    {"CH:motorway", 120},
    {"FR:urban", 50},        {"FR:rural", 80},        {"FR:motorway", 130}, {"FR:zone30", 30},
    {"ES:urban", 50},        {"ES:rural", 90},        {"ES:motorway", 120}, {"AD:urban", 50},
    {"AD:rural", 90},        {"IT:urban", 50},        {"IT:rural", 90},     {"IT:motorway", 130},
    {"LI:urban", 50},        {"LI:rural", 80},        {"NL:urban", 50},     {"NL:rural", 80},
    {"NL:motorway", 130},    {"BE:urban", 50},        {"BE:motorway", 120}, {"GB:nsl_single", 96.56},
    {"GB:nsl_dual", 112.65}, {"GB:motorway", 112.65}, {"IM:nsl_single", 0}, {"IM:nsl_dual", 0},
    {"IM:motorway", 0},      {"PL:urban", 50},        {"PL:rural", 90},     {"PL:motorway", 140},
    {"CZ:urban", 50},        {"CZ:rural", 90},        {"CZ:motorway", 130}, {"DK:urban", 50},
    {"DK:rural", 80},        {"DK:motorway", 130},    {"LU:urban", 50},     {"LU:rural", 90},
    {"LU:motorway", 130},
};

MaxspeedValue ParseSingleMaxspeed(absl::string_view raw) {
  absl::string_view v = absl::StripAsciiWhitespace(raw);
  using Kind = MaxspeedValue::Kind;
  if (v.empty()) return {Kind::kUseDefault, 0};
  if (v == "none" || v == "unlimited") return {Kind::kNoLimit, 0};
  if (v == "signals" || v == "variable" || v == "implicit" || v == "default") {
    return {Kind::kUseDefault, 0};
  }
  if (v == "walk") return {Kind::kSpeed, kWalkKmh};
  for (const ZoneLimit& z : kZoneLimits) {
    if (absl::EqualsIgnoreCase(z.code, v)) {
      return z.kmh > 0 ? MaxspeedValue{Kind::kSpeed, z.kmh} : MaxspeedValue{Kind::kNoLimit, 0};
    }
  }
  if (v.size() > 3 && v[2] == ':' && absl::ascii_isalpha(static_cast<unsigned char>(v[0]))) {
    return {Kind::kUseDefault, 0};  // a zone code we do not know: the class default is closest
  }
  double factor = 1;
  if (absl::ConsumeSuffix(&v, "mph")) {
    factor = kMphToKmh;
  } else if (absl::ConsumeSuffix(&v, "knots")) {
    factor = kKnotToKmh;
  } else if (!absl::ConsumeSuffix(&v, "km/h")) {
    absl::ConsumeSuffix(&v, "kmh") || absl::ConsumeSuffix(&v, "kph");
  }
  v = absl::StripAsciiWhitespace(v);
  double number = 0;
  // SimpleAtod accepts "nan" and "inf": the range check below rejects them.
  if (v.empty() || !absl::ascii_isdigit(static_cast<unsigned char>(v[0])) || !absl::SimpleAtod(v, &number)) {
    return {Kind::kInvalid, 0};
  }
  const double kmh = number * factor;
  if (!std::isfinite(kmh) || kmh <= 0 || kmh > kMaxPlausibleKmh) return {Kind::kInvalid, 0};
  return {Kind::kSpeed, kmh};
}

absl::Status ParseLine(absl::string_view line, int line_number, Profile* p) {
  std::vector<absl::string_view> words = absl::StrSplit(line, absl::ByAnyChar(" \t"), absl::SkipEmpty());
  if (words.empty()) return absl::OkStatus();
  auto error = [&](absl::string_view what) {
    return absl::InvalidArgumentError(absl::StrCat("profile line ", line_number, ": ", what));
  };
  auto number = [&](size_t i, double* out) -> absl::Status {
    if (i >= words.size() || !absl::SimpleAtod(words[i], out) || !std::isfinite(*out) || *out <= 0) {
      return error(absl::StrCat("expected a positive number after '", words[i - 1], "'"));
    }
    return absl::OkStatus();
  };
  auto road_class = [&](size_t i) -> absl::StatusOr<RoadClass> {
    if (i >= words.size()) return error("expected a road class");
    std::optional<RoadClass> c = ParseRoadClass(words[i]);
    if (!c) return error(absl::StrCat("unknown road class '", words[i], "'"));
    return *c;
  };
  const absl::string_view key = words[0];
  if (key == "name") {
    if (words.size() != 2) return error("name takes one word");
    p->name = std::string(words[1]);
  } else if (key == "base") {
    if (words.size() != 2) return error("base takes one built-in profile name");
    const std::string keep_name = p->name;
    absl::StatusOr<Profile> base = BuiltinProfile(words[1]);
    if (!base.ok()) return error(base.status().message());
    *p = *std::move(base);
    if (!keep_name.empty()) p->name = keep_name;
  } else if (key == "class") {
    absl::StatusOr<RoadClass> c = road_class(1);
    if (!c.ok()) return c.status();
    Profile::ClassRule& rule = p->rule(*c);
    rule.included = true;
    for (size_t i = 2; i < words.size(); ++i) {
      if (words[i] == "speed") {
        if (absl::Status s = number(++i, &rule.default_speed_kmh); !s.ok()) return s;
      } else if (words[i] == "max") {
        if (absl::Status s = number(++i, &rule.max_speed_kmh); !s.ok()) return s;
      } else if (words[i] == "choices") {
        rule.speed_choices_kmh.clear();
        while (i + 1 < words.size()) {
          double kmh = 0;
          if (absl::Status s = number(++i, &kmh); !s.ok()) return s;
          rule.speed_choices_kmh.push_back(kmh);
        }
      } else {
        return error(absl::StrCat("unknown class option '", words[i], "'"));
      }
    }
  } else if (key == "exclude") {
    absl::StatusOr<RoadClass> c = road_class(1);
    if (!c.ok()) return c.status();
    p->rule(*c).included = false;
  } else if (key == "graphml_default_class") {
    absl::StatusOr<RoadClass> c = road_class(1);
    if (!c.ok()) return c.status();
    p->graphml_default_class = *c;
  } else if (key == "station_access") {
    if (absl::Status s = number(1, &p->station_detour_factor); !s.ok()) return s;
    if (absl::Status s = number(2, &p->station_access_speed_kmh); !s.ok()) return s;
  } else {
    return error(absl::StrCat("unknown statement '", key, "'"));
  }
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<Profile> BuiltinProfile(absl::string_view name) {
  if (name == "paper") return PaperProfile();
  if (name == "car") return CarProfile();
  if (name == "autobahn") return AutobahnProfile();
  return absl::NotFoundError(
      absl::StrCat("no built-in profile '", name, "' (known: ", absl::StrJoin(BuiltinProfileNames(), ", "), ")"));
}

std::vector<std::string> BuiltinProfileNames() { return {"paper", "car", "autobahn"}; }

absl::StatusOr<Profile> ParseProfile(absl::string_view text) {
  Profile p = EmptyProfile();
  int line_number = 0;
  for (absl::string_view line : absl::StrSplit(text, '\n')) {
    ++line_number;
    if (size_t hash = line.find('#'); hash != absl::string_view::npos) line = line.substr(0, hash);
    if (absl::Status s = ParseLine(line, line_number, &p); !s.ok()) return s;
  }
  if (p.name.empty()) p.name = "custom";
  bool any = false;
  for (const Profile::ClassRule& r : p.classes) any = any || r.included;
  if (!any) return absl::InvalidArgumentError("profile includes no road class");
  return p;
}

absl::StatusOr<Profile> LoadProfile(absl::string_view name_or_path) {
  absl::StatusOr<Profile> builtin = BuiltinProfile(name_or_path);
  if (builtin.ok()) return builtin;
  std::ifstream in{std::string(name_or_path)};
  if (!in) {
    return absl::NotFoundError(absl::StrCat("'", name_or_path, "' is neither a built-in profile (",
                                            absl::StrJoin(BuiltinProfileNames(), ", "),
                                            ") nor a readable profile file"));
  }
  std::stringstream text;
  text << in.rdbuf();
  absl::StatusOr<Profile> p = ParseProfile(text.str());
  if (!p.ok()) {
    return absl::InvalidArgumentError(absl::StrCat(name_or_path, ": ", p.status().message()));
  }
  return p;
}

std::string Profile::ToText() const {
  std::string out = absl::StrCat("name ", name, "\n");
  for (int i = 0; i < kRoadClassCount; ++i) {
    const ClassRule& r = classes[static_cast<size_t>(i)];
    if (!r.included) continue;
    absl::StrAppend(&out, "class ", RoadClassName(static_cast<RoadClass>(i)), " speed ", r.default_speed_kmh, " max ",
                    r.max_speed_kmh);
    if (!r.speed_choices_kmh.empty()) {
      absl::StrAppend(&out, " choices ", absl::StrJoin(r.speed_choices_kmh, " "));
    }
    out += "\n";
  }
  absl::StrAppend(&out, "graphml_default_class ", RoadClassName(graphml_default_class), "\n");
  absl::StrAppend(&out, "station_access ", station_detour_factor, " ", station_access_speed_kmh, "\n");
  return out;
}

MaxspeedValue ParseMaxspeed(absl::string_view value) {
  using Kind = MaxspeedValue::Kind;
  MaxspeedValue lowest{Kind::kUseDefault, 0};
  bool seen_any = false;
  for (absl::string_view part : absl::StrSplit(value, ';', absl::SkipWhitespace())) {
    MaxspeedValue v = ParseSingleMaxspeed(part);
    if (v.kind == Kind::kInvalid) return v;
    if (!seen_any || (v.kind == Kind::kSpeed && (lowest.kind != Kind::kSpeed || v.kmh < lowest.kmh))) {
      lowest = v;
    }
    seen_any = true;
  }
  return lowest;
}

double ResolveSpeedKmh(const Profile& profile, RoadClass c, absl::string_view maxspeed, bool* invalid) {
  const Profile::ClassRule& rule = profile.rule(c);
  const MaxspeedValue v = ParseMaxspeed(maxspeed);
  if (invalid) *invalid = v.kind == MaxspeedValue::Kind::kInvalid;
  double kmh = rule.default_speed_kmh;
  if (v.kind == MaxspeedValue::Kind::kSpeed) kmh = v.kmh;
  // "none" means no posted limit, not that a country road is driven at motorway speed: the
  // class default (130 km/h for motorways) is what drivers do there.
  return std::min(kmh, rule.max_speed_kmh);
}

std::vector<double> SpeedAlternatives(const Profile& profile, RoadClass c, double free_flow_kmh) {
  std::vector<double> speeds = {free_flow_kmh};
  for (double kmh : profile.rule(c).speed_choices_kmh) {
    if (kmh < free_flow_kmh) speeds.push_back(kmh);
  }
  std::sort(speeds.begin() + 1, speeds.end(), std::greater<>());
  speeds.erase(std::unique(speeds.begin(), speeds.end()), speeds.end());
  return speeds;
}

std::vector<float> SpeedLevelCaps(const Profile& profile) {
  std::vector<float> caps;
  for (const Profile::ClassRule& rule : profile.classes) {
    if (!rule.included) continue;
    for (double kmh : rule.speed_choices_kmh) caps.push_back(static_cast<float>(kmh));
  }
  std::sort(caps.begin(), caps.end(), std::greater<>());
  caps.erase(std::unique(caps.begin(), caps.end()), caps.end());
  caps.insert(caps.begin(), 0.0f);
  return caps;
}

}  // namespace evr
