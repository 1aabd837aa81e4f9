// Snapping charging stations onto the work graph and splitting arcs there.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "absl/container/flat_hash_map.h"
#include "absl/strings/str_format.h"
#include "absl/strings/string_view.h"
#include "router/build/work_graph.h"

namespace evr::internal {
namespace {

constexpr double kMetresPerDegree = 6371008.8 * std::numbers::pi / 180.0;
constexpr double kMergeM = 1.0;  // split points closer than this share one node
constexpr size_t kExamples = 10;

// Uniform grid over arc segments in a plane where x = lon * cos(lat0), y = lat (degrees).
class SegmentGrid {
 public:
  struct Entry {
    uint32_t arc;
    uint32_t segment;  // 0 = tail to first geometry point
  };

  SegmentGrid(const WorkGraph& g, double cell_deg, double cos_lat0) : g_(g), cell_(cell_deg), kx_(cos_lat0) {
    for (uint32_t a = 0; a < g.arcs.size(); ++a) {
      const uint32_t points = g.arcs[a].geometry_count + 2;
      for (uint32_t s = 0; s + 1 < points; ++s) Insert(a, s);
    }
  }

  LatLon Point(const WorkArc& arc, uint32_t i) const {
    if (i == 0) return g_.coords[arc.tail];
    if (i == arc.geometry_count + 1) return g_.coords[arc.head];
    return g_.coords[g_.geometry[arc.geometry_first + i - 1]];
  }

  // Candidates in the cells within two cells of p (the sampling step below needs that margin).
  void Candidates(LatLon p, std::vector<Entry>* out) const {
    out->clear();
    const int64_t cx = CellX(p.lon), cy = CellY(p.lat);
    for (int64_t dy = -2; dy <= 2; ++dy) {
      for (int64_t dx = -2; dx <= 2; ++dx) {
        auto it = cells_.find(Key(cx + dx, cy + dy));
        if (it != cells_.end()) out->insert(out->end(), it->second.begin(), it->second.end());
      }
    }
  }

 private:
  int64_t CellX(double lon) const { return static_cast<int64_t>(std::floor(lon * kx_ / cell_)); }
  int64_t CellY(double lat) const { return static_cast<int64_t>(std::floor(lat / cell_)); }
  static uint64_t Key(int64_t x, int64_t y) {
    return (static_cast<uint64_t>(x) << 32) ^ static_cast<uint64_t>(static_cast<uint32_t>(y));
  }

  // Samples the segment every half cell, so that a long segment lands in every cell it crosses
  // or passes within half a cell of.
  void Insert(uint32_t a, uint32_t s) {
    const LatLon p = Point(g_.arcs[a], s), q = Point(g_.arcs[a], s + 1);
    const double dx = (q.lon - p.lon) * kx_, dy = q.lat - p.lat;
    const int steps = 1 + static_cast<int>(std::ceil(std::hypot(dx, dy) / (cell_ / 2)));
    uint64_t last = ~uint64_t{0};
    for (int i = 0; i <= steps; ++i) {
      const double t = static_cast<double>(i) / steps;
      const uint64_t key = Key(CellX(p.lon + t * (q.lon - p.lon)), CellY(p.lat + t * (q.lat - p.lat)));
      if (key == last) continue;
      last = key;
      std::vector<Entry>& cell = cells_[key];
      if (cell.empty() || cell.back().arc != a || cell.back().segment != s) cell.push_back({a, s});
    }
  }

