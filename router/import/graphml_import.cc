#include "router/import/graphml_import.h"

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <expat.h>

#include "absl/container/flat_hash_map.h"
#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "absl/strings/string_view.h"
#include "router/base/geo.h"
#include "router/network/road_class.h"

namespace evr {
namespace {

// The GraphML attributes we use; the <data> of every other key is ignored.
enum class Attr { kNone, kX, kY, kLength, kDistance, kHighway, kMaxspeed, kOneway, kGeometry };
constexpr size_t kAttrCount = 9;
constexpr size_t Slot(Attr a) { return static_cast<size_t>(a); }
// The <data> texts of one node or edge by attribute; nullopt: absent.
using Values = std::array<std::optional<std::string>, kAttrCount>;

Attr NodeAttr(absl::string_view name) {
  if (name == "x" || name == "position_x") return Attr::kX;
  if (name == "y" || name == "position_y") return Attr::kY;
  return Attr::kNone;
}

Attr EdgeAttr(absl::string_view name) {
  if (name == "length") return Attr::kLength;
  if (name == "distance") return Attr::kDistance;
  if (name == "highway") return Attr::kHighway;
  if (name == "maxspeed") return Attr::kMaxspeed;
  if (name == "oneway") return Attr::kOneway;
  if (name == "geometry") return Attr::kGeometry;
  return Attr::kNone;
}

// What the <data> of a <key> means on a node and on an edge (for="all" applies to both).
struct Key {
  Attr node_attr = Attr::kNone;
  Attr edge_attr = Attr::kNone;
};

struct Edge {
  std::string source;
  std::string target;
  uint64_t line = 0;
  std::optional<bool> directed;  // the edge's own "directed" attribute overrides edgedefault
  Values values;
};

std::optional<double> ParseFinite(absl::string_view s) {
  double v = 0;
  if (!absl::SimpleAtod(s, &v) || !std::isfinite(v)) return std::nullopt;
  return v;
}

// OSMnx writes a tag that differed between the OSM ways it merged into one edge as a Python
// list literal, "['primary', 'secondary']"; anything else is a single value.
std::vector<absl::string_view> ListItems(absl::string_view value) {
  absl::string_view v = absl::StripAsciiWhitespace(value);
  if (v.size() < 2 || v.front() != '[' || v.back() != ']') return {v};
  std::vector<absl::string_view> items;
  for (absl::string_view item : absl::StrSplit(v.substr(1, v.size() - 2), ',')) {
    item = absl::StripAsciiWhitespace(item);
    if (item.size() >= 2 && (item.front() == '\'' || item.front() == '"') && item.back() == item.front()) {
      item = item.substr(1, item.size() - 2);
    }
    if (!item.empty()) items.push_back(item);
  }
  return items;
}

absl::string_view FirstItem(absl::string_view value) {
  const std::vector<absl::string_view> items = ListItems(value);
  return items.empty() ? absl::string_view() : items.front();
}

// Of a maxspeed list, the item to resolve: the lowest stated speed (conservative for both time
// and energy), else the first item ("none", "signals", or an invalid one that is then reported).
absl::string_view ChooseMaxspeed(absl::string_view value) {
  const std::vector<absl::string_view> items = ListItems(value);
  absl::string_view chosen = items.empty() ? absl::string_view() : items.front();
  double lowest = std::numeric_limits<double>::infinity();
  for (absl::string_view item : items) {
    const MaxspeedValue v = ParseMaxspeed(item);
    if (v.kind == MaxspeedValue::Kind::kSpeed && v.kmh < lowest) {
      lowest = v.kmh;
      chosen = item;
    }
  }
  return chosen;
}

// OSMnx writes Python booleans; OSM tag values occur too. nullopt: not understood.
std::optional<Direction> ParseOneway(absl::string_view value) {
  const std::string v = absl::AsciiStrToLower(FirstItem(value));
  if (v == "true" || v == "yes" || v == "1") return Direction::kForward;
  if (v == "false" || v == "no" || v == "0") return Direction::kBoth;
  if (v == "-1" || v == "reverse") return Direction::kBackward;
  return std::nullopt;
}

// WKT "LINESTRING (lon lat, lon lat, ...)"; a Z or M value after lon lat is ignored. nullopt
// unless it is a line string of at least two valid points.
std::optional<std::vector<LatLon>> ParseLineString(absl::string_view wkt) {
  absl::string_view s = absl::StripAsciiWhitespace(wkt);
  if (!absl::StartsWithIgnoreCase(s, "LINESTRING")) return std::nullopt;
  s.remove_prefix(absl::string_view("LINESTRING").size());
  while (!s.empty() && s.front() != '(') s.remove_prefix(1);  // " ", " Z ", " M "
  if (s.size() < 2 || s.back() != ')') return std::nullopt;
  std::vector<LatLon> points;
  for (absl::string_view pair : absl::StrSplit(s.substr(1, s.size() - 2), ',')) {
    const std::vector<absl::string_view> numbers = absl::StrSplit(pair, absl::ByAnyChar(" \t\r\n"), absl::SkipEmpty());
    if (numbers.size() < 2) return std::nullopt;
    const std::optional<double> lon = ParseFinite(numbers[0]);
    const std::optional<double> lat = ParseFinite(numbers[1]);
    if (!lon || !lat || !IsValidLatLon({*lat, *lon})) return std::nullopt;
    points.push_back({*lat, *lon});
  }
  if (points.size() < 2) return std::nullopt;
  return points;
}

// One import: expat's callbacks fill `out`. The first error stops the parser and is kept.
class GraphMlReader {
 public:
  GraphMlReader(std::string label, const Profile& profile, RoadInput* out)
      : label_(std::move(label)), profile_(profile), out_(out) {
    // With namespace processing, prefixed GraphML ("g:node") is recognised as well.
    parser_ = XML_ParserCreateNS(nullptr, '|');
    if (parser_ == nullptr) {
      status_ = absl::ResourceExhaustedError("cannot create an XML parser");
      return;
    }
    XML_SetUserData(parser_, this);
    XML_SetElementHandler(
        parser_,
        [](void* self, const XML_Char* name, const XML_Char** atts) {
          static_cast<GraphMlReader*>(self)->Start(LocalName(name), atts);
        },
        [](void* self, const XML_Char* name) { static_cast<GraphMlReader*>(self)->End(LocalName(name)); });
    XML_SetCharacterDataHandler(parser_, [](void* self, const XML_Char* text, int len) {
      GraphMlReader* r = static_cast<GraphMlReader*>(self);
      // Expat splits text at buffer ends and entity references: accumulate until </data>.
      if (r->data_attr_ != Attr::kNone) r->text_.append(text, static_cast<size_t>(len));
    });
  }
  ~GraphMlReader() {
    if (parser_ != nullptr) XML_ParserFree(parser_);
  }
  GraphMlReader(const GraphMlReader&) = delete;
  GraphMlReader& operator=(const GraphMlReader&) = delete;

