#ifndef EVROUTE_ROUTER_PLANNER_PLAN_SEARCH_H_
#define EVROUTE_ROUTER_PLANNER_PLAN_SEARCH_H_

#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "router/model/charging_model.h"
#include "router/planner/planner.h"
#include "router/planner/planner_open_list.h"
#include "router/search/pareto_router.h"

namespace evr {

// One PlanTrip: the A* search over origin, stations and destination (internal to the planner;
// see docs/planner.md "How it plans"). It lives for one plan and borrows the Planner's query
// objects and reused buffers. Run() is the search loop; each of its steps is a member below.
//
// The search graph: stations 0..S-1, then the origin (S) and the destination (S + 1).
class Planner::PlanSearch {
 public:
  // `request` is valid (checked by PlanTrip); `model` is the request's vehicle's.
  PlanSearch(Planner& planner, const PlanRequest& request, const WaitingOracle& oracle, const ChargingModel& model);
  PlanSearch(const PlanSearch&) = delete;
  PlanSearch& operator=(const PlanSearch&) = delete;

  // The plan, or the interrupt's status. Once per object.
  absl::StatusOr<Plan> Run();

 private:
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  static constexpr uint32_t kNone = ~uint32_t{0};
  using Kind = PlannerOpenList::Kind;

  struct Label {
    double g = kInf;  // time since departure to here, plus wait and the full-recharge placeholder
    double arrival_s = 0;
    double wait_s = 0;
    double soc_in = 0;
    uint32_t parent = kNone;
    ParetoRoute route;          // parent -> here, without steps
    double parent_soc_out = 0;  // what the parent charged to for this edge
    double parent_charge_s = 0;
    bool settled = false;
  };
  // What expanding (or weighing an edge out of) node u starts from.
  struct Expansion {
    uint32_t u;
    bool at_station;
    double station_kw, soc_in, max_soc, ready_s;
    uint64_t budget;
    uint32_t from_node;
  };
  // One weighed route of an edge, waiting for the oracle's answer in Flush.
  struct Candidate {
    uint32_t from, to;
    ParetoRoute route;
    double g_ready, soc_out, charge_s, arrival_s, soc_at_next;
    bool estimate;
    double limit;  // an estimate counts only below this g: the head's label when it was made
  };
  uint32_t origin() const { return station_count_; }
  uint32_t destination() const { return station_count_ + 1; }
  uint32_t NodeOf(uint32_t g) const;
  // Excluded by the request, or no charge point there fits the vehicle.
  bool Excluded(uint32_t w) const {
    return (!request_.station_excluded.empty() && request_.station_excluded[w]) || station_kw_[w] < 0;
  }
  const ChargingCurve& Curve(uint32_t station) const { return curves_[kw_index_[station]]; }

  // Steps of Run(), in order.
  void ComputeHeuristic();
  absl::StatusOr<bool> TryDirectDrive(Plan* plan);
  void StartLabels();
  void StartAtOriginStation();
  void MakeCurves();
  void WeighBound(const PlannerOpenList::Entry& top);
  absl::Status EvaluateEstimates(const PlannerOpenList::Entry& top);
  absl::Status Expand(uint32_t u);
  std::string UnreachableReason();
  std::string TargetsNote() const;

  // Expanding u: the least energy and time to every station and the destination, then one
  // estimate or exact evaluation per edge in range.
  void LeastCosts(const Expansion& e, uint64_t* dest_energy, uint64_t* dest_time);
  void LeastCostsBySearch(const Expansion& e, uint64_t* dest_energy, uint64_t* dest_time);
  void AdjustLeastCosts(uint64_t* dest_energy, uint64_t* dest_time);
  void AddEdges(const Expansion& e, uint64_t dest_energy, uint64_t dest_time);
  void EvaluateExactly(const Expansion& e, uint32_t w);

  // Weighing edges.
  Expansion ExpansionOf(uint32_t u) const;
  double ChargeTarget(const Expansion& e, uint32_t w, double used) const;
  void Collect(const Expansion& e, uint32_t w, std::span<ParetoRoute> routes, bool estimate, double limit);
  void AddBound(const Expansion& e, uint32_t w, const Cost& bound);
  void AddEstimate(const Expansion& e, uint32_t w, const Cost& bound);
  void Flush();

