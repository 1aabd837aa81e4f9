#include "router/synth/synth.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <filesystem>
#include <functional>
#include <numbers>

#include "absl/container/flat_hash_map.h"
#include "absl/container/flat_hash_set.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/string_view.h"
#include "osmium/builder/osm_object_builder.hpp"
#include "osmium/io/any_output.hpp"
#include "osmium/io/header.hpp"
#include "osmium/io/writer.hpp"
#include "osmium/memory/buffer.hpp"
#include "osmium/osm/box.hpp"
#include "router/synth/synth_generator.h"

namespace evr {
namespace internal {
namespace {

double Dist2(PlanePoint a, PlanePoint b) { return (a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y); }

// A uniform grid of about one point per cell, searched ring by ring from a centre, so that a
// query for a large disc is answered by the first point found near its centre.
class PointGrid {
 public:
  explicit PointGrid(std::span<const PlanePoint> points) {
    min_x_ = max_x_ = points[0].x, min_y_ = max_y_ = points[0].y;
    for (const PlanePoint& p : points) {
      min_x_ = std::min(min_x_, p.x), max_x_ = std::max(max_x_, p.x);
      min_y_ = std::min(min_y_, p.y), max_y_ = std::max(max_y_, p.y);
    }
    const double span = std::max({max_x_ - min_x_, max_y_ - min_y_, 1e-9});
    cell_ = span / std::max(1.0, std::sqrt(static_cast<double>(points.size())));
    cols_ = static_cast<int64_t>((max_x_ - min_x_) / cell_) + 1;
    rows_ = static_cast<int64_t>((max_y_ - min_y_) / cell_) + 1;
    first_.assign(static_cast<size_t>(cols_ * rows_) + 1, 0);
    std::vector<size_t> cell(points.size());
    for (size_t i = 0; i < points.size(); ++i) {
      cell[i] = static_cast<size_t>(Row(points[i].y) * cols_ + Col(points[i].x));
      ++first_[cell[i] + 1];
    }
    for (size_t c = 1; c < first_.size(); ++c) first_[c] += first_[c - 1];
    members_.resize(points.size());
    std::vector<uint32_t> fill(first_.begin(), first_.end() - 1);
    for (size_t i = 0; i < points.size(); ++i) members_[fill[cell[i]]++] = static_cast<uint32_t>(i);
  }

  // True when `hit(p)` holds for some point p within `radius` of `centre` (others may be tried).
  template <typename Hit>
  bool Any(PlanePoint centre, double radius, const Hit& hit) const {
    const int64_t cx = Col(centre.x), cy = Row(centre.y);
    for (int64_t ring = 0; static_cast<double>(ring - 1) * cell_ <= radius && ring <= cols_ + rows_; ++ring) {
      for (int64_t y = cy - ring; y <= cy + ring; ++y) {
        if (y < 0 || y >= rows_) continue;
        const bool edge_row = y == cy - ring || y == cy + ring;
        for (int64_t x = cx - ring; x <= cx + ring; x += edge_row ? 1 : 2 * std::max<int64_t>(ring, 1)) {
          if (x < 0 || x >= cols_) continue;
          const size_t c = static_cast<size_t>(y * cols_ + x);
          for (uint32_t k = first_[c]; k < first_[c + 1]; ++k) {
            if (hit(members_[k])) return true;
          }
        }
      }
    }
    return false;
  }

 private:
  int64_t Col(double x) const { return std::clamp(static_cast<int64_t>((x - min_x_) / cell_), int64_t{0}, cols_ - 1); }
  int64_t Row(double y) const { return std::clamp(static_cast<int64_t>((y - min_y_) / cell_), int64_t{0}, rows_ - 1); }

