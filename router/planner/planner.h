#ifndef EVROUTE_ROUTER_PLANNER_PLANNER_H_
#define EVROUTE_ROUTER_PLANNER_PLANNER_H_

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/statusor.h"
#include "router/base/interrupt.h"
#include "router/model/charging_model.h"
#include "router/model/vehicle.h"
#include "router/planner/planner_open_list.h"
#include "router/planner/station_distances.h"
#include "router/search/contraction_hierarchy.h"
#include "router/search/pareto_router.h"
#include "router/search/routing_data.h"

namespace evr {

// One question to a waiting-time oracle: the expected wait at `station` for a car arriving at
// `arrival_s` (seconds, the same clock as PlanRequest::departure_s).
struct WaitQuery {
  uint32_t station = 0;
  double arrival_s = 0;
};

// Expected waiting time at stations (e.g. from the CSDB's forecasts). Asked in batches so that a
// remote implementation pays one round trip per planner step, not one per candidate.
class WaitingOracle {
 public:
  virtual ~WaitingOracle() = default;
  // Writes one waiting time in seconds (>= 0) per query into `wait_s` (same size as `queries`).
  virtual void ExpectedWait(std::span<const WaitQuery> queries, std::span<double> wait_s) const = 0;
  // How many lazy edges the planner should evaluate per call. A remote oracle pays a round trip
  // per call, so fewer, larger batches win even though some evaluated edges turn out unneeded.
  virtual size_t PreferredBatch() const { return 1; }
  // Whether a single question costs no more than a local lookup (no round trip): the planner then
  // asks for the wait of a leg's route while its search is still running, to stop that search
  // short of routes too slow to matter (docs/planner.md "How it plans").
  virtual bool AnswersLocally() const { return false; }
};

// No queues anywhere: for planning without a station database.
class ZeroOracle final : public WaitingOracle {
 public:
  void ExpectedWait(std::span<const WaitQuery> queries, std::span<double> wait_s) const override;
  bool AnswersLocally() const override { return true; }
};

enum class Strategy {
  kAdaptive,    // the paper's: charge while the next station is slower, best route per edge
  kMinCharge,   // charge just enough for the next stop
  kCharge80,    // charge to SOC 0.8 (more if the next stop needs it)
  kFullCharge,  // charge to Vehicle::end_soc
  kFastest,     // always the fastest feasible route of each edge (adaptive charging)
  kEconomic,    // always the most economic route of each edge (adaptive charging)
};
// "adaptive", "min-charge", "charge-80", "full-charge", "fastest", "economic".
const char* StrategyName(Strategy strategy);

// An intermediate waypoint of a trip (issue #18 item 1): visited in order, with a dwell there.
struct Via {
  uint32_t node = 0;  // network node; for a station, ignored (the station's node is used)
  // The via is this station: the plan may charge there, after the dwell.
  std::optional<uint32_t> station;
  double dwell_s = 0;  // seconds spent there before driving on; finite, >= 0
};

struct PlanRequest {
  uint32_t origin = 0;       // network node
  uint32_t destination = 0;  // network node
  double departure_s = 0;
  Vehicle vehicle;
  Strategy strategy = Strategy::kAdaptive;
  bool with_paths = false;  // fill PlanLeg::steps
  // The paper's lazy evaluation: edges first get a cheap estimate (least time, least energy), the
  // exact Pareto evaluation runs only when the estimate reaches the top of the open list.
  bool lazy = true;
  // With lazy evaluation and an oracle that takes one edge per call (PreferredBatch() == 1),
  // estimates first enter the open list as lower bounds that skip the charging model and the
  // oracle, and are weighed only if they reach the top; most never do. The plans are the same
  // either way (tested); false weighs every estimate when it is made.
  bool defer_estimates = true;
  // The vehicle stands at this station (a re-plan on arrival, route update level 2): the plan may
  // charge there first, after the oracle's wait for `departure_s`, or drive on without stopping.
  // `origin` is then ignored and the station's node used.
  std::optional<uint32_t> origin_station;
  // Stations the plan must not use (e.g. below a minimum power); empty: all may be used, else one
  // flag per station.
  std::vector<bool> station_excluded;
  // Seconds added to every charging stop (plugging in, payment), after the wait and before the
  // charge. Finite and >= 0; 0 (default): none.
  double stop_overhead_s = 0;
  // Intermediate waypoints, visited in this order (docs/planner.md "Vias"); empty: none.
  std::vector<Via> vias;
  // Up to this many further plans whose charging stations differ (Plan::alternatives); 0: none.
  uint32_t alternatives = 0;
  // Polled during the search; when it reports a stop, PlanTrip returns its status.
  const Interrupt* interrupt = nullptr;
};

// One drive between two consecutive points of the plan (origin, stops, destination).
struct PlanLeg {
  uint32_t from_node = 0;
  uint32_t to_node = 0;
  Cost cost;                    // of the chosen Pareto route
  uint32_t level = 0;           // its speed level
  std::vector<PathStep> steps;  // only with PlanRequest::with_paths
  double departure_s = 0;
  double arrival_s = 0;
  double soc_start = 0;
  double soc_end = 0;
};

struct PlanStop {
  static constexpr uint32_t kNoStation = ~uint32_t{0};
  uint32_t station = 0;  // kNoStation: a via that is not a station
  double arrival_s = 0;
  double wait_s = 0;  // expected, from the oracle
  double soc_in = 0;
  double soc_out = 0;
  double charge_s = 0;
  double overhead_s = 0;   // PlanRequest::stop_overhead_s when it charges
  double dwell_s = 0;      // at a via: its dwell, before any wait and charge
  int32_t via = -1;        // the index into PlanRequest::vias this stop is; -1: a charging stop
  double departure_s = 0;  // arrival + dwell + wait + overhead + charge
  double power_kw = 0;     // the station's power for this vehicle (its best fitting point's)
};

struct PlanStats {
  uint64_t expanded = 0;           // A* nodes taken from the open list
  uint64_t pareto_queries = 0;     // Pareto route sets computed
  uint64_t exact_evaluations = 0;  // edges weighed on their Pareto sets
  uint64_t cut_evaluations = 0;    // of those, searches a found route's label stopped early
  uint64_t routes_considered = 0;  // weighed with the charging model
  uint64_t oracle_queries = 0;     // single (station, time) questions asked
  uint64_t oracle_batches = 0;
};

enum class PlanStatus { kOk, kUnreachable };

struct Plan {
  PlanStatus status = PlanStatus::kUnreachable;
  std::string reason;  // why unreachable; empty when ok
  std::vector<PlanLeg> legs;
  // stops[i] lies between legs[i] and legs[i + 1]. A plan that charges first at its origin
  // station starts with an empty leg (from_node == to_node, zero cost).
  std::vector<PlanStop> stops;
  double driving_s = 0;
  double waiting_s = 0;
  double charging_s = 0;
  double overhead_s = 0;  // the stops' PlanRequest::stop_overhead_s
  double dwell_s = 0;     // the vias' dwells
  double total_s = 0;     // arrival - departure
  double arrival_s = 0;
  PlanStats stats;
  // With PlanRequest::alternatives: further ok plans, sorted by total_s, no two of them (nor one
  // and this plan) charging at the same set of stations (docs/planner.md "Alternatives").
  std::vector<Plan> alternatives;
};

// The charging-route planner (paper section "Adaptive Charging and Routing Strategy"). One object
// per thread: it owns query objects over the shared, immutable RoutingData.
class Planner {
 public:
  // `distances`: the station matrix shared by all planners of a server; nullptr builds one of its
  // own (or searches, for data sets with more than StationDistances::kMaxStations stations).
  explicit Planner(const RoutingData& data, std::shared_ptr<const StationDistances> distances = nullptr);

