#ifndef EVROUTE_CLIENT_EXPERIMENTS_JSON_H_
#define EVROUTE_CLIENT_EXPERIMENTS_JSON_H_

#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "absl/status/statusor.h"

namespace evr {

// A JSON value, just enough to read evr-fleet's summary.json: the report must not depend on a
// JSON library the project does not otherwise need.
struct JsonValue {
  enum class Kind { kNull, kBool, kNumber, kString, kArray, kObject };
  Kind kind = Kind::kNull;
  bool boolean = false;
  double number = 0;
  std::string string;
  std::vector<JsonValue> array;
  std::map<std::string, JsonValue, std::less<>> object;

  // The member `key` of an object, or null when absent or when this is not an object.
  const JsonValue* Find(std::string_view key) const;
  // A member read as a number (booleans as 0/1); `fallback` when absent or of another kind.
  double NumberOr(std::string_view key, double fallback) const;
};

// Parses one JSON document (RFC 8259; \u escapes outside ASCII are kept as UTF-8). NaN and
// Infinity, which some writers emit, read as null. Errors name the byte offset.
absl::StatusOr<JsonValue> ParseJson(std::string_view text);

}  // namespace evr

#endif  // EVROUTE_CLIENT_EXPERIMENTS_JSON_H_
