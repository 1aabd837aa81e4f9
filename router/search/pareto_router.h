#ifndef EVROUTE_ROUTER_SEARCH_PARETO_ROUTER_H_
#define EVROUTE_ROUTER_SEARCH_PARETO_ROUTER_H_

#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "absl/status/status.h"
#include "router/base/interrupt.h"
#include "router/network/speed_levels.h"
#include "router/search/boa_star.h"
#include "router/search/contraction_hierarchy.h"
#include "router/search/pareto_ch.h"
#include "router/search/routing_data.h"

namespace evr {

// One Pareto-optimal route: its cost, the speed level it is driven at, and (when asked) its steps
// with the base network's alternatives.
struct ParetoRoute {
  Cost cost;
  uint32_t level = 0;
  std::vector<PathStep> steps;
};

// The budget a data set's station -> station sets hold every route within: the station pairs'
// when it has them, else the station trees'; 0 with neither.
uint64_t StationSetsBudget(const RoutingData& data);

// Pareto queries over all speed levels of a data set, merged into one Pareto set sorted by time.
// One object per thread: it holds one query object per level.
class ParetoRouter {
 public:
  explicit ParetoRouter(const RoutingData& data);

  // Between any two nodes: exact sets by BOA* with the CHs' one-to-all bounds, or by the Pareto CH
  // (upward + core searches), as node_pair_search() says; epsilon > 0 always takes the Pareto CH.
  // With `max_time_ms`, at least the set's routes of at most that time (BOA* stops short of the
  // rest; the Pareto CH gives the whole set): for callers that have no use for slower routes.
  // With `tighten`, that cap falls as the routes come in (see TimeCapUpdate): at least the set's
  // routes of at most the last cap it gave.
  std::vector<ParetoRoute> Routes(uint32_t source, uint32_t target, uint64_t energy_budget_mwh = kInfDistance,
                                  double epsilon = 0, bool with_paths = false, uint64_t max_time_ms = kInfDistance,
                                  const TimeCapUpdate& tighten = {});

  // The same set as Routes() (exact) for many queries out of one source, such as a planner's
  // legs from its origin: BOA* runs backward from the target with bounds from the source, whose
  // two one-to-all sweeps are made once per source and kept (so the path of the plan's first leg
  // costs no new sweep either). `max_time_ms` and `tighten` as for Routes().
  std::vector<ParetoRoute> RoutesFromSource(uint32_t source, uint32_t target, uint64_t energy_budget_mwh,
                                            uint64_t max_time_ms = kInfDistance, bool with_paths = false,
                                            const TimeCapUpdate& tighten = {});

  // kAuto: BOA* when a level's Pareto CH kept a core (its searches then spend their time in the
  // core's dense label sets), else the Pareto CH (fully contracted, microseconds).
  enum class NodePairSearch { kAuto, kParetoCh, kBoaStar };
  void set_node_pair_search(NodePairSearch s) { node_pair_search_ = s; }
  bool UsesBoaStar() const;
  // Between two stations, from the precomputed station pairs when the data set has them, else
  // from the stations' trees: every route within the lesser of energy_budget_mwh and
  // station_sets_budget() (the exact Pareto set within that budget). With paths from pairs, each
  // level's paths come from one BOA* search cut at that level's most energy and at `max_time_ms`;
  // with paths and `max_time_ms`, only the routes of at most that time are returned (a caller
  // that wants one route's path passes its time: the search then stays inside that route's box).
  std::vector<ParetoRoute> StationRoutes(uint32_t from_station, uint32_t to_station, bool with_paths = false,
                                         uint64_t energy_budget_mwh = kInfDistance,
                                         uint64_t max_time_ms = kInfDistance);
  // The budget StationRoutes answers within (0: neither pairs nor trees prepared).
  uint64_t station_sets_budget() const { return StationSetsBudget(data_); }

