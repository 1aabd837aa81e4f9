#ifndef EVROUTE_ROUTER_BASE_CSV_H_
#define EVROUTE_ROUTER_BASE_CSV_H_

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "absl/status/status.h"

namespace evr {

// One record of a CSV text.
struct CsvRecord {
  std::vector<std::string> fields;  // quotes removed, "" unescaped
  int64_t line = 0;                 // 1-based physical line the record starts on
};

// Splits CSV text into records: RFC 4180 quoting ("a;b", "say ""hi""", line breaks inside
// quotes), any one-byte delimiter (',' or ';'), "\n" or "\r\n" line ends, a leading UTF-8 BOM
// dropped. Lines that are entirely empty are skipped, so a trailing newline or a blank line
// yields no record. Line numbers are physical lines, so a record whose quoted field spans three
// lines advances the next record's number by three: the numbers match what an editor shows.
//
// Lenient where real exports are sloppy, as Python's csv module is: a quote inside an unquoted
// field is kept literally, and text after a closing quote is appended to the field. The only
// error is a quoted field that never closes, because it would silently swallow the rest of the
// text.
//
//   CsvReader reader(text, ';');
//   CsvRecord record;
//   while (reader.Next(record)) { ... record.fields ... record.line ... }
//   if (!reader.status().ok()) return reader.status();
//
// The reader does not copy `text`; it must outlive the reader.
class CsvReader {
 public:
  CsvReader(std::string_view text, char delimiter);

  // Reads the next record into `record` (reusing its storage). Returns false at the end of the
  // text or on an error; status() tells which.
  bool Next(CsvRecord& record);

  // OK unless Next() stopped on malformed quoting; the message names the line.
  const absl::Status& status() const { return status_; }

 private:
  std::string_view text_;
  char delimiter_;
  size_t pos_ = 0;
  int64_t line_ = 1;
  absl::Status status_;
};

// `text` without a leading UTF-8 byte order mark.
std::string_view StripUtf8Bom(std::string_view text);

// The first non-empty line of `text` (BOM and line end removed), i.e. the line CsvReader reads
// first. Quotes are not interpreted, which is enough to sniff a header.
std::string_view FirstLine(std::string_view text);

// `field` without ASCII white space and UTF-8 no-break spaces (U+00A0) at either end; spreadsheet
// exports pad numbers with the latter.
std::string_view TrimCsvField(std::string_view field);

// Every field trimmed, e.g. a header for FindCsvColumn.
std::vector<std::string> TrimCsvFields(const std::vector<std::string>& fields);

// A cell read as a number.
struct CsvNumber {
  double value = 0;
  // Null when `value` is a finite number; else why not, phrased to follow the cell's name:
  // "is missing", "is not a number", "is not a finite number".
  const char* error = nullptr;
};

// Reads a decimal number from a cell (trimmed first). A decimal comma is accepted as well as a
// point, since German spreadsheets write "6,42481200"; a cell with both is rejected, as "1.234,5"
// would be ambiguous. "NaN" and "inf" are "not a finite number".
CsvNumber ParseCsvNumber(std::string_view cell);

// The index of the first header cell equal to `name` ignoring ASCII case, or starting with
// `prefix` (case-sensitive, for names that vary in their suffix between releases).
std::optional<size_t> FindCsvColumn(const std::vector<std::string>& header, std::string_view name);
std::optional<size_t> FindCsvColumnByPrefix(const std::vector<std::string>& header, std::string_view prefix);

}  // namespace evr

#endif  // EVROUTE_ROUTER_BASE_CSV_H_
