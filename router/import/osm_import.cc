#include "router/import/osm_import.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/string_view.h"
#include "absl/strings/strip.h"
#include "osmium/handler.hpp"
#include "osmium/handler/node_locations_for_ways.hpp"
#include "osmium/index/map/flex_mem.hpp"
#include "osmium/io/any_input.hpp"
#include "osmium/memory/buffer.hpp"
#include "osmium/osm.hpp"
#include "osmium/visitor.hpp"
#include "router/base/connectors.h"
#include "router/network/road_network.h"

namespace evr {
namespace {

using LocationIndex = osmium::index::map::FlexMem<osmium::unsigned_object_id_type, osmium::Location>;
using LocationHandler = osmium::handler::NodeLocationsForWays<LocationIndex>;

bool TagIs(const osmium::TagList& tags, const char* key, std::initializer_list<const char*> values) {
  const char* v = tags.get_value_by_key(key);
  if (v == nullptr) return false;
  for (const char* candidate : values) {
    if (absl::string_view(v) == candidate) return true;
  }
  return false;
}

bool MotorVehiclesBarred(const osmium::TagList& tags) {
  if (TagIs(tags, "motor_vehicle", {"no", "private"}) || TagIs(tags, "motorcar", {"no", "private"})) {
    return true;
  }
  if (TagIs(tags, "access", {"no", "private"})) {
    const auto allowed = {"yes", "designated", "permissive"};
    return !TagIs(tags, "motor_vehicle", allowed) && !TagIs(tags, "motorcar", allowed);
  }
  return false;
}

// nullopt: the way cannot be driven in a fixed direction (reversible lanes).
std::optional<Direction> WayDirection(const osmium::TagList& tags, RoadClass c) {
  const char* oneway = tags.get_value_by_key("oneway");
  if (oneway != nullptr) {
    absl::string_view v(oneway);
    if (v == "yes" || v == "true" || v == "1") return Direction::kForward;
    if (v == "-1" || v == "reverse") return Direction::kBackward;
    if (v == "reversible" || v == "alternating") return std::nullopt;
    if (v == "no" || v == "false" || v == "0") return Direction::kBoth;
  }
  if (c == RoadClass::kMotorway || TagIs(tags, "junction", {"roundabout", "circular"})) {
    return Direction::kForward;
  }
  return Direction::kBoth;
}

class Handler : public osmium::handler::Handler {
 public:
  explicit Handler(OsmImporter* importer, bool want_stations) : importer_(importer), want_stations_(want_stations) {}

  void node(const osmium::Node& node) {
    if (!want_stations_ || !TagIs(node.tags(), "amenity", {"charging_station"})) return;
    if (!node.location().valid()) return;
    importer_->AddStation(node, node.location().lat(), node.location().lon());
  }

  void way(const osmium::Way& way) {
    importer_->AddWay(way);
    if (!want_stations_ || !TagIs(way.tags(), "amenity", {"charging_station"})) return;
    double lat = 0, lon = 0;
    int n = 0;
    for (const osmium::NodeRef& ref : way.nodes()) {
      if (!ref.location().valid()) continue;
      lat += ref.location().lat();
      lon += ref.location().lon();
      ++n;
    }
    if (n > 0) importer_->AddStation(way, lat / n, lon / n);
  }

