// Trips with vias (issue #18 item 1): the parts between consecutive points (origin, vias,
// destination) are planned one after the other and chained into one plan.
#include <algorithm>
#include <cmath>
#include <iterator>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "router/planner/planner.h"

namespace evr {
namespace {

void AddStats(const PlanStats& part, PlanStats* trip) {
  trip->expanded += part.expanded;
  trip->pareto_queries += part.pareto_queries;
  trip->exact_evaluations += part.exact_evaluations;
  trip->routes_considered += part.routes_considered;
  trip->oracle_queries += part.oracle_queries;
  trip->oracle_batches += part.oracle_batches;
}

// A leg that goes nowhere, so that stops[i] stays between legs[i] and legs[i + 1] when a part
// has no legs of its own (a via on the node before it).
PlanLeg EmptyLeg(uint32_t node, double time_s, double soc) {
  PlanLeg leg;
  leg.from_node = leg.to_node = node;
  leg.departure_s = leg.arrival_s = time_s;
  leg.soc_start = leg.soc_end = soc;
  return leg;
}

// Appends the part that starts at `via` (reached at `arrival_s` with `soc`) to the trip: the via
// as a stop, then the part's legs and stops. A part that charges first at a via station (its
// empty first leg and first stop) makes that charge the via's stop.
void AppendAfterVia(const Via& via, int32_t via_index, uint32_t via_node, double arrival_s, double soc,
                    const Plan& part, Plan* trip) {
  if (trip->legs.empty()) trip->legs.push_back(EmptyLeg(via_node, arrival_s, soc));
  const bool charges_first = via.station.has_value() && !part.stops.empty() && !part.legs.empty() &&
                             part.stops[0].station == *via.station && part.legs[0].from_node == part.legs[0].to_node;
  size_t first_leg = 0, first_stop = 0;
  PlanStop stop;
  if (charges_first) {
    stop = part.stops[0];  // departs at arrival + dwell + wait + overhead + charge
    first_leg = first_stop = 1;
  } else {
    stop.station = via.station.value_or(PlanStop::kNoStation);
    stop.soc_in = stop.soc_out = soc;
    stop.departure_s = arrival_s + via.dwell_s;
  }
  stop.arrival_s = arrival_s;
  stop.dwell_s = via.dwell_s;
  stop.via = via_index;
  trip->stops.push_back(stop);
  trip->legs.insert(trip->legs.end(), part.legs.begin() + static_cast<std::ptrdiff_t>(first_leg), part.legs.end());
  trip->stops.insert(trip->stops.end(), part.stops.begin() + static_cast<std::ptrdiff_t>(first_stop), part.stops.end());
  if (trip->legs.size() == trip->stops.size()) trip->legs.push_back(EmptyLeg(via_node, stop.departure_s, soc));
}

}  // namespace

absl::Status Planner::CheckVias(const PlanRequest& request) const {
  const uint32_t node_count = data_.network.node_count(), station_count = data_.network.station_count();
  for (size_t i = 0; i < request.vias.size(); ++i) {
    const Via& v = request.vias[i];
    if (v.station.has_value() && *v.station >= station_count) {
      return absl::InvalidArgumentError(absl::StrCat("plan: via ", i, ": station ", *v.station,
                                                     " does not exist (the data set has ", station_count, ")"));
    }
    if (!v.station.has_value() && v.node >= node_count) {
      return absl::InvalidArgumentError(
          absl::StrCat("plan: via ", i, ": node ", v.node, " is not a node (the network has ", node_count, ")"));
    }
    if (!std::isfinite(v.dwell_s) || v.dwell_s < 0) {
      return absl::InvalidArgumentError(
          absl::StrCat("plan: via ", i, ": dwell_s must be a finite number >= 0 (seconds), got ", v.dwell_s));
    }
  }
  return absl::OkStatus();
}

// Each part is planned on its own, from the time and SOC the previous one arrives with (plus the
// via's dwell), so the trip is the chain of the parts' plans: a part does not know the next one
// and may arrive at a via with little charge left (then the next part charges early, and if it
// cannot, the previous part is planned again to arrive with more; see kRaisedFloors). A via that
// is a station starts its part there as PlanRequest::origin_station, so the part may charge
// there first. Arriving at a via station counts as arriving at a charger
// (min_charger_arrival_soc); min_arrival_soc holds at the destination only.
absl::StatusOr<Plan> Planner::PlanWithVias(const PlanRequest& request, const WaitingOracle& oracle) {
  if (absl::Status s = CheckVias(request); !s.ok()) return s;
  const auto node_of = [&](const Via& v) { return v.station.has_value() ? station_nodes_[*v.station] : v.node; };
  Plan trip;
  trip.status = PlanStatus::kOk;
  PlanRequest part_req = request;
  part_req.vias.clear();
  part_req.alternatives = 0;  // of the whole trip, not of a part
  double arrival_s = request.departure_s, soc = request.vehicle.initial_soc;
  const size_t n = request.vias.size();
  // A part that cannot go on from where the previous one arrived makes that one plan again to
  // arrive with more: its min_arrival_soc raised to these, one step per failure, at most three
  // steps per part (so at most 3 (n + 1) re-plans).
  constexpr double kRaisedFloors[] = {0.25, 0.5, 0.75};
  struct Snapshot {
    Plan trip;
    double arrival_s, soc;
  };
  std::vector<Snapshot> before(n + 1);
  std::vector<size_t> raised(n + 1, 0);
  for (size_t k = 0; k <= n;) {
    before[k] = {trip, arrival_s, soc};
    part_req.origin = k == 0 ? request.origin : node_of(request.vias[k - 1]);
    part_req.origin_station = k == 0 ? request.origin_station : request.vias[k - 1].station;
    part_req.departure_s = k == 0 ? request.departure_s : arrival_s + request.vias[k - 1].dwell_s;
    // Rounding must not push a carried SOC out of [0, 1], which the vehicle's check refuses.
    part_req.vehicle.initial_soc = std::clamp(soc, 0.0, 1.0);
    const bool last = k == n;
    part_req.destination = last ? request.destination : node_of(request.vias[k]);
    double floor = last                                  ? request.vehicle.min_arrival_soc
                   : request.vias[k].station.has_value() ? request.vehicle.min_charger_arrival_soc
                                                         : 0.0;
    if (raised[k] > 0) floor = std::max(floor, kRaisedFloors[raised[k] - 1]);
    part_req.vehicle.min_arrival_soc = floor;
    absl::StatusOr<Plan> part = PlanTrip(part_req, oracle);
    if (!part.ok()) return part.status();
    AddStats(part->stats, &trip.stats);
    if (part->status != PlanStatus::kOk) {
      if (k > 0 && raised[k - 1] < std::size(kRaisedFloors)) {
        ++raised[k - 1];
        const PlanStats stats = trip.stats;
        trip = before[k - 1].trip;
        trip.stats = stats;
        arrival_s = before[k - 1].arrival_s;
        soc = before[k - 1].soc;
        --k;
        continue;
      }
      Plan failed;
      failed.stats = trip.stats;
      failed.reason = absl::StrCat(k == 0 ? "origin" : absl::StrCat("via ", k - 1), " -> ",
                                   last ? "destination" : absl::StrCat("via ", k), ": ", part->reason);
      return failed;
    }
    if (k == 0) {
      trip.legs = part->legs;
      trip.stops = part->stops;
    } else {
      AppendAfterVia(request.vias[k - 1], static_cast<int32_t>(k - 1), part_req.origin, arrival_s, soc, *part, &trip);
      trip.dwell_s += request.vias[k - 1].dwell_s;
    }
    trip.driving_s += part->driving_s;
    trip.waiting_s += part->waiting_s;
    trip.charging_s += part->charging_s;
    trip.overhead_s += part->overhead_s;
    arrival_s = part->legs.empty() ? part_req.departure_s : part->arrival_s;
    if (!part->legs.empty()) soc = part->legs.back().soc_end;
    ++k;
  }
  trip.arrival_s = arrival_s;
  trip.total_s = arrival_s - request.departure_s;
  return trip;
}

}  // namespace evr