  // For many queries with one end fixed (a planner's origin or destination): that end's search
  // trees, one per speed level, and the routes between them and a station's precomputed trees.
  // The same routes as Routes(), without searching from the fixed end each time.
  std::vector<SearchTree> ForwardTrees(uint32_t source, uint64_t energy_budget_mwh) {
    return EndTrees(source, energy_budget_mwh, true);
  }
  std::vector<SearchTree> BackwardTrees(uint32_t target, uint64_t energy_budget_mwh) {
    return EndTrees(target, energy_budget_mwh, false);
  }
  std::vector<ParetoRoute> RoutesFromTrees(std::span<const SearchTree> forward, uint32_t to_station,
                                           uint64_t energy_budget_mwh) const;
  std::vector<ParetoRoute> RoutesToTrees(uint32_t from_station, std::span<const SearchTree> backward,
                                         uint64_t energy_budget_mwh) const;

  uint32_t level_count() const { return static_cast<uint32_t>(levels_.size()); }

  // Polled inside Routes() and, with paths from the station pairs, StationRoutes() (one BOA* per
  // level); after a stop they return nothing and interrupted() says why (until the next call).
  // Without paths StationRoutes() is a lookup and is never interrupted.
  void set_interrupt(const Interrupt* interrupt);
  const absl::Status& interrupted() const { return interrupted_; }

 private:
  struct TargetBounds {  // see bounds_to_
    uint32_t node = ~uint32_t{0};
    std::vector<uint64_t> time, energy;
  };
  void MapToBase(uint32_t level, std::vector<PathStep>* steps) const;
  std::vector<ParetoRoute> PairRoutes(uint32_t from_station, uint32_t to_station, bool with_paths,
                                      uint64_t energy_budget_mwh, uint64_t max_time_ms);
  // Time and energy from every node to `target` by the CHs' sweeps, kept for the next calls.
  const TargetBounds& BoundsTo(uint32_t target);
  std::vector<ParetoRoute> ChRoutes(uint32_t source, uint32_t target, uint64_t energy_budget_mwh, double epsilon,
                                    bool with_paths);
  std::vector<ParetoRoute> BoaRoutes(uint32_t source, uint32_t target, uint64_t energy_budget_mwh, bool with_paths,
                                     uint64_t max_time_ms, const TimeCapUpdate& tighten);
  // Every level's BOA* by `run(search, cap, update)`, merged (see the definition).
  template <typename Run>
  std::vector<ParetoRoute> LevelRoutes(bool with_paths, uint64_t max_time_ms, const TimeCapUpdate& tighten, Run run);
  BoaStarSearch& Boa(uint32_t level);
  std::vector<ParetoRoute> TreeRoutes(uint32_t from_station, uint32_t to_station, bool with_paths,
                                      uint64_t energy_budget_mwh);
  std::vector<SearchTree> EndTrees(uint32_t node, uint64_t energy_budget_mwh, bool forward);

  const RoutingData& data_;
  std::vector<LevelNetwork> levels_;
  std::vector<ParetoChQuery> queries_;
  std::vector<std::unique_ptr<BoaStarSearch>> boa_;  // per level, made on first use
  NodePairSearch node_pair_search_ = NodePairSearch::kAuto;
  // BOA*'s bounds: time and energy to `node` from every node, by the CHs' sweeps. Two targets are
  // kept, the last used first: a plan's paths ask for its destination's (made by its search) and
  // for each stop's in turn, and one sweep pair costs about as much as the search it guides.
  ContractionHierarchyQuery time_query_, energy_query_;
  std::array<TargetBounds, 2> bounds_to_;
  // RoutesFromSource's bounds: time and energy from `bounds_source_` to every node.
  uint32_t bounds_source_ = ~uint32_t{0};
  std::vector<uint64_t> source_time_, source_energy_;
  const Interrupt* interrupt_ = nullptr;
  absl::Status interrupted_;
};

// Merges per-level Pareto sets into one (ties keep the lower level).
std::vector<ParetoRoute> MergeLevels(std::vector<ParetoRoute> routes);

// The same answer as ParetoRouter::Routes by the plain reference search on every level, for tests
// and benchmarks (costs and levels; no paths).
std::vector<ParetoRoute> ReferenceParetoRoutes(std::span<const LevelNetwork> levels, uint32_t source, uint32_t target,
                                               uint64_t energy_budget_mwh = kInfDistance);

}  // namespace evr

#endif  // EVROUTE_ROUTER_SEARCH_PARETO_ROUTER_H_