  absl::Status Feed(const char* data, size_t size, bool final) {
    if (!status_.ok()) return status_;
    if (XML_Parse(parser_, data, static_cast<int>(size), final ? 1 : 0) == XML_STATUS_ERROR &&
        status_.ok()) {  // not stopped by one of our callbacks
      return Error(XML_GetCurrentLineNumber(parser_),
                   absl::StrCat("XML syntax error: ", XML_ErrorString(XML_GetErrorCode(parser_))));
    }
    return status_;
  }

  // After the last Feed: the edges that came before their nodes, and the final check.
  absl::Status Finish() {
    if (!status_.ok()) return status_;
    for (Edge& e : forward_references_) {
      if (absl::Status s = AddEdge(e, /*may_defer=*/false); !s.ok()) return s;
    }
    if (kept_ == 0) {
      return absl::InvalidArgumentError(absl::StrCat(label_,
                                                     ": no edges left after filtering by "
                                                     "profile '",
                                                     profile_.name, "' (", edges_read_, " read)"));
    }
    return absl::OkStatus();
  }

 private:
  static absl::string_view LocalName(const XML_Char* name) {
    const absl::string_view n(name);
    const size_t bar = n.rfind('|');
    return bar == absl::string_view::npos ? n : n.substr(bar + 1);
  }
  static absl::string_view Attribute(const XML_Char** atts, absl::string_view wanted) {
    for (size_t i = 0; atts[i] != nullptr; i += 2) {
      if (LocalName(atts[i]) == wanted) return atts[i + 1];
    }
    return {};
  }
  absl::Status Error(uint64_t line, absl::string_view what) const {
    return absl::InvalidArgumentError(absl::StrCat(label_, ", line ", line, ": ", what));
  }
  void Issue(const Edge& e, absl::string_view what) {
    out_->issues.Add(absl::StrCat(label_, ", line ", e.line, ": edge '", e.source, "' -> '", e.target, "': ", what));
  }
  // Every edge not added counts; `issue` empty: an ordinary filtering decision, not an issue.
  void Skip(const Edge& e, absl::string_view issue) {
    ++out_->ways_skipped;
    if (!issue.empty()) Issue(e, issue);
  }
  void Fail(absl::Status s) {
    if (!status_.ok()) return;
    status_ = std::move(s);
    XML_StopParser(parser_, XML_FALSE);
  }
  uint64_t Line() const { return XML_GetCurrentLineNumber(parser_); }

