#ifndef EVROUTE_ROUTER_NETWORK_ROAD_CLASS_H_
#define EVROUTE_ROUTER_NETWORK_ROAD_CLASS_H_

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

#include "absl/strings/string_view.h"

namespace evr {

// OSM highway classes the importers know, plus the synthetic leg to a charging station.
enum class RoadClass : uint8_t {
  kMotorway,
  kMotorwayLink,
  kTrunk,
  kTrunkLink,
  kPrimary,
  kPrimaryLink,
  kSecondary,
  kSecondaryLink,
  kTertiary,
  kTertiaryLink,
  kUnclassified,
  kResidential,
  kLivingStreet,
  kService,
  kStationAccess,
};
inline constexpr int kRoadClassCount = 15;

// The OSM tag value ("motorway_link"); "station_access" for the synthetic class.
absl::string_view RoadClassName(RoadClass c);
std::optional<RoadClass> ParseRoadClass(absl::string_view osm_highway_value);

inline constexpr int Index(RoadClass c) { return static_cast<int>(c); }

}  // namespace evr

#endif  // EVROUTE_ROUTER_NETWORK_ROAD_CLASS_H_
