#include "router/export/network_export.h"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "router/build/network_build.h"
#include "router/import/graphml_import.h"
#include "router/import/osm_import.h"
#include "router/import/station_import.h"
#include "router/storage/network_io.h"
#include "tests/map_fixtures.h"
#include "tests/test_data.h"

namespace evr {
namespace {

// ---------------------------------------------------------------------------------------------
// Readers written independently of the exporter, strict on purpose: any deviation from the
// format is an error message, so that a file other tools might choke on fails the test.

std::vector<std::string> Tokens(const std::string& line) {
  std::vector<std::string> tokens;
  std::istringstream in(line);
  for (std::string t; in >> t;) tokens.push_back(t);
  return tokens;
}

// A whole token as a decimal integer: no sign unless `allow_negative`, no '+', no blanks.
bool ParseInt(const std::string& token, int64_t* value, bool allow_negative = false) {
  if (token.empty() || (token[0] == '-' && !allow_negative)) return false;
  const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), *value);
  return ec == std::errc() && end == token.data() + token.size();
}

struct DimacsFile {
  std::vector<std::string> comments;
  std::vector<std::string> problem;  // the tokens after "p"
  std::vector<std::vector<std::string>> lines;
};

// Comment lines ("c ..." or "c") first, then exactly one problem line, then data lines that start
// with `designator` (none when empty) followed by exactly `fields` tokens. Single spaces between
// tokens; every line ends with '\n', so that a truncated file is caught.
std::string ReadDimacs(const std::string& path, const std::string& text, const std::string& designator, int fields,
                       DimacsFile* out) {
  if (text.empty() || text.back() != '\n') return path + ": does not end with a newline";
  size_t start = 0;
  int line_number = 0;
  while (start < text.size()) {
    const size_t end = text.find('\n', start);
    const std::string line = text.substr(start, end - start);
    start = end + 1;
    ++line_number;
    const std::string where = path + ":" + std::to_string(line_number) + ": ";
    if (line.empty()) return where + "empty line";
    if (line == "c" || line.rfind("c ", 0) == 0) {
      if (!out->problem.empty()) return where + "comment after the problem line";
      out->comments.push_back(line);
      continue;
    }
    std::vector<std::string> tokens = Tokens(line);
    std::string joined;
    for (const std::string& t : tokens) joined += (joined.empty() ? "" : " ") + t;
    if (joined != line) return where + "not single-space separated: '" + line + "'";
    if (tokens[0] == "p") {
      if (!out->problem.empty()) return where + "second problem line";
      out->problem.assign(tokens.begin() + 1, tokens.end());
      continue;
    }
    if (out->problem.empty()) return where + "data before the problem line";
    if (!designator.empty()) {
      if (tokens[0] != designator) return where + "expected '" + designator + "', got '" + tokens[0] + "'";
      tokens.erase(tokens.begin());
    }
    if (static_cast<int>(tokens.size()) != fields) return where + "wrong number of fields";
    out->lines.push_back(std::move(tokens));
  }
  if (out->problem.empty()) return path + ": no problem line";
  return "";
}

struct ArcLine {
  int64_t tail, head, a, b;
  auto operator<=>(const ArcLine&) const = default;
};

// .gr (a u v w) or -te.txt (u v time energy): the problem line's counts must match the lines,
// node ids 1..n, weights >= 1.
std::string ReadArcs(const std::string& path, const std::string& text, bool two_cost, int64_t* nodes,
                     std::vector<ArcLine>* arcs) {
  DimacsFile f;
  if (std::string e = ReadDimacs(path, text, two_cost ? "" : "a", two_cost ? 4 : 3, &f); !e.empty()) return e;
  int64_t m = 0;
  if (f.problem.size() != 3 || f.problem[0] != (two_cost ? "te" : "sp") || !ParseInt(f.problem[1], nodes) ||
      !ParseInt(f.problem[2], &m)) {
    return path + ": bad problem line";
  }
  if (m != static_cast<int64_t>(f.lines.size())) {
    return path + ": problem line says " + std::to_string(m) + " arcs, file has " + std::to_string(f.lines.size());
  }
  for (const std::vector<std::string>& t : f.lines) {
    ArcLine arc{};
    int64_t w2 = 1;
    if (!ParseInt(t[0], &arc.tail) || !ParseInt(t[1], &arc.head) || !ParseInt(t[2], &arc.a) ||
        (two_cost && !ParseInt(t[3], &w2))) {
      return path + ": not an integer in '" + t[0] + " " + t[1] + " " + t[2] + "'";
    }
    arc.b = two_cost ? w2 : 0;
    if (arc.tail < 1 || arc.tail > *nodes || arc.head < 1 || arc.head > *nodes) return path + ": node out of range";
    if (arc.a < 1 || w2 < 1) return path + ": weight below 1";
    arcs->push_back(arc);
  }
  return "";
}