  void Start(absl::string_view name, const XML_Char** atts) {
    if (!status_.ok()) return;  // expat may still report an element after XML_StopParser
    if (name == "key") {
      const absl::string_view domain = Attribute(atts, "for");
      const absl::string_view attr_name = Attribute(atts, "attr.name");
      Key& key = keys_[Attribute(atts, "id")];
      const bool all = domain == "all" || domain.empty();  // GraphML's default is "all"
      if (all || domain == "node") key.node_attr = NodeAttr(attr_name);
      if (all || domain == "edge") key.edge_attr = EdgeAttr(attr_name);
      has_x_ = has_x_ || key.node_attr == Attr::kX;
      has_y_ = has_y_ || key.node_attr == Attr::kY;
    } else if (name == "graph") {
      if (in_node_ || in_edge_ || ++graph_depth_ > 1) {
        return Fail(Error(Line(), "nested graphs are not supported"));
      }
      directed_ = Attribute(atts, "edgedefault") != "undirected";
    } else if (name == "node") {
      if (!has_x_ || !has_y_) {
        return Fail(Error(Line(), "no node coordinate keys (x/y or position_x/position_y)"));
      }
      in_node_ = true;
      node_id_ = std::string(Attribute(atts, "id"));
      node_line_ = Line();
      node_values_ = Values();
    } else if (name == "edge") {
      in_edge_ = true;
      edge_ = Edge{std::string(Attribute(atts, "source")), std::string(Attribute(atts, "target")), Line(), std::nullopt,
                   Values()};
      const absl::string_view directed = Attribute(atts, "directed");
      if (directed == "true" || directed == "false") edge_.directed = directed == "true";
    } else if (name == "data" && (in_node_ || in_edge_)) {
      const auto key = keys_.find(Attribute(atts, "key"));
      if (key == keys_.end()) return;  // an undeclared key cannot be one of ours
      data_attr_ = in_node_ ? key->second.node_attr : key->second.edge_attr;
      text_.clear();
    }
  }

  void End(absl::string_view name) {
    if (!status_.ok()) return;
    if (name == "data" && data_attr_ != Attr::kNone) {
      (in_node_ ? node_values_ : edge_.values)[Slot(data_attr_)] = std::move(text_);
      text_.clear();
      data_attr_ = Attr::kNone;
    } else if (name == "graph") {
      --graph_depth_;
    } else if (name == "node" && in_node_) {
      in_node_ = false;
      if (absl::Status s = AddNode(); !s.ok()) Fail(std::move(s));
    } else if (name == "edge" && in_edge_) {
      in_edge_ = false;
      ++edges_read_;
      ++out_->ways_read;
      if (absl::Status s = AddEdge(edge_, /*may_defer=*/true); !s.ok()) Fail(std::move(s));
    }
  }

