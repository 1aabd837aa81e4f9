#ifndef EVROUTE_ROUTER_EXPORT_NETWORK_EXPORT_H_
#define EVROUTE_ROUTER_EXPORT_NETWORK_EXPORT_H_

#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "router/base/progress.h"
#include "router/network/road_network.h"
#include "router/storage/dataset.h"

namespace evr {

// Exports of a prepared network for other tools: the DIMACS 9th Implementation Challenge
// formats (routing research codes) and GeoJSON (QGIS, browsers). Nothing here changes the
// network; the writers only format it.

// Where the network comes from; stated in every file's header so that an export can be traced
// back to the data set (and its inputs) it was made from.
struct ExportSource {
  std::string name;                 // the data set file, as given
  uint64_t fingerprint = 0;         // DataSet::fingerprint(): inputs, profile and options
  std::string profile;              // profile name, or empty when unknown
  std::vector<std::string> inputs;  // "roads: FILE (xxh3 HASH)", one per input file
};

// The source description of an opened data set (its fingerprint, and the profile and inputs
// recorded in its "profile" and "meta" sections); `name` is how the caller named the file.
ExportSource ExportSourceOf(const DataSet& dataset, const std::string& name);

// DIMACS weights are integers in coarser units than the data set's ms and mWh. Both roundings
// keep every arc weight >= 1, because several DIMACS codes assume positive arc weights.
inline constexpr uint32_t kDimacsTimeUnitMs = 100;  // tenths of a second, as the challenge's -t graphs

// Milliseconds to tenths of a second, rounded to nearest (halves up), at least 1.
uint32_t DimacsTime(TimeMs time_ms);
// Milliwatt-hours to watt-hours, rounded up, at least 1.
uint32_t DimacsEnergyWh(EnergyMwh energy_mwh);
// 1e-7 degrees (the data set's unit) to the challenge's micro-degrees, rounded to nearest
// (halves away from zero).
int32_t MicroDegrees(int32_t fixed_1e7);

// The five files of a DIMACS export, all named after one prefix.
struct DimacsPaths {
  std::string coordinates;   // PREFIX.co
  std::string time_graph;    // PREFIX-t.gr
  std::string energy_graph;  // PREFIX-e.gr
  std::string two_cost;      // PREFIX-te.txt
  std::string stations;      // PREFIX-stations.txt
};
DimacsPaths DimacsPathsFor(const std::string& prefix);

// The individual DIMACS files, to any stream. Node ids are the data set's node numbers + 1
// (DIMACS counts from 1); arc lines follow the data set's arc order, one line per (time,
// energy) alternative, the free-flow one first.
void WriteDimacsCoordinates(const RoadNetworkView& network, const ExportSource& source, std::ostream& out);
void WriteDimacsTimeGraph(const RoadNetworkView& network, const ExportSource& source, std::ostream& out);
void WriteDimacsEnergyGraph(const RoadNetworkView& network, const ExportSource& source, std::ostream& out);
// `tail head time_ms energy_mwh` per alternative: the exact data set weights, for bi-objective
// codes that must see the same Pareto sets as our searches.
void WriteDimacsTwoCost(const RoadNetworkView& network, const ExportSource& source, std::ostream& out);
// `station node points kw source_id` per station (station = data set station number + 1).
void WriteDimacsStations(const RoadNetworkView& network, const ExportSource& source, std::ostream& out);

// Writes all five files. Each goes to FILE.tmp first and is renamed when complete, so that no
// reader sees half a file. The error names the file that could not be written.
absl::Status ExportDimacs(const RoadNetworkView& network, const ExportSource& source, const std::string& prefix,
                          const ProgressCallback& progress = {});

// RFC 7946 GeoJSON: one FeatureCollection with a LineString per arc (tail, geometry, head; lon/lat
// order) and a Point per station. Ids are the data set's (from 0), as in the router and the API.
void WriteGeoJson(const RoadNetworkView& network, const ExportSource& source, std::ostream& out,
                  const ProgressCallback& progress = {});
absl::Status ExportGeoJson(const RoadNetworkView& network, const ExportSource& source, const std::string& path,
                           const ProgressCallback& progress = {});

// A string as a JSON string literal (quotes included). Invalid UTF-8 becomes U+FFFD, because
// JSON text must be UTF-8 and a station name from a mis-encoded source must not spoil the file.
std::string JsonString(absl::string_view s);

}  // namespace evr

#endif  // EVROUTE_ROUTER_EXPORT_NETWORK_EXPORT_H_
