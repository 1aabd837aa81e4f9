#ifndef EVROUTE_ROUTER_STORAGE_NETWORK_IO_H_
#define EVROUTE_ROUTER_STORAGE_NETWORK_IO_H_

#include "absl/status/statusor.h"
#include "router/network/road_network.h"
#include "router/storage/dataset.h"

namespace evr {

// Stores every array of the network as its own section ("network.head", "station.node", ...).
void AddNetworkSections(const RoadNetwork& network, DataSetWriter* writer);

// A view straight into the mapped file (no copy); valid while `dataset` lives. Fails, naming the
// section, when one is missing or the arrays do not fit together.
absl::StatusOr<RoadNetworkView> NetworkFromDataSet(const DataSet& dataset);

}  // namespace evr

#endif  // EVROUTE_ROUTER_STORAGE_NETWORK_IO_H_