// p aux sp co N, then exactly one "v id x y" per node id 1..N.
std::string ReadCoordinates(const std::string& path, const std::string& text,
                            std::map<int64_t, std::pair<int64_t, int64_t>>* coords) {
  DimacsFile f;
  if (std::string e = ReadDimacs(path, text, "v", 3, &f); !e.empty()) return e;
  int64_t n = 0;
  if (f.problem.size() != 4 || f.problem[0] != "aux" || f.problem[1] != "sp" || f.problem[2] != "co" ||
      !ParseInt(f.problem[3], &n)) {
    return path + ": bad problem line";
  }
  if (n != static_cast<int64_t>(f.lines.size())) return path + ": problem line count differs from the v lines";
  for (const std::vector<std::string>& t : f.lines) {
    int64_t id = 0, x = 0, y = 0;
    if (!ParseInt(t[0], &id) || !ParseInt(t[1], &x, true) || !ParseInt(t[2], &y, true)) return path + ": bad v line";
    if (id < 1 || id > n || !coords->emplace(id, std::make_pair(x, y)).second) return path + ": bad or repeated id";
    if (x < -180000000 || x > 180000000 || y < -90000000 || y > 90000000) return path + ": coordinate out of range";
  }
  return "";
}

struct StationLine {
  int64_t station, node, points;
  float kw;
  std::string source_id;
};

std::string ReadStations(const std::string& path, const std::string& text, std::vector<StationLine>* stations) {
  DimacsFile f;
  if (std::string e = ReadDimacs(path, text, "", 5, &f); !e.empty()) return e;
  int64_t k = 0;
  if (f.problem.size() != 2 || f.problem[0] != "stations" || !ParseInt(f.problem[1], &k)) {
    return path + ": bad problem line";
  }
  if (k != static_cast<int64_t>(f.lines.size())) return path + ": problem line count differs from the lines";
  for (const std::vector<std::string>& t : f.lines) {
    StationLine s{};
    const auto [end, ec] = std::from_chars(t[3].data(), t[3].data() + t[3].size(), s.kw);
    if (!ParseInt(t[0], &s.station) || !ParseInt(t[1], &s.node) || !ParseInt(t[2], &s.points) || ec != std::errc() ||
        end != t[3].data() + t[3].size()) {
      return path + ": bad station line";
    }
    s.source_id = t[4];
    stations->push_back(s);
  }
  return "";
}

// ---------------------------------------------------------------------------------------------
// UTF-8, the slow and obvious way: a sequence is valid exactly when re-encoding the code point it
// spells gives the same bytes (which rules out overlong forms) and the code point is a scalar
// value. Used both to check the JSON text and as the reference for JsonString's U+FFFD.

std::string EncodeUtf8(uint32_t cp) {  // the shortest form, by the table of RFC 3629
  if (cp < 0x80) return std::string(1, static_cast<char>(cp));
  const int continuation = cp < 0x800 ? 1 : cp < 0x10000 ? 2 : 3;
  const uint32_t lead[] = {0, 0xc0, 0xe0, 0xf0};
  std::string out(1, static_cast<char>(lead[continuation] | (cp >> (6 * continuation))));
  for (int k = continuation - 1; k >= 0; --k) out += static_cast<char>(0x80 | ((cp >> (6 * k)) & 0x3f));
  return out;
}

// Length of the valid sequence at s[i], or 0.
size_t ValidSequenceAt(const std::string& s, size_t i) {
  for (size_t length = 1; length <= 4 && i + length <= s.size(); ++length) {
    const uint32_t lead_bits[] = {0, 7, 5, 4, 3};
    uint32_t cp = static_cast<unsigned char>(s[i]) & ((1u << lead_bits[length]) - 1);
    for (size_t k = 1; k < length; ++k) cp = (cp << 6) | (static_cast<unsigned char>(s[i + k]) & 0x3fu);
    if (cp > 0x10ffff || (cp >= 0xd800 && cp <= 0xdfff)) continue;
    if (EncodeUtf8(cp) == s.substr(i, length)) return length;
  }
  return 0;
}

bool ValidUtf8(const std::string& s) {
  for (size_t i = 0; i < s.size();) {
    const size_t length = ValidSequenceAt(s, i);
    if (length == 0) return false;
    i += length;
  }
  return true;
}

std::string ReferenceSanitized(const std::string& s) {
  std::string out;
  for (size_t i = 0; i < s.size();) {
    const size_t length = ValidSequenceAt(s, i);
    out += length == 0 ? EncodeUtf8(0xfffd) : s.substr(i, length);
    i += length == 0 ? 1 : length;
  }
  return out;
}

// A strict RFC 8259 JSON parser: no trailing commas, no NaN, no leading zeros, no raw control
// characters, escapes checked, duplicate keys refused, and the text must be valid UTF-8.
struct Json {
  enum class Type { kNull, kBool, kNumber, kString, kArray, kObject };
  Type type = Type::kNull;
  bool boolean = false;
  std::string text;  // a number's literal text, or a string's decoded value
  std::vector<Json> items;
  std::map<std::string, Json> members;

