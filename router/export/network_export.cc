#include "router/export/network_export.h"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <iterator>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"
#include "router/network/road_class.h"

namespace evr {
namespace {

// Lines are formatted into one string (absl::StrAppend, no locale) and handed to the stream in
// 64 KB pieces, rather than one operator<< call per number for millions of arcs.
class Buffered {
 public:
  explicit Buffered(std::ostream& out) : out_(out) { text_.reserve(kFlushBytes + 4096); }
  ~Buffered() { Flush(); }
  Buffered(const Buffered&) = delete;
  Buffered& operator=(const Buffered&) = delete;

  std::string& text() { return text_; }
  // Call after each line or feature.
  void MaybeFlush() {
    if (text_.size() >= kFlushBytes) Flush();
  }
  void Flush() {
    out_.write(text_.data(), static_cast<std::streamsize>(text_.size()));
    text_.clear();
  }

 private:
  static constexpr size_t kFlushBytes = 1 << 16;
  std::ostream& out_;
  std::string text_;
};

std::string FingerprintHex(uint64_t fingerprint) { return absl::StrFormat("%016x", fingerprint); }

// A file name with a newline must not end a comment line early and turn the rest into data.
std::string CommentText(absl::string_view s) {
  std::string text(s);
  for (char& c : text) {
    if (static_cast<unsigned char>(c) < ' ' || c == '\x7f') c = '?';
  }
  return text;
}

void AppendSourceComment(const ExportSource& source, std::string* out) {
  absl::StrAppend(out, "c source: ", source.name.empty() ? "(unnamed)" : CommentText(source.name),
                  " (data set fingerprint ", FingerprintHex(source.fingerprint));
  if (!source.profile.empty()) absl::StrAppend(out, ", profile ", CommentText(source.profile));
  absl::StrAppend(out, ")\n");
  for (const std::string& input : source.inputs) absl::StrAppend(out, "c input ", CommentText(input), "\n");
}

// Shortest text that reads back as the same float (std::to_chars), so that lengths, speeds and
// powers survive an export unchanged. Non-finite values cannot occur in a checked network; JSON
// has no spelling for them, hence "null" as a safe fallback.
void AppendFloat(float value, std::string* out) {
  if (!std::isfinite(value)) {
    out->append("null");
    return;
  }
  char buffer[32];
  const std::to_chars_result r = std::to_chars(buffer, buffer + sizeof(buffer), value);
  out->append(buffer, r.ptr);
}

// 1e-7 degrees as an exact decimal ("8.05", "-0.0000001"): no binary floating point in between,
// so the GeoJSON coordinates are exactly the data set's.
void AppendDegrees(int32_t fixed, std::string* out) {
  int64_t v = fixed;
  if (v < 0) {
    out->push_back('-');
    v = -v;
  }
  const int64_t whole = v / 10000000;
  int64_t fraction = v % 10000000;
  absl::StrAppend(out, whole);
  if (fraction == 0) return;
  char digits[8];
  for (int i = 6; i >= 0; --i) {
    digits[i] = static_cast<char>('0' + fraction % 10);
    fraction /= 10;
  }
  int length = 7;
  while (digits[length - 1] == '0') --length;
  out->push_back('.');
  out->append(digits, static_cast<size_t>(length));
}

void AppendPosition(FixedLatLon p, std::string* out) {
  out->push_back('[');
  AppendDegrees(p.lon, out);
  out->push_back(',');
  AppendDegrees(p.lat, out);
  out->push_back(']');
}

uint32_t AlternativeCount(const RoadNetworkView& n) {
  return n.first_alternative.empty() ? 0 : n.first_alternative.back();
}

// Calls fn(tail, arc, alternative) for every arc alternative, in arc order.
template <typename Fn>
void ForEachAlternative(const RoadNetworkView& n, Fn&& fn) {
  for (uint32_t tail = 0; tail < n.node_count(); ++tail) {
    for (uint32_t arc = n.first_out[tail]; arc < n.first_out[tail + 1]; ++arc) {
      for (uint32_t k = n.first_alternative[arc]; k < n.first_alternative[arc + 1]; ++k) fn(tail, arc, k);
    }
  }
}

void AppendGraphHeader(const RoadNetworkView& n, const ExportSource& source, absl::string_view what,
                       absl::string_view units, std::string* out) {
  absl::StrAppend(out, "c DIMACS 9th Implementation Challenge shortest-path graph, written by evroute: ", what, "\n");
  AppendSourceComment(source, out);
  absl::StrAppend(out, "c weights: ", units, "\n");
  absl::StrAppend(out, "c nodes: data set node number + 1; ", n.arc_count(), " arcs, one 'a' line per (time, energy)",
                  " alternative (speed choice), in data set arc order, the free-flow speed first\n");
  absl::StrAppend(out, "p sp ", n.node_count(), " ", AlternativeCount(n), "\n");
}

void WriteGraph(const RoadNetworkView& n, const ExportSource& source, absl::string_view what, absl::string_view units,
                const std::function<uint32_t(uint32_t)>& weight, std::ostream& out) {
  Buffered b(out);
  AppendGraphHeader(n, source, what, units, &b.text());
  ForEachAlternative(n, [&](uint32_t tail, uint32_t arc, uint32_t k) {
    absl::StrAppend(&b.text(), "a ", tail + 1, " ", n.head[arc] + 1, " ", weight(k), "\n");
    b.MaybeFlush();
  });
}

// Whitespace would split the column, and the source ids we import never contain any; a foreign
// register might, so it is replaced rather than trusted.
std::string OneToken(absl::string_view s) {
  if (s.empty()) return "-";
  std::string token(s);
  for (char& c : token) {
    if (static_cast<unsigned char>(c) <= ' ' || c == '\x7f') c = '_';
  }
  return token;
}

std::string ErrnoText() { return std::strerror(errno); }

// Writes through `write` to PATH.tmp, then renames to PATH.
absl::Status WriteFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) return absl::PermissionDeniedError(absl::StrCat(tmp, ": cannot create: ", ErrnoText()));
    write(out);
    out.flush();
    if (!out) {
      const std::string error = ErrnoText();
      std::remove(tmp.c_str());
      return absl::DataLossError(absl::StrCat(tmp, ": write failed: ", error));
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    return absl::PermissionDeniedError(absl::StrCat("cannot rename ", tmp, " to ", path, ": ", ErrnoText()));
  }
  return absl::OkStatus();
}

