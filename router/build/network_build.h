#ifndef EVROUTE_ROUTER_BUILD_NETWORK_BUILD_H_
#define EVROUTE_ROUTER_BUILD_NETWORK_BUILD_H_

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "router/base/progress.h"
#include "router/import/profile.h"
#include "router/import/road_input.h"
#include "router/model/energy_model.h"
#include "router/network/road_network.h"

namespace evr {

struct NetworkBuildOptions {
  double max_snap_km = 2.0;
};

struct NetworkBuildStats {
  int64_t input_nodes = 0;
  int64_t input_arcs = 0;  // directed segments before anything is dropped
  int64_t components = 0;
  int64_t scc_nodes = 0;
  int64_t scc_arcs = 0;
  int64_t compressed_nodes = 0;  // after chain compression, before stations
  int64_t compressed_arcs = 0;
  int64_t stations_read = 0;
  int64_t stations_attached = 0;
  int64_t stations_left_out = 0;
  std::vector<std::string> left_out_examples;
};

// Import output -> the final network: segments, the largest strongly connected component, chain
// compression, station attachment, CSR with per-arc time and energy (and speed alternatives).
// Fails when nothing routable is left.
absl::StatusOr<RoadNetwork> BuildNetwork(const RoadInput& input, const std::vector<StationInput>& stations,
                                         const Profile& profile, const EnergyModel& energy,
                                         const NetworkBuildOptions& options, NetworkBuildStats* stats,
                                         const ProgressCallback& progress = {});

// Weights of one arc at one speed (>= 1 each, so that no arc is free; beyond 32 bits, or NaN, the
// largest value).
TimeMs ArcTimeMs(double length_m, double speed_kmh);
EnergyMwh ArcEnergyMwh(double length_m, double speed_kmh, const EnergyModel& energy);

}  // namespace evr

#endif  // EVROUTE_ROUTER_BUILD_NETWORK_BUILD_H_