  double min_x_, max_x_, min_y_, max_y_, cell_;
  int64_t cols_, rows_;
  std::vector<uint32_t> first_, members_;
};

}  // namespace

std::vector<std::pair<uint32_t, uint32_t>> GabrielGraph(std::span<const PlanePoint> points) {
  std::vector<std::pair<uint32_t, uint32_t>> edges;
  if (points.size() < 2) return edges;
  const PointGrid grid(points);
  // All pairs: a far pair is refuted by the first point near its midpoint, so this costs about
  // O(n^2) cheap checks, a second for the 6,000 places of a country.
  for (uint32_t a = 0; a < points.size(); ++a) {
    for (uint32_t b = a + 1; b < points.size(); ++b) {
      const PlanePoint m{(points[a].x + points[b].x) / 2, (points[a].y + points[b].y) / 2};
      const double r2 = Dist2(points[a], points[b]) / 4;
      const bool blocked =
          grid.Any(m, std::sqrt(r2), [&](uint32_t c) { return c != a && c != b && Dist2(points[c], m) < r2; });
      if (!blocked) edges.emplace_back(a, b);
    }
  }
  return edges;
}

std::vector<std::pair<uint32_t, uint32_t>> RelativeNeighbourhoodGraph(std::span<const PlanePoint> points) {
  std::vector<std::pair<uint32_t, uint32_t>> edges;
  if (points.size() < 2) return edges;
  const PointGrid grid(points);
  // The RNG is a subgraph of the Gabriel graph; its lune lies within sqrt(3)/2 |ab| of the midpoint.
  for (const auto& [a, b] : GabrielGraph(points)) {
    const PlanePoint m{(points[a].x + points[b].x) / 2, (points[a].y + points[b].y) / 2};
    const double d2 = Dist2(points[a], points[b]);
    // The ends by copy: clang 14 (the fuzz build's) cannot capture structured bindings.
    const bool blocked = grid.Any(m, std::sqrt(d2) * 0.8661, [&, pa = a, pb = b](uint32_t c) {
      return c != pa && c != pb && Dist2(points[c], points[pa]) < d2 && Dist2(points[c], points[pb]) < d2;
    });
    if (!blocked) edges.emplace_back(a, b);
  }
  return edges;
}

}  // namespace internal

namespace synth_detail {

// Fast-charging sites of the BNetzA register of 2022-01-01 (3,225 sites, grouped as our importer
// does), counted by highest power (kW) and charge points: the joint distribution stations are
// drawn from.
constexpr std::array<double, 7> kPowerKw = {50, 75, 100, 150, 175, 300, 350};
constexpr std::array<uint32_t, 7> kPoints = {1, 2, 3, 4, 6, 8, 12};
constexpr int kSiteCounts[7][7] = {
    {65, 1464, 197, 62, 11, 4, 0}, {30, 77, 101, 8, 6, 5, 1},   {10, 11, 36, 10, 0, 0, 0}, {25, 323, 127, 68, 15, 5, 3},
    {7, 32, 5, 18, 5, 0, 0},       {0, 171, 11, 130, 12, 8, 8}, {0, 19, 0, 99, 34, 0, 2},
};

std::vector<PlanePoint> Generator::Meander(PlanePoint a, PlanePoint b, double amplitude, double step_km, double t0,
                                           double t1) {
  const double dx = b.x - a.x, dy = b.y - a.y, length = std::hypot(dx, dy);
  const PlanePoint normal{-dy / length, dx / length};
  std::array<double, 6> coef;
  for (size_t k = 0; k < coef.size(); ++k) coef[k] = rng_.Normal() * amplitude / std::pow(double(k + 1), 1.5);
  const size_t steps = std::max<size_t>(1, static_cast<size_t>(std::ceil(length * (t1 - t0) / step_km)));
  std::vector<PlanePoint> line;
  line.reserve(steps + 1);
  for (size_t i = 0; i <= steps; ++i) {
    const double t = t0 + (t1 - t0) * static_cast<double>(i) / static_cast<double>(steps);
    double offset = 0;
    for (size_t k = 0; k < coef.size(); ++k) offset += coef[k] * std::sin(double(k + 1) * std::numbers::pi * t);
    offset *= length;
    line.push_back({a.x + t * dx + offset * normal.x, a.y + t * dy + offset * normal.y});
  }
  return line;
}

void Generator::AddLine(const std::vector<PlanePoint>& line, uint32_t from, uint32_t to, RoadClass c, bool oneway,
                        bool at_grade, const std::string& ref, double urban_from_km, double urban_to_km, Speed rural,
                        Speed urban) {
  Road road;
  road.road_class = c;
  road.oneway = oneway;
  road.at_grade = at_grade;
  road.ref = ref;
  double total = 0;
  for (size_t i = 1; i < line.size(); ++i) total += std::sqrt(internal::Dist2(line[i - 1], line[i]));
  // Outside built-up areas the limit changes every 0.2-1.5 km, and roads pass through villages
  // (50 km/h), as mapped limits do; each change is a node that chain compression keeps.
  double at = 0, section_end = 0;
  Speed section = rural;
  for (size_t i = 0; i < line.size(); ++i) {
    if (i == 0) {
      road.vertices.push_back(from);
      continue;
    }
    const double seg = std::sqrt(internal::Dist2(line[i - 1], line[i]));
    const double mid = at + seg / 2;
    at += seg;
    if (mid > section_end) {
      section_end = mid + rng_.Uniform(0.2, 1.5);
      section = rural == kNoTag || urban == kNoTag              ? rural
                : c != RoadClass::kMotorway && rng_.Chance(0.2) ? urban
                                                                : RuralSpeed(c);
    }
    road.speed.push_back(mid < urban_from_km || mid > total - urban_to_km ? urban : section);
    road.vertices.push_back(i + 1 == line.size() ? to : AddVertex(line[i]));
  }
  AddRoad(std::move(road));
}

Speed Generator::RuralSpeed(RoadClass c) {
  const double u = rng_.Uniform();
  switch (c) {
    case RoadClass::kMotorway:
      return u < 0.5 ? kNoTag : u < 0.7 ? kNone : u < 0.85 ? k130 : u < 0.95 ? k120 : k100;
    case RoadClass::kTrunk:
      return u < 0.3 ? kNoTag : u < 0.8 ? k100 : k120;
    case RoadClass::kPrimary:
      return u < 0.25 ? kNoTag : u < 0.6 ? k100 : u < 0.75 ? k80 : u < 0.9 ? k70 : kRural;
    default:
      return u < 0.3 ? kNoTag : u < 0.55 ? k100 : u < 0.7 ? k80 : u < 0.85 ? k70 : u < 0.95 ? k60 : kRural;
  }
}

void Generator::PlacePlaces() {
  const double area = o_.width_km * o_.height_km;
  const size_t n = o_.places > 0 ? static_cast<size_t>(o_.places)
                                 : std::max<size_t>(20, static_cast<size_t>(std::lround(area / kPaperAreaKm2 * 6000)));
  auto share = [&](int32_t given, double fraction, size_t at_least) {
    const size_t v = given > 0
                         ? static_cast<size_t>(given)
                         : std::max(at_least, static_cast<size_t>(std::lround(fraction * static_cast<double>(n))));
    return std::min(v, n);
  };
  motorway_cities_ = share(o_.motorway_cities, 0.015, 3);
  trunk_places_ = std::max(motorway_cities_, share(o_.trunk_places, 0.025, 5));
  primary_places_ = std::max(trunk_places_, share(o_.primary_places, 0.2, 10));
  std::vector<double> population(n);
  for (double& p : population) p = std::min(4e6, 2000 * std::pow(1 - rng_.Uniform(), -1 / 1.1));
  std::sort(population.begin(), population.end(), std::greater<>());
  // Largest first; big cities keep apart (as real ones do), every place keeps out of the
  // built-up area of the others.
  const double city_spacing = 0.5 * std::sqrt(area / static_cast<double>(motorway_cities_));
  const double margin = std::min(o_.width_km, o_.height_km) * 0.03;
  for (size_t i = 0; i < n; ++i) {
    Place place;
    place.population = population[i];
    place.radius_km = std::min(8.0, 0.4 + 0.01 * std::sqrt(place.population));
    for (int attempt = 0; attempt < 200; ++attempt) {
      place.pos = {rng_.Uniform(-o_.width_km / 2 + margin, o_.width_km / 2 - margin),
                   rng_.Uniform(-o_.height_km / 2 + margin, o_.height_km / 2 - margin)};
      bool ok = true;
      for (size_t j = 0; j < places_.size() && ok; ++j) {
        const double d = std::sqrt(internal::Dist2(place.pos, places_[j].pos));
        ok = d > std::max(1.0, places_[j].radius_km + place.radius_km) && (i >= motorway_cities_ || d > city_spacing);
      }
      if (ok) break;
    }
    place.vertex = AddVertex(place.pos);
    places_.push_back(place);
    hubs_.push_back({place.pos, place.vertex});
  }
  motorway_ends_.resize(n);
  summary_.places = static_cast<int64_t>(n);
  summary_.motorway_cities = static_cast<int64_t>(motorway_cities_);
}

void Generator::AddPlaceRoad(uint32_t a, uint32_t b, RoadClass c) {
  const Place &pa = places_[a], &pb = places_[b];
  const std::string ref = absl::StrCat(c == RoadClass::kTrunk     ? "B "
                                       : c == RoadClass::kPrimary ? "B "
                                                                  : "L ",
                                       ++ref_counter_[Index(c)]);
  const Speed rural = RuralSpeed(c);
  const Speed urban = c == RoadClass::kTrunk ? k70 : k50;
  const double amplitude = c == RoadClass::kTrunk ? 0.03 : c == RoadClass::kPrimary ? 0.05 : 0.07;
  std::vector<PlanePoint> line = Meander(pa.pos, pb.pos, amplitude, 0.5);
  if (c != RoadClass::kTrunk || !rng_.Chance(o_.dual_trunk_share)) {
    AddLine(line, pa.vertex, pb.vertex, c, false, true, ref, pa.radius_km, pb.radius_km, rural, urban);
    return;
  }
  // One-way pair: the two carriageways 15 m apart, meeting at both place centres.
  const double dx = pb.pos.x - pa.pos.x, dy = pb.pos.y - pa.pos.y, length = std::hypot(dx, dy);
  for (int side = 0; side < 2; ++side) {
    std::vector<PlanePoint> carriageway = line;
    const double sign = side == 0 ? -1 : 1;  // right-hand traffic: a->b on the right
    for (size_t i = 1; i + 1 < carriageway.size(); ++i) {
      carriageway[i].x += sign * 0.0075 * -dy / length;
      carriageway[i].y += sign * 0.0075 * dx / length;
    }
    if (side == 1) std::reverse(carriageway.begin(), carriageway.end());
    AddLine(carriageway, side == 0 ? pa.vertex : pb.vertex, side == 0 ? pb.vertex : pa.vertex, c, true, false, ref,
            side == 0 ? pa.radius_km : pb.radius_km, side == 0 ? pb.radius_km : pa.radius_km, rural, urban);
  }
}

void Generator::AddMotorway(uint32_t a, uint32_t b) {
  const Place &pa = places_[a], &pb = places_[b];
  const double length = std::sqrt(internal::Dist2(pa.pos, pb.pos));
  // Motorways meet at an interchange in each of their cities, ramps a few hundred metres long.
  const double r = 0.8;
  if (length < 2 * r + 2) {
    AddPlaceRoad(a, b, RoadClass::kTrunk);
    return;
  }
  AddMotorwayLine(a, b, Meander(pa.pos, pb.pos, 0.02, 0.5, r / length, 1 - r / length), {});
}

void Generator::AddMotorwayLine(uint32_t a, uint32_t b, std::vector<PlanePoint> centre,
                                const std::vector<PlanePoint>& normals) {
  const PlanePoint pa = hubs_[a].pos, pb = hubs_[b].pos;
  const double dx = pb.x - pa.x, dy = pb.y - pa.y, length = std::hypot(dx, dy);
  const double ra = 0.8, rb = 0.8;
  MotorwayLine m;
  m.ref = absl::StrCat("A ", ++ref_counter_[Index(RoadClass::kMotorway)]);
  m.centre = std::move(centre);
  for (size_t i = 0; i < m.centre.size(); ++i) {
    const PlanePoint p = m.centre[i];
    // 12 m to the right of a->b (normals point left).
    const PlanePoint right = normals.empty() ? PlanePoint{dy / length * 0.012, -dx / length * 0.012}
                                             : PlanePoint{-normals[i].x * 0.012, -normals[i].y * 0.012};
    m.forward.push_back(AddVertex({p.x + right.x, p.y + right.y}));
    m.backward.push_back(AddVertex({p.x - right.x, p.y - right.y}));
  }
  // Lower limits near cities; in the open, sections of 5-30 km with their own limit (or none).
  const Speed near = rng_.Chance(0.5) ? k120 : k100;
  std::vector<Speed> open(m.centre.size());
  double along = 0, section_end = 0;
  Speed section = kNoTag;
  for (size_t i = 1; i < m.centre.size(); ++i) {
    along += std::sqrt(internal::Dist2(m.centre[i - 1], m.centre[i]));
    if (along > section_end) section_end = along + rng_.Uniform(5, 30), section = RuralSpeed(RoadClass::kMotorway);
    const bool close =
        std::sqrt(internal::Dist2(m.centre[i], pa)) < ra + 5 || std::sqrt(internal::Dist2(m.centre[i], pb)) < rb + 5;
    open[i] = close ? near : section;
  }
  auto carriageway = [&](const std::vector<uint32_t>& ids, bool reverse) {
    Road road;
    road.road_class = RoadClass::kMotorway;
    road.oneway = true;
    road.at_grade = false;
    road.ref = m.ref;
    road.vertices = ids;
    for (size_t i = 1; i < ids.size(); ++i) road.speed.push_back(open[reverse ? ids.size() - i : i]);
    if (reverse) std::reverse(road.vertices.begin(), road.vertices.end());
    AddRoad(std::move(road));
  };
  carriageway(m.forward, false);
  carriageway(m.backward, true);
  // The ramps leave towards the line's own ends (bent lines do not leave along a->b).
  auto unit = [](PlanePoint from, PlanePoint to) {
    const double l = std::max(1e-9, std::sqrt(internal::Dist2(from, to)));
    return PlanePoint{(to.x - from.x) / l, (to.y - from.y) / l};
  };
  const PlanePoint toward_a = normals.empty() ? PlanePoint{dx / length, dy / length} : unit(pa, m.centre.front());
  const PlanePoint toward_b = normals.empty() ? PlanePoint{-dx / length, -dy / length} : unit(pb, m.centre.back());
  motorway_ends_[a].push_back({m.backward.front(), m.forward.front(), toward_a, ra});
  motorway_ends_[b].push_back({m.forward.back(), m.backward.back(), toward_b, rb});
  motorways_.push_back(std::move(m));
}

void Generator::AddLink(uint32_t from, uint32_t to, PlanePoint bend, RoadClass c) {
  // A quadratic Bezier from -> bend -> to, a node every 100 m.
  const PlanePoint a = vertices_[from], b = vertices_[to];
  const double length = std::sqrt(internal::Dist2(a, bend)) + std::sqrt(internal::Dist2(bend, b));
  const size_t steps = std::max<size_t>(2, static_cast<size_t>(length / 0.1));
  std::vector<PlanePoint> line;
  for (size_t i = 0; i <= steps; ++i) {
    const double t = static_cast<double>(i) / static_cast<double>(steps), u = 1 - t;
    line.push_back({u * u * a.x + 2 * u * t * bend.x + t * t * b.x, u * u * a.y + 2 * u * t * bend.y + t * t * b.y});
  }
  AddLine(line, from, to, c, true, false, "", 0, 0, kNoTag, kNoTag);
}

void Generator::BuildRoads() {
  // Each class joins the places of its level and above, by a Gabriel graph (the relative
  // neighbourhood graph for secondary roads: villages are joined more sparsely); a pair already
  // joined by a higher class gets no second road.
  absl::flat_hash_set<std::pair<uint32_t, uint32_t>> joined;
  const std::pair<size_t, RoadClass> levels[] = {{motorway_cities_, RoadClass::kMotorway},
                                                 {trunk_places_, RoadClass::kTrunk},
                                                 {primary_places_, RoadClass::kPrimary},
                                                 {places_.size(), RoadClass::kSecondary}};
  for (const auto& [count, road_class] : levels) {
    std::vector<PlanePoint> points;
    for (size_t i = 0; i < count; ++i) points.push_back(places_[i].pos);
    const auto edges = road_class == RoadClass::kSecondary ? internal::RelativeNeighbourhoodGraph(points)
                                                           : internal::GabrielGraph(points);
    for (const auto& [a, b] : edges) {
      if (!joined.insert({a, b}).second) continue;
      if (road_class == RoadClass::kMotorway) {
        AddMotorway(a, b);
      } else {
        AddPlaceRoad(a, b, road_class);
      }
    }
    Report(progress_, "roads", static_cast<double>(Index(road_class) + 2) / 8);
  }
}

void Generator::BuildInterchanges() {
  for (size_t p = 0; p < hubs_.size(); ++p) {
    const std::vector<MotorwayEnd>& ends = motorway_ends_[p];
    const PlanePoint c = hubs_[p].pos;
    for (size_t i = 0; i < ends.size(); ++i) {
      // Exit to the city: off-ramp to a junction just inside the motorway, feeder road in.
      const double r = ends[i].radius / 2;
      const uint32_t junction = AddVertex({c.x + ends[i].toward.x * r, c.y + ends[i].toward.y * r});
      const PlanePoint jp = vertices_[junction];
      const PlanePoint side{-ends[i].toward.y * 0.1, ends[i].toward.x * 0.1};
      AddLink(ends[i].arrive, junction, {jp.x + side.x, jp.y + side.y}, RoadClass::kMotorwayLink);
      AddLink(junction, ends[i].depart, {jp.x - side.x, jp.y - side.y}, RoadClass::kMotorwayLink);
      AddLine(Meander(c, jp, 0.02, 0.5), hubs_[p].vertex, junction, RoadClass::kPrimary, false, true, "", 50, 0, k50,
              k50);
      // Motorway to motorway.
      for (size_t j = 0; j < ends.size(); ++j) {
        if (j == i) continue;
        const PlanePoint a = vertices_[ends[i].arrive], b = vertices_[ends[j].depart];
        const PlanePoint bend{c.x + 0.4 * ((a.x + b.x) / 2 - c.x), c.y + 0.4 * ((a.y + b.y) / 2 - c.y)};
        AddLink(ends[i].arrive, ends[j].depart, bend, RoadClass::kMotorwayLink);
        ++summary_.interchanges;
      }
    }
  }
  // Exits along the motorways to the nearest place, when there is one within 12 km.
  for (MotorwayLine& m : motorways_) {
    double along = 0, next = rng_.Uniform(4, o_.exit_max_km);
    const size_t n = m.centre.size();
    for (size_t i = 1; i + 1 < n; ++i) {
      along += std::sqrt(internal::Dist2(m.centre[i - 1], m.centre[i]));
      if (along < next) continue;
      next = along + rng_.Uniform(o_.exit_min_km, o_.exit_max_km);
      size_t best = places_.size();
      double best_d2 = 12.0 * 12.0;
      for (size_t p = 0; p < places_.size(); ++p) {
        const double d2 = internal::Dist2(places_[p].pos, m.centre[i]);
        if (d2 < best_d2) best = p, best_d2 = d2;
      }
      if (best == places_.size() || best_d2 < 1) continue;
      const PlanePoint dir{m.centre[i + 1].x - m.centre[i - 1].x, m.centre[i + 1].y - m.centre[i - 1].y};
      const double len = std::hypot(dir.x, dir.y);
      const PlanePoint right{dir.y / len, -dir.x / len};
      const double side =
          (places_[best].pos.x - m.centre[i].x) * right.x + (places_[best].pos.y - m.centre[i].y) * right.y > 0 ? 1
                                                                                                                : -1;
      const PlanePoint j{m.centre[i].x + side * 0.35 * right.x, m.centre[i].y + side * 0.35 * right.y};
      const uint32_t junction = AddVertex(j);
      auto bend = [&](size_t k) { return PlanePoint{(m.centre[k].x + j.x) / 2, (m.centre[k].y + j.y) / 2}; };
      AddLink(m.forward[i - 1], junction, bend(i - 1), RoadClass::kMotorwayLink);
      AddLink(junction, m.forward[i + 1], bend(i + 1), RoadClass::kMotorwayLink);
      AddLink(m.backward[i + 1], junction, bend(i + 1), RoadClass::kMotorwayLink);
      AddLink(junction, m.backward[i - 1], bend(i - 1), RoadClass::kMotorwayLink);
      AddLine(Meander(j, places_[best].pos, 0.05, 0.5), junction, places_[best].vertex, RoadClass::kSecondary, false,
              true, "", 0, places_[best].radius_km, RuralSpeed(RoadClass::kSecondary), k50);
      ++summary_.exits;
      ++i;  // the next exit needs vertices of its own
    }
  }
}

void Generator::AddStreetGrids() {
  // Towns get a few main streets across their built-up area, two families at right angles; they
  // cross each other and every road out of the centre (which must leave the square they make),
  // so the crossings join them to the network.
  std::vector<uint8_t> at_grade_end(vertices_.size(), 0);
  for (const Road& road : roads_) {
    if (road.at_grade) at_grade_end[road.vertices.front()] = at_grade_end[road.vertices.back()] = 1;
  }
  for (const Place& place : places_) {
    if (place.radius_km < 1 || !at_grade_end[place.vertex]) continue;
    const size_t lines = 2 + static_cast<size_t>(place.radius_km / 1.5);
    const double angle = rng_.Uniform(0, std::numbers::pi / 2);
    for (int family = 0; family < 2; ++family) {
      const double a = angle + family * std::numbers::pi / 2;
      const PlanePoint along{std::cos(a), std::sin(a)}, across{-std::sin(a), std::cos(a)};
      for (size_t k = 0; k < lines; ++k) {
        const double offset = place.radius_km * (-0.6 + 1.2 * static_cast<double>(k) / static_cast<double>(lines - 1));
        const double half = std::sqrt(place.radius_km * place.radius_km - offset * offset);
        const PlanePoint mid{place.pos.x + offset * across.x, place.pos.y + offset * across.y};
        const PlanePoint from{mid.x - half * along.x, mid.y - half * along.y};
        const PlanePoint to{mid.x + half * along.x, mid.y + half * along.y};
        const uint32_t start = AddVertex(from), end = AddVertex(to);
        AddLine(Meander(from, to, 0.01, 0.3), start, end, RoadClass::kSecondary, false, true, "", 50, 0, k50, k50);
      }
    }
  }
}

void Generator::InsertCrossings() {
  // Proper crossings of at-grade segments of different roads, found through a 2 km grid; a
  // crossing is kept only in the cell that holds its point, so that it is found once.
  constexpr double kCell = 2.0;
  struct Seg {
    uint32_t road, index;
  };
  absl::flat_hash_map<std::pair<int64_t, int64_t>, std::vector<Seg>> grid;
  auto key = [](double v) { return static_cast<int64_t>(std::floor(v / kCell)); };
  for (uint32_t r = 0; r < roads_.size(); ++r) {
    if (!roads_[r].at_grade) continue;
    const std::vector<uint32_t>& v = roads_[r].vertices;
    for (uint32_t i = 0; i + 1 < v.size(); ++i) {
      const PlanePoint a = vertices_[v[i]], b = vertices_[v[i + 1]];
      for (int64_t gx = key(std::min(a.x, b.x)); gx <= key(std::max(a.x, b.x)); ++gx) {
        for (int64_t gy = key(std::min(a.y, b.y)); gy <= key(std::max(a.y, b.y)); ++gy)
          grid[{gx, gy}].push_back({r, i});
      }
    }
  }
  struct Cut {
    uint32_t index;
    double t;
    uint32_t vertex;
  };
  std::vector<std::vector<Cut>> cuts(roads_.size());
  std::vector<std::pair<std::pair<int64_t, int64_t>, const std::vector<Seg>*>> cells;
  for (const auto& [cell, segs] : grid) cells.push_back({cell, &segs});
  std::sort(cells.begin(), cells.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
  for (const auto& [cell, segs] : cells) {
    for (size_t i = 0; i < segs->size(); ++i) {
      for (size_t k = i + 1; k < segs->size(); ++k) {
        const Seg s = (*segs)[i], q = (*segs)[k];
        if (s.road == q.road) continue;
        const std::vector<uint32_t>& sv = roads_[s.road].vertices;
        const std::vector<uint32_t>& qv = roads_[q.road].vertices;
        const PlanePoint a = vertices_[sv[s.index]], b = vertices_[sv[s.index + 1]];
        const PlanePoint c = vertices_[qv[q.index]], d = vertices_[qv[q.index + 1]];
        const double den = (b.x - a.x) * (d.y - c.y) - (b.y - a.y) * (d.x - c.x);
        if (std::abs(den) < 1e-12) continue;
        const double t = ((c.x - a.x) * (d.y - c.y) - (c.y - a.y) * (d.x - c.x)) / den;
        const double u = ((c.x - a.x) * (b.y - a.y) - (c.y - a.y) * (b.x - a.x)) / den;
        if (t <= 1e-6 || t >= 1 - 1e-6 || u <= 1e-6 || u >= 1 - 1e-6) continue;
        const PlanePoint x{a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)};
        if (key(x.x) != cell.first || key(x.y) != cell.second) continue;
        const uint32_t vertex = AddVertex(x);
        cuts[s.road].push_back({s.index, t, vertex});
        cuts[q.road].push_back({q.index, u, vertex});
        ++summary_.crossings;
      }
    }
  }
  for (size_t r = 0; r < roads_.size(); ++r) {
    if (cuts[r].empty()) continue;
    std::sort(cuts[r].begin(), cuts[r].end(),
              [](const Cut& x, const Cut& y) { return std::pair(x.index, x.t) < std::pair(y.index, y.t); });
    Road& road = roads_[r];
    std::vector<uint32_t> vertices = {road.vertices[0]};
    std::vector<uint8_t> speed;
    size_t c = 0;
    for (uint32_t i = 0; i + 1 < road.vertices.size(); ++i) {
      for (; c < cuts[r].size() && cuts[r][c].index == i; ++c) {
        vertices.push_back(cuts[r][c].vertex);
        speed.push_back(road.speed[i]);
      }
      vertices.push_back(road.vertices[i + 1]);
      speed.push_back(road.speed[i]);
    }
    road.vertices = std::move(vertices);
    road.speed = std::move(speed);
  }
}

Station Generator::DrawStation(PlanePoint pos) {
  int total = 0;
  for (const auto& row : kSiteCounts) {
    for (int count : row) total += count;
  }
  int pick = static_cast<int>(rng_.Index(static_cast<size_t>(total)));
  Station s;
  s.pos = pos;
  for (size_t p = 0; p < kPowerKw.size() && s.points == 0; ++p) {
    for (size_t q = 0; q < kPoints.size(); ++q) {
      pick -= kSiteCounts[p][q];
      if (pick < 0) {
        s.kw = kPowerKw[p], s.points = kPoints[q];
        break;
      }
    }
  }
  return s;
}

void Generator::PlaceStations() {
  // Service areas on both sides of every motorway, every 30-60 km.
  for (const MotorwayLine& m : motorways_) {
    double along = 0, next = rng_.Uniform(5, o_.service_area_max_km);
    for (size_t i = 1; i + 1 < m.centre.size(); ++i) {
      along += std::sqrt(internal::Dist2(m.centre[i - 1], m.centre[i]));
      if (along < next) continue;
      next = along + rng_.Uniform(o_.service_area_min_km, o_.service_area_max_km);
      const PlanePoint dir{m.centre[i + 1].x - m.centre[i - 1].x, m.centre[i + 1].y - m.centre[i - 1].y};
      const double len = std::hypot(dir.x, dir.y);
      for (double side : {1.0, -1.0}) {
        const double off = side * rng_.Uniform(0.06, 0.15);
        Station s = DrawStation({m.centre[i].x + off * dir.y / len, m.centre[i].y - off * dir.x / len});
        s.name = absl::StrCat("Rastanlage ", m.ref, " km ", static_cast<int>(along), side > 0 ? " Ost" : " West");
        stations_.push_back(std::move(s));
      }
    }
  }
  summary_.service_area_stations = static_cast<int64_t>(stations_.size());
  // The rest in places, chosen by population, a short way off a road vertex of the built-up area.
  std::vector<std::vector<uint32_t>> near(places_.size());
  {
    std::vector<uint32_t> owner(vertices_.size(), ~0u);
    for (uint32_t p = 0; p < places_.size(); ++p) owner[places_[p].vertex] = p;
    for (const Road& road : roads_) {
      if (!road.at_grade) continue;
      for (uint32_t end : {road.vertices.front(), road.vertices.back()}) {
        if (owner[end] == ~0u) continue;
        const Place& place = places_[owner[end]];
        for (uint32_t v : road.vertices) {
          if (internal::Dist2(vertices_[v], place.pos) < place.radius_km * place.radius_km)
            near[owner[end]].push_back(v);
        }
      }
    }
  }
  std::vector<double> cumulative;
  double sum = 0;
  for (const Place& p : places_) cumulative.push_back(sum += p.population);
  const int64_t wanted = o_.stations > 0 ? o_.stations : std::lround(1051 * o_.width_km * o_.height_km / kPaperAreaKm2);
  const int64_t remaining = std::max<int64_t>(0, wanted - summary_.service_area_stations);
  for (int64_t k = 0; k < remaining; ++k) {
    const size_t p = static_cast<size_t>(std::upper_bound(cumulative.begin(), cumulative.end(), rng_.Uniform() * sum) -
                                         cumulative.begin());
    const size_t place = std::min(p, places_.size() - 1);
    const PlanePoint base =
        near[place].empty() ? places_[place].pos : vertices_[near[place][rng_.Index(near[place].size())]];
    const double angle = rng_.Uniform(0, 2 * std::numbers::pi), d = rng_.Uniform(0.03, 0.2);
    Station s = DrawStation({base.x + d * std::cos(angle), base.y + d * std::sin(angle)});
    s.name = absl::StrCat("Ort ", place + 1, " Ladepark ", k + 1);
    stations_.push_back(std::move(s));
  }
  summary_.place_stations = remaining;
}

absl::Status Generator::Write(const std::string& path) {
  // Interior nodes per segment, spread evenly over all road length so that the total hits the
  // target (OSM's geometry nodes: degree-2 chains the importer compresses).
  double total_km = 0;
  for (const Road& road : roads_) {
    for (size_t i = 1; i < road.vertices.size(); ++i)
      total_km += std::sqrt(internal::Dist2(vertices_[road.vertices[i - 1]], vertices_[road.vertices[i]]));
  }
  const double target = o_.target_nodes > 0 ? static_cast<double>(o_.target_nodes)
                                            : kPaperNodes * o_.width_km * o_.height_km / kPaperAreaKm2;
  const double interior = std::max(0.0, target - static_cast<double>(vertices_.size()));
  const double per_km = total_km > 0 ? interior / total_km : 0;
  std::vector<std::vector<uint32_t>> counts(roads_.size());
  double carry = 0;
  std::vector<uint32_t> uses(vertices_.size(), 0);
  for (size_t r = 0; r < roads_.size(); ++r) {
    const Road& road = roads_[r];
    for (size_t i = 1; i < road.vertices.size(); ++i) {
      const double km = std::sqrt(internal::Dist2(vertices_[road.vertices[i - 1]], vertices_[road.vertices[i]]));
      carry += km * per_km;
      const double whole = std::floor(carry);
      carry -= whole;
      counts[r].push_back(static_cast<uint32_t>(whole));
      summary_.km_by_class[static_cast<size_t>(Index(road.road_class))] += km;
      ++uses[road.vertices[i - 1]], ++uses[road.vertices[i]];
    }
  }
  for (uint32_t u : uses) summary_.junction_nodes += u >= 3 ? 1 : 0;
  summary_.min_corner = ToLatLon({-o_.width_km / 2, -o_.height_km / 2});
  summary_.max_corner = ToLatLon({o_.width_km / 2, o_.height_km / 2});
  try {
    osmium::io::Header header;
    header.set("generator", "evr-synth");
    header.add_box(osmium::Box(summary_.min_corner.lon, summary_.min_corner.lat, summary_.max_corner.lon,
                               summary_.max_corner.lat));
    osmium::io::Writer writer(osmium::io::File(path, "pbf"), header, osmium::io::overwrite::allow);
    constexpr size_t kBufferBytes = 1 << 22;
    osmium::memory::Buffer buffer(kBufferBytes, osmium::memory::Buffer::auto_grow::yes);
    auto flush = [&](bool force) {
      if (buffer.committed() > kBufferBytes - 4096 || (force && buffer.committed() > 0)) {
        writer(std::move(buffer));
        buffer = osmium::memory::Buffer(kBufferBytes, osmium::memory::Buffer::auto_grow::yes);
      }
    };
    int64_t next_id = 1;
    auto node = [&](PlanePoint p) {
      const LatLon ll = ToLatLon(p);
      {
        osmium::builder::NodeBuilder builder(buffer);
        builder.set_id(next_id++).set_version(1).set_location(osmium::Location(ll.lon, ll.lat));
      }
      buffer.commit();
      flush(false);
    };
    for (const PlanePoint& p : vertices_) node(p);
    for (size_t r = 0; r < roads_.size(); ++r) {
      const Road& road = roads_[r];
      for (size_t i = 1; i < road.vertices.size(); ++i) {
        const PlanePoint a = vertices_[road.vertices[i - 1]], b = vertices_[road.vertices[i]];
        for (uint32_t k = 1; k <= counts[r][i - 1]; ++k) {
          const double t = static_cast<double>(k) / static_cast<double>(counts[r][i - 1] + 1);
          node({a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)});
        }
      }
    }
    summary_.road_nodes = next_id - 1;
    Report(progress_, "write", 0.4);
    for (size_t s = 0; s < stations_.size(); ++s) {
      const Station& st = stations_[s];
      const LatLon ll = ToLatLon(st.pos);
      {
        osmium::builder::NodeBuilder builder(buffer);
        builder.set_id(next_id++).set_version(1).set_location(osmium::Location(ll.lon, ll.lat));
        osmium::builder::TagListBuilder tags(builder);
        tags.add_tag("amenity", "charging_station");
        tags.add_tag("name", st.name);
        tags.add_tag("operator", absl::StrCat("Betreiber ", 1 + s % 17));
        tags.add_tag("capacity", absl::StrCat(st.points));
        tags.add_tag("socket:type2_combo", absl::StrCat(st.points));
        tags.add_tag("socket:type2_combo:output", absl::StrCat(st.kw, " kW"));
        if (st.kw <= 50) tags.add_tag("socket:chademo:output", "50 kW");
      }
      buffer.commit();
      flush(false);
      summary_.charge_points += st.points;
      ++summary_.stations_by_power[st.kw < 50 ? 0 : st.kw < 100 ? 1 : st.kw < 150 ? 2 : st.kw < 300 ? 3 : 4];
    }
    // Ways: cut where the speed changes and every 1-4 km, as mappers split OSM ways.
    int64_t way_id = 1, interior_id = static_cast<int64_t>(vertices_.size()) + 1;
    std::vector<int64_t> nodes;
    for (size_t r = 0; r < roads_.size(); ++r) {
      const Road& road = roads_[r];
      size_t i = 1;
      while (i < road.vertices.size()) {
        nodes.assign(1, road.vertices[i - 1] + 1);
        const uint8_t speed = road.speed[i - 1];
        const double cut_km = rng_.Uniform(1, 4);
        double km = 0;
        for (; i < road.vertices.size() && road.speed[i - 1] == speed && km < cut_km; ++i) {
          for (uint32_t k = 0; k < counts[r][i - 1]; ++k) nodes.push_back(interior_id++);
          nodes.push_back(road.vertices[i] + 1);
          km += std::sqrt(internal::Dist2(vertices_[road.vertices[i - 1]], vertices_[road.vertices[i]]));
        }
        {
          osmium::builder::WayBuilder builder(buffer);
          builder.set_id(way_id++).set_version(1);
          {
            osmium::builder::WayNodeListBuilder refs(builder);
            for (int64_t id : nodes) refs.add_node_ref(id);
          }
          osmium::builder::TagListBuilder tags(builder);
          tags.add_tag("highway", std::string(RoadClassName(road.road_class)));
          if (!road.ref.empty()) tags.add_tag("ref", road.ref);
          if (speed != kNoTag) tags.add_tag("maxspeed", kMaxspeedTags[speed]);
          if (road.oneway) tags.add_tag("oneway", "yes");
        }
        buffer.commit();
        flush(false);
        ++summary_.ways;
        ++summary_.ways_by_class[static_cast<size_t>(Index(road.road_class))];
        if (road.oneway) ++summary_.oneway_ways;
      }
      if (r % 4096 == 0)
        Report(progress_, "write", 0.4 + 0.6 * static_cast<double>(r) / static_cast<double>(roads_.size()));
    }
    flush(true);
    writer.close();
  } catch (const std::exception& e) {
    return absl::InternalError(absl::StrCat(path, ": cannot write: ", e.what()));
  }
  Report(progress_, "write", 1);
  std::error_code ec;
  summary_.file_bytes = std::filesystem::file_size(path, ec);
  return absl::OkStatus();
}

absl::StatusOr<SynthSummary> Generator::Run(const std::string& path) {
  Report(progress_, "places", 0);
  if (real()) {
    if (absl::Status s = BuildFromRealData(); !s.ok()) return s;
  } else {
    PlacePlaces();
  }
  Report(progress_, "places", 1);
  Report(progress_, "roads", 0);
  BuildRoads();
  BuildInterchanges();
  AddStreetGrids();
  InsertCrossings();
  Report(progress_, "roads", 1);
  // Real mode: the stations are a real register's, snapped by evr-prepare as to any map.
  if (!real()) {
    Report(progress_, "stations", 0);
    PlaceStations();
    Report(progress_, "stations", 1);
  }
  Report(progress_, "write", 0);
  if (absl::Status s = Write(path); !s.ok()) return s;
  return summary_;
}

}  // namespace synth_detail

