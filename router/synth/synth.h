#ifndef EVROUTE_ROUTER_SYNTH_SYNTH_H_
#define EVROUTE_ROUTER_SYNTH_SYNTH_H_

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/statusor.h"
#include "router/base/geo.h"
#include "router/base/progress.h"
#include "router/network/road_class.h"

namespace evr {

// A generated country-sized road network, written as an .osm.pbf so that it goes through the
// normal import path (evr-prepare --roads F --stations F). There is no Germany-wide OSM extract
// on our machines; this stands in for the paper's 4.3M-node network in scale benchmarks. It is
// not a map of anything: results on it say how the software scales, not how Germany drives.
//
// Layout: places at random with Zipf-like (Pareto) populations; Gabriel graphs over the largest
// places give the road classes (motorway between the largest, then trunk, primary; secondary
// roads join all places by their relative neighbourhood graph). Motorways are dual carriageways (two one-way ways) with
// interchanges at their cities and exits to nearby places, joined by motorway_link ramps; a share of trunk roads are
// one-way pairs too. At-grade roads that cross get a junction node; motorways and one-way pairs cross on bridges.
// Geometry nodes along the ways make degree-2 chains as in OSM. Charging stations are amenity=charging_station nodes at
// motorway service areas (both sides, every 30-60 km) and in places (weighted by population), with capacity and socket
// outputs drawn from the BNetzA 2022 fast-charger distribution.
struct SynthOptions {
  uint64_t seed = 1;
  double width_km = 800;
  double height_km = 600;
  LatLon centre{51.0, 10.4};
  // Road nodes to write (every way is of a class in the paper's filter). 0: 4.3M scaled by area,
  // so that the default country matches the paper's 4,318,497 nodes.
  int64_t target_nodes = 0;
  // 0: scaled by area (6,000 places on 800 x 600 km); the class shares are of the places.
  int32_t places = 0;
  int32_t motorway_cities = 0;    // 0: 1.5 % of the places (at least 3)
  int32_t trunk_places = 0;       // 0: 2.5 % (at least 5)
  int32_t primary_places = 0;     // 0: 20 % (at least 10)
  double dual_trunk_share = 0.3;  // trunk roads built as one-way pairs
  // Total; service areas first, the rest in places. 0: the paper's 1,051 scaled by area.
  int32_t stations = 0;
  double service_area_min_km = 30;
  double service_area_max_km = 60;
  double exit_min_km = 4;  // motorway exits to a place nearby, every min..max km
  double exit_max_km = 10;

  // Real-data mode (synth_real.cc), on when skeleton_path is set; places_path is then required.
  // Motorways follow the skeleton's links (ETISplus GraphML) between its junctions, bent to the
  // OSM motorway node positions (CSV files "lat,lon" in motorway_nodes_dir, optional) where those
  // lie near; the places are real towns ("geonames_id,name,lat,lon,population,feature_code",
  // PPLX rows left out) with their populations; the centre and size come from the data, the node
  // target defaults to the paper's 4,318,497, and no stations are generated (snap a register).
  std::string skeleton_path;
  std::string places_path;
  std::string motorway_nodes_dir;
  double junction_merge_km = 3;  // skeleton junctions closer than this form one interchange
  double bend_snap_km = 2;       // a motorway point moves to a real node at most this far
};

struct SynthSummary {
  int64_t places = 0;
  int64_t motorway_cities = 0;
  int64_t road_nodes = 0;
  int64_t junction_nodes = 0;  // road nodes on 3 or more way segments
  int64_t ways = 0;
  int64_t oneway_ways = 0;
  int64_t interchanges = 0;  // motorway-to-motorway ramps
  int64_t exits = 0;         // motorway exits to places
  int64_t crossings = 0;     // at-grade junctions where two roads cross
  std::array<double, kRoadClassCount> km_by_class{};
  std::array<int64_t, kRoadClassCount> ways_by_class{};
  int64_t service_area_stations = 0;
  int64_t place_stations = 0;
  int64_t charge_points = 0;
  std::array<int64_t, 5> stations_by_power{};  // <50, 50-99, 100-149, 150-299, >=300 kW
  // Real-data mode only.
  int64_t skeleton_junctions = 0;    // GraphML nodes
  int64_t skeleton_links = 0;        // undirected links
  int64_t interchange_hubs = 0;      // junctions after merging close ones
  int64_t motorway_lines = 0;        // links built (between distinct hubs)
  int64_t motorway_points = 0;       // centre-line points of those
  int64_t motorway_points_bent = 0;  // of them, moved onto a real motorway node
  int64_t real_motorway_nodes = 0;   // OSM positions read
  int64_t places_read = 0;           // rows of the places file
  int64_t places_left_out = 0;       // PPLX rows, and towns inside a larger one's built-up area
  double population = 0;             // of the places kept
  LatLon min_corner;
  LatLon max_corner;
  uint64_t file_bytes = 0;
};

// Generates the network for `options` and writes it to `path` (.osm.pbf). Deterministic: the
// same options give the same file, byte for byte. Errors: bad options, unwritable file.
absl::StatusOr<SynthSummary> GenerateSyntheticNetwork(const SynthOptions& options, const std::string& path,
                                                      const ProgressCallback& progress = {});

// "key: value" lines, one figure a line.
std::string FormatSynthSummary(const SynthSummary& summary);

namespace internal {

struct PlanePoint {
  double x = 0;  // km east
  double y = 0;  // km north
};

// Gabriel graph: a-b is an edge when no other point lies strictly inside the circle with
// diameter a-b. Points must be distinct. Edges as (a, b) with a < b, sorted.
std::vector<std::pair<uint32_t, uint32_t>> GabrielGraph(std::span<const PlanePoint> points);
// Relative neighbourhood graph: a-b is an edge when no other point is closer to both a and b
// than they are to each other. Sparser than the Gabriel graph, still connected.
std::vector<std::pair<uint32_t, uint32_t>> RelativeNeighbourhoodGraph(std::span<const PlanePoint> points);

}  // namespace internal
}  // namespace evr

#endif  // EVROUTE_ROUTER_SYNTH_SYNTH_H_
