#include "router/storage/network_io.h"

namespace evr {
namespace {

// One table of (section name, member) pairs drives both writing and reading, so the two
// cannot drift apart.
template <typename Fn>
void ForEachArray(Fn&& fn, auto& network) {
  fn("network.first_out", network.first_out);
  fn("network.node_coord", network.node_coord);
  fn("network.head", network.head);
  fn("network.length_m", network.length_m);
  fn("network.speed_kmh", network.speed_kmh);
  fn("network.road_class", network.road_class);
  fn("network.time_ms", network.time_ms);
  fn("network.energy_mwh", network.energy_mwh);
  fn("network.first_alternative", network.first_alternative);
  fn("network.alternative_speed", network.alternative_speed_kmh);
  fn("network.alternative_time_ms", network.alternative_time_ms);
  fn("network.alternative_energy", network.alternative_energy_mwh);
  fn("network.first_geometry", network.first_geometry);
  fn("network.geometry", network.geometry);
  fn("station.node", network.station_node);
  fn("station.coord", network.station_coord);
  fn("station.points", network.station_points);
  fn("station.max_kw", network.station_max_kw);
  fn("station.snap_m", network.station_snap_m);
  fn("station.source_id.offsets", network.station_source_id.offsets);
  fn("station.source_id.chars", network.station_source_id.chars);
  fn("station.name.offsets", network.station_name.offsets);
  fn("station.name.chars", network.station_name.chars);
  fn("station.operator.offsets", network.station_operator.offsets);
  fn("station.operator.chars", network.station_operator.chars);
}

// Written since issue #18 "Plugs"; a data set without them still loads (every point then takes
// any connector at the station's power), so the format version stays.
template <typename Fn>
void ForEachPlugArray(Fn&& fn, auto& network) {
  fn("station.first_plug", network.station_first_plug);
  fn("station.plug_connectors", network.plug_connectors);
  fn("station.plug_points", network.plug_points);
  fn("station.plug_kw", network.plug_kw);
}

}  // namespace

void AddNetworkSections(const RoadNetwork& network, DataSetWriter* writer) {
  AddSections(
      writer, "", [](auto&& fn, const auto& d) { ForEachArray(fn, d); }, network);
  if (!network.station_first_plug.empty()) {
    AddSections(
        writer, "", [](auto&& fn, const auto& d) { ForEachPlugArray(fn, d); }, network);
  }
}

absl::StatusOr<RoadNetworkView> NetworkFromDataSet(const DataSet& dataset) {
  RoadNetworkView view;
  const auto for_each = [](auto&& fn, auto& v) { ForEachArray(fn, v); };
  if (absl::Status status = GetSections(dataset, "", for_each, &view); !status.ok()) {
    return status;
  }
  if (dataset.Has("station.first_plug")) {
    const auto for_each_plug = [](auto&& fn, auto& v) { ForEachPlugArray(fn, v); };
    if (absl::Status status = GetSections(dataset, "", for_each_plug, &view); !status.ok()) return status;
  }
  if (std::string problem = CheckNetwork(view); !problem.empty()) {
    return absl::DataLossError(absl::StrCat("data set network is inconsistent: ", problem));
  }
  return view;
}

}  // namespace evr
