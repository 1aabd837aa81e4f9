#include "router/base/connectors.h"

#include <catch2/catch.hpp>

namespace evr {
namespace {

TEST_CASE("Connectors: the BNetzA register's spellings", "[connectors]") {
  // Every spelling in the 2019 and 2022 registers (counted in the real files).
  CHECK(ParseBnetzaConnectors("AC Steckdose Typ 2") == kConnectorType2);
  CHECK(ParseBnetzaConnectors("AC Kupplung Typ 2") == kConnectorType2);
  CHECK(ParseBnetzaConnectors("DC Kupplung Combo") == kConnectorCcs);
  CHECK(ParseBnetzaConnectors("DC CHAdeMO") == kConnectorChademo);
  CHECK(ParseBnetzaConnectors("AC Schuko") == kConnectorSchuko);
  CHECK(ParseBnetzaConnectors("AC CEE 5 polig") == kConnectorCee);
  CHECK(ParseBnetzaConnectors("AC CEE 3 polig; AC CEE 5 polig") == kConnectorCee);
  CHECK(ParseBnetzaConnectors("Steckdose Typ 1") == kConnectorType1);
  CHECK(ParseBnetzaConnectors("Tesla") == kConnectorTesla);
  CHECK(ParseBnetzaConnectors("Typ 2 / Tesla") == (kConnectorType2 | kConnectorTesla));
  CHECK(ParseBnetzaConnectors("DC Kupplung Tesla Typ 2") == kConnectorTesla);
  CHECK(ParseBnetzaConnectors("AC Kupplung Typ 2, DC CHAdeMO, DC Kupplung Combo") ==
        (kConnectorType2 | kConnectorChademo | kConnectorCcs));
  CHECK(ParseBnetzaConnectors("Induktiv") == kConnectorOther);
  CHECK(ParseBnetzaConnectors("") == kAnyConnector);
  CHECK(ParseBnetzaConnectors(" 0 ") == kAnyConnector);
}

TEST_CASE("Connectors: names, OSM socket keys and their default powers", "[connectors]") {
  for (int bit = 0; bit < kConnectorTypeCount; ++bit) {
    const Connector c = static_cast<Connector>(1 << bit);
    CHECK(ParseConnectorName(ConnectorName(c)) == c);
  }
  CHECK(ParseConnectorName("CCS2") == kConnectorCcs);
  CHECK(ParseConnectorName(" Type2 ") == kConnectorType2);
  CHECK(!ParseConnectorName("plug").has_value());
  CHECK(ConnectorMaskName(kAnyConnector) == "any");
  CHECK(ConnectorMaskName(kConnectorType2 | kConnectorChademo) == "type2,chademo");

  CHECK(OsmSocketConnector("type2_combo") == kConnectorCcs);
  CHECK(OsmSocketConnector("type2") == kConnectorType2);
  CHECK(OsmSocketConnector("chademo") == kConnectorChademo);
  CHECK(OsmSocketConnector("schuko") == kConnectorSchuko);
  CHECK(OsmSocketConnector("something_new") == kConnectorOther);
  CHECK(!OsmSocketConnector("type2:voltage").has_value());
  CHECK(!OsmSocketConnector("").has_value());
  CHECK(OsmSocketDefaultKw("type2") == 22);
  CHECK(OsmSocketDefaultKw("type2_combo") == 50);
  CHECK(OsmSocketDefaultKw("chademo") == 50);
  CHECK(OsmSocketDefaultKw("schuko") == Approx(3.7));
  CHECK(OsmSocketDefaultKw("something_new") == 0);
}

TEST_CASE("Connectors: fit", "[connectors]") {
  CHECK(ConnectorsFit(kAnyConnector, kConnectorCcs));
  CHECK(ConnectorsFit(kConnectorChademo, kAnyConnector));
  CHECK(ConnectorsFit(kConnectorCcs | kConnectorType2, kConnectorCcs));
  CHECK(!ConnectorsFit(kConnectorChademo, kConnectorCcs));
}

}  // namespace
}  // namespace evr