  // Pareto routes of the edge from -> to within `budget_mwh`; on an interrupt, interrupted_ is set.
  // Energies are the vehicle's (with its consumption extras, if any). With `max_time_ms`, at least
  // its routes of at most that time (see TimeCapMs).
  std::vector<ParetoRoute> EdgeRoutes(uint32_t from, uint32_t to, uint64_t budget_mwh, bool with_paths,
                                      uint64_t max_time_ms = kInfDistance, const TimeCapUpdate& tighten = {});
  // EdgeRoutes for weighing the edge e.u -> w exactly, cut where its routes stop mattering.
  std::vector<ParetoRoute> ExactRoutes(const Expansion& e, uint32_t w);
  double LabelOf(const Expansion& e, uint32_t w, const Cost& cost);
  double LeastExtraS(const Expansion& e, uint32_t w);
  uint64_t LeastEdgeEnergyMwh(const Expansion& e, uint32_t w);
  struct ChargeAndPlaceholder {
    double charge_s = 0, placeholder_s = 0;
  };
  std::optional<ChargeAndPlaceholder> ExtrasOf(const Expansion& e, uint32_t w, double used) const;
  // The longest drive on the edge e.u -> w whose label could still matter, given w's limit.
  uint64_t TimeCapMs(const Expansion& e, uint32_t w, double limit, double extra_s = 0) const;
  // The consumption extras on B(v) routes: each route's energy adjusted, those beyond the budget
  // or now dominated dropped (a Pareto set of (T, E) holds every Pareto route of (T, f E + a T)).
  void AdjustRoutes(std::vector<ParetoRoute>& routes, uint64_t budget_mwh) const;
  // The same on a lower bound of energy and time (kInfDistance stays).
  uint64_t AdjustedBound(uint64_t energy_mwh, uint64_t time_ms) const;
  bool MakeTrees(std::vector<SearchTree>& trees, std::optional<uint64_t>& made_budget, bool forward, uint32_t node,
                 uint64_t budget_mwh);

  // The plan along the labels' parents from the destination's label.
  void Finish(uint32_t dest_label, Plan* plan);
  void AddStopAndLeg(uint32_t from, uint32_t to, Plan* plan);

  Planner& planner_;
  const PlanRequest& request_;
  const WaitingOracle& oracle_;
  const ChargingModel& model_;
  const Vehicle& car_;
  const double cap_;  // battery kWh
  const uint32_t node_count_;
  const uint32_t station_count_;
  const uint32_t origin_node_;
  const bool extras_;  // the vehicle's consumption extras change B(v)'s energies
  // Each station's power for this vehicle (negative: no point fits) and its index into the
  // distinct powers the curves follow: the Planner's own when the vehicle takes every point at
  // its power (Vehicle::TakesEveryPoint), else made for this plan.
  std::span<const float> station_kw_;
  std::span<const uint32_t> kw_index_;
  const std::vector<double>* distinct_kw_;
  PlanStats stats_;
  absl::Status interrupted_;

  std::vector<Label> labels_;
  std::vector<double> heuristic_s_;  // CH driving time to the destination
  // With the station matrix: time and energy from each station (and the origin, last) to the
  // destination, and from the origin to each station (and the destination, last).
  std::vector<uint64_t> to_dest_, origin_time_, origin_energy_, energy_to_dest_;
  // The origin's forward and the destination's backward search trees (per speed level), made on
  // first use: every origin -> station and station -> destination edge combines one of them with
  // the station's precomputed tree. The budget they were made for; none: not made yet (a budget
  // can be 0 mWh: a car at its reserve still reaches stations on its own node).
  std::vector<SearchTree> origin_trees_, destination_trees_;
  std::optional<uint64_t> origin_trees_budget_, destination_trees_budget_;

  // The open list and its batches in the making.
  PlannerOpenList& open_;
  std::vector<PlannerOpenList::Member> pending_, bounds_;
  size_t lazy_batch_ = 1;
  bool defer_ = false;
  uint32_t reached_stations_ = 0;
  double max_soc_anywhere_ = 0;

  // Per expansion or flush, reused.
  std::vector<Candidate> candidates_;
  std::vector<ChargingCurve>& curves_;  // per distinct station power, for this vehicle
  std::vector<WaitQuery> queries_;
  std::vector<double> waits_;
  std::vector<ParetoRoute> exact_routes_;
  std::vector<uint64_t>& least_energy_;  // per station, of one expansion
  std::vector<uint64_t>& least_time_;
  std::vector<bool> no_targets_, is_target_;  // per node, for LeastCostsBySearch
};

}  // namespace evr

#endif  // EVROUTE_ROUTER_PLANNER_PLAN_SEARCH_H_