  const Json& at(const std::string& key) const {
    static const Json kMissing;
    auto it = members.find(key);
    return it == members.end() ? kMissing : it->second;
  }
  int64_t integer() const {
    int64_t v = -1;
    return ParseInt(text, &v, true) ? v : -999999;
  }
};

class JsonParser {
 public:
  explicit JsonParser(const std::string& text) : s_(text) {}

  std::string Parse(Json* out) {
    if (!ValidUtf8(s_)) return "not valid UTF-8";
    SkipSpace();
    if (!Value(out, 0)) return error_;
    SkipSpace();
    if (i_ != s_.size()) {
      Fail("trailing characters");
      return error_;
    }
    return "";
  }

 private:
  bool Fail(const std::string& message) {
    if (error_.empty()) error_ = message + " at byte " + std::to_string(i_);
    return false;
  }
  void SkipSpace() {
    while (i_ < s_.size() && (s_[i_] == ' ' || s_[i_] == '\t' || s_[i_] == '\n' || s_[i_] == '\r')) ++i_;
  }
  bool Literal(const char* word) {
    const std::string w = word;
    if (s_.compare(i_, w.size(), w) != 0) return Fail("bad literal");
    i_ += w.size();
    return true;
  }
  bool Digits() {
    const size_t start = i_;
    while (i_ < s_.size() && s_[i_] >= '0' && s_[i_] <= '9') ++i_;
    return i_ > start || Fail("digit expected");
  }
  bool Number(Json* out) {
    const size_t start = i_;
    if (s_[i_] == '-') ++i_;
    if (i_ < s_.size() && s_[i_] == '0') {
      ++i_;
    } else if (!Digits()) {
      return false;
    }
    if (i_ < s_.size() && s_[i_] == '.') {
      ++i_;
      if (!Digits()) return false;
    }
    if (i_ < s_.size() && (s_[i_] == 'e' || s_[i_] == 'E')) {
      ++i_;
      if (i_ < s_.size() && (s_[i_] == '+' || s_[i_] == '-')) ++i_;
      if (!Digits()) return false;
    }
    out->type = Json::Type::kNumber;
    out->text = s_.substr(start, i_ - start);
    return true;
  }
  bool Hex4(uint32_t* v) {
    if (i_ + 4 > s_.size()) return Fail("short \\u escape");
    const auto [end, ec] = std::from_chars(s_.data() + i_, s_.data() + i_ + 4, *v, 16);
    if (ec != std::errc() || end != s_.data() + i_ + 4) return Fail("bad hex digits");
    i_ += 4;
    return true;
  }
  bool String(std::string* out) {
    ++i_;  // opening quote
    while (true) {
      if (i_ >= s_.size()) return Fail("unterminated string");
      const unsigned char c = static_cast<unsigned char>(s_[i_]);
      if (c == '"') {
        ++i_;
        return true;
      }
      if (c < 0x20) return Fail("raw control character in a string");
      if (c != '\\') {
        out->push_back(s_[i_++]);
        continue;
      }
      if (++i_ >= s_.size()) return Fail("unterminated escape");
      const char e = s_[i_++];
      const std::string simple = "\"\\/bfnrt", meaning = "\"\\/\b\f\n\r\t";
      if (size_t k = simple.find(e); k != std::string::npos) {
        out->push_back(meaning[k]);
      } else if (e == 'u') {
        uint32_t cp = 0;
        if (!Hex4(&cp)) return false;
        if (cp >= 0xdc00 && cp <= 0xdfff) return Fail("lone low surrogate");
        if (cp >= 0xd800 && cp <= 0xdbff) {
          uint32_t low = 0;
          if (s_.compare(i_, 2, "\\u") != 0) return Fail("lone high surrogate");
          i_ += 2;
          if (!Hex4(&low) || low < 0xdc00 || low > 0xdfff) return Fail("bad surrogate pair");
          cp = 0x10000 + ((cp - 0xd800) << 10) + (low - 0xdc00);
        }
        *out += EncodeUtf8(cp);
      } else {
        return Fail("bad escape");
      }
    }
  }
  bool Value(Json* out, int depth) {
    if (depth > 64) return Fail("too deep");
    if (i_ >= s_.size()) return Fail("value expected");
    const char c = s_[i_];
    if (c == 'n') return Literal("null");
    if (c == 't' || c == 'f') {
      out->type = Json::Type::kBool;
      out->boolean = c == 't';
      return Literal(c == 't' ? "true" : "false");
    }
    if (c == '"') {
      out->type = Json::Type::kString;
      return String(&out->text);
    }
    if (c == '-' || (c >= '0' && c <= '9')) return Number(out);
    const bool array = c == '[';
    if (!array && c != '{') return Fail("unexpected character");
    out->type = array ? Json::Type::kArray : Json::Type::kObject;
    ++i_;
    SkipSpace();
    if (i_ < s_.size() && s_[i_] == (array ? ']' : '}')) {
      ++i_;
      return true;
    }
    while (true) {
      SkipSpace();
      Json value;
      if (array) {
        if (!Value(&value, depth + 1)) return false;
        out->items.push_back(std::move(value));
      } else {
        std::string key;
        if (i_ >= s_.size() || s_[i_] != '"' || !String(&key)) return Fail("key expected");
        SkipSpace();
        if (i_ >= s_.size() || s_[i_++] != ':') return Fail("':' expected");
        SkipSpace();
        if (!Value(&value, depth + 1)) return false;
        if (!out->members.emplace(key, std::move(value)).second) return Fail("duplicate key '" + key + "'");
      }
      SkipSpace();
      if (i_ < s_.size() && s_[i_] == ',') {
        ++i_;
        continue;
      }
      if (i_ < s_.size() && s_[i_] == (array ? ']' : '}')) {
        ++i_;
        return true;
      }
      return Fail("',' or end expected");
    }
  }

