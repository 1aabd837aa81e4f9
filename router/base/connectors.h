#ifndef EVROUTE_ROUTER_BASE_CONNECTORS_H_
#define EVROUTE_ROUTER_BASE_CONNECTORS_H_

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace evr {

// Connector types of a charge point, or the ones a vehicle takes, as a bitmask (issue #18
// "Plugs"). The empty mask means "any": a charge point whose connectors are unknown fits every
// car, and a car that lists none takes every point (the paper's model).
using ConnectorMask = uint8_t;

enum Connector : ConnectorMask {
  kConnectorType2 = 1 << 0,    // AC IEC 62196 Type 2, socket or tethered cable
  kConnectorCcs = 1 << 1,      // DC Combined Charging System (Combo 2, and Combo 1)
  kConnectorChademo = 1 << 2,  // DC CHAdeMO
  kConnectorTesla = 1 << 3,    // Tesla's own (Supercharger, destination)
  kConnectorSchuko = 1 << 4,   // AC household socket (Schuko CEE 7/4 and other domestic ones)
  kConnectorType1 = 1 << 5,    // AC SAE J1772 Type 1
  kConnectorCee = 1 << 6,      // AC industrial CEE (blue 3-pin, red 5-pin)
  kConnectorOther = 1 << 7,    // any other connector
};
inline constexpr ConnectorMask kAnyConnector = 0;
inline constexpr int kConnectorTypeCount = 8;
// The DC ones; a car's max_dc_kw caps them, max_ac_kw the others.
inline constexpr ConnectorMask kDcConnectors = kConnectorCcs | kConnectorChademo | kConnectorTesla;

// A point with connectors `point` fits a car taking `car`: either is "any", or they share one.
inline bool ConnectorsFit(ConnectorMask car, ConnectorMask point) {
  return car == kAnyConnector || point == kAnyConnector || (car & point) != 0;
}

// "type2", "ccs", "chademo", "tesla", "schuko", "type1", "cee", "other" for one bit.
const char* ConnectorName(Connector connector);
// Names joined by ','; "any" for the empty mask.
std::string ConnectorMaskName(ConnectorMask mask);
// One name (case-insensitive; also "combo"/"ccs2" for CCS, "j1772" for Type 1), or nullopt.
std::optional<Connector> ParseConnectorName(std::string_view name);

// One BNetzA "Steckertypen" cell, e.g. "AC Steckdose Typ 2, DC Kupplung Combo" (',' or ';'
// between types). Known spellings of the 2019 and 2022 registers map to their type; any other
// non-empty part is kConnectorOther; an empty cell (or "0") is the empty mask.
ConnectorMask ParseBnetzaConnectors(std::string_view cell);

// An OSM socket key's type ("type2" from "socket:type2" / "socket:type2:output"), or nullopt
// when the key is not a socket type (e.g. "socket:type2:voltage" asks for the base key only).
std::optional<Connector> OsmSocketConnector(std::string_view socket_type);
// The documented default power in kW of an OSM socket type whose station gives no output
// (docs/models.md "Plugs"); 0 for a type without a default.
double OsmSocketDefaultKw(std::string_view socket_type);

}  // namespace evr

#endif  // EVROUTE_ROUTER_BASE_CONNECTORS_H_