void AppendAlternative(const RoadNetworkView& n, uint32_t k, std::string* out) {
  out->append("{\"speed_kmh\":");
  AppendFloat(n.alternative_speed_kmh[k], out);
  absl::StrAppend(out, ",\"time_ms\":", n.alternative_time_ms[k], ",\"energy_mwh\":", n.alternative_energy_mwh[k], "}");
}

}  // namespace

uint32_t DimacsTime(TimeMs time_ms) {
  const uint64_t rounded = (uint64_t{time_ms} + kDimacsTimeUnitMs / 2) / kDimacsTimeUnitMs;
  return rounded == 0 ? 1 : static_cast<uint32_t>(rounded);
}

uint32_t DimacsEnergyWh(EnergyMwh energy_mwh) {
  const uint64_t rounded = (uint64_t{energy_mwh} + 999) / 1000;
  return rounded == 0 ? 1 : static_cast<uint32_t>(rounded);
}

int32_t MicroDegrees(int32_t fixed_1e7) {
  const int64_t v = fixed_1e7;
  return static_cast<int32_t>(v >= 0 ? (v + 5) / 10 : -((-v + 5) / 10));
}

ExportSource ExportSourceOf(const DataSet& dataset, const std::string& name) {
  ExportSource source{.name = name, .fingerprint = dataset.fingerprint(), .profile = "", .inputs = {}};
  if (absl::StatusOr<absl::string_view> profile = dataset.GetText("profile"); profile.ok()) {
    absl::string_view first_line = profile->substr(0, profile->find('\n'));
    if (absl::ConsumePrefix(&first_line, "name ")) source.profile = std::string(first_line);
  }
  if (absl::StatusOr<absl::string_view> meta = dataset.GetText("meta"); meta.ok()) {
    for (absl::string_view line : absl::StrSplit(*meta, '\n')) {
      if (absl::ConsumePrefix(&line, "input ")) source.inputs.emplace_back(line);
    }
  }
  return source;
}

