#include "router/network/road_class.h"

#include "absl/strings/string_view.h"

namespace evr {
namespace {
constexpr std::array<absl::string_view, kRoadClassCount> kNames = {
    "motorway",     "motorway_link", "trunk",          "trunk_link", "primary",
    "primary_link", "secondary",     "secondary_link", "tertiary",   "tertiary_link",
    "unclassified", "residential",   "living_street",  "service",    "station_access"};
}  // namespace

absl::string_view RoadClassName(RoadClass c) { return kNames[static_cast<size_t>(Index(c))]; }

std::optional<RoadClass> ParseRoadClass(absl::string_view value) {
  for (size_t i = 0; i < kNames.size(); ++i) {
    if (kNames[i] == value) return static_cast<RoadClass>(i);
  }
  return std::nullopt;
}

}  // namespace evr