  absl::Status AddNode() {
    if (node_id_.empty()) return Error(node_line_, "node without an id");
    LatLon p;
    for (Attr a : {Attr::kX, Attr::kY}) {
      const char* axis = a == Attr::kX ? "x (longitude)" : "y (latitude)";
      const std::optional<std::string>& text = node_values_[Slot(a)];
      if (!text) return Error(node_line_, absl::StrCat("node '", node_id_, "' has no ", axis));
      const std::optional<double> v = ParseFinite(*text);
      if (!v) {
        return Error(node_line_, absl::StrCat("node '", node_id_, "' has an unusable ", axis, " '",
                                              absl::StripAsciiWhitespace(*text), "'"));
      }
      (a == Attr::kX ? p.lon : p.lat) = *v;
    }
    if (!IsValidLatLon(p)) {
      return Error(node_line_,
                   absl::StrCat("node '", node_id_, "' is out of range (lon ", p.lon, ", lat ", p.lat, ")"));
    }
    const uint32_t index = static_cast<uint32_t>(out_->node_coords.size());
    if (!node_index_.try_emplace(node_id_, index).second) {
      return Error(node_line_, absl::StrCat("node '", node_id_, "' is declared twice"));
    }
    out_->AddNode(p);
    return absl::OkStatus();
  }

  absl::Status AddEdge(Edge& e, bool may_defer) {
    const auto source = node_index_.find(e.source);
    const auto target = node_index_.find(e.target);
    if (source == node_index_.end() || target == node_index_.end()) {
      // GraphML allows an edge before its nodes; only the end of the file decides.
      if (may_defer) {
        forward_references_.push_back(std::move(e));
        return absl::OkStatus();
      }
      const std::string& missing = source == node_index_.end() ? e.source : e.target;
      return Error(e.line,
                   absl::StrCat("edge '", e.source, "' -> '", e.target, "' names unknown node '", missing, "'"));
    }
    if (source->second == target->second) {
      Skip(e, "self-loop skipped");
      return absl::OkStatus();
    }
    const Values& v = e.values;
    const std::optional<std::string>& highway = v[Slot(Attr::kHighway)];
    // OSMnx lists the classes of the ways it merged; the first is the edge's own.
    const std::optional<RoadClass> road_class =
        highway ? ParseRoadClass(FirstItem(*highway)) : profile_.graphml_default_class;
    if (!road_class || !profile_.rule(*road_class).included) {  // footway etc. is no error
      Skip(e, "");
      return absl::OkStatus();
    }

    // Every edge of a directed graph is one direction: OSMnx writes a two-way road twice.
    Direction direction = Direction::kForward;
    if (!e.directed.value_or(directed_)) {
      direction = Direction::kBoth;
      if (const std::optional<std::string>& oneway = v[Slot(Attr::kOneway)]; oneway) {
        const std::optional<Direction> d = ParseOneway(*oneway);
        if (!d) Issue(e, absl::StrCat("oneway '", *oneway, "' not understood, taken as two-way"));
        direction = d.value_or(Direction::kBoth);
      }
    }

    double length_m = std::numeric_limits<double>::quiet_NaN();  // NaN: the builder measures
    const bool in_km = !v[Slot(Attr::kLength)] && v[Slot(Attr::kDistance)];
    if (const std::optional<std::string>& text = v[Slot(in_km ? Attr::kDistance : Attr::kLength)]; text) {
      const std::optional<double> value = ParseFinite(*text);
      // Half the Earth's circumference: no road edge is longer.
      constexpr double kMaxEdgeM = 20'000'000;
      if (value && *value >= 0 && (in_km ? *value * 1000 : *value) <= kMaxEdgeM) {
        length_m = in_km ? *value * 1000 : *value;
      } else {
        Issue(e, absl::StrCat("unusable ", in_km ? "distance" : "length", " '", *text,
                              "', the straight-line length is used"));
      }
    }

    const std::optional<std::string>& maxspeed = v[Slot(Attr::kMaxspeed)];
    bool invalid = false;
    const double speed_kmh =
        ResolveSpeedKmh(profile_, *road_class, maxspeed ? ChooseMaxspeed(*maxspeed) : absl::string_view(), &invalid);
    if (invalid) Issue(e, absl::StrCat("invalid maxspeed '", *maxspeed, "', class default used"));

    std::vector<uint32_t> nodes = {source->second};
    if (const std::optional<std::string>& wkt = v[Slot(Attr::kGeometry)]; wkt) {
      std::optional<std::vector<LatLon>> line = ParseLineString(*wkt);
      if (!line) {
        Issue(e, "geometry is not a valid WKT LINESTRING, a straight line is used");
      } else {
        // Its end points are the edge's own nodes. A geometry stored target to source (possible
        // in undirected graphs) is turned around so that its interior runs from source.
        const LatLon s = out_->node_coords[source->second];
        const LatLon t = out_->node_coords[target->second];
        if (HaversineM(line->front(), t) + HaversineM(line->back(), s) <
            HaversineM(line->front(), s) + HaversineM(line->back(), t)) {
          std::reverse(line->begin(), line->end());
        }
        for (size_t i = 1; i + 1 < line->size(); ++i) nodes.push_back(out_->AddNode((*line)[i]));
      }
    }
    nodes.push_back(target->second);
    out_->AddWay(nodes, *road_class, direction, static_cast<float>(speed_kmh), length_m);
    ++kept_;
    return absl::OkStatus();
  }

