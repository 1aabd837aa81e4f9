#include "router/build/network_build.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "absl/strings/str_cat.h"
#include "absl/strings/string_view.h"
#include "router/build/work_graph.h"

namespace evr {
namespace {

// The station's points by kind as plug groups, equal kinds merged (in order of first
// appearance); points a source leaves untyped take any connector at the station's power.
void AddPlugGroups(const StationInput& in, RoadNetwork& n) {
  if (n.station_first_plug.empty()) n.station_first_plug.push_back(0);
  const size_t first = n.plug_connectors.size();
  uint32_t typed = 0;
  auto add = [&](ConnectorMask connectors, float kw, uint32_t count) {
    if (count == 0) return;
    for (size_t g = first; g < n.plug_connectors.size(); ++g) {
      if (n.plug_connectors[g] == connectors && n.plug_kw[g] == kw) {
        n.plug_points[g] += count;
        return;
      }
    }
    n.plug_connectors.push_back(connectors);
    n.plug_kw.push_back(kw);
    n.plug_points.push_back(count);
  };
  const float max_kw = static_cast<float>(in.max_kw);
  for (const ChargePointInput& p : in.plugs) {
    const uint32_t count = std::min(p.count, in.points - typed);
    add(p.connectors, std::min(static_cast<float>(p.kw), max_kw), count);
    typed += count;
  }
  add(kAnyConnector, max_kw, in.points - typed);
  n.station_first_plug.push_back(static_cast<uint32_t>(n.plug_connectors.size()));
}

}  // namespace

namespace {

// Interleaved bits of quantised lat/lon: numbering nodes along a Z-curve keeps neighbours close
// in memory, which every search over the CSR arrays profits from.
uint64_t MortonKey(LatLon p) {
  auto quantise = [](double v, double lo, double span) {
    return static_cast<uint32_t>(std::clamp((v - lo) / span, 0.0, 1.0) * 4294967295.0);
  };
  const uint32_t x = quantise(p.lon, -180, 360), y = quantise(p.lat, -90, 180);
  uint64_t key = 0;
  for (int bit = 31; bit >= 0; --bit) {
    key = (key << 2) | (uint64_t{(y >> bit) & 1u} << 1) | ((x >> bit) & 1u);
  }
  return key;
}

RoadNetwork Finalize(const internal::WorkGraph& g, const std::vector<StationInput>& stations,
                     const internal::AttachResult& attached, const Profile& profile, const EnergyModel& energy) {
  constexpr uint32_t kNone = ~uint32_t{0};
  std::vector<uint32_t> used;
  {
    std::vector<uint8_t> is_used(g.coords.size(), 0);
    for (const internal::WorkArc& a : g.arcs) is_used[a.tail] = is_used[a.head] = 1;
    for (uint32_t v = 0; v < g.coords.size(); ++v) {
      if (is_used[v]) used.push_back(v);
    }
  }
  std::vector<uint64_t> key(g.coords.size(), 0);
  for (uint32_t v : used) key[v] = MortonKey(g.coords[v]);
  std::stable_sort(used.begin(), used.end(), [&](uint32_t a, uint32_t b) { return key[a] < key[b]; });
  std::vector<uint32_t> new_id(g.coords.size(), kNone);
  for (uint32_t i = 0; i < used.size(); ++i) new_id[used[i]] = i;

  std::vector<uint32_t> order(g.arcs.size());
  std::iota(order.begin(), order.end(), 0u);
  std::stable_sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) {
    return std::pair(new_id[g.arcs[a].tail], new_id[g.arcs[a].head]) <
           std::pair(new_id[g.arcs[b].tail], new_id[g.arcs[b].head]);
  });

  RoadNetwork n;
  const uint32_t node_count = static_cast<uint32_t>(used.size());
  n.node_coord.reserve(node_count);
  for (uint32_t v : used) n.node_coord.push_back(ToFixed(g.coords[v]));
  n.first_out.assign(node_count + 1, 0);
  n.first_alternative.push_back(0);
  n.first_geometry.push_back(0);
  for (uint32_t i : order) {
    const internal::WorkArc& a = g.arcs[i];
    ++n.first_out[new_id[a.tail] + 1];
    n.head.push_back(new_id[a.head]);
    n.length_m.push_back(static_cast<float>(a.length_m));
    n.speed_kmh.push_back(a.speed_kmh);
    n.road_class.push_back(a.road_class);
    // Alternatives are kept only while each is slower and strictly more economic than the last,
    // so that every alternative is Pareto-optimal on its own arc.
    const std::vector<double> speeds = SpeedAlternatives(profile, a.road_class, a.speed_kmh);
    for (size_t k = 0; k < speeds.size(); ++k) {
      const TimeMs t = ArcTimeMs(a.length_m, speeds[k]);
      const EnergyMwh e = ArcEnergyMwh(a.length_m, speeds[k], energy);
      if (k > 0 && (t <= n.alternative_time_ms.back() || e >= n.alternative_energy_mwh.back())) continue;
      n.alternative_speed_kmh.push_back(static_cast<float>(speeds[k]));
      n.alternative_time_ms.push_back(t);
      n.alternative_energy_mwh.push_back(e);
    }
    n.time_ms.push_back(n.alternative_time_ms[n.first_alternative.back()]);
    n.energy_mwh.push_back(n.alternative_energy_mwh[n.first_alternative.back()]);
    n.first_alternative.push_back(static_cast<uint32_t>(n.alternative_time_ms.size()));
    for (uint32_t k = 0; k < a.geometry_count; ++k) {
      n.geometry.push_back(ToFixed(g.coords[g.geometry[a.geometry_first + k]]));
    }
    n.first_geometry.push_back(static_cast<uint32_t>(n.geometry.size()));
  }
  std::partial_sum(n.first_out.begin(), n.first_out.end(), n.first_out.begin());

