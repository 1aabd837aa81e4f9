#ifndef EVROUTE_CSDB_STATION_H_
#define EVROUTE_CSDB_STATION_H_

#include <compare>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace evr::csdb {

// The CSDB's own station id (csdb/ must not include router/): the station's index in the data set
// or station file it was loaded from, which is also what the router calls a StationId, so the two
// agree on the wire ("stations/17") without sharing a header.
class StationId {
 public:
  static constexpr uint32_t kInvalidValue = std::numeric_limits<uint32_t>::max();
  constexpr StationId() = default;
  constexpr explicit StationId(uint32_t value) : value_(value) {}
  constexpr uint32_t value() const { return value_; }
  constexpr bool valid() const { return value_ != kInvalidValue; }
  constexpr auto operator<=>(const StationId&) const = default;
  template <typename H>
  friend H AbslHashValue(H h, StationId id) {
    return H::combine(std::move(h), id.value_);
  }

 private:
  uint32_t value_ = kInvalidValue;
};

// The connector types of a charge point, or the ones a car takes, as a bitmask (issue #18
// "Plugs"). The bits mean what router/base/connectors.h's ConnectorMask bits mean (csdb/ cannot
// include it; server/ translates, and the wire carries the same bits): 1 Type 2, 2 CCS, 4 CHAdeMO,
// 8 Tesla, 16 Schuko, 32 Type 1, 64 CEE, 128 other. 0 is "any": a point whose connectors are
// unknown fits every car, and a car that lists none takes every point (the paper's model).
using Connectors = uint8_t;
inline constexpr Connectors kAnyConnectors = 0;

// A car taking `car` can use a point with `point`: either is "any", or they share a type.
inline bool ConnectorsFit(Connectors car, Connectors point) {
  return car == kAnyConnectors || point == kAnyConnectors || (car & point) != 0;
}

struct ChargePoint {
  double power_kw = 0;
  Connectors connectors = kAnyConnectors;
};

// Charge points of one kind: `points` of them with these connectors at `power_kw` (the data set's
// plug sections). A station's points are its groups' points in group order.
struct PointGroup {
  Connectors connectors = kAnyConnectors;
  double power_kw = 0;
  uint32_t points = 0;
};

struct Station {
  StationId id;
  std::string source_id;  // where it came from, e.g. "bnetza:1234"
  std::string name;
  double lat = 0;
  double lon = 0;
  std::vector<ChargePoint> points;  // in group order (see PointGroup)
};

// The points of `groups`, in order: what Station::points holds.
std::vector<ChargePoint> PointsOfGroups(const std::vector<PointGroup>& groups);

}  // namespace evr::csdb

#endif  // EVROUTE_CSDB_STATION_H_