  const std::string label_;
  const Profile& profile_;
  RoadInput* const out_;
  XML_Parser parser_ = nullptr;
  absl::Status status_;

  absl::flat_hash_map<std::string, Key> keys_;
  bool has_x_ = false;
  bool has_y_ = false;
  bool directed_ = true;  // GraphML's edgedefault when absent
  int graph_depth_ = 0;

  bool in_node_ = false;
  std::string node_id_;
  uint64_t node_line_ = 0;
  Values node_values_;
  bool in_edge_ = false;
  Edge edge_;
  Attr data_attr_ = Attr::kNone;  // of the <data> being read; kNone: its text is not kept
  std::string text_;

  absl::flat_hash_map<std::string, uint32_t> node_index_;  // GraphML id -> RoadInput node
  std::vector<Edge> forward_references_;
  int64_t edges_read_ = 0;
  int64_t kept_ = 0;
};

// Runs `feed` and, on error, takes back what the import added to `out`, so that a failed import
// leaves the caller's road input as it was (issues already reported stay reported).
template <typename FeedFn>
absl::Status RunImport(std::string label, const Profile& profile, RoadInput* out, FeedFn feed) {
  const size_t nodes = out->node_coords.size();
  const size_t way_nodes = out->way_nodes.size();
  const size_t ways = out->ways.size();
  const int64_t read = out->ways_read;
  const int64_t skipped = out->ways_skipped;
  GraphMlReader reader(std::move(label), profile, out);
  absl::Status status = feed(reader);
  if (status.ok()) status = reader.Finish();
  if (!status.ok()) {
    out->node_coords.resize(nodes);
    out->way_nodes.resize(way_nodes);
    out->ways.resize(ways);
    out->ways_read = read;
    out->ways_skipped = skipped;
  }
  return status;
}

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};

}  // namespace

absl::Status ImportGraphMlFile(const std::string& path, const Profile& profile, RoadInput* out) {
  std::unique_ptr<std::FILE, FileCloser> file(std::fopen(path.c_str(), "rb"));
  if (!file) {
    return absl::NotFoundError(absl::StrCat("cannot open GraphML file '", path, "': ", std::strerror(errno)));
  }
  return RunImport(path, profile, out, [&](GraphMlReader& reader) -> absl::Status {
    std::vector<char> buffer(size_t{1} << 16);
    for (bool done = false; !done;) {
      const size_t n = std::fread(buffer.data(), 1, buffer.size(), file.get());
      if (std::ferror(file.get())) {
        return absl::NotFoundError(absl::StrCat("cannot read GraphML file '", path, "': ", std::strerror(errno)));
      }
      done = std::feof(file.get()) != 0;
      if (absl::Status s = reader.Feed(buffer.data(), n, done); !s.ok()) return s;
    }
    return absl::OkStatus();
  });
}

absl::Status ImportGraphMlText(std::string_view xml, const Profile& profile, RoadInput* out) {
  return RunImport("GraphML text", profile, out, [&](GraphMlReader& reader) -> absl::Status {
    // In chunks, because XML_Parse takes an int length.
    constexpr size_t kChunk = size_t{1} << 20;
    size_t offset = 0;
    do {
      const size_t n = std::min(kChunk, xml.size() - offset);
      const bool final = offset + n == xml.size();
      if (absl::Status s = reader.Feed(xml.data() + offset, n, final); !s.ok()) return s;
      offset += n;
    } while (offset < xml.size());
    return absl::OkStatus();
  });
}

}  // namespace evr
