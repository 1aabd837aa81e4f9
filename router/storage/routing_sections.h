#ifndef EVROUTE_ROUTER_STORAGE_ROUTING_SECTIONS_H_
#define EVROUTE_ROUTER_STORAGE_ROUTING_SECTIONS_H_

#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "router/network/road_network.h"
#include "router/search/contraction_hierarchy.h"
#include "router/search/pareto_ch.h"
#include "router/search/routing_data.h"
#include "router/search/station_pairs.h"
#include "router/search/station_table.h"
#include "router/search/station_trees.h"
#include "router/storage/dataset.h"

namespace evr {

// The routing sections of a data set. Each reader checks sizes and indices and answers DataLoss
// with the section's name on the first problem; the views point into the mapped file.
void AddChSections(const ChData& ch, absl::string_view prefix, DataSetWriter* writer);
absl::StatusOr<ChView> ChFromDataSet(const DataSet& dataset, absl::string_view prefix);
// Sizes and indices consistent; the first problem as a message, or empty.
std::string CheckCh(const ChView& ch);

void AddParetoChSections(const ParetoChData& ch, absl::string_view prefix, DataSetWriter* writer);
absl::StatusOr<ParetoChView> ParetoChFromDataSet(const DataSet& dataset, absl::string_view prefix);
std::string CheckParetoCh(const ParetoChView& ch);

void AddStationTreesSections(const StationTreesData& trees, absl::string_view prefix, DataSetWriter* writer);
absl::StatusOr<StationTreesView> StationTreesFromDataSet(const DataSet& dataset, absl::string_view prefix);

void AddStationTableSections(const StationTableData& table, DataSetWriter* writer);
// Checks offsets, targets (below `station_count`, sorted per row) and sizes, as for the pairs.
absl::StatusOr<StationTableView> StationTableFromDataSet(const DataSet& dataset, uint32_t station_count);

void AddStationPairsSections(const StationPairsData& pairs, DataSetWriter* writer);
// Checks offsets, targets (below `station_count`, sorted per row) and sizes.
absl::StatusOr<StationPairsView> StationPairsFromDataSet(const DataSet& dataset, uint32_t station_count);

// Indices that only the network or the Pareto CH can check: a Pareto CH's original arcs and
// alternatives; every tree's offsets, node ranks, parents and CH arcs. The first problem, or empty.
std::string CheckParetoChAgainstNetwork(const ParetoChView& ch, const RoadNetworkView& network);
std::string CheckStationTrees(const StationTreesView& trees, const ParetoChView& ch);

// The network and every routing section of `dataset`, as views into it.
absl::StatusOr<RoutingData> LoadRoutingData(const DataSet& dataset);

}  // namespace evr

#endif  // EVROUTE_ROUTER_STORAGE_ROUTING_SECTIONS_H_
