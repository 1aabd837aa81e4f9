#ifndef EVROUTE_SERVER_ROUTER_PLUGS_H_
#define EVROUTE_SERVER_ROUTER_PLUGS_H_

// Plugs (issue #18) between proto and core: a vehicle's connectors and AC/DC caps, a station's
// charge point groups. Only translation and range checks; the planner decides what fits.
#include "absl/status/status.h"
#include "proto/router.pb.h"
#include "router/model/vehicle.h"
#include "router/network/road_network.h"

namespace evr::server {

namespace routerpb = ::evr::router::v1;

// Sets car->connectors (when the request lists any) and car->max_ac_kw / max_dc_kw (when set);
// INVALID_ARGUMENT naming the field for CONNECTOR_UNSPECIFIED, an unknown value, one listed
// twice, or a cap outside [kMinChargeKw, kMaxChargeKw] (NaN included).
absl::Status ApplyVehiclePlugs(const routerpb::Vehicle& v, Vehicle* car);

// Connector bit <-> proto enum; CONNECTOR_UNSPECIFIED for the empty mask.
routerpb::Connector ToProtoConnector(Connector connector);
// The mask of one proto value, or 0 for CONNECTOR_UNSPECIFIED and unknown values.
ConnectorMask FromProtoConnector(int connector);

// Station s's charge point groups into `out` (StationInfo.plugs).
void FillStationPlugs(const RoadNetworkView& network, uint32_t s, routerpb::StationInfo* out);

}  // namespace evr::server

#endif  // EVROUTE_SERVER_ROUTER_PLUGS_H_