DimacsPaths DimacsPathsFor(const std::string& prefix) {
  return {prefix + ".co", prefix + "-t.gr", prefix + "-e.gr", prefix + "-te.txt", prefix + "-stations.txt"};
}

void WriteDimacsCoordinates(const RoadNetworkView& n, const ExportSource& source, std::ostream& out) {
  Buffered b(out);
  std::string& t = b.text();
  absl::StrAppend(&t, "c DIMACS 9th Implementation Challenge coordinates, written by evroute\n");
  AppendSourceComment(source, &t);
  absl::StrAppend(&t, "c nodes: data set node number + 1\n",
                  "c coordinates: longitude then latitude (WGS 84) in micro-degrees, rounded to nearest "
                  "(halves away from zero) from the data set's 1e-7 degrees\n",
                  "p aux sp co ", n.node_count(), "\n");
  for (uint32_t v = 0; v < n.node_count(); ++v) {
    absl::StrAppend(&t, "v ", v + 1, " ", MicroDegrees(n.node_coord[v].lon), " ", MicroDegrees(n.node_coord[v].lat),
                    "\n");
    b.MaybeFlush();
  }
}

void WriteDimacsTimeGraph(const RoadNetworkView& n, const ExportSource& source, std::ostream& out) {
  WriteGraph(
      n, source, "arc travel times",
      "travel time in tenths of a second (data set milliseconds / 100, rounded to nearest, halves up, "
      "at least 1)",
      [&](uint32_t k) { return DimacsTime(n.alternative_time_ms[k]); }, out);
}

void WriteDimacsEnergyGraph(const RoadNetworkView& n, const ExportSource& source, std::ostream& out) {
  WriteGraph(
      n, source, "arc energy", "energy in watt-hours (data set milliwatt-hours / 1000, rounded up, at least 1)",
      [&](uint32_t k) { return DimacsEnergyWh(n.alternative_energy_mwh[k]); }, out);
}

void WriteDimacsTwoCost(const RoadNetworkView& n, const ExportSource& source, std::ostream& out) {
  Buffered b(out);
  std::string& t = b.text();
  absl::StrAppend(&t, "c two-cost arc list, written by evroute: tail head time energy\n");
  AppendSourceComment(source, &t);
  absl::StrAppend(&t,
                  "c time in milliseconds and energy in milliwatt-hours: the data set's exact integer weights, "
                  "not rounded (the -t.gr and -e.gr files are rounded)\n",
                  "c nodes: data set node number + 1; one line per arc alternative, in data set arc order\n", "p te ",
                  n.node_count(), " ", AlternativeCount(n), "\n");
  ForEachAlternative(n, [&](uint32_t tail, uint32_t arc, uint32_t k) {
    absl::StrAppend(&t, tail + 1, " ", n.head[arc] + 1, " ", n.alternative_time_ms[k], " ", n.alternative_energy_mwh[k],
                    "\n");
    b.MaybeFlush();
  });
}

void WriteDimacsStations(const RoadNetworkView& n, const ExportSource& source, std::ostream& out) {
  Buffered b(out);
  std::string& t = b.text();
  absl::StrAppend(&t, "c charging stations, written by evroute: station node points kw source_id\n");
  AppendSourceComment(source, &t);
  absl::StrAppend(&t,
                  "c station: data set station number + 1; node: DIMACS node id (data set node + 1) of the "
                  "station's own node, joined to the road by an access arc each way\n",
                  "c points: charge points; kw: the station's highest charging power in kilowatts; source_id: "
                  "id in the source register ('-' when none, whitespace replaced by '_')\n",
                  "p stations ", n.station_count(), "\n");
  for (uint32_t s = 0; s < n.station_count(); ++s) {
    absl::StrAppend(&t, s + 1, " ", n.station_node[s] + 1, " ", n.station_points[s], " ");
    AppendFloat(n.station_max_kw[s], &t);
    absl::StrAppend(&t, " ", OneToken(n.station_source_id[s]), "\n");
    b.MaybeFlush();
  }
}

