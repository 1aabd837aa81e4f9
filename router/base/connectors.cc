#include "router/base/connectors.h"

#include <cctype>

namespace evr {
namespace {

std::string Lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '"')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '"' || s.back() == '\r')) {
    s.remove_suffix(1);
  }
  return s;
}

bool Contains(const std::string& s, std::string_view part) { return s.find(part) != std::string::npos; }

// One type as the register spells it ("AC Steckdose Typ 2", "DC Kupplung Combo", "DC CHAdeMO",
// "AC Schuko", "AC CEE 5 polig", "Steckdose Typ 1", "Tesla", "Typ 2 / Tesla"), lower-cased.
ConnectorMask BnetzaPart(const std::string& p) {
  ConnectorMask m = 0;
  if (Contains(p, "combo") || Contains(p, "ccs")) m |= kConnectorCcs;
  if (Contains(p, "chademo")) m |= kConnectorChademo;
  if (Contains(p, "tesla")) m |= kConnectorTesla;
  if (Contains(p, "schuko")) m |= kConnectorSchuko;
  if (Contains(p, "cee")) m |= kConnectorCee;
  if (Contains(p, "typ 1") || Contains(p, "type 1")) m |= kConnectorType1;
  // "Typ 2" names the AC plug unless it only describes a Combo or Tesla inlet ("DC Kupplung
  // Tesla Typ 2" is a Supercharger's).
  if ((Contains(p, "typ 2") || Contains(p, "type 2")) && !Contains(p, "dc ")) m |= kConnectorType2;
  return m == 0 ? ConnectorMask{kConnectorOther} : m;
}

}  // namespace

const char* ConnectorName(Connector connector) {
  switch (connector) {
    case kConnectorType2:
      return "type2";
    case kConnectorCcs:
      return "ccs";
    case kConnectorChademo:
      return "chademo";
    case kConnectorTesla:
      return "tesla";
    case kConnectorSchuko:
      return "schuko";
    case kConnectorType1:
      return "type1";
    case kConnectorCee:
      return "cee";
    case kConnectorOther:
      return "other";
  }
  return "?";
}

std::string ConnectorMaskName(ConnectorMask mask) {
  if (mask == kAnyConnector) return "any";
  std::string out;
  for (int bit = 0; bit < kConnectorTypeCount; ++bit) {
    if ((mask & (1 << bit)) == 0) continue;
    if (!out.empty()) out += ',';
    out += ConnectorName(static_cast<Connector>(1 << bit));
  }
  return out;
}

std::optional<Connector> ParseConnectorName(std::string_view name) {
  const std::string n = Lower(Trim(name));
  for (int bit = 0; bit < kConnectorTypeCount; ++bit) {
    const Connector c = static_cast<Connector>(1 << bit);
    if (n == ConnectorName(c)) return c;
  }
  if (n == "combo" || n == "ccs2" || n == "ccs1") return kConnectorCcs;
  if (n == "j1772") return kConnectorType1;
  return std::nullopt;
}

ConnectorMask ParseBnetzaConnectors(std::string_view cell) {
  ConnectorMask m = 0;
  size_t start = 0;
  while (start <= cell.size()) {
    size_t end = cell.find_first_of(",;", start);
    if (end == std::string_view::npos) end = cell.size();
    const std::string_view part = Trim(cell.substr(start, end - start));
    if (!part.empty() && part != "0") m |= BnetzaPart(Lower(part));
    start = end + 1;
  }
  return m;
}

namespace {

struct OsmSocket {
  std::string_view key;
  Connector connector;
  double default_kw;
};

// OSM's socket:* types (wiki "Key:socket") with a default power for stations that tag no
// output: each the usual public rating of the type (docs/models.md "Plugs").
constexpr OsmSocket kOsmSockets[] = {
    {"type2", kConnectorType2, 22},
    {"type2_cable", kConnectorType2, 22},
    {"type2_combo", kConnectorCcs, 50},
    {"type1_combo", kConnectorCcs, 50},
    {"chademo", kConnectorChademo, 50},
    {"tesla_supercharger", kConnectorTesla, 120},
    {"tesla_supercharger_ccs", kConnectorCcs, 120},
    {"tesla_destination", kConnectorTesla, 11},
    {"tesla_standard", kConnectorTesla, 11},
    {"type1", kConnectorType1, 7.4},
    {"schuko", kConnectorSchuko, 3.7},
    {"typee", kConnectorSchuko, 3.7},
    {"bs1363", kConnectorSchuko, 3},
    {"cee_blue", kConnectorCee, 3.7},
    {"cee_red_16a", kConnectorCee, 11},
    {"cee_red_32a", kConnectorCee, 22},
    {"cee_red_63a", kConnectorCee, 43},
    {"cee_red_125a", kConnectorCee, 43},
    {"type3c", kConnectorOther, 22},
    {"gb_dc", kConnectorOther, 50},
    {"gb_ac", kConnectorOther, 7},
    {"nacs", kConnectorTesla, 120},
};

const OsmSocket* FindOsmSocket(std::string_view type) {
  for (const OsmSocket& s : kOsmSockets) {
    if (s.key == type) return &s;
  }
  return nullptr;
}

}  // namespace

std::optional<Connector> OsmSocketConnector(std::string_view socket_type) {
  if (socket_type.empty() || socket_type.find(':') != std::string_view::npos) return std::nullopt;
  if (const OsmSocket* s = FindOsmSocket(socket_type)) return s->connector;
  return kConnectorOther;
}

double OsmSocketDefaultKw(std::string_view socket_type) {
  const OsmSocket* s = FindOsmSocket(socket_type);
  return s == nullptr ? 0 : s->default_kw;
}

}  // namespace evr