  for (const internal::AttachedStation& s : attached.attached) {
    const StationInput& in = stations[s.input_index];
    n.station_node.push_back(new_id[s.node]);
    n.station_coord.push_back(ToFixed(in.position));
    n.station_points.push_back(in.points);
    n.station_max_kw.push_back(static_cast<float>(in.max_kw));
    n.station_snap_m.push_back(static_cast<float>(s.snap_m));
    n.station_source_id.Add(in.source_id);
    n.station_name.Add(in.name);
    n.station_operator.Add(in.operator_name);
    AddPlugGroups(in, n);
  }
  return n;
}

}  // namespace

namespace {

// At least 1, at most the type's largest value: an arc of thousands of km at walking pace (49
// days) does not fit 32 bits, and converting a double beyond the range is undefined (found by
// fuzz_graphml_import). NaN counts as the largest.
template <typename T>
T Saturated(double x) {
  constexpr double kMax = static_cast<double>(std::numeric_limits<T>::max());
  return static_cast<T>(x >= 1.0 ? std::min(std::round(x), kMax) : x < 1.0 ? 1.0 : kMax);
}

}  // namespace

TimeMs ArcTimeMs(double length_m, double speed_kmh) { return Saturated<TimeMs>(length_m * 3600.0 / speed_kmh); }

EnergyMwh ArcEnergyMwh(double length_m, double speed_kmh, const EnergyModel& energy) {
  return Saturated<EnergyMwh>(length_m / 1000.0 * energy.KwhPerKm(speed_kmh) * 1e6);
}

absl::StatusOr<RoadNetwork> BuildNetwork(const RoadInput& input, const std::vector<StationInput>& stations,
                                         const Profile& profile, const EnergyModel& energy,
                                         const NetworkBuildOptions& options, NetworkBuildStats* stats,
                                         const ProgressCallback& progress) {
  NetworkBuildStats local;
  NetworkBuildStats& st = stats != nullptr ? *stats : local;
  for (const RoadInput::Way& w : input.ways) {
    if (!std::isfinite(w.speed_kmh) || w.speed_kmh <= 0) {
      return absl::InvalidArgumentError(
          absl::StrCat("a way of class ", RoadClassName(w.road_class), " has speed ", w.speed_kmh, " km/h"));
    }
  }
  if (!std::isfinite(options.max_snap_km) || options.max_snap_km < 0) {
    return absl::InvalidArgumentError(absl::StrCat("max snap distance ", options.max_snap_km, " km"));
  }
  Report(progress, "segments", 0);
  internal::WorkGraph g = internal::MakeSegments(input);
  st.input_nodes = static_cast<int64_t>(input.node_coords.size());
  st.input_arcs = static_cast<int64_t>(g.arcs.size());
  if (g.arcs.empty()) return absl::InvalidArgumentError("no road segments after filtering");
  Report(progress, "segments", 1);

  Report(progress, "strongly connected components", 0);
  uint32_t kept = 0;
  st.components = internal::KeepLargestScc(&g, &kept);
  st.scc_nodes = kept;
  st.scc_arcs = static_cast<int64_t>(g.arcs.size());
  if (g.arcs.empty())
    return absl::InvalidArgumentError("no strongly connected road network (all roads one-way dead ends?)");
  Report(progress, "strongly connected components", 1);

  Report(progress, "chain compression", 0);
  internal::CompressChains(&g);
  st.compressed_arcs = static_cast<int64_t>(g.arcs.size());
  {
    std::vector<uint8_t> seen(g.coords.size(), 0);
    for (const internal::WorkArc& a : g.arcs) seen[a.tail] = seen[a.head] = 1;
    st.compressed_nodes = std::count(seen.begin(), seen.end(), 1);
  }
  Report(progress, "chain compression", 1);

  Report(progress, "station attachment", 0);
  st.stations_read = static_cast<int64_t>(stations.size());
  internal::AttachResult attached = internal::AttachStations(
      stations, options.max_snap_km * 1000.0, profile.station_detour_factor, profile.station_access_speed_kmh, &g);
  st.stations_attached = static_cast<int64_t>(attached.attached.size());
  st.stations_left_out = attached.left_out;
  st.left_out_examples = attached.left_out_examples;
  Report(progress, "station attachment", 1);

  Report(progress, "network arrays", 0);
  RoadNetwork network = Finalize(g, stations, attached, profile, energy);
  Report(progress, "network arrays", 1);
  return network;
}

}  // namespace evr