  const std::string& s_;
  size_t i_ = 0;
  std::string error_;
};

// A JSON number literal of degrees back to 1e-7 degrees, digit by digit (no binary floating
// point), so that "exactly the data set's coordinate" can be asserted.
int64_t FixedFromDegreesText(const std::string& text) {
  const bool negative = !text.empty() && text[0] == '-';
  const std::string body = negative ? text.substr(1) : text;
  const size_t dot = body.find('.');
  std::string whole = body.substr(0, dot), fraction = dot == std::string::npos ? "" : body.substr(dot + 1);
  if (fraction.size() > 7 || body.find_first_of("eE") != std::string::npos) return INT64_MIN;
  fraction.resize(7, '0');
  int64_t w = 0, f = 0;
  if (!ParseInt(whole, &w) || !ParseInt(fraction, &f)) return INT64_MIN;
  return (negative ? -1 : 1) * (w * 10000000 + f);
}

// ---------------------------------------------------------------------------------------------
// What the files should hold, from the network and the stated rounding rules (in floating
// point, independently of the exporter's integer arithmetic).

int64_t RefTime(TimeMs ms) { return std::max<int64_t>(1, std::llround(static_cast<double>(ms) / 100.0)); }
int64_t RefEnergy(EnergyMwh mwh) { return std::max<int64_t>(1, static_cast<int64_t>(std::ceil(mwh / 1000.0))); }
int64_t RefMicro(int32_t fixed) { return std::lround(static_cast<double>(fixed) / 10.0); }

std::vector<ArcLine> ExpectedArcs(const RoadNetworkView& n, char kind) {
  std::vector<ArcLine> arcs;
  const std::vector<uint32_t> tails = n.ComputeTails();
  for (uint32_t arc = 0; arc < n.arc_count(); ++arc) {
    for (uint32_t k = n.first_alternative[arc]; k < n.first_alternative[arc + 1]; ++k) {
      const TimeMs t = n.alternative_time_ms[k];
      const EnergyMwh e = n.alternative_energy_mwh[k];
      ArcLine line{tails[arc] + int64_t{1}, n.head[arc] + int64_t{1}, 0, 0};
      if (kind == 't') line.a = RefTime(t);
      if (kind == 'e') line.a = RefEnergy(e);
      if (kind == 'x') line = {line.tail, line.head, t, e};
      arcs.push_back(line);
    }
  }
  return arcs;
}

struct DimacsTexts {
  std::string co, t, e, te, stations;
};

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// Reads all five files back strictly and compares them with the network; "" when all agree.
std::string CheckDimacs(const RoadNetworkView& n, const DimacsTexts& files) {
  std::map<int64_t, std::pair<int64_t, int64_t>> coords;
  if (std::string e = ReadCoordinates("co", files.co, &coords); !e.empty()) return e;
  if (coords.size() != n.node_count()) return "co: wrong node count";
  for (uint32_t v = 0; v < n.node_count(); ++v) {
    if (coords[v + 1] != std::make_pair(RefMicro(n.node_coord[v].lon), RefMicro(n.node_coord[v].lat))) {
      return "co: node " + std::to_string(v) + " has other coordinates";
    }
  }
  const std::pair<const std::string*, char> graphs[] = {{&files.t, 't'}, {&files.e, 'e'}, {&files.te, 'x'}};
  for (const auto& [text, kind] : graphs) {
    int64_t nodes = 0;
    std::vector<ArcLine> arcs;
    const std::string name = std::string("graph ") + kind;
    if (std::string e = ReadArcs(name, *text, kind == 'x', &nodes, &arcs); !e.empty()) return e;
    if (nodes != n.node_count()) return name + ": wrong node count";
    if (arcs != ExpectedArcs(n, kind)) return name + ": arcs or weights differ";
  }
  std::vector<StationLine> stations;
  if (std::string e = ReadStations("stations", files.stations, &stations); !e.empty()) return e;
  if (stations.size() != n.station_count()) return "stations: wrong count";
  for (uint32_t s = 0; s < n.station_count(); ++s) {
    const StationLine& l = stations[s];
    std::string id(n.station_source_id[s]);
    for (char& c : id) c = static_cast<unsigned char>(c) <= ' ' || c == '\x7f' ? '_' : c;
    if (l.station != s + 1 || l.node != n.station_node[s] + 1 || l.points != n.station_points[s] ||
        l.kw != n.station_max_kw[s] || l.source_id != (id.empty() ? "-" : id)) {
      return "stations: station " + std::to_string(s) + " differs";
    }
  }
  return "";
}

