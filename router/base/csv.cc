#include "router/base/csv.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <system_error>

#include "absl/strings/str_format.h"

namespace evr {
namespace {

constexpr std::string_view kUtf8Bom = "\xEF\xBB\xBF";
constexpr std::string_view kNoBreakSpace = "\xC2\xA0";

bool IsAsciiSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v'; }

char AsciiLower(char c) { return c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c; }

bool EqualsIgnoreAsciiCase(std::string_view a, std::string_view b) {
  return a.size() == b.size() &&
         std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) { return AsciiLower(x) == AsciiLower(y); });
}

}  // namespace

CsvReader::CsvReader(std::string_view text, char delimiter) : text_(StripUtf8Bom(text)), delimiter_(delimiter) {}

bool CsvReader::Next(CsvRecord& record) {
  if (!status_.ok()) return false;
  const size_t n = text_.size();

  // Skip empty lines, so that a trailing newline or a blank separator line is not a record.
  while (pos_ < n) {
    if (text_[pos_] == '\n') {
      ++pos_;
      ++line_;
    } else if (text_[pos_] == '\r' && pos_ + 1 < n && text_[pos_ + 1] == '\n') {
      pos_ += 2;
      ++line_;
    } else {
      break;
    }
  }
  if (pos_ >= n) return false;

  record.line = line_;
  size_t count = 0;
  while (true) {
    // Reuse the record's strings: a large file then allocates only for its first rows.
    if (count == record.fields.size()) record.fields.emplace_back();
    std::string& field = record.fields[count++];
    field.clear();

    if (pos_ < n && text_[pos_] == '"') {
      const int64_t quote_line = line_;
      ++pos_;
      while (true) {
        const size_t close = text_.find('"', pos_);
        if (close == std::string_view::npos) {
          status_ = absl::InvalidArgumentError(
              absl::StrFormat("line %d: quoted field is never closed (missing '\"')", quote_line));
          return false;
        }
        line_ += std::count(text_.begin() + static_cast<std::ptrdiff_t>(pos_),
                            text_.begin() + static_cast<std::ptrdiff_t>(close), '\n');
        field.append(text_.substr(pos_, close - pos_));
        pos_ = close + 1;
        if (pos_ < n && text_[pos_] == '"') {  // "" is an escaped quote
          field.push_back('"');
          ++pos_;
          continue;
        }
        break;
      }
    }

    // The unquoted field, or whatever follows a closing quote up to the delimiter.
    size_t end = pos_;
    while (end < n && text_[end] != delimiter_ && text_[end] != '\n') ++end;
    size_t content_end = end;
    const bool at_line_end = end == n || text_[end] == '\n';
    if (at_line_end && content_end > pos_ && text_[content_end - 1] == '\r') --content_end;
    field.append(text_.substr(pos_, content_end - pos_));
    pos_ = end;

    if (pos_ < n && text_[pos_] == delimiter_) {
      ++pos_;  // a delimiter right before the line end leaves one more, empty field
      continue;
    }
    if (pos_ < n) {  // '\n'
      ++pos_;
      ++line_;
    }
    break;
  }
  record.fields.resize(count);
  return true;
}

std::string_view StripUtf8Bom(std::string_view text) {
  if (text.substr(0, kUtf8Bom.size()) == kUtf8Bom) text.remove_prefix(kUtf8Bom.size());
  return text;
}

std::string_view FirstLine(std::string_view text) {
  text = StripUtf8Bom(text);
  // Skip empty lines as CsvReader does, so that the sniffed line is the header it will read.
  while (!text.empty() && (text.front() == '\n' || text.substr(0, 2) == "\r\n")) {
    text.remove_prefix(text.front() == '\n' ? 1 : 2);
  }
  text = text.substr(0, text.find('\n'));
  if (!text.empty() && text.back() == '\r') text.remove_suffix(1);
  return text;
}

std::string_view TrimCsvField(std::string_view field) {
  while (true) {
    if (!field.empty() && IsAsciiSpace(field.front())) {
      field.remove_prefix(1);
    } else if (field.substr(0, kNoBreakSpace.size()) == kNoBreakSpace) {
      field.remove_prefix(kNoBreakSpace.size());
    } else {
      break;
    }
  }
  while (true) {
    if (!field.empty() && IsAsciiSpace(field.back())) {
      field.remove_suffix(1);
    } else if (field.size() >= kNoBreakSpace.size() &&
               field.substr(field.size() - kNoBreakSpace.size()) == kNoBreakSpace) {
      field.remove_suffix(kNoBreakSpace.size());
    } else {
      break;
    }
  }
  return field;
}

std::vector<std::string> TrimCsvFields(const std::vector<std::string>& fields) {
  std::vector<std::string> trimmed;
  trimmed.reserve(fields.size());
  for (const std::string& f : fields) trimmed.emplace_back(TrimCsvField(f));
  return trimmed;
}

CsvNumber ParseCsvNumber(std::string_view cell) {
  cell = TrimCsvField(cell);
  if (cell.empty()) return {0, "is missing"};
  // A copy, because from_chars wants a '.' and the cell is const; longer cells are no number.
  char buffer[64];
  if (cell.size() >= sizeof(buffer)) return {0, "is not a number"};
  size_t length = 0;
  bool seen_separator = false;
  for (char c : cell) {
    if (c == ',' || c == '.') {
      if (seen_separator) return {0, "is not a number"};
      seen_separator = true;
      c = '.';
    }
    buffer[length++] = c;
  }
  const char* begin = buffer[0] == '+' ? buffer + 1 : buffer;  // from_chars rejects '+'
  const char* const end = buffer + length;
  double value = 0;
  const auto [parsed_end, ec] = std::from_chars(begin, end, value);
  if (ec == std::errc::result_out_of_range) return {0, "is not a finite number"};
  if (ec != std::errc() || parsed_end != end) return {0, "is not a number"};
  if (!std::isfinite(value)) return {0, "is not a finite number"};
  return {value, nullptr};
}

std::optional<size_t> FindCsvColumn(const std::vector<std::string>& header, std::string_view name) {
  for (size_t i = 0; i < header.size(); ++i) {
    if (EqualsIgnoreAsciiCase(header[i], name)) return i;
  }
  return std::nullopt;
}

std::optional<size_t> FindCsvColumnByPrefix(const std::vector<std::string>& header, std::string_view prefix) {
  for (size_t i = 0; i < header.size(); ++i) {
    if (std::string_view(header[i]).starts_with(prefix)) return i;
  }
  return std::nullopt;
}

}  // namespace evr