absl::Status ExportDimacs(const RoadNetworkView& network, const ExportSource& source, const std::string& prefix,
                          const ProgressCallback& progress) {
  const DimacsPaths paths = DimacsPathsFor(prefix);
  using Writer = void (*)(const RoadNetworkView&, const ExportSource&, std::ostream&);
  const std::pair<const std::string*, Writer> files[] = {
      {&paths.coordinates, &WriteDimacsCoordinates},  {&paths.time_graph, &WriteDimacsTimeGraph},
      {&paths.energy_graph, &WriteDimacsEnergyGraph}, {&paths.two_cost, &WriteDimacsTwoCost},
      {&paths.stations, &WriteDimacsStations},
  };
  constexpr double kFiles = std::size(files);
  double done = 0;
  for (const auto& [path, writer] : files) {
    Report(progress, "export dimacs", done / kFiles);
    absl::Status status = WriteFileAtomically(*path, [&, w = writer](std::ostream& out) { w(network, source, out); });
    if (!status.ok()) return status;
    ++done;
  }
  Report(progress, "export dimacs", 1);
  return absl::OkStatus();
}

void WriteGeoJson(const RoadNetworkView& n, const ExportSource& source, std::ostream& out,
                  const ProgressCallback& progress) {
  Buffered b(out);
  std::string& t = b.text();
  // RFC 7946 allows members of its own ("foreign members"); this one says where the file comes
  // from and what the property units are, since GeoJSON has no place for units.
  absl::StrAppend(&t, "{\"type\":\"FeatureCollection\",\n\"evroute\":{\"source\":", JsonString(source.name),
                  ",\"fingerprint\":\"", FingerprintHex(source.fingerprint),
                  "\",\"profile\":", JsonString(source.profile), ",\"arcs\":", n.arc_count(),
                  ",\"stations\":", n.station_count(),
                  ",\"ids\":\"data set numbering, from 0\",\"units\":{\"length_m\":\"metre\",\"speed_kmh\":\"km/h\","
                  "\"time_ms\":\"millisecond\",\"energy_mwh\":\"milliwatt-hour\",\"max_kw\":\"kilowatt\","
                  "\"snap_m\":\"metre\"}},\n\"features\":[\n");
  bool first = true;
  auto separator = [&] {
    if (!first) t.append(",\n");
    first = false;
  };
  constexpr uint32_t kProgressStep = 1 << 14;
  for (uint32_t tail = 0; tail < n.node_count(); ++tail) {
    for (uint32_t arc = n.first_out[tail]; arc < n.first_out[tail + 1]; ++arc) {
      if (arc % kProgressStep == 0) {
        Report(progress, "export geojson",
               static_cast<double>(arc) / std::max(1.0, static_cast<double>(n.arc_count())));
      }
      separator();
      absl::StrAppend(&t, "{\"type\":\"Feature\",\"id\":\"arc/", arc,
                      "\",\"geometry\":{\"type\":\"LineString\",\"coordinates\":[");
      AppendPosition(n.node_coord[tail], &t);
      for (uint32_t g = n.first_geometry[arc]; g < n.first_geometry[arc + 1]; ++g) {
        t.push_back(',');
        AppendPosition(n.geometry[g], &t);
      }
      t.push_back(',');
      AppendPosition(n.node_coord[n.head[arc]], &t);
      absl::StrAppend(&t, "]},\"properties\":{\"kind\":\"arc\",\"arc\":", arc, ",\"tail\":", tail,
                      ",\"head\":", n.head[arc], ",\"class\":\"", RoadClassName(n.road_class[arc]),
                      "\",\"speed_kmh\":");
      AppendFloat(n.speed_kmh[arc], &t);
      t.append(",\"length_m\":");
      AppendFloat(n.length_m[arc], &t);
      absl::StrAppend(&t, ",\"time_ms\":", n.time_ms[arc], ",\"energy_mwh\":", n.energy_mwh[arc],
                      ",\"alternatives\":[");
      for (uint32_t k = n.first_alternative[arc]; k < n.first_alternative[arc + 1]; ++k) {
        if (k != n.first_alternative[arc]) t.push_back(',');
        AppendAlternative(n, k, &t);
      }
      t.append("]}}");
      b.MaybeFlush();
    }
  }
  for (uint32_t s = 0; s < n.station_count(); ++s) {
    separator();
    absl::StrAppend(&t, "{\"type\":\"Feature\",\"id\":\"station/", s,
                    "\",\"geometry\":{\"type\":\"Point\",\"coordinates\":");
    AppendPosition(n.station_coord[s], &t);
    absl::StrAppend(&t, "},\"properties\":{\"kind\":\"station\",\"station\":", s, ",\"node\":", n.station_node[s],
                    ",\"points\":", n.station_points[s], ",\"max_kw\":");
    AppendFloat(n.station_max_kw[s], &t);
    t.append(",\"snap_m\":");
    AppendFloat(n.station_snap_m[s], &t);
    absl::StrAppend(&t, ",\"source_id\":", JsonString(n.station_source_id[s]),
                    ",\"name\":", JsonString(n.station_name[s]), ",\"operator\":", JsonString(n.station_operator[s]),
                    "}}");
    b.MaybeFlush();
  }
  t.append("\n]}\n");
  Report(progress, "export geojson", 1);
}