float FloatOf(const Json& j) {
  float v = -1;
  std::from_chars(j.text.data(), j.text.data() + j.text.size(), v);
  return j.type == Json::Type::kNumber ? v : -1;
}

bool SamePosition(const Json& p, FixedLatLon expected) {  // RFC 7946: [longitude, latitude]
  return p.type == Json::Type::kArray && p.items.size() == 2 && FixedFromDegreesText(p.items[0].text) == expected.lon &&
         FixedFromDegreesText(p.items[1].text) == expected.lat;
}

// Parses a GeoJSON export and compares every feature with the network; "" when all agree.
std::string CheckGeoJson(const RoadNetworkView& n, const std::string& text) {
  Json root;
  if (std::string e = JsonParser(text).Parse(&root); !e.empty()) return "geojson: " + e;
  if (root.at("type").text != "FeatureCollection" || root.members.count("crs") != 0)
    return "not an RFC 7946 collection";
  const std::vector<Json>& features = root.at("features").items;
  if (features.size() != n.arc_count() + n.station_count()) return "wrong feature count";
  const std::vector<uint32_t> tails = n.ComputeTails();
  for (uint32_t arc = 0; arc < n.arc_count(); ++arc) {
    const Json& f = features[arc];
    const Json& g = f.at("geometry");
    const Json& p = f.at("properties");
    const std::string where = "arc " + std::to_string(arc) + ": ";
    if (f.at("type").text != "Feature" || f.at("id").text != "arc/" + std::to_string(arc)) return where + "bad feature";
    const std::vector<Json>& c = g.at("coordinates").items;
    if (g.at("type").text != "LineString" || c.size() != 2 + n.first_geometry[arc + 1] - n.first_geometry[arc]) {
      return where + "bad LineString";
    }
    if (!SamePosition(c.front(), n.node_coord[tails[arc]]) || !SamePosition(c.back(), n.node_coord[n.head[arc]])) {
      return where + "ends differ";
    }
    for (uint32_t g_index = n.first_geometry[arc]; g_index < n.first_geometry[arc + 1]; ++g_index) {
      if (!SamePosition(c[1 + g_index - n.first_geometry[arc]], n.geometry[g_index])) return where + "geometry differs";
    }
    if (p.at("kind").text != "arc" || p.at("arc").integer() != arc || p.at("tail").integer() != tails[arc] ||
        p.at("head").integer() != n.head[arc] || p.at("class").text != std::string(RoadClassName(n.road_class[arc])) ||
        FloatOf(p.at("speed_kmh")) != n.speed_kmh[arc] || FloatOf(p.at("length_m")) != n.length_m[arc] ||
        p.at("time_ms").integer() != n.time_ms[arc] || p.at("energy_mwh").integer() != n.energy_mwh[arc]) {
      return where + "properties differ";
    }
    const std::vector<Json>& alts = p.at("alternatives").items;
    if (alts.size() != n.first_alternative[arc + 1] - n.first_alternative[arc]) return where + "alternative count";
    for (size_t i = 0; i < alts.size(); ++i) {
      const size_t k = n.first_alternative[arc] + i;
      if (FloatOf(alts[i].at("speed_kmh")) != n.alternative_speed_kmh[k] ||
          alts[i].at("time_ms").integer() != n.alternative_time_ms[k] ||
          alts[i].at("energy_mwh").integer() != n.alternative_energy_mwh[k]) {
        return where + "alternative " + std::to_string(i) + " differs";
      }
    }
  }
  for (uint32_t s = 0; s < n.station_count(); ++s) {
    const Json& f = features[n.arc_count() + s];
    const Json& p = f.at("properties");
    const std::string where = "station " + std::to_string(s) + ": ";
    if (f.at("id").text != "station/" + std::to_string(s) || f.at("geometry").at("type").text != "Point" ||
        !SamePosition(f.at("geometry").at("coordinates"), n.station_coord[s])) {
      return where + "bad Point";
    }
    if (p.at("kind").text != "station" || p.at("station").integer() != s ||
        p.at("node").integer() != n.station_node[s] || p.at("points").integer() != n.station_points[s] ||
        FloatOf(p.at("max_kw")) != n.station_max_kw[s] || FloatOf(p.at("snap_m")) != n.station_snap_m[s] ||
        p.at("source_id").text != ReferenceSanitized(std::string(n.station_source_id[s])) ||
        p.at("name").text != ReferenceSanitized(std::string(n.station_name[s])) ||
        p.at("operator").text != ReferenceSanitized(std::string(n.station_operator[s]))) {
      return where + "properties differ";
    }
  }
  return "";
}