absl::StatusOr<SynthSummary> GenerateSyntheticNetwork(const SynthOptions& options, const std::string& path,
                                                      const ProgressCallback& progress) {
  auto positive = [](double v) { return std::isfinite(v) && v > 0; };
  if (!positive(options.width_km) || !positive(options.height_km) || options.width_km < 20 || options.height_km < 20) {
    return absl::InvalidArgumentError(absl::StrCat("country of ", options.width_km, " x ", options.height_km,
                                                   " km: each side must be at least 20 km"));
  }
  if (options.width_km > 3000 || options.height_km > 3000 || !IsValidLatLon(options.centre) ||
      std::abs(options.centre.lat) + options.height_km / 2 / synth_detail::kKmPerDegree > 80) {
    return absl::InvalidArgumentError(absl::StrCat(
        "country of ", options.width_km, " x ", options.height_km, " km around ", options.centre.lat, ",",
        options.centre.lon, " does not fit the local projection (at most 3000 km, within 80 degrees of latitude)"));
  }
  if (options.target_nodes < 0 || options.places < 0 || options.motorway_cities < 0 || options.trunk_places < 0 ||
      options.primary_places < 0 || options.stations < 0) {
    return absl::InvalidArgumentError("node, place and station counts must be >= 0");
  }
  if (options.places > 0 && options.places < 3) return absl::InvalidArgumentError("need at least 3 places");
  if (!(options.service_area_min_km > 0 && options.service_area_min_km <= options.service_area_max_km) ||
      !(options.exit_min_km > 0 && options.exit_min_km <= options.exit_max_km)) {
    return absl::InvalidArgumentError("service area and exit spacings need 0 < min <= max");
  }
  if (!(options.dual_trunk_share >= 0 && options.dual_trunk_share <= 1)) {
    return absl::InvalidArgumentError("dual trunk share must be in [0, 1]");
  }
  synth_detail::Generator generator(options, progress);
  return generator.Run(path);
}