  const WorkGraph& g_;
  double cell_;
  double kx_;
  absl::flat_hash_map<uint64_t, std::vector<Entry>> cells_;
};

struct Snap {
  size_t station;
  double offset_m;  // haversine distance along the representative arc from its tail
  LatLon point;
  double distance_m;
};

std::vector<double> CumulativeLengths(const SegmentGrid& grid, const WorkArc& arc) {
  std::vector<double> cum = {0};
  for (uint32_t i = 0; i + 1 < arc.geometry_count + 2; ++i) {
    cum.push_back(cum.back() + HaversineM(grid.Point(arc, i), grid.Point(arc, i + 1)));
  }
  return cum;
}

// The reverse twin of an arc of a two-way road: same ends swapped, same class, speed, length and
// geometry reversed. kNone when the road is one-way here.
uint32_t FindTwin(const WorkGraph& g, const absl::flat_hash_map<uint64_t, std::vector<uint32_t>>& by_ends, uint32_t a) {
  const WorkArc& x = g.arcs[a];
  auto it = by_ends.find((uint64_t{x.head} << 32) | x.tail);
  if (it == by_ends.end()) return ~uint32_t{0};
  for (uint32_t b : it->second) {
    const WorkArc& y = g.arcs[b];
    if (b == a || y.road_class != x.road_class || y.speed_kmh != x.speed_kmh || y.geometry_count != x.geometry_count ||
        std::abs(y.length_m - x.length_m) > 1e-3) {
      continue;
    }
    bool same = true;
    for (uint32_t i = 0; i < x.geometry_count && same; ++i) {
      same = g.geometry[x.geometry_first + i] == g.geometry[y.geometry_first + y.geometry_count - 1 - i];
    }
    if (same) return b;
  }
  return ~uint32_t{0};
}

// Where a station's snap splits its arc: the offset along the arc and the node there.
using Cut = std::pair<double, uint32_t>;

double MeanCosLat(const WorkGraph& g) {
  double lat_sum = 0;
  for (const WorkArc& a : g.arcs) lat_sum += g.coords[a.tail].lat;
  return std::cos(lat_sum / static_cast<double>(g.arcs.size()) * std::numbers::pi / 180);
}

// AttachStations' steps and the state they share: the grid over the arc segments, the arcs by
// their ends (for twins), the snaps per arc, and per station the node it attaches to.
class StationAttacher {
 public:
  StationAttacher(const std::vector<StationInput>& stations, double max_snap_m, WorkGraph* graph)
      : stations_(stations),
        max_snap_m_(max_snap_m),
        g_(*graph),
        grid_(g_, std::max(max_snap_m / kMetresPerDegree, 0.002), MeanCosLat(g_)),
        attach_node_(stations.size(), ~uint32_t{0}),
        snap_distance_(stations.size(), 0) {
    for (uint32_t a = 0; a < g_.arcs.size(); ++a) {
      by_ends_[(uint64_t{g_.arcs[a].tail} << 32) | g_.arcs[a].head].push_back(a);
    }
  }

  // Nearest segment for each station; snaps are grouped by the lower id of an arc and its twin.
  void SnapAll(AttachResult* result);
  // Splits each snapped arc (and twin) once at all its snap points, in order along the arc.
  void SplitSnappedArcs();
  // A node of its own per station, joined both ways; the leg's cost makes a detour count.
  void AddStationNodes(double detour_factor, double access_speed_kmh, AttachResult* result);

 private:
  bool Nearest(LatLon p, SegmentGrid::Entry* entry, SegmentProjection* projection);
  void AddSnap(size_t s, const SegmentGrid::Entry& entry, const SegmentProjection& projection);
  void SplitArc(uint32_t arc_id);
  std::vector<Cut> CutPoints(const WorkArc& original, double total, const std::vector<Snap>& snaps);
  std::vector<WorkArc> Pieces(const WorkArc& original, const std::vector<double>& cum, std::vector<Cut> cuts);
  void AddTwinPieces(uint32_t twin, const std::vector<WorkArc>& pieces);