  // InvalidArgument for unknown nodes or stations or an invalid vehicle; the interrupt's status
  // when it stopped the search; otherwise a plan, which may be kUnreachable with a reason. The
  // search is bounded: each station is expanded at most once.
  absl::StatusOr<Plan> PlanTrip(const PlanRequest& request, const WaitingOracle& oracle);

  // The search for legs out of the origin and into the destination where no precomputed set
  // holds them (ParetoRouter::NodePairSearch; by default the data set's kind decides). For tests
  // that want BOA* on networks too small to keep a core.
  void set_node_pair_search(ParetoRouter::NodePairSearch search) { router_.set_node_pair_search(search); }
  // Whether a leg's search stops where its routes can no longer improve the head's label
  // (docs/planner.md "A leg's search stops at its best label"; default on). Off: every leg's set
  // up to the limits alone, for tests that check the cut changes no plan.
  void set_cut_leg_searches(bool cut) { cut_leg_searches_ = cut; }

 private:
  // One PlanTrip's search state and steps (router/planner/plan_search.h).
  class PlanSearch;

  // A trip with vias: one plan per part, chained (router/planner/plan_vias.cc).
  absl::StatusOr<Plan> PlanWithVias(const PlanRequest& request, const WaitingOracle& oracle);
  absl::Status CheckVias(const PlanRequest& request) const;
  // Fills best->alternatives by planning again with stations of earlier plans excluded
  // (router/planner/plan_alternatives.cc).
  absl::Status AddAlternatives(const PlanRequest& request, const WaitingOracle& oracle, Plan* best);

