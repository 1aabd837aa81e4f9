#include "router/import/station_import.h"

#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include <catch2/catch.hpp>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "router/network/road_network.h"
#include "tests/test_data.h"

namespace evr {
namespace {

using Catch::Contains;

// The 2022 register's header, verbatim (including BNetzA's "Ladeeinrichung").
constexpr char kHeader2022[] =
    "Betreiber;Straße;Hausnummer;Adresszusatz;Postleitzahl;Ort;Bundesland;"
    "Kreis/kreisfreie Stadt;Breitengrad;Längengrad;Inbetriebnahmedatum;Anschlussleistung;"
    "Art der Ladeeinrichung;Anzahl Ladepunkte;Steckertypen1;P1 [kW];Public Key1;Steckertypen2;"
    "P2 [kW];Public Key2;Steckertypen3;P3 [kW];Public Key3;Steckertypen4;P4 [kW];Public Key4\n";

// The 2019 register's header: longitude before latitude, "Postleitzahl Ort", "[kW]" suffixes.
constexpr char kHeader2019[] =
    "Betreiber;Adresse;Postleitzahl Ort;Bundesland;Längengrad [DG];Breitengrad [DG];"
    "Inbetriebnahmedatum;Anschlussleistung [kW];Art der Ladeeinrichtung;Anzahl Ladepunkte;"
    "Steckertypen1;P1 [kW];Public Key1;Steckertypen2;P2 [kW];Public Key2;Steckertypen3;P3 [kW];"
    "Public Key3;Steckertypen4;P4 [kW];Public Key4\n";

constexpr char kFast[] = "Schnellladeeinrichtung";
constexpr char kNormal[] = "Normalladeeinrichtung";

// absl::string_view, as Debian's Abseil StrCat does not take std::string_view.
// One 26-field row of the 2022 layout.
std::string Row2022(absl::string_view op, absl::string_view ort, absl::string_view lat, absl::string_view lon,
                    absl::string_view type, absl::string_view points, absl::string_view p1, absl::string_view p2 = "",
                    absl::string_view anschluss = "44") {
  return absl::StrCat(op, ";Hauptstr.;1;;12345;", ort, ";Bayern;Landkreis X;", lat, ";", lon, ";2021-05-25;", anschluss,
                      ";", type, ";", points, ";AC Steckdose Typ 2;", p1, ";;AC Steckdose Typ 2;", p2, ";;;;;;;\n");
}

// One 22-field row of the 2019 layout.
std::string Row2019(absl::string_view op, absl::string_view plz_ort, absl::string_view lon, absl::string_view lat,
                    absl::string_view type, absl::string_view points, absl::string_view p1, absl::string_view p2 = "",
                    absl::string_view anschluss = "44") {
  return absl::StrCat(op, ";Luisenring 49;", plz_ort, ";Baden-Württemberg;", lon, ";", lat, ";2019-02-25;", anschluss,
                      ";", type, ";", points, ";AC Steckdose Typ 2;", p1, ";;AC Steckdose Typ 2;", p2, ";;;;;;;\n");
}

StationImport ImportOk(absl::StatusOr<StationImport> result) {
  INFO(result.status().ToString());
  REQUIRE(result.ok());
  return *std::move(result);
}

StationFilter Filter(StationFilter::Type type, double min_kw = 0) {
  StationFilter f;
  f.type = type;
  f.min_kw = min_kw;
  return f;
}

TEST_CASE("Stations: BNetzA 2022 rows group by coordinates and operator") {
  const std::string csv = absl::StrCat(
      kHeader2022, Row2022("IONITY GmbH", "Irschenberg", "47.8019310", "12.1761230", kFast, "2", "50", "50"),
      // A device 4.5 m away at the same site (same 1e-4 degree cell), same operator: joins it.
      Row2022("IONITY GmbH", "Irschenberg", "47.80189", "12.176123", kFast, "4", "350", "150"),
      // Same place, another operator: a station of its own.
      Row2022("Mer Germany GmbH", "Irschenberg", "47.801931", "12.176123", kFast, "1", "75"),
      Row2022("Charge-ON", "Düsseldorf", "51.22695", "6.78335", kNormal, "1", "22"));

  SECTION("fast only") {
    const StationImport r = ImportOk(ImportBnetzaCsv(csv, Filter(StationFilter::Type::kFast)));
    CHECK(r.rows_read == 4);
    CHECK(r.rows_filtered == 1);
    CHECK(r.rows_invalid == 0);
    CHECK(r.issues.count() == 0);
    REQUIRE(r.stations.size() == 2);
    const StationInput& ionity = r.stations[0];
    CHECK(ionity.source_id == "bnetza:2");
    CHECK(ionity.name == "IONITY GmbH, Irschenberg");
    CHECK(ionity.operator_name == "IONITY GmbH");
    CHECK(ionity.points == 6);
    CHECK(ionity.max_kw == 350);
    CHECK(ionity.position.lat == Approx(47.801931));
    CHECK(ionity.position.lon == Approx(12.176123));
    CHECK(r.stations[1].source_id == "bnetza:4");
    CHECK(r.stations[1].operator_name == "Mer Germany GmbH");
    CHECK(r.stations[1].points == 1);
    CHECK(r.stations[1].max_kw == 75);
  }
  SECTION("normal only") {
    const StationImport r = ImportOk(ImportBnetzaCsv(csv, Filter(StationFilter::Type::kNormal)));
    CHECK(r.rows_filtered == 3);
    REQUIRE(r.stations.size() == 1);
    CHECK(r.stations[0].source_id == "bnetza:5");
    CHECK(r.stations[0].name == "Charge-ON, Düsseldorf");
    CHECK(r.stations[0].max_kw == 22);
  }
  SECTION("all, in order of first appearance") {
    const StationImport r = ImportOk(ImportBnetzaCsv(csv, Filter(StationFilter::Type::kAll)));
    CHECK(r.rows_filtered == 0);
    REQUIRE(r.stations.size() == 3);
    CHECK(r.stations[0].source_id == "bnetza:2");
    CHECK(r.stations[1].source_id == "bnetza:4");
    CHECK(r.stations[2].source_id == "bnetza:5");
  }
}

TEST_CASE("Stations: BNetzA 2019 header, decimal commas and the Anschlussleistung fallback") {
  const std::string csv = absl::StrCat(
      kHeader2019,
      // The no-break space is how one release padded a coordinate typed as text.
      Row2019("MVV Energie AG", "68159 Mannheim", "8,468098", "49,494409\xC2\xA0", kFast, "2", "50,5", "22"),
      // No P values: the row's Anschlussleistung stands in.
      Row2019("EnBW", "76646 Bruchsal", "8.589817", "49.129422", kFast, "1", "", "", "150"),
      // A 0 kW point is noise: ignored with an issue, the other point counts.
      Row2019("EnBW", "70173 Stuttgart", "9.18", "48.78", kFast, "2", "0", "43"));
  const StationImport r = ImportOk(ImportBnetzaCsv(csv, Filter(StationFilter::Type::kFast)));
  CHECK(r.rows_read == 3);
  CHECK(r.rows_invalid == 0);
  REQUIRE(r.stations.size() == 3);
  CHECK(r.stations[0].name == "MVV Energie AG, 68159 Mannheim");
  CHECK(r.stations[0].position.lat == Approx(49.494409));  // latitude read from its own column
  CHECK(r.stations[0].position.lon == Approx(8.468098));
  CHECK(r.stations[0].max_kw == Approx(50.5));
  CHECK(r.stations[1].max_kw == 150);
  CHECK(r.stations[2].max_kw == 43);
  REQUIRE(r.issues.count() == 1);
  CHECK_THAT(r.issues.first_messages()[0], Contains("line 4:") && Contains("P1 [kW]"));
}

TEST_CASE("Stations: malformed BNetzA rows are counted and reported with their line") {
  const std::string csv =
      absl::StrCat(kHeader2022, Row2022("A", "Ort", "", "12.1", kFast, "2", "50"),  // line 2: missing latitude
                   Row2022("A", "Ort", "abc", "12.1", kFast, "2", "50"),            // line 3
                   Row2022("A", "Ort", "48.1", "NaN", kFast, "2", "50"),            // line 4
                   Row2022("A", "Ort", "95.0", "12.1", kFast, "2", "50"),           // line 5
                   Row2022("A", "Ort", "0", "0", kFast, "2", "50"),                 // line 6
                   Row2022("A", "Ort", "48.1", "-180.5", kFast, "2", "50"),         // line 7
                   "A;too;few;fields\n",                                            // line 8
                   Row2022("A", "Ort", "48.1", "12.1", "Wallbox", "2", "50"),       // line 9: unknown type
                   Row2022("A", "Ort", "48.1", "12.1", kFast, "zwei", "50"),        // line 10: kept, 1 point
                   Row2022("A", "Ort", "48.2", "12.2", kNormal, "2", "22"));        // line 11: filtered, not judged
  const StationImport r = ImportOk(ImportBnetzaCsv(csv, Filter(StationFilter::Type::kFast)));
  CHECK(r.rows_read == 10);
  CHECK(r.rows_invalid == 8);
  CHECK(r.rows_filtered == 1);
  REQUIRE(r.stations.size() == 1);
  CHECK(r.stations[0].source_id == "bnetza:10");
  CHECK(r.stations[0].points == 1);

  REQUIRE(r.issues.count() == 9);
  const std::vector<std::string>& m = r.issues.first_messages();
  CHECK_THAT(m[0], Contains("line 2:") && Contains("latitude is missing"));
  CHECK_THAT(m[1], Contains("line 3:") && Contains("'abc' is not a number"));
  CHECK_THAT(m[2], Contains("line 4:") && Contains("longitude 'NaN' is not a finite number"));
  CHECK_THAT(m[3], Contains("line 5:") && Contains("latitude '95.0' is out of range"));
  CHECK_THAT(m[4], Contains("line 6:") && Contains("0,0"));
  CHECK_THAT(m[5], Contains("line 7:") && Contains("longitude '-180.5' is out of range"));
  CHECK_THAT(m[6], Contains("line 8:") && Contains("4 fields where the header has 26"));
  CHECK_THAT(m[7], Contains("line 9:") && Contains("'Wallbox'"));
  CHECK_THAT(m[8], Contains("line 10:") && Contains("Anzahl Ladepunkte") && Contains("counted as 1"));
}

TEST_CASE("Stations: min_kw judges the grouped station and counts its rows as filtered") {
  const std::string csv =
      absl::StrCat(kHeader2022, Row2022("A", "Ort", "48.1", "12.1", kFast, "2", "50", "50"),
                   Row2022("A", "Ort", "48.1", "12.1", kFast, "2", "150", "150"),  // lifts the group above
                   Row2022("B", "Ort", "48.2", "12.2", kFast, "2", "50", "50"),
                   Row2022("B", "Ort", "48.2", "12.2", kFast, "1", "75"));
  const StationImport r = ImportOk(ImportBnetzaCsv(csv, Filter(StationFilter::Type::kFast, /*min_kw=*/100)));
  CHECK(r.rows_read == 4);
  CHECK(r.rows_filtered == 2);
  REQUIRE(r.stations.size() == 1);
  CHECK(r.stations[0].operator_name == "A");
  CHECK(r.stations[0].points == 4);  // its 50 kW points still count
  CHECK(r.stations[0].max_kw == 150);
}

TEST_CASE("Stations: quoted BNetzA fields may hold the delimiter and line breaks") {
  const std::string csv =
      absl::StrCat("\xEF\xBB\xBF", kHeader2019,
                   "\"Autobahn Tank & Rast GmbH\";\"BAB6; Raststätte Hockenheimring\";68766 Hockenheim;BW;"
                   "8.5;49.3;2019-01-01;50;Schnellladeeinrichtung;1;DC CCS;50;\"d161 d2d2\r\n6296 2C1C\";"
                   ";;;;;;;;\r\n",
                   Row2019("MVV Energie AG", "68159 Mannheim", "8.4", "49.4", kFast, "1", "50"));
  const StationImport r = ImportOk(ImportBnetzaCsv(csv, Filter(StationFilter::Type::kFast)));
  CHECK(r.rows_invalid == 0);
  REQUIRE(r.stations.size() == 2);
  CHECK(r.stations[0].operator_name == "Autobahn Tank & Rast GmbH");
  CHECK(r.stations[0].source_id == "bnetza:2");
  // Physical lines: the quoted key spans lines 2 and 3, so the next row is on line 4.
  CHECK(r.stations[1].source_id == "bnetza:4");
}

TEST_CASE("Stations: an unclosed quote fails the import with its line; cut input never crashes") {
  const std::string csv = absl::StrCat(kHeader2022, Row2022("A", "Ort", "48.1", "12.1", kFast, "2", "50"),
                                       Row2022("\"A", "Ort", "48.1", "12.1", kFast, "2", "50"),
                                       Row2022("B", "Ort", "48.2", "12.2", kFast, "2", "50"));
  const absl::StatusOr<StationImport> r = ImportBnetzaCsv(csv, StationFilter());
  REQUIRE_FALSE(r.ok());
  CHECK(r.status().code() == absl::StatusCode::kInvalidArgument);
  CHECK_THAT(std::string(r.status().message()), Contains("line 3"));

  // Every prefix of a valid file, cut mid-field or mid-character, gives a result or an error.
  const std::string good =
      absl::StrCat(kHeader2019, Row2019("MVV", "68159 Mannheim", "8,46", "49,49", kFast, "2", "50", "22"),
                   Row2019("\"B; C\"", "1 X", "8.5", "49.5", kNormal, "1", "11"));
  for (size_t n = 0; n <= good.size(); ++n) {
    const absl::StatusOr<StationImport> cut =
        ImportBnetzaCsv(std::string_view(good).substr(0, n), Filter(StationFilter::Type::kAll));
    if (cut.ok()) CHECK(cut->stations.size() <= 2);
  }
}

TEST_CASE("Stations: BNetzA header without a required column is an error naming it") {
  const absl::StatusOr<StationImport> r =
      ImportBnetzaCsv("Betreiber;Ort;Breitengrad;Art der Ladeeinrichtung;Anzahl Ladepunkte;P1 [kW]\n", StationFilter());
  REQUIRE_FALSE(r.ok());
  CHECK(r.status().code() == absl::StatusCode::kInvalidArgument);
  CHECK_THAT(std::string(r.status().message()), Contains("Längengrad"));
  CHECK_FALSE(ImportBnetzaCsv("", StationFilter()).ok());
}

TEST_CASE("Stations: our CSV reads columns in any order and ignores extra ones") {
  const std::string csv =
      "kw,lat,comment,id,lon,points,name\n"
      "150,52.52,\"fast, near A100\",s1,13.40,4,\"Berlin, Mitte\"\n"
      "22,48.14,,s2,11.58,2,München\n"
      "11,48.14,,s3,11.58,1,Slow\n";
  SECTION("all") {
    const StationImport r = ImportOk(ImportStationCsv(csv, StationFilter()));
    CHECK(r.rows_read == 3);
    REQUIRE(r.stations.size() == 3);  // no type column, so the default kFast does not apply
    CHECK(r.stations[0].source_id == "s1");
    CHECK(r.stations[0].name == "Berlin, Mitte");
    CHECK(r.stations[0].position.lat == Approx(52.52));
    CHECK(r.stations[0].position.lon == Approx(13.40));
    CHECK(r.stations[0].points == 4);
    CHECK(r.stations[0].max_kw == 150);
  }
  SECTION("min_kw") {
    const StationImport r = ImportOk(ImportStationCsv(csv, Filter(StationFilter::Type::kFast, 20)));
    CHECK(r.rows_filtered == 1);
    REQUIRE(r.stations.size() == 2);
    CHECK(r.stations[1].source_id == "s2");
  }
}

TEST_CASE("Stations: our CSV rejects bad rows with their line and a missing column") {
  const std::string csv =
      "id,name,lat,lon,points,kw\r\n"
      "a,A,52.5,13.4,0,50\r\n"    // line 2: points must be >= 1
      "b,B,52.5,13.4,2.5,50\r\n"  // line 3: points must be an integer
      "c,C,52.5,13.4,2,-1\r\n"    // line 4
      "d,D,52.5,13.4,2,inf\r\n"   // line 5
      "e,E,NaN,13.4,2,50\r\n"     // line 6
      "f,F,52.5,13.4,2,50\r\n"    // line 7: good
      "f,F2,52.6,13.5,2,50\r\n"   // line 8: repeated id
      ",G,52.5,13.4,2,50\r\n";    // line 9
  const StationImport r = ImportOk(ImportStationCsv(csv, StationFilter()));
  CHECK(r.rows_read == 8);
  CHECK(r.rows_invalid == 7);
  REQUIRE(r.stations.size() == 1);
  CHECK(r.stations[0].source_id == "f");
  const std::vector<std::string>& m = r.issues.first_messages();
  REQUIRE(m.size() == 7);
  CHECK_THAT(m[0], Contains("line 2:") && Contains("points '0'"));
  CHECK_THAT(m[1], Contains("line 3:") && Contains("points '2.5'"));
  CHECK_THAT(m[2], Contains("line 4:") && Contains("kw '-1'"));
  CHECK_THAT(m[3], Contains("line 5:") && Contains("kw 'inf'"));
  CHECK_THAT(m[4], Contains("line 6:") && Contains("latitude 'NaN'"));
  CHECK_THAT(m[5], Contains("line 8:") && Contains("line 7"));
  CHECK_THAT(m[6], Contains("line 9:") && Contains("id is missing"));

  const absl::StatusOr<StationImport> missing = ImportStationCsv("id,name,lat,lon,kw\n1,x,52,13,50\n", StationFilter());
  REQUIRE_FALSE(missing.ok());
  CHECK(missing.status().code() == absl::StatusCode::kInvalidArgument);
  CHECK_THAT(std::string(missing.status().message()), Contains("\"points\""));
}

// Issue #20 item 3: points=2147483647 passed the CSV reader into a data set, and the CSDB then
// allocated that many points (~250 MB/s) and never served.
TEST_CASE("Stations: counts and powers beyond the limits are rejected with a message") {
  const std::string csv = absl::StrCat("id,name,lat,lon,points,kw\n",
                                       "a,A,52.5,13.4,2147483647,50\n",  // line 2
                                       "b,B,52.5,13.4,1001,50\n",        // line 3: one more than kMaxStationPoints
                                       "c,C,52.5,13.4,1000,4000\n",      // line 4: both at their limit
                                       "d,D,52.5,13.4,2,4000.5\n",       // line 5
                                       "e,E,52.5,13.4,2,1e300\n");       // line 6
  const StationImport r = ImportOk(ImportStationCsv(csv, StationFilter()));
  CHECK(r.rows_invalid == 4);
  REQUIRE(r.stations.size() == 1);
  CHECK(r.stations[0].points == kMaxStationPoints);
  const std::vector<std::string>& m = r.issues.first_messages();
  REQUIRE(m.size() == 4);
  CHECK_THAT(m[0], Contains("line 2:") && Contains("1..1000"));
  CHECK_THAT(m[1], Contains("line 3:") && Contains("points '1001'"));
  CHECK_THAT(m[2], Contains("line 5:") && Contains("4000]"));
  CHECK_THAT(m[3], Contains("line 6:") && Contains("kw '1e300'"));

  // BNetzA: a row's count beyond the limit counts as one point, a power beyond it is ignored,
  // and rows that would push one site past the limit are left out.
  const std::string bnetza = absl::StrCat(kHeader2022, Row2022("Op", "X", "49.1", "8.1", kFast, "2147483647", "50"),
                                          Row2022("Op", "X", "49.2", "8.2", kFast, "2", "9999999"),
                                          Row2022("Big", "Y", "49.3", "8.3", kFast, "600", "150"),
                                          Row2022("Big", "Y", "49.3", "8.3", kFast, "600", "150"));
  const StationImport b = ImportOk(ImportBnetzaCsv(bnetza, Filter(StationFilter::Type::kFast)));
  REQUIRE(b.stations.size() == 3);
  CHECK(b.stations[0].points == 1);
  CHECK(b.stations[1].max_kw == 44);  // the P1 value is ignored; Anschlussleistung stands in
  CHECK(b.stations[2].points == 600);
  CHECK(b.rows_invalid == 1);
  bool site_reported = false;
  for (const std::string& issue : b.issues.first_messages()) {
    site_reported = site_reported || absl::StrContains(issue, "more than 1000 charge points");
  }
  CHECK(site_reported);
}

// A file in the temp directory with these contents, removed when the test ends.
class TempFile {
 public:
  TempFile(std::string_view name, std::string_view contents) : file_("evr_station_import_test_" + std::string(name)) {
    std::ofstream(file_.path(), std::ios::binary) << contents;
  }
  const std::string& path() const { return file_.path(); }