 private:
  OsmImporter* importer_;
  bool want_stations_;
};

}  // namespace

double ParseOsmPowerKw(absl::string_view value) {
  absl::string_view v = absl::StripAsciiWhitespace(value);
  if (size_t semi = v.find(';'); semi != absl::string_view::npos) v = v.substr(0, semi);
  double factor = 0;  // unknown unit until decided below
  if (absl::ConsumeSuffix(&v, "kW") || absl::ConsumeSuffix(&v, "kw") || absl::ConsumeSuffix(&v, "kVA") ||
      absl::ConsumeSuffix(&v, "KW")) {
    factor = 1;
  } else if (absl::ConsumeSuffix(&v, "MW")) {
    factor = 1000;
  } else if (absl::ConsumeSuffix(&v, "W")) {
    factor = 0.001;
  }
  v = absl::StripAsciiWhitespace(v);
  double number = 0;
  if (v.empty() || !absl::ascii_isdigit(static_cast<unsigned char>(v[0])) || !absl::SimpleAtod(v, &number) ||
      !std::isfinite(number) || number <= 0) {
    return 0;
  }
  // Without a unit, mappers write kW ("50"); values above 1000 can only be watts.
  if (factor == 0) factor = number > 1000 ? 0.001 : 1;
  return number * factor;
}

OsmImporter::OsmImporter(const Profile& profile, RoadInput* roads, StationImport* stations,
                         StationFilter station_filter)
    : profile_(profile), roads_(roads), stations_(stations), station_filter_(station_filter) {}

uint32_t OsmImporter::NodeIndex(int64_t osm_id, double lat, double lon) {
  auto [it, inserted] = node_index_.try_emplace(osm_id, 0);
  if (inserted) it->second = roads_->AddNode({lat, lon});
  return it->second;
}

void OsmImporter::AddWay(const osmium::Way& way) {
  const char* highway = way.tags().get_value_by_key("highway");
  if (highway == nullptr || roads_ == nullptr) return;
  ++roads_->ways_read;
  const std::optional<RoadClass> c = ParseRoadClass(highway);
  if (!c || !profile_.rule(*c).included || *c == RoadClass::kStationAccess || TagIs(way.tags(), "area", {"yes"}) ||
      MotorVehiclesBarred(way.tags())) {
    ++roads_->ways_skipped;
    return;
  }
  const std::optional<Direction> direction = WayDirection(way.tags(), *c);
  if (!direction || !ways_seen_.insert(way.id()).second) {
    ++roads_->ways_skipped;
    return;
  }
  const auto located = [](const osmium::NodeRef& ref) { return ref.location().valid(); };
  if (std::count_if(way.nodes().begin(), way.nodes().end(), located) < 2) {
    ++roads_->ways_skipped;  // (almost) entirely outside the extract
    return;
  }
  std::vector<uint32_t> nodes;
  nodes.reserve(way.nodes().size());
  for (const osmium::NodeRef& ref : way.nodes()) {
    if (located(ref)) nodes.push_back(NodeIndex(ref.ref(), ref.location().lat(), ref.location().lon()));
  }
  bool reported = false;
  auto speed = [&](const char* key) {
    const char* maxspeed = way.tags().get_value_by_key(key);
    if (maxspeed == nullptr) maxspeed = way.tags().get_value_by_key("maxspeed", "");
    bool invalid = false;
    const double kmh = ResolveSpeedKmh(profile_, *c, maxspeed, &invalid);
    if (invalid && !reported) {
      reported = true;
      roads_->issues.Add(absl::StrCat("way ", way.id(), ": unusable maxspeed '", maxspeed, "'"));
    }
    return static_cast<float>(kmh);
  };
  const float forward = speed("maxspeed:forward");
  const float backward = speed("maxspeed:backward");
  if (*direction == Direction::kBoth && forward != backward) {
    roads_->AddWay(nodes, *c, Direction::kForward, forward);
    roads_->AddWay(nodes, *c, Direction::kBackward, backward);
  } else {
    roads_->AddWay(nodes, *c, *direction, *direction == Direction::kBackward ? backward : forward);
  }
}

namespace {

// The station's points by socket type (issue #18 "Plugs"): "socket:TYPE=N" counts N points
// (a value that is no count, or only "socket:TYPE:output", counts 1), each at its
// "socket:TYPE:output", else the station's power, else the type's default (OsmSocketDefaultKw),
// which then also is the station's power when it had none. When the sockets outnumber the points
// (one charger with several cables), every point takes all of the types at the best power.
template <typename Power>
void AddOsmPlugs(const osmium::TagList& tags, const Power& power, StationInput& s) {
  std::vector<std::pair<std::string, ChargePointInput>> sockets;  // by type, in tag order
  for (const osmium::Tag& tag : tags) {
    absl::string_view key = tag.key();
    if (!absl::ConsumePrefix(&key, "socket:")) continue;
    const bool output = absl::ConsumeSuffix(&key, ":output");
    const std::string_view type(key.data(), key.size());
    const std::optional<Connector> connector = OsmSocketConnector(type);
    if (!connector) continue;
    auto it = std::find_if(sockets.begin(), sockets.end(), [&](const auto& e) { return e.first == type; });
    if (it == sockets.end()) {
      sockets.push_back({std::string(type), ChargePointInput{*connector, 0, 1}});
      it = sockets.end() - 1;
    }
    if (output) {
      it->second.kw = power(tag.value());
    } else if (uint32_t n = 0; absl::SimpleAtoi(tag.value(), &n) && n >= 1 && n <= kMaxStationPoints) {
      it->second.count = n;
    }
  }
  uint64_t total = 0;
  double best = 0;
  for (auto& [type, p] : sockets) {
    if (p.kw == 0) p.kw = s.max_kw > 0 ? s.max_kw : OsmSocketDefaultKw(type);
    total += p.count;
    best = std::max(best, p.kw);
  }
  s.max_kw = std::max(s.max_kw, best);
  if (total <= s.points) {
    for (const auto& [type, p] : sockets) s.plugs.push_back(p);
    return;
  }
  ChargePointInput all{kAnyConnector, s.max_kw, s.points};
  for (const auto& [type, p] : sockets) all.connectors |= p.connectors;
  s.plugs.push_back(all);
}

}  // namespace

void OsmImporter::AddStation(const osmium::OSMObject& object, double lat, double lon) {
  const bool is_way = object.type() == osmium::item_type::way;
  if (!stations_seen_.insert(is_way ? -object.id() : object.id()).second) return;
  ++stations_->rows_read;
  StationInput s;
  s.source_id = absl::StrCat("osm:", is_way ? "w" : "n", object.id());
  s.position = {lat, lon};
  const osmium::TagList& tags = object.tags();
  s.name = tags.get_value_by_key("name", "");
  s.operator_name = tags.get_value_by_key("operator", "");
  if (s.name.empty()) s.name = s.operator_name.empty() ? s.source_id : s.operator_name;
  if (const char* capacity = tags.get_value_by_key("capacity")) {
    uint32_t points = 0;
    if (absl::SimpleAtoi(capacity, &points) && points > 0 && points <= kMaxStationPoints) {
      s.points = points;
    } else {
      stations_->issues.Add(absl::StrCat(s.source_id, ": capacity '", absl::string_view(capacity).substr(0, 32),
                                         "' is not a count in 1..", kMaxStationPoints, "; counted as 1"));
    }
  }
  // A power beyond the limit is a tagging error: it is left out, as an unreadable one is.
  const auto power = [&](const char* value) {
    const double kw = ParseOsmPowerKw(value);
    if (kw <= kMaxStationKw) return kw;
    stations_->issues.Add(absl::StrCat(s.source_id, ": power '", absl::string_view(value).substr(0, 32),
                                       "' is more than ", kMaxStationKw, " kW; ignored"));
    return 0.0;
  };
  for (const osmium::Tag& tag : tags) {
    absl::string_view key = tag.key();
    if (absl::StartsWith(key, "socket:") && absl::EndsWith(key, ":output")) {
      s.max_kw = std::max(s.max_kw, power(tag.value()));
    }
  }
  if (s.max_kw == 0) {
    if (const char* output = tags.get_value_by_key("charging_station:output")) s.max_kw = power(output);
  }
  AddOsmPlugs(tags, power, s);
  if (s.max_kw < station_filter_.min_kw) {
    ++stations_->rows_filtered;
    return;
  }
  stations_->stations.push_back(std::move(s));
}

void OsmImporter::ImportBuffer(osmium::memory::Buffer& buffer) {
  LocationIndex index;
  LocationHandler locations(index);
  locations.ignore_errors();
  Handler handler(this, stations_ != nullptr);
  osmium::apply(buffer, locations, handler);
}

absl::Status OsmImporter::ImportFile(const std::string& path, const ProgressCallback& progress) {
  if (std::error_code ec; !std::filesystem::is_regular_file(path, ec)) {
    return absl::NotFoundError(absl::StrCat(path, ": no such file"));
  }
  try {
    osmium::io::Reader reader(path, osmium::osm_entity_bits::node | osmium::osm_entity_bits::way);
    LocationIndex index;
    LocationHandler locations(index);
    locations.ignore_errors();
    Handler handler(this, stations_ != nullptr);
    const std::string phase = absl::StrCat(roads_ != nullptr ? "read roads " : "read stations ",
                                           std::filesystem::path(path).filename().string());
    const double file_size = static_cast<double>(std::max<size_t>(reader.file_size(), 1));
    while (osmium::memory::Buffer buffer = reader.read()) {
      osmium::apply(buffer, locations, handler);
      // The reader's offset runs ahead of the buffers still being decoded: never report done early.
      Report(progress, phase, std::min(0.99, static_cast<double>(reader.offset()) / file_size));
    }
    reader.close();
    Report(progress, phase, 1);
  } catch (const std::exception& e) {
    return absl::InvalidArgumentError(absl::StrCat(path, ": cannot read as OSM: ", e.what()));
  }
  return absl::OkStatus();
}

}  // namespace evr