  // Least time or least energy (over all alternatives, so a lower bound for every level) from
  // `source` to every node, by Dijkstra. Stops once the distance exceeds `bound` or once
  // `targets_left` of the nodes flagged in `is_target` are settled. Results in dist_ (kInfDistance
  // for nodes not settled).
  void Search(uint32_t source, bool energy, uint64_t bound, const std::vector<bool>& is_target, uint32_t targets_left);

  const RoutingData& data_;
  ParetoRouter router_;
  bool cut_leg_searches_ = true;
  std::vector<uint64_t> dist_;
  std::vector<uint32_t> touched_;
  std::vector<uint64_t> arc_time_, arc_energy_;  // least over the arc's alternatives
  ContractionHierarchyQuery ch_time_;
  ContractionHierarchyQuery ch_energy_;
  std::vector<uint32_t> station_nodes_;
  std::shared_ptr<const StationDistances> distances_;
  // Reused between plans.
  PlannerOpenList open_;
  std::vector<uint64_t> least_energy_, least_time_;  // per station, of one expansion
  std::vector<ChargingCurve> curves_;                // per distinct station power
  std::vector<double> distinct_kw_;                  // station powers, sorted, each once
  std::vector<uint32_t> station_kw_index_;           // station -> index into distinct_kw_
  // The same for a vehicle that does not take every point at its power (Vehicle::TakesEveryPoint),
  // made per plan: its power at each station (negative: no point fits, not a stop).
  std::vector<float> vehicle_kw_;
  std::vector<double> vehicle_distinct_kw_;
  std::vector<uint32_t> vehicle_kw_index_;
};

// The power (kW, before the car's max_charge_kw) `vehicle` charges at station `s`: that of its
// best fitting charge point under its AC/DC caps (Vehicle::PointKw); negative when none fits.
double VehicleStationKw(const RoadNetworkView& network, uint32_t s, const Vehicle& vehicle);

// Each power's index into `distinct` (sorted, each once, a NaN entry last for NaN or negative
// powers: those cannot charge), as the planner keeps them to share charging curves.
void IndexStationPowers(std::span<const float> kw, std::vector<double>* distinct, std::vector<uint32_t>* index);

}  // namespace evr

#endif  // EVROUTE_ROUTER_PLANNER_PLANNER_H_