  const std::vector<StationInput>& stations_;
  const double max_snap_m_;
  WorkGraph& g_;
  const SegmentGrid grid_;
  absl::flat_hash_map<uint64_t, std::vector<uint32_t>> by_ends_;
  absl::flat_hash_map<uint32_t, std::vector<Snap>> snaps_by_arc_;
  absl::flat_hash_map<uint32_t, uint32_t> twin_of_;
  std::vector<SegmentGrid::Entry> candidates_;  // reused per station
  std::vector<uint32_t> attach_node_;           // per station; ~0: left out
  std::vector<double> snap_distance_;
};

void StationAttacher::SnapAll(AttachResult* result) {
  for (size_t s = 0; s < stations_.size(); ++s) {
    const LatLon p = stations_[s].position;
    SegmentGrid::Entry best_entry{};
    SegmentProjection best_projection;
    if (Nearest(p, &best_entry, &best_projection)) {
      AddSnap(s, best_entry, best_projection);
      continue;
    }
    ++result->left_out;
    if (result->left_out_examples.size() < kExamples) {
      result->left_out_examples.push_back(absl::StrFormat("%s (%.5f, %.5f): no road within %.1f km",
                                                          stations_[s].source_id, p.lat, p.lon, max_snap_m_ / 1000));
    }
  }
}

// The nearest segment within max_snap_m_; ties go to the lowest (arc, segment), so that the
// result does not depend on the grid's order.
bool StationAttacher::Nearest(LatLon p, SegmentGrid::Entry* entry, SegmentProjection* projection) {
  grid_.Candidates(p, &candidates_);
  double best = max_snap_m_;
  bool found = false;
  for (const SegmentGrid::Entry& e : candidates_) {
    const WorkArc& arc = g_.arcs[e.arc];
    const SegmentProjection pr = ProjectOntoSegment(p, grid_.Point(arc, e.segment), grid_.Point(arc, e.segment + 1));
    if (pr.distance_m < best ||
        (found && pr.distance_m == best && std::pair(e.arc, e.segment) < std::pair(entry->arc, entry->segment))) {
      best = pr.distance_m;
      *entry = e;
      *projection = pr;
      found = true;
    }
  }
  return found;
}

// Files station s's snap under its arc, or under the arc's twin (offset from the twin's tail)
// when the twin's id is lower, so that both directions split once at the same points.
void StationAttacher::AddSnap(size_t s, const SegmentGrid::Entry& entry, const SegmentProjection& projection) {
  uint32_t arc = entry.arc;
  const WorkArc& a = g_.arcs[arc];
  std::vector<double> cum = CumulativeLengths(grid_, a);
  double offset = cum[entry.segment] + projection.fraction * (cum[entry.segment + 1] - cum[entry.segment]);
  auto [twin_it, inserted] = twin_of_.try_emplace(arc, 0);
  if (inserted) twin_it->second = FindTwin(g_, by_ends_, arc);
  const uint32_t twin = twin_it->second;
  if (twin != ~uint32_t{0} && twin < arc) {
    twin_of_[twin] = arc;
    offset = cum.back() - offset;
    arc = twin;
  }
  snaps_by_arc_[arc].push_back({s, offset, projection.point, projection.distance_m});
}

void StationAttacher::SplitSnappedArcs() {
  std::vector<uint32_t> snapped_arcs;
  for (const auto& [arc, unused] : snaps_by_arc_) snapped_arcs.push_back(arc);
  std::sort(snapped_arcs.begin(), snapped_arcs.end());
  for (uint32_t arc_id : snapped_arcs) SplitArc(arc_id);
}

void StationAttacher::SplitArc(uint32_t arc_id) {
  std::vector<Snap>& snaps = snaps_by_arc_[arc_id];
  std::sort(snaps.begin(), snaps.end(), [](const Snap& x, const Snap& y) {
    return std::tie(x.offset_m, x.station) < std::tie(y.offset_m, y.station);
  });
  const WorkArc original = g_.arcs[arc_id];
  auto twin_it = twin_of_.find(arc_id);
  const uint32_t twin = twin_it == twin_of_.end() ? ~uint32_t{0} : twin_it->second;
  const std::vector<double> cum = CumulativeLengths(grid_, original);
  std::vector<Cut> cuts = CutPoints(original, cum.back(), snaps);
  if (cuts.empty()) return;
  const std::vector<WorkArc> pieces = Pieces(original, cum, std::move(cuts));
  g_.arcs[arc_id] = pieces[0];
  for (size_t i = 1; i < pieces.size(); ++i) g_.arcs.push_back(pieces[i]);
  if (twin != ~uint32_t{0}) AddTwinPieces(twin, pieces);
}

// Split points (offset, node) along `original` (length `total`), sorted; the arc's own ends are
// used when a snap lies within kMergeM of them. Sets each snapped station's attach node.
std::vector<Cut> StationAttacher::CutPoints(const WorkArc& original, double total, const std::vector<Snap>& snaps) {
  std::vector<Cut> cuts;
  for (const Snap& snap : snaps) {
    uint32_t node = 0;
    if (snap.offset_m < kMergeM) {
      node = original.tail;
    } else if (snap.offset_m > total - kMergeM) {
      node = original.head;
    } else if (!cuts.empty() && snap.offset_m - cuts.back().first < kMergeM) {
      node = cuts.back().second;
    } else {
      node = g_.AddNode(snap.point);
      cuts.emplace_back(snap.offset_m, node);
    }
    attach_node_[snap.station] = node;
    snap_distance_[snap.station] = snap.distance_m;
  }
  return cuts;
}

// Pieces between consecutive cuts; interior geometry points keep their node ids.
std::vector<WorkArc> StationAttacher::Pieces(const WorkArc& original, const std::vector<double>& cum,
                                             std::vector<Cut> cuts) {
  const double total = cum.back();
  const double scale = total > 0 ? original.length_m / total : 0;
  std::vector<WorkArc> pieces;
  double from_offset = 0;
  uint32_t from_node = original.tail;
  uint32_t point = 1;  // next polyline point index (1..geometry_count are interior)
  cuts.emplace_back(total, original.head);
  for (const auto& [to_offset, to_node] : cuts) {
    WorkArc piece = original;
    piece.tail = from_node;
    piece.head = to_node;
    piece.length_m =
        total > 0 ? (to_offset - from_offset) * scale : original.length_m / static_cast<double>(cuts.size());
    piece.geometry_first = static_cast<uint32_t>(g_.geometry.size());
    while (point <= original.geometry_count && cum[point] < to_offset) {
      const uint32_t id = g_.geometry[original.geometry_first + point - 1];
      g_.geometry.push_back(id);
      ++point;
    }
    piece.geometry_count = static_cast<uint32_t>(g_.geometry.size()) - piece.geometry_first;
    pieces.push_back(piece);
    from_offset = to_offset;
    from_node = to_node;
  }
  return pieces;
}

// The twin's pieces: each piece reversed, the first in the twin's place.
void StationAttacher::AddTwinPieces(uint32_t twin, const std::vector<WorkArc>& pieces) {
  for (size_t i = 0; i < pieces.size(); ++i) {
    WorkArc back = pieces[i];
    std::swap(back.tail, back.head);
    back.geometry_first = static_cast<uint32_t>(g_.geometry.size());
    for (uint32_t k = back.geometry_count; k > 0; --k) {
      const uint32_t id = g_.geometry[pieces[i].geometry_first + k - 1];
      g_.geometry.push_back(id);
    }
    if (i == 0) {
      g_.arcs[twin] = back;
    } else {
      g_.arcs.push_back(back);
    }
  }
}

void StationAttacher::AddStationNodes(double detour_factor, double access_speed_kmh, AttachResult* result) {
  for (size_t s = 0; s < stations_.size(); ++s) {
    if (attach_node_[s] == ~uint32_t{0}) continue;
    const uint32_t station_node = g_.AddNode(stations_[s].position);
    WorkArc leg;
    leg.tail = attach_node_[s];
    leg.head = station_node;
    leg.length_m = std::max(snap_distance_[s] * detour_factor, 1.0);
    leg.speed_kmh = static_cast<float>(access_speed_kmh);
    leg.road_class = RoadClass::kStationAccess;
    leg.geometry_first = static_cast<uint32_t>(g_.geometry.size());
    g_.arcs.push_back(leg);
    std::swap(leg.tail, leg.head);
    g_.arcs.push_back(leg);
    result->attached.push_back({station_node, s, snap_distance_[s]});
  }
}

}  // namespace

AttachResult AttachStations(const std::vector<StationInput>& stations, double max_snap_m, double detour_factor,
                            double access_speed_kmh, WorkGraph* graph) {
  AttachResult result;
  if (graph->arcs.empty() || stations.empty()) {
    result.left_out = static_cast<int64_t>(stations.size());
    return result;
  }
  StationAttacher attacher(stations, max_snap_m, graph);
  attacher.SnapAll(&result);
  attacher.SplitSnappedArcs();
  attacher.AddStationNodes(detour_factor, access_speed_kmh, &result);
  return result;
}

}  // namespace evr::internal
