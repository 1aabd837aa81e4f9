#include "router/base/csv.h"

#include <string>
#include <vector>

#include <catch2/catch.hpp>

namespace evr {
namespace {

using Rows = std::vector<std::vector<std::string>>;

constexpr char kBom[] = "\xEF\xBB\xBF";
constexpr char kNoBreakSpace[] = "\xC2\xA0";

// All records of `text`, with their line numbers; fails the test on a reader error.
Rows ReadAll(std::string_view text, char delimiter, std::vector<int64_t>* lines = nullptr) {
  CsvReader reader(text, delimiter);
  CsvRecord record;
  Rows rows;
  while (reader.Next(record)) {
    rows.push_back(record.fields);
    if (lines != nullptr) lines->push_back(record.line);
  }
  REQUIRE(reader.status().ok());
  return rows;
}

TEST_CASE("CSV: splits plain fields with either delimiter") {
  CHECK(ReadAll("a,b,c\n1,2,3\n", ',') == Rows{{"a", "b", "c"}, {"1", "2", "3"}});
  CHECK(ReadAll("a;b,c;d\n", ';') == Rows{{"a", "b,c", "d"}});
  // Empty fields, including a trailing one, are kept: column positions must not shift.
  CHECK(ReadAll(";x;;\n", ';') == Rows{{"", "x", "", ""}});
  // No newline after the last record.
  CHECK(ReadAll("a,b", ',') == Rows{{"a", "b"}});
}

TEST_CASE("CSV: quoted fields hold the delimiter, quotes and line breaks") {
  std::vector<int64_t> lines;
  const Rows rows = ReadAll(
      "name;street;kw\n"
      "\"Hotel \"\"Zum Eichwerder\"\"\";\"BAB6; Raststätte\";22\n"
      "x;\"key line 1\nkey line 2\nkey line 3\";50\n"
      "y;z;11\n",
      ';', &lines);
  REQUIRE(rows.size() == 4);
  CHECK(rows[1] == std::vector<std::string>{"Hotel \"Zum Eichwerder\"", "BAB6; Raststätte", "22"});
  CHECK(rows[2] == std::vector<std::string>{"x", "key line 1\nkey line 2\nkey line 3", "50"});
  CHECK(rows[3] == std::vector<std::string>{"y", "z", "11"});
  // Physical lines: the record after the three-line field starts on line 6.
  CHECK(lines == std::vector<int64_t>{1, 2, 3, 6});
}

TEST_CASE("CSV: BOM, CRLF line ends and blank lines") {
  std::vector<int64_t> lines;
  const Rows rows = ReadAll(std::string(kBom) + "id,kw\r\n1,\"50\"\r\n\r\n2,22\r\n", ',', &lines);
  CHECK(rows == Rows{{"id", "kw"}, {"1", "50"}, {"2", "22"}});
  CHECK(lines == std::vector<int64_t>{1, 2, 4});
  CHECK(ReadAll("", ',').empty());
  CHECK(ReadAll("\n\r\n", ',').empty());
}

TEST_CASE("CSV: sloppy quoting is kept literally, an unclosed quote is an error") {
  CHECK(ReadAll("ab\"c,d\n", ',') == Rows{{"ab\"c", "d"}});
  CHECK(ReadAll("\"ab\"c,d\n", ',') == Rows{{"abc", "d"}});

  CsvReader reader("a,b\n1,2\n3,\"never closed\n4,5\n", ',');
  CsvRecord record;
  CHECK(reader.Next(record));
  CHECK(reader.Next(record));
  CHECK_FALSE(reader.Next(record));
  CHECK(reader.status().code() == absl::StatusCode::kInvalidArgument);
  CHECK_THAT(std::string(reader.status().message()), Catch::Contains("line 3"));
  CHECK_FALSE(reader.Next(record));  // stays stopped
}

TEST_CASE("CSV: record storage is reused without leaking fields") {
  CsvReader reader("a,b,c,d\nx\n", ',');
  CsvRecord record;
  REQUIRE(reader.Next(record));
  CHECK(record.fields.size() == 4);
  REQUIRE(reader.Next(record));
  CHECK(record.fields == std::vector<std::string>{"x"});
  CHECK(record.line == 2);
}

TEST_CASE("CSV: FirstLine and TrimCsvField") {
  CHECK(FirstLine(std::string(kBom) + "a;b\r\nc") == "a;b");
  CHECK(FirstLine("\n\r\nhead\nbody") == "head");
  CHECK(FirstLine("") == "");
  CHECK(TrimCsvField("  6.4248 \t") == "6.4248");
  CHECK(TrimCsvField(std::string(kNoBreakSpace) + "6,42481200" + kNoBreakSpace) == "6,42481200");
  CHECK(TrimCsvField(" " + std::string(kNoBreakSpace) + " ") == "");
  // Only whole no-break spaces go; other UTF-8 stays intact.
  CHECK(TrimCsvField("Längengrad") == "Längengrad");
}

TEST_CASE("CSV: ParseCsvNumber accepts decimal commas and names what is wrong") {
  CHECK(ParseCsvNumber("52.113735").value == Approx(52.113735));
  CHECK(ParseCsvNumber("6,42481200").value == Approx(6.424812));
  CHECK(ParseCsvNumber(std::string(kNoBreakSpace) + "6,42481200" + kNoBreakSpace).error == nullptr);
  CHECK(ParseCsvNumber(" -12 ").value == -12);
  CHECK(ParseCsvNumber("+3").value == 3);
  CHECK(ParseCsvNumber("1e2").value == 100);
  CHECK(std::string(ParseCsvNumber("").error) == "is missing");
  CHECK(std::string(ParseCsvNumber("  ").error) == "is missing");
  CHECK(std::string(ParseCsvNumber("abc").error) == "is not a number");
  CHECK(std::string(ParseCsvNumber("12abc").error) == "is not a number");
  CHECK(std::string(ParseCsvNumber("1.234,5").error) == "is not a number");
  CHECK(std::string(ParseCsvNumber("NaN").error) == "is not a finite number");
  CHECK(std::string(ParseCsvNumber("-inf").error) == "is not a finite number");
  CHECK(std::string(ParseCsvNumber("1e999").error) == "is not a finite number");
  CHECK(std::string(ParseCsvNumber(std::string(100, '1')).error) == "is not a number");
}

TEST_CASE("CSV: FindCsvColumn by name or prefix") {
  const std::vector<std::string> header = {"Postleitzahl", "Ort", "Breitengrad [DG]", "LAT"};
  CHECK(FindCsvColumn(header, "ort") == 1u);
  CHECK(FindCsvColumn(header, "lat") == 3u);
  CHECK_FALSE(FindCsvColumn(header, "Postleitzahl Ort").has_value());
  CHECK(FindCsvColumnByPrefix(header, "Breitengrad") == 2u);
  CHECK(FindCsvColumnByPrefix(header, "Post") == 0u);
  CHECK_FALSE(FindCsvColumnByPrefix(header, "breitengrad").has_value());
}

}  // namespace
}  // namespace evr
