#include "router/search/pareto_router.h"

#include <algorithm>
#include <optional>

#include "absl/strings/str_cat.h"
#include "router/search/reference_search.h"

namespace evr {

std::vector<ParetoRoute> MergeLevels(std::vector<ParetoRoute> routes) {
  std::stable_sort(routes.begin(), routes.end(), [](const ParetoRoute& a, const ParetoRoute& b) {
    return std::tie(a.cost, a.level) < std::tie(b.cost, b.level);
  });
  std::vector<ParetoRoute> kept;
  for (ParetoRoute& r : routes) {
    if (kept.empty() || r.cost.energy_mwh < kept.back().cost.energy_mwh) kept.push_back(std::move(r));
  }
  return kept;
}

ParetoRouter::ParetoRouter(const RoutingData& data)
    : data_(data), time_query_(data.ch_time), energy_query_(data.ch_energy) {
  for (size_t level = 0; level < data.level_caps.size(); ++level) {
    levels_.emplace_back(data.network, data.level_caps[level]);
    queries_.emplace_back(data.pareto_ch[level]);
  }
}

void ParetoRouter::set_interrupt(const Interrupt* interrupt) {
  interrupt_ = interrupt;
  for (ParetoChQuery& q : queries_) q.set_interrupt(interrupt);
  for (std::unique_ptr<BoaStarSearch>& b : boa_) {
    if (b) b->set_interrupt(interrupt);
  }
}

bool ParetoRouter::UsesBoaStar() const {
  if (node_pair_search_ != NodePairSearch::kAuto) return node_pair_search_ == NodePairSearch::kBoaStar;
  for (const ParetoChView& ch : data_.pareto_ch) {
    if (ch.core_first_rank() < ch.node_count()) return true;
  }
  return false;
}

BoaStarSearch& ParetoRouter::Boa(uint32_t level) {
  boa_.resize(levels_.size());
  if (!boa_[level]) {
    boa_[level] = std::make_unique<BoaStarSearch>(levels_[level].view());
    boa_[level]->set_interrupt(interrupt_);
  }
  return *boa_[level];
}

void ParetoRouter::MapToBase(uint32_t level, std::vector<PathStep>* steps) const {
  for (PathStep& s : *steps) s.alternative = levels_[level].base_alternative(s.arc);
}

std::vector<ParetoRoute> ParetoRouter::Routes(uint32_t source, uint32_t target, uint64_t energy_budget_mwh,
                                              double epsilon, bool with_paths, uint64_t max_time_ms,
                                              const TimeCapUpdate& tighten) {
  if (epsilon == 0 && UsesBoaStar()) {
    return BoaRoutes(source, target, energy_budget_mwh, with_paths, max_time_ms, tighten);
  }
  return ChRoutes(source, target, energy_budget_mwh, epsilon, with_paths);
}

// Each level's arcs are alternatives of the base arcs, so distances on the least time and the
// least energy per arc (the two CHs) bound every level from below, consistently.
std::vector<ParetoRoute> ParetoRouter::BoaRoutes(uint32_t source, uint32_t target, uint64_t energy_budget_mwh,
                                                 bool with_paths, uint64_t max_time_ms, const TimeCapUpdate& tighten) {
  interrupted_ = absl::OkStatus();
  const TargetBounds& bounds = BoundsTo(target);
  return LevelRoutes(
      with_paths, max_time_ms, tighten, [&](BoaStarSearch& boa, uint64_t cap, const TimeCapUpdate& update) {
        return boa.RunWithBounds(source, target, energy_budget_mwh, bounds.time, bounds.energy, cap, update);
      });
}

// A level's routes beyond a time cap cannot dominate the others' routes within it, so the merged
// set cut at the cap is the merge of the cut sets. A cap that `tighten` lowers holds for every
// level (it says which times are of no use to the caller), provided the route that set it is in
// the merged set: when another level's route dominates it, the levels run again without tighten.
template <typename Run>
std::vector<ParetoRoute> ParetoRouter::LevelRoutes(bool with_paths, uint64_t max_time_ms, const TimeCapUpdate& tighten,
                                                   Run run) {
  std::vector<ParetoRoute> routes;
  uint64_t cap = max_time_ms;
  std::optional<ParetoRoute> capped_by;  // the route that set the cap last, if tighten did
  uint32_t level = 0;
  const TimeCapUpdate update = [&](const Cost& c) {
    if (const uint64_t t = tighten(c); t < cap) cap = t, capped_by = ParetoRoute{c, level, {}};
    return cap;
  };
  for (; level < levels_.size(); ++level) {
    BoaStarSearch& boa = Boa(level);
    for (ParetoPath& p : run(boa, cap, tighten ? update : TimeCapUpdate{})) {
      ParetoRoute r{p.cost, level, {}};
      if (with_paths) {
        r.steps = std::move(p.steps);  // from the source on, in either direction of search
        MapToBase(level, &r.steps);
      }
      routes.push_back(std::move(r));
    }
    if (!boa.interrupted().ok()) {
      interrupted_ = boa.interrupted();
      return {};
    }
  }
  routes = MergeLevels(std::move(routes));
  if (capped_by.has_value() && levels_.size() > 1 &&
      std::none_of(routes.begin(), routes.end(),
                   [&](const ParetoRoute& r) { return r.level == capped_by->level && r.cost == capped_by->cost; })) {
    return LevelRoutes(with_paths, max_time_ms, {}, run);
  }
  return routes;
}

const ParetoRouter::TargetBounds& ParetoRouter::BoundsTo(uint32_t target) {
  if (bounds_to_[1].node == target) std::swap(bounds_to_[0], bounds_to_[1]);
  if (bounds_to_[0].node == target) return bounds_to_[0];
  std::swap(bounds_to_[0], bounds_to_[1]);  // the older one makes room
  bounds_to_[0].time = time_query_.AllToOne(target);
  bounds_to_[0].energy = energy_query_.AllToOne(target);
  bounds_to_[0].node = target;
  return bounds_to_[0];
}

// A level's routes beyond max_time_ms cannot dominate the others' routes within it, so the merged
// set cut at max_time_ms is the merge of the cut sets.
std::vector<ParetoRoute> ParetoRouter::RoutesFromSource(uint32_t source, uint32_t target, uint64_t energy_budget_mwh,
                                                        uint64_t max_time_ms, bool with_paths,
                                                        const TimeCapUpdate& tighten) {
  if (!UsesBoaStar()) return ChRoutes(source, target, energy_budget_mwh, 0, with_paths);
  interrupted_ = absl::OkStatus();
  if (bounds_source_ != source) {
    source_time_ = time_query_.OneToAll(source);
    source_energy_ = energy_query_.OneToAll(source);
    bounds_source_ = source;
  }
  return LevelRoutes(
      with_paths, max_time_ms, tighten, [&](BoaStarSearch& boa, uint64_t cap, const TimeCapUpdate& update) {
        return boa.RunBackwardWithBounds(source, target, energy_budget_mwh, source_time_, source_energy_, cap, update);
      });
}

std::vector<ParetoRoute> ParetoRouter::ChRoutes(uint32_t source, uint32_t target, uint64_t energy_budget_mwh,
                                                double epsilon, bool with_paths) {
  std::vector<ParetoRoute> routes;
  interrupted_ = absl::OkStatus();
  for (uint32_t level = 0; level < queries_.size(); ++level) {
    const std::vector<Cost> costs = queries_[level].Run(source, target, energy_budget_mwh, epsilon);
    if (!queries_[level].interrupted().ok()) {
      interrupted_ = queries_[level].interrupted();
      return {};
    }
    for (size_t i = 0; i < costs.size(); ++i) {
      ParetoRoute r{costs[i], level, {}};
      if (with_paths) {
        r.steps = queries_[level].Path(i);
        MapToBase(level, &r.steps);
      }
      routes.push_back(std::move(r));
    }
  }
  return MergeLevels(std::move(routes));
}

uint64_t StationSetsBudget(const RoutingData& data) {
  if (data.pairs.has_value()) return data.pairs->budget();
  return data.trees.empty() ? 0 : data.trees[0].budget();
}

std::vector<ParetoRoute> ParetoRouter::StationRoutes(uint32_t from_station, uint32_t to_station, bool with_paths,
                                                     uint64_t energy_budget_mwh, uint64_t max_time_ms) {
  if (data_.pairs.has_value()) return PairRoutes(from_station, to_station, with_paths, energy_budget_mwh, max_time_ms);
  std::vector<ParetoRoute> routes = TreeRoutes(from_station, to_station, with_paths, energy_budget_mwh);
  if (with_paths) std::erase_if(routes, [&](const ParetoRoute& r) { return r.cost.time_ms > max_time_ms; });
  return routes;
}

std::vector<ParetoRoute> ParetoRouter::PairRoutes(uint32_t from_station, uint32_t to_station, bool with_paths,
                                                  uint64_t energy_budget_mwh, uint64_t max_time_ms) {
  interrupted_ = absl::OkStatus();
  // A station to itself: the empty route at level 0, as the trees answer.
  if (from_station == to_station) return {ParetoRoute{{0, 0}, 0, {}}};
  std::vector<ParetoRoute> routes;
  // The merged set cut at a budget is the Pareto set within it: whatever dominates a route uses
  // no more energy than it does.
  for (const PairPoint& p : data_.pairs->Lookup(from_station, to_station)) {
    // The level is two bits of a varint, not checked at load (the bytes are not decoded then).
    if (p.level >= levels_.size()) {
      interrupted_ = absl::DataLossError(absl::StrCat("station pairs ", from_station, " -> ", to_station,
                                                      " name a speed level the data set does not have"));
      return {};
    }
    if (p.cost.energy_mwh <= energy_budget_mwh) routes.push_back({p.cost, p.level, {}});
  }
  if (!with_paths) return routes;
  std::erase_if(routes, [&](const ParetoRoute& r) { return r.cost.time_ms > max_time_ms; });
  const uint32_t source = data_.network.station_node[from_station], target = data_.network.station_node[to_station];
  // The CHs' exact distances bound every level from below (BoaRoutes), and with the time cap the
  // search stays inside the box of the routes asked for; a plan's leg asks for one route.
  const TargetBounds& bounds = BoundsTo(target);
  for (uint32_t level = 0; level < levels_.size(); ++level) {
    uint64_t most = 0;
    bool any = false;
    for (const ParetoRoute& r : routes) {
      if (r.level == level) most = std::max(most, r.cost.energy_mwh), any = true;
    }
    if (!any) continue;
    // The level's own Pareto set within that energy holds every merged point of the level.
    BoaStarSearch& boa = Boa(level);
    std::vector<ParetoPath> paths = boa.RunWithBounds(source, target, most, bounds.time, bounds.energy, max_time_ms);
    if (!boa.interrupted().ok()) {
      interrupted_ = boa.interrupted();
      return {};
    }
    for (ParetoRoute& r : routes) {
      if (r.level != level) continue;
      const auto it = std::lower_bound(paths.begin(), paths.end(), r.cost,
                                       [](const ParetoPath& p, const Cost& c) { return p.cost < c; });
      if (it == paths.end() || it->cost != r.cost) {
        // The pairs were made from another network than this one: say so rather than return a
        // route without its path.
        interrupted_ = absl::DataLossError(absl::StrCat("station pairs ", from_station, " -> ", to_station,
                                                        " hold a route the network does not have"));
        return {};
      }
      r.steps = std::move(it->steps);
      MapToBase(level, &r.steps);
    }
  }
  return routes;
}

std::vector<ParetoRoute> ParetoRouter::TreeRoutes(uint32_t from_station, uint32_t to_station, bool with_paths,
                                                  uint64_t energy_budget_mwh) {
  std::vector<ParetoRoute> routes;
  std::vector<std::pair<uint32_t, uint32_t>> origins;
  for (uint32_t level = 0; level < data_.trees.size(); ++level) {
    const StationTreesView& trees = data_.trees[level];
    const SearchTreeView forward = trees.Forward(from_station), backward = trees.Backward(to_station);
    const std::vector<Cost> costs =
        CombineTrees(forward, backward, std::min(energy_budget_mwh, trees.budget()), with_paths ? &origins : nullptr);
    for (size_t i = 0; i < costs.size(); ++i) {
      ParetoRoute r{costs[i], level, {}};
      if (with_paths) {
        // Only the chosen routes are unpacked: the trees keep parents, not paths.
        r.steps = UnpackTreePath(data_.pareto_ch[level], forward, origins[i].first, true);
        std::vector<PathStep> back = UnpackTreePath(data_.pareto_ch[level], backward, origins[i].second, false);
        r.steps.insert(r.steps.end(), back.begin(), back.end());
        MapToBase(level, &r.steps);
      }
      routes.push_back(std::move(r));
    }
  }
  return MergeLevels(std::move(routes));
}

std::vector<SearchTree> ParetoRouter::EndTrees(uint32_t node, uint64_t energy_budget_mwh, bool forward) {
  std::vector<SearchTree> trees;
  interrupted_ = absl::OkStatus();
  for (ParetoChQuery& q : queries_) {
    trees.push_back(forward ? q.ForwardTree(node, energy_budget_mwh) : q.BackwardTree(node, energy_budget_mwh));
    if (!q.interrupted().ok()) {
      interrupted_ = q.interrupted();
      return {};
    }
  }
  return trees;
}

std::vector<ParetoRoute> ParetoRouter::RoutesFromTrees(std::span<const SearchTree> forward, uint32_t to_station,
                                                       uint64_t energy_budget_mwh) const {
  std::vector<ParetoRoute> routes;
  for (uint32_t level = 0; level < forward.size() && level < data_.trees.size(); ++level) {
    for (const Cost& c :
         CombineTrees(View(forward[level]), data_.trees[level].Backward(to_station), energy_budget_mwh)) {
      routes.push_back({c, level, {}});
    }
  }
  return MergeLevels(std::move(routes));
}

std::vector<ParetoRoute> ParetoRouter::RoutesToTrees(uint32_t from_station, std::span<const SearchTree> backward,
                                                     uint64_t energy_budget_mwh) const {
  std::vector<ParetoRoute> routes;
  for (uint32_t level = 0; level < backward.size() && level < data_.trees.size(); ++level) {
    for (const Cost& c :
         CombineTrees(data_.trees[level].Forward(from_station), View(backward[level]), energy_budget_mwh)) {
      routes.push_back({c, level, {}});
    }
  }
  return MergeLevels(std::move(routes));
}

std::vector<ParetoRoute> ReferenceParetoRoutes(std::span<const LevelNetwork> levels, uint32_t source, uint32_t target,
                                               uint64_t energy_budget_mwh) {
  std::vector<ParetoRoute> routes;
  for (uint32_t level = 0; level < levels.size(); ++level) {
    for (const ParetoPath& p : ReferenceParetoSearch(levels[level].view(), source, target, energy_budget_mwh)) {
      routes.push_back({p.cost, level, {}});
    }
  }
  return MergeLevels(std::move(routes));
}

}  // namespace evr