std::string FormatSynthSummary(const SynthSummary& s) {
  std::string out;
  absl::StrAppendFormat(&out, "places: %d\nmotorway cities: %d\nroad nodes: %d\njunction nodes: %d\nways: %d\n",
                        s.places, s.motorway_cities, s.road_nodes, s.junction_nodes, s.ways);
  absl::StrAppendFormat(&out, "one-way ways: %d\nmotorway interchange ramps: %d\nmotorway exits: %d\ncrossings: %d\n",
                        s.oneway_ways, s.interchanges, s.exits, s.crossings);
  double total = 0;
  for (int c = 0; c < kRoadClassCount; ++c) {
    if (s.ways_by_class[static_cast<size_t>(c)] == 0) continue;
    total += s.km_by_class[static_cast<size_t>(c)];
    absl::StrAppendFormat(&out, "km %s: %.1f\nways %s: %d\n", RoadClassName(static_cast<RoadClass>(c)),
                          s.km_by_class[static_cast<size_t>(c)], RoadClassName(static_cast<RoadClass>(c)),
                          s.ways_by_class[static_cast<size_t>(c)]);
  }
  absl::StrAppendFormat(&out, "km total (way length, carriageways apart): %.1f\n", total);
  absl::StrAppendFormat(
      &out, "stations: %d\nstations at service areas: %d\nstations in places: %d\ncharge points: %d\n",
      s.service_area_stations + s.place_stations, s.service_area_stations, s.place_stations, s.charge_points);
  const char* labels[] = {"<50", "50-99", "100-149", "150-299", ">=300"};
  for (size_t i = 0; i < s.stations_by_power.size(); ++i) {
    absl::StrAppendFormat(&out, "stations %s kW: %d\n", labels[i], s.stations_by_power[i]);
  }
  if (s.skeleton_junctions > 0) {
    absl::StrAppendFormat(&out,
                          "skeleton junctions: %d\nskeleton links: %d\ninterchange hubs: %d\nmotorway lines: %d\n",
                          s.skeleton_junctions, s.skeleton_links, s.interchange_hubs, s.motorway_lines);
    absl::StrAppendFormat(&out, "real motorway nodes: %d\nmotorway points: %d\nmotorway points bent: %d\n",
                          s.real_motorway_nodes, s.motorway_points, s.motorway_points_bent);
    absl::StrAppendFormat(&out, "places read: %d\nplaces left out: %d\npopulation: %.0f\n", s.places_read,
                          s.places_left_out, s.population);
  }
  absl::StrAppendFormat(&out, "bbox: %.5f,%.5f,%.5f,%.5f\nfile bytes: %d\n", s.min_corner.lat, s.min_corner.lon,
                        s.max_corner.lat, s.max_corner.lon, s.file_bytes);
  return out;
}

}  // namespace evr