 private:
  testing::ScopedTempPath file_;
};

TEST_CASE("Stations: ImportStationsFile picks the format from the header") {
  const TempFile bnetza(
      "bnetza.csv", absl::StrCat("\xEF\xBB\xBF", kHeader2022, Row2022("A", "Ort", "48.1", "12.1", kFast, "2", "50")));
  const StationImport b = ImportOk(ImportStationsFile(bnetza.path(), StationFilter()));
  REQUIRE(b.stations.size() == 1);
  CHECK(b.stations[0].source_id == "bnetza:2");

  const TempFile ours("ours.csv", "lat,lon,id,name,points,kw\n48.1,12.1,x,X,2,50\n");
  const StationImport o = ImportOk(ImportStationsFile(ours.path(), StationFilter()));
  REQUIRE(o.stations.size() == 1);
  CHECK(o.stations[0].source_id == "x");

  // Recognised as ours by lat/lon, so the error names the missing column and the file.
  const TempFile incomplete("incomplete.csv", "id,lat,lon\nx,48.1,12.1\n");
  const absl::StatusOr<StationImport> i = ImportStationsFile(incomplete.path(), StationFilter());
  REQUIRE_FALSE(i.ok());
  CHECK_THAT(std::string(i.status().message()), Contains(incomplete.path()) && Contains("\"points\""));

  const TempFile unknown("unknown.csv", "Latitude,Longitude,Name\n1,2,3\n");
  const absl::StatusOr<StationImport> u = ImportStationsFile(unknown.path(), StationFilter());
  REQUIRE_FALSE(u.ok());
  CHECK(u.status().code() == absl::StatusCode::kInvalidArgument);
  CHECK_THAT(std::string(u.status().message()), Contains("unknown station file format") && Contains(unknown.path()) &&
                                                    Contains("id,name,lat,lon,points,kw") && Contains("Betreiber"));

  const TempFile empty("empty.csv", "");
  const absl::StatusOr<StationImport> e = ImportStationsFile(empty.path(), StationFilter());
  REQUIRE_FALSE(e.ok());
  CHECK(e.status().code() == absl::StatusCode::kInvalidArgument);
  CHECK_THAT(std::string(e.status().message()), Contains(empty.path()) && Contains("empty"));

  const std::string absent = "/nonexistent/evr/stations.csv";
  const absl::StatusOr<StationImport> n = ImportStationsFile(absent, StationFilter());
  REQUIRE_FALSE(n.ok());
  CHECK(n.status().code() == absl::StatusCode::kNotFound);
  CHECK_THAT(std::string(n.status().message()), Contains(absent));

  const std::string directory = std::filesystem::temp_directory_path().string();
  CHECK(ImportStationsFile(directory, StationFilter()).status().code() == absl::StatusCode::kNotFound);
}

TEST_CASE("Stations: LooksLikeBnetza") {
  CHECK(LooksLikeBnetza(kHeader2022));
  CHECK(LooksLikeBnetza(kHeader2019));
  CHECK_FALSE(LooksLikeBnetza("id,name,lat,lon,points,kw"));
  CHECK_FALSE(LooksLikeBnetza("Betreiber;Ort"));
}

int64_t SumPoints(const StationImport& r) {
  int64_t sum = 0;
  for (const StationInput& s : r.stations) sum += s.points;
  return sum;
}

TEST_CASE("Stations: real BNetzA register 2022-01-01") {
  EVR_REQUIRE_DATA_FILE(path, "charging/bnetza-ladesaeulenregister-2022-01-01.csv");
  const auto start = std::chrono::steady_clock::now();
  const StationImport r = ImportOk(ImportStationsFile(path, Filter(StationFilter::Type::kFast)));
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  INFO("import took " << seconds << " s");
  CHECK(r.rows_read == 25868);
  CHECK(r.rows_invalid == 0);
  CHECK(r.rows_filtered == 21758);  // the Normalladeeinrichtung rows
  // Rows group into a station by operator and coordinates rounded to 1e-4 degrees (a site; see
  // station_import.cc). PROVENANCE.md's 3,219 "distinct coordinates" is the count at that
  // resolution without the operator; 6 of those sites have fast chargers of two operators
  // (e.g. IONITY and Mer at one Autobahn site), giving 3,225. At 1e-7 degrees it would be 3,274.
  CHECK(r.stations.size() == 3225);
  CHECK(SumPoints(r) == 8158);  // every fast row's "Anzahl Ladepunkte"; none is bad
  CHECK(r.issues.count() == 0);
}

// A row with its commissioning date replaced.
std::string Dated(std::string row, absl::string_view date) {
  const size_t at = row.find("2021-05-25");
  REQUIRE(at != std::string::npos);
  return row.replace(at, 10, std::string(date));
}

TEST_CASE("Stations: the commissioning-date filter keeps the rows commissioned before the day") {
  const std::string csv = absl::StrCat(
      kHeader2022, Dated(Row2022("A", "Ort", "48.1", "12.1", kFast, "2", "50"), "2019-12-31"),
      Dated(Row2022("A", "Ort", "48.1", "12.1", kFast, "4", "150"), "2020-01-01"),  // the day itself: out
      Dated(Row2022("B", "Ort", "48.2", "12.2", kFast, "1", "75"), "15.06.2018"),   // German form
      Dated(Row2022("C", "Ort", "48.3", "12.3", kFast, "1", "75"), "2021-03-01"),
      Dated(Row2022("D", "Ort", "48.4", "12.4", kFast, "1", "75"), ""),  // no date: invalid with the filter
      Dated(Row2022("E", "Ort", "48.5", "12.5", kNormal, "1", "22"), "2010-01-01"));
  StationFilter filter = Filter(StationFilter::Type::kFast);
  filter.commissioned_before = "2020-01-01";
  const StationImport r = ImportOk(ImportBnetzaCsv(csv, filter));
  CHECK(r.rows_read == 6);
  CHECK(r.rows_filtered == 3);  // 2020-01-01, 2021-03-01 and the normal charger
  CHECK(r.rows_invalid == 1);
  CHECK_THAT(r.issues.first_messages()[0], Contains("line 6:") && Contains("Inbetriebnahmedatum"));
  REQUIRE(r.stations.size() == 2);
  CHECK(r.stations[0].operator_name == "A");
  CHECK(r.stations[0].points == 2);  // the 150 kW row came later
  CHECK(r.stations[0].max_kw == 50);
  CHECK(r.stations[1].operator_name == "B");
  // Without the filter every fast row counts, the undated one too.
  CHECK(ImportOk(ImportBnetzaCsv(csv, Filter(StationFilter::Type::kFast))).stations.size() == 4);
}

TEST_CASE("Stations: commissioning dates parse in both forms, calendar checked") {
  CHECK(ParseCommissioningDate("2020-01-01") == "2020-01-01");
  CHECK(ParseCommissioningDate(" 01.02.2019 ") == "2019-02-01");
  CHECK(ParseCommissioningDate("2020-02-29") == "2020-02-29");
  CHECK_FALSE(ParseCommissioningDate("2019-02-29"));
  CHECK_FALSE(ParseCommissioningDate("2019-13-01"));
  CHECK_FALSE(ParseCommissioningDate("2019-1-1"));
  CHECK_FALSE(ParseCommissioningDate(""));
  CHECK_FALSE(ParseCommissioningDate("44197"));  // a spreadsheet serial number
}

TEST_CASE("Stations: the date filter on a source without dates is an error") {
  StationFilter filter;
  filter.commissioned_before = "2020-01-01";
  CHECK_FALSE(ImportStationCsv("id,name,lat,lon,points,kw\na,A,48.1,12.1,2,50\n", filter).ok());
  // A BNetzA file without the date column.
  CHECK_FALSE(ImportBnetzaCsv("Betreiber;Breitengrad;Längengrad;Art der Ladeeinrichung;Anzahl Ladepunkte;P1 [kW]\n"
                              "A;48.1;12.1;Schnellladeeinrichtung;1;50\n",
                              filter)
                  .ok());
}

TEST_CASE("Stations: real BNetzA register 2022-01-01 cut at 2020-01-01 (the paper's era)") {
  EVR_REQUIRE_DATA_FILE(path, "charging/bnetza-ladesaeulenregister-2022-01-01.csv");
  StationFilter filter = Filter(StationFilter::Type::kFast);
  filter.commissioned_before = "2020-01-01";
  const StationImport r = ImportOk(ImportStationsFile(path, filter));
  CHECK(r.rows_read == 25868);
  CHECK(r.rows_invalid == 0);
  CHECK(r.stations.size() == 1694);
  CHECK(SumPoints(r) == 3983);
  // The issue's 1,695 sites and 3,986 points include the day itself: one 3-point site of
  // Stadtwerke Tübingen was commissioned on 2020-01-01.
  filter.commissioned_before = "2020-01-02";
  const StationImport with_day = ImportOk(ImportStationsFile(path, filter));
  CHECK(with_day.stations.size() == 1695);
  CHECK(SumPoints(with_day) == 3986);
}

TEST_CASE("Stations: real BNetzA register 2019-07-19") {
  EVR_REQUIRE_DATA_FILE(path, "charging/bnetza-ladesaeulenregister-2019-07-19.csv");
  const StationImport r = ImportOk(ImportStationsFile(path, Filter(StationFilter::Type::kFast)));
  CHECK(r.rows_read == 9690);
  CHECK(r.rows_invalid == 0);
  CHECK(r.rows_filtered == 8432);
  // As for 2022: PROVENANCE.md's 982 sites at 1e-4 degrees, plus sites where Autobahn Tank & Rast
  // and the charger operator (Charge-ON, IONITY) both registered fast chargers.
  CHECK(r.stations.size() == 1014);
  CHECK(SumPoints(r) == 2340);
}

}  // namespace
}  // namespace evr