class TempDir {
 public:
  explicit TempDir(const std::string& name) : dir_("evr_export_test_" + name), path_(dir_.path()) {
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  std::string operator/(const std::string& file) const { return (path_ / file).string(); }
  std::filesystem::path path() const { return path_; }

 private:
  testing::ScopedTempPath dir_;  // removed with all in it at the end
  std::filesystem::path path_;
};

// Exports through the file functions and checks both formats; returns the DIMACS comments too.
void ExportAndCheck(const RoadNetworkView& n, const ExportSource& source, const TempDir& dir,
                    std::string* time_graph_text = nullptr) {
  REQUIRE(ExportDimacs(n, source, dir / "net").ok());
  REQUIRE(ExportGeoJson(n, source, dir / "net.geojson").ok());
  const DimacsPaths paths = DimacsPathsFor(dir / "net");
  const DimacsTexts texts{ReadText(paths.coordinates), ReadText(paths.time_graph), ReadText(paths.energy_graph),
                          ReadText(paths.two_cost), ReadText(paths.stations)};
  CHECK(CheckDimacs(n, texts) == "");
  CHECK(CheckGeoJson(n, ReadText(dir / "net.geojson")) == "");
  for (const auto& entry : std::filesystem::directory_iterator(dir.path())) {
    CHECK(entry.path().extension() != ".tmp");  // every file was renamed into place
  }
  if (time_graph_text != nullptr) *time_graph_text = texts.t;
}

TEST_CASE("Export: DIMACS roundings are the stated ones", "[export]") {
  CHECK(DimacsTime(1) == 1);  // never 0, even for a 1 ms arc
  CHECK(DimacsTime(49) == 1);
  CHECK(DimacsTime(149) == 1);
  CHECK(DimacsTime(150) == 2);  // halves up
  CHECK(DimacsTime(12345) == 123);
  CHECK(DimacsTime(UINT32_MAX) == 42949673);
  CHECK(DimacsEnergyWh(1) == 1);
  CHECK(DimacsEnergyWh(1000) == 1);
  CHECK(DimacsEnergyWh(1001) == 2);  // up
  CHECK(DimacsEnergyWh(UINT32_MAX) == 4294968);
  CHECK(MicroDegrees(4) == 0);
  CHECK(MicroDegrees(5) == 1);
  CHECK(MicroDegrees(-5) == -1);  // halves away from zero
  CHECK(MicroDegrees(-4) == 0);
  CHECK(MicroDegrees(-1800000000) == -180000000);
  CHECK(MicroDegrees(INT32_MIN) == -214748365);
  std::mt19937 rng(7);
  for (int i = 0; i < 100000; ++i) {
    const uint32_t x = static_cast<uint32_t>(rng());
    REQUIRE(DimacsTime(x % 100000) == RefTime(x % 100000));
    REQUIRE(DimacsTime(x) == RefTime(x));
    REQUIRE(DimacsEnergyWh(x) == RefEnergy(x));
    REQUIRE(MicroDegrees(static_cast<int32_t>(x)) == RefMicro(static_cast<int32_t>(x)));
  }
}

TEST_CASE("Export: a small graph read back gives the same arcs and costs", "[export]") {
  //   a ==== m ==== b ---- c       a-b motorway through m (geometry), two-way, with speed
  //                 |              choice; b-c primary; s a station next to b
  //                 s
  RoadInput in;
  const uint32_t a = in.AddNode({49.0, 8.0}), m = in.AddNode({49.0, 8.05}), b = in.AddNode({49.0, 8.1});
  const uint32_t c = in.AddNode({49.1, 8.1});
  in.AddWay({a, m, b}, RoadClass::kMotorway, Direction::kBoth, 130);
  in.AddWay({b, c}, RoadClass::kPrimary, Direction::kBoth, 80);
  const StationInput s{"bnetza:7", "Ladepark \"B\" \\ Süd", "Op", {48.999, 8.1}, 4, 150};
  const PaperEnergyModel energy;
  absl::StatusOr<RoadNetwork> built = BuildNetwork(in, {s}, *BuiltinProfile("autobahn"), energy, {}, nullptr);
  REQUIRE(built.ok());
  const RoadNetworkView n = View(*built);
  REQUIRE(n.first_alternative.back() > n.arc_count());  // speed choice is exercised
  REQUIRE(!n.geometry.empty());                         // and so is geometry
  TempDir dir("small");
  std::string time_graph;
  ExportAndCheck(n, {.name = "small.evr", .fingerprint = 0xdeadbeef, .profile = "autobahn", .inputs = {"roads: x"}},
                 dir, &time_graph);
  CHECK_THAT(time_graph, Catch::Contains("fingerprint 00000000deadbeef, profile autobahn"));
  CHECK_THAT(time_graph, Catch::Contains("tenths of a second"));
  CHECK_THAT(time_graph, Catch::Contains("c input roads: x\n"));
  CHECK_THAT(ReadText(dir / "net-e.gr"), Catch::Contains("watt-hours"));
  CHECK_THAT(ReadText(dir / "net-te.txt"), Catch::Contains("milliseconds"));
}

TEST_CASE("Export: an unwritable place is reported with the file name", "[export]") {
  RoadNetwork empty;
  empty.first_out = {0};
  empty.first_alternative = {0};
  empty.first_geometry = {0};
  const absl::Status s = ExportDimacs(View(empty), {}, "/nonexistent-dir/net");
  CHECK(!s.ok());
  CHECK_THAT(std::string(s.message()), Catch::Contains("/nonexistent-dir/net.co"));
  CHECK(!ExportGeoJson(View(empty), {}, "/nonexistent-dir/net.geojson").ok());
}

std::string RandomBytes(std::mt19937& rng) {
  const std::string pieces[] = {"a",
                                " ",
                                "\"",
                                "\\",
                                "\n",
                                "\x01",
                                "\x7f",
                                "\xc3\xa4",
                                "\xe2\x82\xac",
                                "\xf0\x9f\x94\x8c",
                                "\xc0\xaf",
                                "\xed\xa0\x80",
                                "\xf4\x90\x80\x80",
                                "\xe2\x82",
                                "\x80",
                                "\xff",
                                "/",
                                "\t"};
  std::string s;
  for (size_t i = rng() % 8; i > 0; --i) s += pieces[rng() % std::size(pieces)];
  return s;
}

// Any network CheckNetwork accepts, with extreme coordinates, weights and strings.
RoadNetwork RandomNetwork(std::mt19937& rng) {
  auto coord = [&] {
    const int32_t special[] = {0, 1, -1, 5, -5, 15, 900000000, -900000000, 1800000000, -1800000000, 10000000};
    if (rng() % 4 == 0) return FixedLatLon{special[rng() % 11] / 2, special[rng() % 11]};
    return FixedLatLon{static_cast<int32_t>(static_cast<int64_t>(rng() % 1800000001) - 900000000),
                       static_cast<int32_t>(static_cast<int64_t>(rng() % 3600000001u) - 1800000000)};
  };
  auto real = [&](float lo, float hi) { return std::uniform_real_distribution<float>(lo, hi)(rng); };
  auto weight = [&] {
    return rng() % 3 == 0 ? static_cast<uint32_t>(rng()) | 1u : 1 + static_cast<uint32_t>(rng() % 2000);
  };
  RoadNetwork n;
  n.first_out = n.first_alternative = n.first_geometry = {0};
  const uint32_t nodes = 1 + static_cast<uint32_t>(rng() % 12);
  for (uint32_t v = 0; v < nodes; ++v) {
    n.node_coord.push_back(coord());
    for (uint32_t d = static_cast<uint32_t>(rng() % 4); d > 0; --d) {
      n.head.push_back(static_cast<uint32_t>(rng() % nodes));
      n.length_m.push_back(rng() % 5 == 0 ? 0.0f : real(0.1f, 300000));
      n.speed_kmh.push_back(real(1, 130));
      n.road_class.push_back(static_cast<RoadClass>(rng() % kRoadClassCount));
      for (uint32_t k = 1 + static_cast<uint32_t>(rng() % 3); k > 0; --k) {
        n.alternative_speed_kmh.push_back(real(1, 130));
        n.alternative_time_ms.push_back(weight());
        n.alternative_energy_mwh.push_back(weight());
      }
      n.time_ms.push_back(n.alternative_time_ms[n.first_alternative.back()]);
      n.energy_mwh.push_back(n.alternative_energy_mwh[n.first_alternative.back()]);
      n.first_alternative.push_back(static_cast<uint32_t>(n.alternative_time_ms.size()));
      for (uint32_t g = static_cast<uint32_t>(rng() % 4); g > 0; --g) n.geometry.push_back(coord());
      n.first_geometry.push_back(static_cast<uint32_t>(n.geometry.size()));
    }
    n.first_out.push_back(static_cast<uint32_t>(n.head.size()));
  }
  for (uint32_t s = static_cast<uint32_t>(rng() % 5); s > 0; --s) {
    n.station_node.push_back(static_cast<uint32_t>(rng() % nodes));
    n.station_coord.push_back(coord());
    n.station_points.push_back(static_cast<uint32_t>(rng() % 40));
    n.station_max_kw.push_back(real(0, 400));
    n.station_snap_m.push_back(real(0, 2000));
    n.station_source_id.Add(RandomBytes(rng));
    n.station_name.Add(RandomBytes(rng));
    n.station_operator.Add(RandomBytes(rng));
  }
  return n;
}

TEST_CASE("Export: random networks read back unchanged from DIMACS and GeoJSON", "[export]") {
  std::mt19937 rng(42);
  for (int round = 0; round < 300; ++round) {
    const RoadNetwork random = RandomNetwork(rng);
    const RoadNetworkView n = View(random);
    REQUIRE(CheckNetwork(n) == "");
    const ExportSource source{
        .name = RandomBytes(rng), .fingerprint = rng(), .profile = RandomBytes(rng), .inputs = {}};
    std::ostringstream co, t, e, te, st, geojson;
    WriteDimacsCoordinates(n, source, co);
    WriteDimacsTimeGraph(n, source, t);
    WriteDimacsEnergyGraph(n, source, e);
    WriteDimacsTwoCost(n, source, te);
    WriteDimacsStations(n, source, st);
    WriteGeoJson(n, source, geojson);
    INFO("round " << round);
    REQUIRE(CheckDimacs(n, {co.str(), t.str(), e.str(), te.str(), st.str()}) == "");
    REQUIRE(CheckGeoJson(n, geojson.str()) == "");
  }
}

TEST_CASE("Export: JSON strings escape and replace exactly what they must", "[export]") {
  CHECK(JsonString("a\"b\\c\n\x01") == "\"a\\\"b\\\\c\\n\\u0001\"");
  CHECK(JsonString("Bahnhofstraße €") == "\"Bahnhofstraße €\"");     // valid UTF-8 is kept as is
  CHECK(JsonString("\xc0\xaf") == "\"\\ufffd\\ufffd\"");             // overlong '/'
  CHECK(JsonString("\xed\xa0\x80") == "\"\\ufffd\\ufffd\\ufffd\"");  // a surrogate
  std::mt19937 rng(3);
  for (int i = 0; i < 20000; ++i) {
    std::string bytes;
    for (size_t k = rng() % 6; k > 0; --k) bytes += static_cast<char>(rng() % 3 == 0 ? rng() % 128 : 128 + rng() % 128);
    Json parsed;
    INFO("input bytes " << bytes.size());
    REQUIRE(JsonParser(JsonString(bytes)).Parse(&parsed) == "");
    REQUIRE(parsed.text == ReferenceSanitized(bytes));
  }
}

// Writes the network as a data set, opens it as the servers do, and exports that.
void CheckRealDataSet(const std::string& name, const RoadNetwork& network) {
  TempDir dir(name);
  DataSetWriter writer;
  writer.set_fingerprint(0x5eed);
  writer.AddText("profile", "name test\n");
  writer.AddText("meta", "input roads: real (xxh3 0)\n");
  AddNetworkSections(network, &writer);
  REQUIRE(writer.Write(dir / "net.evr").ok());
  absl::StatusOr<DataSet> ds = DataSet::Open(dir / "net.evr");
  REQUIRE(ds.ok());
  absl::StatusOr<RoadNetworkView> view = NetworkFromDataSet(*ds);
  REQUIRE(view.ok());
  const ExportSource source = ExportSourceOf(*ds, "net.evr");
  CHECK(source.profile == "test");
  CHECK(source.inputs == std::vector<std::string>{"roads: real (xxh3 0)"});
  std::string time_graph;
  ExportAndCheck(*view, source, dir, &time_graph);
  CHECK_THAT(time_graph, Catch::Contains("fingerprint 0000000000005eed"));
}

TEST_CASE("Export: the Germany data set exports and reads back strictly", "[export][real]") {
  const std::optional<RoadNetwork> network = testing::LoadRealMap(testing::kRealMaps[4]);  // skeleton + BNetzA
  if (!network) {
    WARN("skipped: roads/de-etisplus-impact-graph.graphml not found under EVR_DATA_DIR");
    return;
  }
  CHECK(network->station_count() > 1000);
  CHECK(network->first_alternative.back() > network->arc_count());
  CheckRealDataSet("germany", *network);
}

TEST_CASE("Export: the Heidelberg data set exports and reads back strictly", "[export][real]") {
  EVR_REQUIRE_DATA_FILE(osm, "osm/heidelberg-ors.osm.pbf");
  EVR_REQUIRE_DATA_FILE(register_csv, "charging/bnetza-ladesaeulenregister-2022-01-01.csv");
  const Profile profile = *BuiltinProfile("paper");
  RoadInput roads;
  OsmImporter importer(profile, &roads);
  REQUIRE(importer.ImportFile(osm).ok());
  absl::StatusOr<StationImport> stations = ImportStationsFile(register_csv, {});
  REQUIRE(stations.ok());
  const PaperEnergyModel energy;
  absl::StatusOr<RoadNetwork> network = BuildNetwork(roads, stations->stations, profile, energy, {}, nullptr);
  REQUIRE(network.ok());
  CHECK(network->station_count() > 0);
  CheckRealDataSet("heidelberg", *network);
}

}  // namespace
}  // namespace evr
