#ifndef EVROUTE_SERVER_ROUTER_RANGE_H_
#define EVROUTE_SERVER_ROUTER_RANGE_H_

// ComputeReachableRange (issue #18) between proto and core: the request's own range checks and
// the response from the core's result. The search is router/planner/reachable_range.h.
#include <cstdint>

#include "absl/status/status.h"
#include "proto/router.pb.h"
#include "router/network/road_network.h"
#include "router/planner/reachable_range.h"

namespace evr::server {

namespace routerpb = ::evr::router::v1;

// include_nodes returns at most this many nodes (3 numbers each, about 1.5 MB), so that an answer
// stays well inside gRPC's default 4 MB message limit.
inline constexpr uint32_t kMaxRangeNodes = 100'000;

// INVALID_ARGUMENT naming the field: max_charging_stops above kMaxRangeStops, outline_sectors
// neither 0 nor in [kMinOutlineSectors, kMaxOutlineSectors]. The vehicle, the filter and the
// origin are checked as PlanChargingRoute checks them.
absl::Status CheckRangeRequest(const routerpb::ComputeReachableRangeRequest& req);

// Counts, outline and (as asked) the nodes of `range`, searched from `origin`.
void FillRangeResponse(const RoadNetworkView& network, const RangeResult& range, uint32_t origin,
                       const routerpb::ComputeReachableRangeRequest& req,
                       routerpb::ComputeReachableRangeResponse* resp);

}  // namespace evr::server

#endif  // EVROUTE_SERVER_ROUTER_RANGE_H_