absl::Status ExportGeoJson(const RoadNetworkView& network, const ExportSource& source, const std::string& path,
                           const ProgressCallback& progress) {
  return WriteFileAtomically(path, [&](std::ostream& out) { WriteGeoJson(network, source, out, progress); });
}

std::string JsonString(absl::string_view s) {
  std::string out = "\"";
  out.reserve(s.size() + 2);
  const auto* p = reinterpret_cast<const unsigned char*>(s.data());
  const size_t size = s.size();
  size_t i = 0;
  while (i < size) {
    const unsigned char c = p[i];
    if (c < 0x80) {
      switch (c) {
        case '"':
          out.append("\\\"");
          break;
        case '\\':
          out.append("\\\\");
          break;
        case '\n':
          out.append("\\n");
          break;
        case '\r':
          out.append("\\r");
          break;
        case '\t':
          out.append("\\t");
          break;
        default:
          if (c < 0x20) {
            absl::StrAppendFormat(&out, "\\u%04x", static_cast<unsigned>(c));
          } else {
            out.push_back(static_cast<char>(c));
          }
      }
      ++i;
      continue;
    }
    // A multi-byte UTF-8 sequence, checked as RFC 3629 defines it: no overlong forms, no
    // surrogates, nothing above U+10FFFF.
    size_t length = 0;
    uint32_t min = 0;
    uint32_t code = 0;
    if (c >= 0xc2 && c <= 0xdf) {
      length = 2;
      min = 0x80;
      code = c & 0x1fu;
    } else if (c >= 0xe0 && c <= 0xef) {
      length = 3;
      min = 0x800;
      code = c & 0x0fu;
    } else if (c >= 0xf0 && c <= 0xf4) {
      length = 4;
      min = 0x10000;
      code = c & 0x07u;
    }
    bool valid = length != 0 && i + length <= size;
    for (size_t k = 1; valid && k < length; ++k) {
      if ((p[i + k] & 0xc0u) != 0x80u) {
        valid = false;
      } else {
        code = (code << 6) | (p[i + k] & 0x3fu);
      }
    }
    valid = valid && code >= min && code <= 0x10ffff && !(code >= 0xd800 && code <= 0xdfff);
    if (valid) {
      out.append(s.data() + i, length);
      i += length;
    } else {
      out.append("\\ufffd");
      ++i;
    }
  }
  out.push_back('"');
  return out;
}

}  // namespace evr
