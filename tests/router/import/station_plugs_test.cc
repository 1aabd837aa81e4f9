// Plugs (issue #18): each importer keeps its charge points' connectors and powers.

#include <string>

#include <catch2/catch.hpp>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "osmium/builder/attr.hpp"
#include "osmium/memory/buffer.hpp"
#include "router/import/osm_import.h"
#include "router/import/station_import.h"
#include "tests/test_data.h"

namespace evr {
namespace {

using Catch::Contains;

constexpr char kHeader2022[] =
    "Betreiber;Straße;Hausnummer;Adresszusatz;Postleitzahl;Ort;Bundesland;"
    "Kreis/kreisfreie Stadt;Breitengrad;Längengrad;Inbetriebnahmedatum;Anschlussleistung;"
    "Art der Ladeeinrichung;Anzahl Ladepunkte;Steckertypen1;P1 [kW];Public Key1;Steckertypen2;"
    "P2 [kW];Public Key2;Steckertypen3;P3 [kW];Public Key3;Steckertypen4;P4 [kW];Public Key4\n";

// A 2022 row with up to four (type, kW) points.
std::string Row(const char* lat, const char* points, std::vector<std::pair<const char*, const char*>> plugs) {
  std::string row = absl::StrCat("Op;Str.;1;;12345;Ort;Bayern;Kreis;", lat, ";12.0;2021-05-25;300;",
                                 "Schnellladeeinrichtung;", points);
  plugs.resize(4, {"", ""});
  for (const auto& [type, kw] : plugs) absl::StrAppend(&row, ";", type, ";", kw, ";");
  return row + "\n";
}

int CountWith(const StationInput& s, ConnectorMask c) {
  int n = 0;
  for (const ChargePointInput& p : s.plugs) n += (p.connectors & c) != 0 ? static_cast<int>(p.count) : 0;
  return n;
}

uint32_t Sum(const StationInput& s) {
  uint32_t n = 0;
  for (const ChargePointInput& p : s.plugs) n += p.count;
  return n;
}

TEST_CASE("Plugs: BNetzA rows keep each point's connectors and power", "[plugs]") {
  const std::string csv =
      absl::StrCat(kHeader2022, Row("48.0", "2", {{"DC Kupplung Combo", "150"}, {"AC Steckdose Typ 2", "22"}}),
                   // Same site: a triple charger of one point (the register lists its types in one cell).
                   Row("48.0", "1", {{"AC Kupplung Typ 2, DC CHAdeMO, DC Kupplung Combo", "50"}}),
                   // More points than typed columns: the rest are untyped at the row's power.
                   Row("49.0", "3", {{"DC CHAdeMO", "50"}}),
                   // More types than points: merged into the last point.
                   Row("50.0", "1", {{"DC Kupplung Combo", "50"}, {"DC CHAdeMO", "50"}}));
  absl::StatusOr<StationImport> r = ImportBnetzaCsv(csv, StationFilter{});
  REQUIRE(r.ok());
  REQUIRE(r->stations.size() == 3);
  const StationInput& a = r->stations[0];
  CHECK(a.points == 3);
  CHECK(a.max_kw == 150);
  REQUIRE(a.plugs.size() == 3);
  CHECK(a.plugs[0].connectors == kConnectorCcs);
  CHECK(a.plugs[0].kw == 150);
  CHECK(a.plugs[1].connectors == kConnectorType2);
  CHECK(a.plugs[1].kw == 22);
  CHECK(a.plugs[2].connectors == (kConnectorType2 | kConnectorChademo | kConnectorCcs));
  CHECK(a.plugs[2].kw == 50);
  const StationInput& b = r->stations[1];
  CHECK(Sum(b) == 3);
  CHECK(CountWith(b, kConnectorChademo) == 1);
  CHECK(b.plugs.back().connectors == kAnyConnector);
  CHECK(b.plugs.back().count == 2);
  const StationInput& c = r->stations[2];
  REQUIRE(c.plugs.size() == 1);
  CHECK(c.plugs[0].connectors == (kConnectorCcs | kConnectorChademo));
}

TEST_CASE("Plugs: our CSV's optional plugs column", "[plugs]") {
  const std::string csv =
      "id,name,lat,lon,points,kw,plugs\n"
      "a,A,48.0,11.0,6,150,ccs:150:2;type2:22:4\n"
      "b,B,48.1,11.0,2,50,ccs+chademo\n"
      "c,C,48.2,11.0,2,50,\n"
      "d,D,48.3,11.0,2,50,plug:50\n"
      "e,E,48.4,11.0,2,50,ccs:60\n"
      "f,F,48.5,11.0,2,50,ccs:50:3\n"
      "g,G,48.6,11.0,2,50,ccs:50:1:1\n";
  absl::StatusOr<StationImport> r = ImportStationCsv(csv, StationFilter{});
  REQUIRE(r.ok());
  REQUIRE(r->stations.size() == 3);
  const StationInput& a = r->stations[0];
  REQUIRE(a.plugs.size() == 2);
  CHECK(a.plugs[0].connectors == kConnectorCcs);
  CHECK(a.plugs[0].count == 2);
  CHECK(a.plugs[1].kw == 22);
  CHECK(a.plugs[1].count == 4);
  const StationInput& b = r->stations[1];
  REQUIRE(b.plugs.size() == 1);
  CHECK(b.plugs[0].connectors == (kConnectorCcs | kConnectorChademo));
  CHECK(b.plugs[0].kw == 50);  // the row's
  CHECK(b.plugs[0].count == 1);
  CHECK(r->stations[2].plugs.empty());  // an empty cell: untyped
  CHECK(r->rows_invalid == 4);
  const std::string issues = absl::StrJoin(r->issues.first_messages(), "\n");
  CHECK_THAT(issues, Contains("unknown connector 'plug'"));
  CHECK_THAT(issues, Contains("kW is not in (0, 50]"));
  CHECK_THAT(issues, Contains("more points (3) than the row has (2)"));
  CHECK_THAT(issues, Contains("is not TYPES[:KW[:COUNT]]"));
}

using namespace osmium::builder::attr;  // NOLINT: the builder's attribute DSL, test file only

StationImport OsmStations(void (*add)(osmium::memory::Buffer&)) {
  osmium::memory::Buffer buffer(1 << 16, osmium::memory::Buffer::auto_grow::yes);
  add(buffer);
  RoadInput roads;
  StationImport stations;
  const Profile profile = *BuiltinProfile("paper");
  OsmImporter importer(profile, &roads, &stations);
  importer.ImportBuffer(buffer);
  return stations;
}

TEST_CASE("Plugs: OSM sockets, and default powers where no output is tagged", "[plugs][osm]") {
  const StationImport in = OsmStations([](osmium::memory::Buffer& b) {
    osmium::builder::add_node(b, _id(1), _location(8.5, 49.5), _tag("amenity", "charging_station"),
                              _tag("capacity", "4"), _tag("socket:type2_combo", "2"),
                              _tag("socket:type2_combo:output", "150 kW"), _tag("socket:type2", "2"),
                              _tag("socket:type2:output", "22 kW"));
    // Sockets, no output anywhere (both Isle of Man stations): the types' defaults.
    osmium::builder::add_node(b, _id(2), _location(8.6, 49.5), _tag("amenity", "charging_station"),
                              _tag("capacity", "2"), _tag("socket:type2", "1"), _tag("socket:chademo", "1"));
    // More sockets than points: one charger with several cables.
    osmium::builder::add_node(b, _id(3), _location(8.7, 49.5), _tag("amenity", "charging_station"),
                              _tag("socket:type2_combo", "1"), _tag("socket:chademo", "1"),
                              _tag("socket:type2_combo:output", "50 kW"));
    // No sockets: as before.
    osmium::builder::add_node(b, _id(4), _location(8.8, 49.5), _tag("amenity", "charging_station"),
                              _tag("charging_station:output", "11 kW"));
  });
  REQUIRE(in.stations.size() == 4);
  const StationInput& a = in.stations[0];
  CHECK(a.max_kw == 150);
  REQUIRE(a.plugs.size() == 2);
  CHECK(a.plugs[0].connectors == kConnectorCcs);
  CHECK(a.plugs[0].count == 2);
  CHECK(a.plugs[0].kw == 150);
  CHECK(a.plugs[1].kw == 22);
  const StationInput& b = in.stations[1];
  CHECK(b.max_kw == 50);  // was 0 kW before plugs
  REQUIRE(b.plugs.size() == 2);
  CHECK(b.plugs[0].kw == 22);
  CHECK(b.plugs[1].connectors == kConnectorChademo);
  CHECK(b.plugs[1].kw == 50);
  const StationInput& c = in.stations[2];
  CHECK(c.points == 1);
  REQUIRE(c.plugs.size() == 1);
  CHECK(c.plugs[0].connectors == (kConnectorCcs | kConnectorChademo));
  CHECK(c.plugs[0].kw == 50);
  CHECK(in.stations[3].plugs.empty());
  CHECK(in.stations[3].max_kw == 11);
}

TEST_CASE("Plugs: real BNetzA register 2022-01-01, fast chargers", "[plugs][real]") {
  EVR_REQUIRE_DATA_FILE(path, "charging/bnetza-ladesaeulenregister-2022-01-01.csv");
  absl::StatusOr<StationImport> r = ImportStationsFile(path, StationFilter{});
  REQUIRE(r.ok());
  int ccs = 0, chademo = 0, type2 = 0, untyped = 0;
  for (const StationInput& s : r->stations) {
    INFO(s.source_id);
    CHECK(Sum(s) == s.points);
    ccs += CountWith(s, kConnectorCcs);
    chademo += CountWith(s, kConnectorChademo);
    type2 += CountWith(s, kConnectorType2);
    for (const ChargePointInput& p : s.plugs) untyped += p.connectors == kAnyConnector ? static_cast<int>(p.count) : 0;
  }
  // Counted independently from the file (Python's csv module, the same per-row rules).
  CHECK(ccs == 5419);
  CHECK(chademo == 2515);
  CHECK(type2 == 2861);
  CHECK(untyped == 0);
}

}  // namespace
}  // namespace evr
