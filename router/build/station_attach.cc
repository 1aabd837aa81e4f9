// Snapping charging stations onto the work graph and splitting arcs there.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "absl/strings/string_view.h"
#include "absl/container/flat_hash_map.h"
#include "absl/strings/str_format.h"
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

  SegmentGrid(const WorkGraph& g, double cell_deg, double cos_lat0)
      : g_(g), cell_(cell_deg), kx_(cos_lat0) {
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
uint32_t FindTwin(const WorkGraph& g, const absl::flat_hash_map<uint64_t, std::vector<uint32_t>>& by_ends,
                  uint32_t a) {
  const WorkArc& x = g.arcs[a];
  auto it = by_ends.find((uint64_t{x.head} << 32) | x.tail);
  if (it == by_ends.end()) return ~uint32_t{0};
  for (uint32_t b : it->second) {
    const WorkArc& y = g.arcs[b];
    if (b == a || y.road_class != x.road_class || y.speed_kmh != x.speed_kmh ||
        y.geometry_count != x.geometry_count || std::abs(y.length_m - x.length_m) > 1e-3) {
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

}  // namespace

AttachResult AttachStations(const std::vector<StationInput>& stations, double max_snap_m,
                            double detour_factor, double access_speed_kmh, WorkGraph* graph) {
  WorkGraph& g = *graph;
  AttachResult result;
  if (g.arcs.empty() || stations.empty()) {
    result.left_out = static_cast<int64_t>(stations.size());
    return result;
  }
  double lat_sum = 0;
  for (const WorkArc& a : g.arcs) lat_sum += g.coords[a.tail].lat;
  const double cos_lat0 = std::cos(lat_sum / static_cast<double>(g.arcs.size()) * std::numbers::pi / 180);
  const double cell_deg = std::max(max_snap_m / kMetresPerDegree, 0.002);
  const SegmentGrid grid(g, cell_deg, cos_lat0);

  absl::flat_hash_map<uint64_t, std::vector<uint32_t>> by_ends;
  for (uint32_t a = 0; a < g.arcs.size(); ++a) {
    by_ends[(uint64_t{g.arcs[a].tail} << 32) | g.arcs[a].head].push_back(a);
  }

  // Nearest segment for each station; snaps are grouped by the lower id of an arc and its twin.
  absl::flat_hash_map<uint32_t, std::vector<Snap>> snaps_by_arc;
  absl::flat_hash_map<uint32_t, uint32_t> twin_of;
  std::vector<SegmentGrid::Entry> candidates;
  for (size_t s = 0; s < stations.size(); ++s) {
    const LatLon p = stations[s].position;
    grid.Candidates(p, &candidates);
    double best = max_snap_m;
    bool found = false;
    SegmentGrid::Entry best_entry{};
    SegmentProjection best_projection;
    for (const SegmentGrid::Entry& e : candidates) {
      const WorkArc& arc = g.arcs[e.arc];
      const SegmentProjection pr = ProjectOntoSegment(p, grid.Point(arc, e.segment), grid.Point(arc, e.segment + 1));
      if (pr.distance_m < best || (found && pr.distance_m == best &&
                                   std::pair(e.arc, e.segment) < std::pair(best_entry.arc, best_entry.segment))) {
        best = pr.distance_m;
        best_entry = e;
        best_projection = pr;
        found = true;
      }
    }
    if (!found) {
      ++result.left_out;
      if (result.left_out_examples.size() < kExamples) {
        result.left_out_examples.push_back(absl::StrFormat(
            "%s (%.5f, %.5f): no road within %.1f km", stations[s].source_id, p.lat, p.lon, max_snap_m / 1000));
      }
      continue;
    }
    uint32_t arc = best_entry.arc;
    const WorkArc& a = g.arcs[arc];
    std::vector<double> cum = CumulativeLengths(grid, a);
    double offset = cum[best_entry.segment] +
                    best_projection.fraction * (cum[best_entry.segment + 1] - cum[best_entry.segment]);
    auto [twin_it, inserted] = twin_of.try_emplace(arc, 0);
    if (inserted) twin_it->second = FindTwin(g, by_ends, arc);
    const uint32_t twin = twin_it->second;
    if (twin != ~uint32_t{0} && twin < arc) {
      twin_of[twin] = arc;
      offset = cum.back() - offset;
      arc = twin;
    }
    snaps_by_arc[arc].push_back({s, offset, best_projection.point, best_projection.distance_m});
  }

  // Split each snapped arc (and twin) once at all its snap points, in order along the arc.
  std::vector<uint32_t> snapped_arcs;
  for (const auto& [arc, unused] : snaps_by_arc) snapped_arcs.push_back(arc);
  std::sort(snapped_arcs.begin(), snapped_arcs.end());
  std::vector<uint32_t> attach_node(stations.size(), ~uint32_t{0});
  std::vector<double> snap_distance(stations.size(), 0);
  for (uint32_t arc_id : snapped_arcs) {
    std::vector<Snap>& snaps = snaps_by_arc[arc_id];
    std::sort(snaps.begin(), snaps.end(), [](const Snap& x, const Snap& y) {
      return std::tie(x.offset_m, x.station) < std::tie(y.offset_m, y.station);
    });
    const WorkArc original = g.arcs[arc_id];
    auto twin_it = twin_of.find(arc_id);
    const uint32_t twin = twin_it == twin_of.end() ? ~uint32_t{0} : twin_it->second;
    const std::vector<double> cum = CumulativeLengths(grid, original);
    const double total = cum.back();
    const double scale = total > 0 ? original.length_m / total : 0;

    // Split points: (offset, node); the arc's own ends are used when a snap lies within kMergeM.
    std::vector<std::pair<double, uint32_t>> cuts;
    for (const Snap& snap : snaps) {
      uint32_t node = 0;
      if (snap.offset_m < kMergeM) {
        node = original.tail;
      } else if (snap.offset_m > total - kMergeM) {
        node = original.head;
      } else if (!cuts.empty() && snap.offset_m - cuts.back().first < kMergeM) {
        node = cuts.back().second;
      } else {
        node = g.AddNode(snap.point);
        cuts.emplace_back(snap.offset_m, node);
      }
      attach_node[snap.station] = node;
      snap_distance[snap.station] = snap.distance_m;
    }
    if (cuts.empty()) continue;

    // Pieces between consecutive cuts; interior geometry points keep their node ids.
    std::vector<WorkArc> pieces;
    double from_offset = 0;
    uint32_t from_node = original.tail;
    uint32_t point = 1;  // next polyline point index (1..geometry_count are interior)
    cuts.emplace_back(total, original.head);
    for (const auto& [to_offset, to_node] : cuts) {
      WorkArc piece = original;
      piece.tail = from_node;
      piece.head = to_node;
      piece.length_m = total > 0 ? (to_offset - from_offset) * scale
                                 : original.length_m / static_cast<double>(cuts.size());
      piece.geometry_first = static_cast<uint32_t>(g.geometry.size());
      while (point <= original.geometry_count && cum[point] < to_offset) {
        const uint32_t id = g.geometry[original.geometry_first + point - 1];
        g.geometry.push_back(id);
        ++point;
      }
      piece.geometry_count = static_cast<uint32_t>(g.geometry.size()) - piece.geometry_first;
      pieces.push_back(piece);
      from_offset = to_offset;
      from_node = to_node;
    }
    g.arcs[arc_id] = pieces[0];
    for (size_t i = 1; i < pieces.size(); ++i) g.arcs.push_back(pieces[i]);
    if (twin == ~uint32_t{0}) continue;
    for (size_t i = 0; i < pieces.size(); ++i) {
      WorkArc back = pieces[i];
      std::swap(back.tail, back.head);
      back.geometry_first = static_cast<uint32_t>(g.geometry.size());
      for (uint32_t k = back.geometry_count; k > 0; --k) {
        const uint32_t id = g.geometry[pieces[i].geometry_first + k - 1];
        g.geometry.push_back(id);
      }
      if (i == 0) {
        g.arcs[twin] = back;
      } else {
        g.arcs.push_back(back);
      }
    }
  }

  // A node of its own per station, joined both ways; the leg's cost makes a detour count.
  for (size_t s = 0; s < stations.size(); ++s) {
    if (attach_node[s] == ~uint32_t{0}) continue;
    const uint32_t station_node = g.AddNode(stations[s].position);
    WorkArc leg;
    leg.tail = attach_node[s];
    leg.head = station_node;
    leg.length_m = std::max(snap_distance[s] * detour_factor, 1.0);
    leg.speed_kmh = static_cast<float>(access_speed_kmh);
    leg.road_class = RoadClass::kStationAccess;
    leg.geometry_first = static_cast<uint32_t>(g.geometry.size());
    g.arcs.push_back(leg);
    std::swap(leg.tail, leg.head);
    g.arcs.push_back(leg);
    result.attached.push_back({station_node, s, snap_distance[s]});
  }
  return result;
}

}  // namespace evr::internal
