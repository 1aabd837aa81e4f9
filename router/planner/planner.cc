#include "router/planner/planner.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <tuple>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"

namespace evr {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr uint32_t kNone = ~uint32_t{0};
constexpr double kMwhPerKwh = 1e6;
// Guards SOC arithmetic against rounding so that "exactly enough" never lands below the reserve.
constexpr double kSocSlack = 1e-9;

double Seconds(uint64_t ms) { return static_cast<double>(ms) / 1000.0; }
double Kwh(uint64_t mwh) { return static_cast<double>(mwh) / kMwhPerKwh; }
uint64_t BudgetMwh(double kwh) { return kwh <= 0 ? 0 : static_cast<uint64_t>(std::floor(kwh * kMwhPerKwh)); }

}  // namespace

void ZeroOracle::ExpectedWait(std::span<const WaitQuery> queries, std::span<double> wait_s) const {
  for (size_t i = 0; i < queries.size() && i < wait_s.size(); ++i) wait_s[i] = 0;
}

const char* StrategyName(Strategy strategy) {
  switch (strategy) {
    case Strategy::kAdaptive: return "adaptive";
    case Strategy::kMinCharge: return "min-charge";
    case Strategy::kCharge80: return "charge-80";
    case Strategy::kFullCharge: return "full-charge";
    case Strategy::kFastest: return "fastest";
    case Strategy::kEconomic: return "economic";
  }
  return "unknown";
}

// The search graph: stations 0..S-1, then the origin (S) and the destination (S + 1).
struct Planner::Context {
  const PlanRequest& request;
  const WaitingOracle& oracle;
  ChargingModel model;
  uint32_t station_count;
  PlanStats stats;
  uint32_t origin_node = 0;
  absl::Status interrupted;

  struct Label {
    double g = kInf;  // time since departure to here, plus wait and the full-recharge placeholder
    double arrival_s = 0;
    double wait_s = 0;
    double soc_in = 0;
    uint32_t parent = kNone;
    ParetoRoute route;            // parent -> here, without steps
    double parent_soc_out = 0;    // what the parent charged to for this edge
    double parent_charge_s = 0;
    bool settled = false;
  };
  std::vector<Label> labels;
  std::vector<double> heuristic_s;  // CH driving time to the destination
  // The origin's forward and the destination's backward search trees (per speed level), made on
  // first use: every origin -> station and station -> destination edge combines one of them with
  // the station's precomputed tree. The budget they were made for; none: not made yet (a budget
  // can be 0 mWh: a car at its reserve still reaches stations on its own node).
  std::vector<SearchTree> origin_trees, destination_trees;
  std::optional<uint64_t> origin_trees_budget, destination_trees_budget;

  uint32_t origin() const { return station_count; }
  uint32_t destination() const { return station_count + 1; }
};

Planner::Planner(const RoutingData& data, std::shared_ptr<const StationDistances> distances)
    : data_(data), router_(data), ch_time_(data.ch_time), ch_energy_(data.ch_energy),
      station_nodes_(data.network.station_node.begin(), data.network.station_node.end()),
      distances_(distances != nullptr && distances->station_count() == data.network.station_count()
                     ? std::move(distances)
                     : StationDistances::Build(data)) {
  const RoadNetworkView& n = data_.network;
  // A NaN power (which the import rejects) would break the sort: such stations share one
  // entry at the end, whose curve cannot charge, as ChargingModel answers for NaN.
  for (double kw : n.station_max_kw) {
    if (!std::isnan(kw)) distinct_kw_.push_back(kw);
  }
  std::sort(distinct_kw_.begin(), distinct_kw_.end());
  distinct_kw_.erase(std::unique(distinct_kw_.begin(), distinct_kw_.end()), distinct_kw_.end());
  const uint32_t nan_index = static_cast<uint32_t>(distinct_kw_.size());
  for (double kw : n.station_max_kw) {
    station_kw_index_.push_back(
        std::isnan(kw) ? nan_index
                       : static_cast<uint32_t>(std::lower_bound(distinct_kw_.begin(), distinct_kw_.end(), kw) -
                                               distinct_kw_.begin()));
  }
  distinct_kw_.push_back(std::numeric_limits<double>::quiet_NaN());
  dist_.assign(n.node_count(), kInfDistance);
  const uint32_t arcs = static_cast<uint32_t>(n.head.size());
  arc_time_.assign(arcs, kInfDistance);
  arc_energy_.assign(arcs, kInfDistance);
  for (uint32_t a = 0; a < arcs; ++a) {
    for (uint32_t i = n.first_alternative[a]; i < n.first_alternative[a + 1]; ++i) {
      arc_time_[a] = std::min<uint64_t>(arc_time_[a], n.alternative_time_ms[i]);
      arc_energy_[a] = std::min<uint64_t>(arc_energy_[a], n.alternative_energy_mwh[i]);
    }
  }
}

void Planner::Search(uint32_t source, bool energy, uint64_t bound, const std::vector<bool>& is_target,
                     uint32_t targets_left) {
  for (uint32_t v : touched_) dist_[v] = kInfDistance;
  touched_.clear();
  const RoadNetworkView& n = data_.network;
  const std::vector<uint64_t>& weight = energy ? arc_energy_ : arc_time_;
  using Item = std::pair<uint64_t, uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  std::vector<uint64_t>& tentative = dist_;
  // dist_ doubles as the tentative distance; `settled` marks final ones.
  std::vector<bool> settled(n.node_count(), false);
  tentative[source] = 0;
  touched_.push_back(source);
  queue.push({0, source});
  while (!queue.empty() && targets_left > 0) {
    const auto [d, v] = queue.top();
    queue.pop();
    if (settled[v] || d > tentative[v]) continue;
    if (d > bound) break;
    settled[v] = true;
    if (is_target[v]) --targets_left;
    for (uint32_t a = n.first_out[v]; a < n.first_out[v + 1]; ++a) {
      const uint32_t w = n.head[a];
      const uint64_t nd = d + weight[a];
      if (nd < tentative[w]) {
        if (tentative[w] == kInfDistance) touched_.push_back(w);
        tentative[w] = nd;
        queue.push({nd, w});
      }
    }
  }
  // Only settled distances are exact; forget the rest.
  for (uint32_t v : touched_) {
    if (!settled[v]) dist_[v] = kInfDistance;
  }
}

std::vector<ParetoRoute> Planner::EdgeRoutes(Context& ctx, uint32_t from, uint32_t to, uint64_t budget_mwh,
                                             bool with_paths) {
  ++ctx.stats.pareto_queries;
  const auto node_of = [&](uint32_t g) {
    return g < ctx.station_count ? station_nodes_[g] : g == ctx.origin() ? ctx.origin_node : ctx.request.destination;
  };
  std::vector<ParetoRoute> routes;
  // Station pairs or trees answer station -> station within their budget; the ends' legs need
  // the trees.
  const bool station_sets = router_.station_sets_budget() >= budget_mwh;
  const bool station_trees = !data_.trees.empty() && data_.trees[0].budget() >= budget_mwh;
  const auto made = [&](std::vector<SearchTree>& trees, std::optional<uint64_t>& made_budget, bool forward,
                        uint32_t node) {
    if (!made_budget.has_value() || *made_budget < budget_mwh) {
      // A larger budget's trees hold every route of a smaller one; CombineTrees cuts at the budget.
      trees = forward ? router_.ForwardTrees(node, budget_mwh) : router_.BackwardTrees(node, budget_mwh);
      if (!router_.interrupted().ok()) {
        ctx.interrupted = router_.interrupted();
        return false;
      }
      made_budget = budget_mwh;
    }
    return true;
  };
  if (from < ctx.station_count && to < ctx.station_count && station_sets) {
    routes = router_.StationRoutes(from, to, with_paths);
  } else if (from == ctx.origin() && to < ctx.station_count && station_trees && !with_paths) {
    if (!made(ctx.origin_trees, ctx.origin_trees_budget, true, ctx.origin_node)) return {};
    routes = router_.RoutesFromTrees(ctx.origin_trees, to, budget_mwh);
  } else if (from < ctx.station_count && to == ctx.destination() && station_trees && !with_paths) {
    if (!made(ctx.destination_trees, ctx.destination_trees_budget, false, ctx.request.destination)) return {};
    routes = router_.RoutesToTrees(from, ctx.destination_trees, budget_mwh);
  } else {
    routes = router_.Routes(node_of(from), node_of(to), budget_mwh, 0, with_paths);
    if (!router_.interrupted().ok()) ctx.interrupted = router_.interrupted();
  }
  std::erase_if(routes, [&](const ParetoRoute& r) { return r.cost.energy_mwh > budget_mwh; });
  return routes;
}

absl::StatusOr<Plan> Planner::PlanTrip(const PlanRequest& request, const WaitingOracle& oracle) {
  const uint32_t node_count = data_.network.node_count();
  if (request.origin >= node_count || request.destination >= node_count) {
    return absl::InvalidArgumentError(absl::StrCat("plan: origin ", request.origin, " or destination ",
                                                   request.destination, " is not a node (the network has ",
                                                   node_count, ")"));
  }
  const uint32_t station_count = data_.network.station_count();
  if (request.origin_station.has_value() && *request.origin_station >= station_count) {
    return absl::InvalidArgumentError(absl::StrCat("plan: origin station ", *request.origin_station,
                                                   " does not exist (the data set has ", station_count, ")"));
  }
  if (!request.station_excluded.empty() && request.station_excluded.size() != station_count) {
    return absl::InvalidArgumentError(absl::StrCat("plan: station_excluded has ", request.station_excluded.size(),
                                                   " flags for ", station_count, " stations"));
  }
  absl::StatusOr<ChargingModel> model = ChargingModel::Create(request.vehicle);
  if (!model.ok()) return model.status();
  const Vehicle& car = request.vehicle;
  Context ctx{request, oracle, *model, station_count, {}, 0, {}, {}, {}, {}, {}, {}, {}};
  ctx.origin_node = request.origin_station.has_value() ? station_nodes_[*request.origin_station] : request.origin;
  const auto excluded = [&](uint32_t w) { return !request.station_excluded.empty() && request.station_excluded[w]; };
  router_.set_interrupt(request.interrupt);
  Plan plan;
  const double cap = car.battery_kwh;
  const uint32_t origin_node = ctx.origin_node;

  if (origin_node == request.destination) {
    plan.status = PlanStatus::kOk;
    plan.arrival_s = request.departure_s;
    return plan;
  }

  // Heuristic: single-criterion CH driving time to the destination, admissible for driving time.
  // With the station matrix, the range and estimate searches of each step become lookups; only
  // the origin's row and the destination's column are searched, once per plan, by one upward
  // search each against the stations' buckets.
  std::vector<uint64_t> to_dest, origin_time, origin_energy, energy_to_dest;
  if (distances_ != nullptr) {
    const uint32_t s = ctx.station_count;
    to_dest.resize(s + 1);
    energy_to_dest.resize(s + 1);
    origin_time.resize(s + 1);
    origin_energy.resize(s + 1);
    distances_->ToNode(ch_time_, false, request.destination, std::span<uint64_t>(to_dest).first(s));
    distances_->ToNode(ch_energy_, true, request.destination, std::span<uint64_t>(energy_to_dest).first(s));
    distances_->FromNode(ch_time_, false, origin_node, std::span<uint64_t>(origin_time).first(s));
    distances_->FromNode(ch_energy_, true, origin_node, std::span<uint64_t>(origin_energy).first(s));
    to_dest[s] = origin_time[s] = ch_time_.Distance(origin_node, request.destination);
    energy_to_dest[s] = origin_energy[s] = ch_energy_.Distance(origin_node, request.destination);
  } else {
    std::vector<uint32_t> sources = station_nodes_;
    sources.push_back(origin_node);
    // Many ends against one: a PHAST sweep when the ends are many for the network's size.
    const bool sweep = static_cast<uint64_t>(node_count) < 64 * uint64_t{sources.size()};
    if (!sweep) {
      to_dest = ch_time_.ManyToOne(sources, request.destination);
    } else {
      const std::vector<uint64_t> all = ch_time_.AllToOne(request.destination);
      for (uint32_t v : sources) to_dest.push_back(all[v]);
    }
  }
  ctx.heuristic_s.resize(ctx.station_count + 2, 0);
  for (uint32_t i = 0; i <= ctx.station_count; ++i) {
    ctx.heuristic_s[i] = to_dest[i] == kInfDistance ? kInf : Seconds(to_dest[i]);
  }
  if (ctx.heuristic_s[ctx.origin()] == kInf) {
    plan.reason = absl::StrCat("no road path from node ", origin_node, " to node ", request.destination);
    return plan;
  }

  // Direct drive when the battery suffices.
  {
    std::vector<ParetoRoute> direct =
        EdgeRoutes(ctx, ctx.origin(), ctx.destination(), BudgetMwh(car.UsableKwh(car.initial_soc)), false);
    if (!ctx.interrupted.ok()) return ctx.interrupted;
    if (!direct.empty()) {
      ctx.labels.resize(ctx.station_count + 2);
      Context::Label& d = ctx.labels[ctx.destination()];
      // Sorted by time: the front is the fastest, the back the most economic.
      d.route = request.strategy == Strategy::kEconomic ? direct.back() : direct.front();
      d.parent = ctx.origin();
      d.arrival_s = request.departure_s + Seconds(d.route.cost.time_ms);
      ctx.labels[ctx.origin()].soc_in = car.initial_soc;
      ctx.labels[ctx.origin()].arrival_s = request.departure_s;
      d.parent_soc_out = car.initial_soc;
      Finish(ctx, ctx.destination(), &plan);
      return plan;
    }
  }

  ctx.labels.assign(ctx.station_count + 2, {});
  Context::Label& start = ctx.labels[ctx.origin()];
  start.g = 0;
  start.arrival_s = request.departure_s;
  start.soc_in = car.initial_soc;
  using Kind = PlannerOpenList::Kind;
  PlannerOpenList& open = open_;
  open.Reset(ctx.station_count + 2);
  std::vector<PlannerOpenList::Member> pending, bounds;
  // A remote oracle pays per call: evaluate that many lazy edges from the top of the open list
  // with one call. Evaluating an edge early never settles a label too soon, since every exact
  // entry it adds has a key no smaller than its estimate's, which was on top.
  const size_t lazy_batch = std::max<size_t>(1, oracle.PreferredBatch());
  // With one edge per call, estimates first go on the open list as bounds (`add_bound`) and meet
  // the charging model and the oracle only if they come to the top: most never do. Batched
  // oracles weigh estimates at once, so that their calls stay one per batch.
  const bool defer = lazy_batch == 1 && request.defer_estimates;
  open.PushExact(ctx.heuristic_s[ctx.origin()], ctx.origin());
  if (request.origin_station.has_value() && !excluded(*request.origin_station) &&
      ctx.heuristic_s[*request.origin_station] != kInf) {
    // Standing at a station: stopping here is a start of its own, after the wait for now.
    const uint32_t s0 = *request.origin_station;
    const WaitQuery q{s0, request.departure_s};
    double wait = 0;
    oracle.ExpectedWait(std::span<const WaitQuery>(&q, 1), std::span<double>(&wait, 1));
    ++ctx.stats.oracle_batches;
    ++ctx.stats.oracle_queries;
    Context::Label& ls = ctx.labels[s0];
    ls.wait_s = std::max(0.0, wait);
    ls.g = ls.wait_s;
    ls.arrival_s = request.departure_s;
    ls.soc_in = car.initial_soc;
    open.PushExact(ls.g + ctx.heuristic_s[s0], s0);
  }
  uint32_t reached_stations = 0;
  double max_soc_anywhere = std::max(car.initial_soc, car.end_soc);

  struct Expansion {
    uint32_t u;
    bool at_station;
    double station_kw, soc_in, max_soc, ready_s;
    uint64_t budget;
    uint32_t from_node;
  };
  const auto expansion = [&](uint32_t u) {
    const Context::Label& lu = ctx.labels[u];
    Expansion e;
    e.u = u;
    e.at_station = u < ctx.station_count;
    e.station_kw = e.at_station ? data_.network.station_max_kw[u] : 0;
    e.soc_in = lu.soc_in;
    e.max_soc = e.at_station ? std::max(lu.soc_in, car.end_soc) : lu.soc_in;
    e.budget = BudgetMwh(car.UsableKwh(e.max_soc));
    e.ready_s = lu.arrival_s + lu.wait_s;
    e.from_node = e.at_station ? station_nodes_[u] : origin_node;
    return e;
  };

  struct Candidate {
    uint32_t from, to;
    ParetoRoute route;
    double g_ready, soc_out, charge_s, arrival_s, soc_at_next;
    bool estimate;
    double limit;  // an estimate counts only below this g: the head's label when it was made
  };
  std::vector<Candidate> candidates;
  // The charging curve of every distinct station power, for this vehicle.
  std::vector<ChargingCurve>& curves = curves_;
  curves.clear();
  for (double kw : distinct_kw_) curves.push_back(model->Curve(kw));
  const auto curve = [&](uint32_t station) -> const ChargingCurve& { return curves[station_kw_index_[station]]; };
  std::vector<WaitQuery> queries;
  std::vector<double> waits;

  // What to charge to at e.u before driving a route that uses `used` of the battery to w, by the
  // strategy; NaN when the route does not fit.
  const auto charge_target = [&](const Expansion& e, uint32_t w, double used) {
    const double need = car.reserve_soc + used + kSocSlack;
    double target = std::max(e.soc_in, need);
    if (target > e.max_soc + kSocSlack) return std::numeric_limits<double>::quiet_NaN();
    if (!e.at_station) return std::min(target, e.max_soc);  // no charging here; the slack stays
    switch (request.strategy) {
      case Strategy::kMinCharge: break;
      case Strategy::kCharge80: target = std::max(target, 0.8); break;
      case Strategy::kFullCharge: target = std::max(target, car.end_soc); break;
      case Strategy::kAdaptive:
      case Strategy::kFastest:
      case Strategy::kEconomic:
        // Keep charging while the next station would charge slower than this one does now.
        if (w < ctx.station_count) {
          const double next_kw = model->ChargeKw(data_.network.station_max_kw[w]);
          if (model->PowerAt(target, e.station_kw) > next_kw) {
            const double lo = std::max(target, ChargingModel::kPhaseSwitchSoc);
            target = model->PowerAt(lo, e.station_kw) <= next_kw
                         ? lo
                         : std::max(lo, model->SocWherePowerFallsTo(next_kw, e.station_kw));
          }
        }
        break;
    }
    return std::min(target, e.max_soc);
  };

  // Weighs every route of one edge e.u -> w; after all edges of one expansion, `flush` asks the
  // oracle once for all that were collected and keeps, per head, the best. Exact edges update the
  // head's label; estimates only go on the open list, if below `limit`.
  const auto collect = [&](const Expansion& e, uint32_t w, std::span<ParetoRoute> routes, bool estimate,
                           double limit) {
    if (routes.empty() || ctx.labels[w].settled) return;
    if (request.strategy == Strategy::kFastest) routes = routes.first(1);
    if (request.strategy == Strategy::kEconomic) routes = routes.last(1);
    const double g_ready = e.ready_s - request.departure_s;
    for (ParetoRoute& r : routes) {
      // `flush` keeps only weights below the limit, and the weight is at least the sum so far
      // (the terms left are >= 0, and rounded sums are monotone): skip the charging model.
      const double drive_s = Seconds(r.cost.time_ms);
      if (g_ready + drive_s >= limit) continue;
      const double used = Kwh(r.cost.energy_mwh) / cap;
      const double target = charge_target(e, w, used);
      if (std::isnan(target)) continue;
      ++ctx.stats.routes_considered;
      const double charge_s = e.at_station ? curve(e.u).SecondsToCharge(e.soc_in, target) : 0;
      if (!std::isfinite(charge_s) || g_ready + charge_s + drive_s >= limit) continue;
      const double arrival = e.ready_s + charge_s + drive_s;
      candidates.push_back(
          {e.u, w, std::move(r), g_ready, target, charge_s, arrival, target - used, estimate, limit});
      if (w < ctx.station_count) queries.push_back({w, arrival});
    }
  };
  // A lower bound, without the charging model's exp/log, on the key `collect` and `flush` would
  // give the estimate e.u -> w over `bound` (ChargingCurve::LeastSeconds for both charging
  // times; the wait counts 0). Nothing when the estimate would be dropped.
  const auto add_bound = [&](const Expansion& e, uint32_t w, const Cost& bound) {
    const double limit = ctx.labels[w].g;
    const double g_ready = e.ready_s - request.departure_s;
    const double drive_s = Seconds(bound.time_ms);
    if (g_ready + drive_s >= limit) return;
    const double used = Kwh(bound.energy_mwh) / cap;
    const double target = charge_target(e, w, used);
    if (std::isnan(target)) return;
    const double charge_lb = e.at_station ? curve(e.u).LeastSeconds(e.soc_in, target) : 0;
    if (!std::isfinite(charge_lb) || g_ready + charge_lb + drive_s >= limit) return;
    double full_lb = w < ctx.station_count ? curve(w).LeastSeconds(target - used, car.end_soc) : 0;
    if (!std::isfinite(full_lb)) full_lb = 0;  // the placeholder counts 0 there
    bounds.push_back({g_ready + charge_lb + drive_s + full_lb + ctx.heuristic_s[w], w, bound, limit});
  };
  // An expansion's estimate of the edge e.u -> w, from its least time and least energy.
  const auto add_estimate = [&](const Expansion& e, uint32_t w, const Cost& bound) {
    if (defer) return add_bound(e, w, bound);
    ParetoRoute r{bound, 0, {}};
    collect(e, w, std::span<ParetoRoute>(&r, 1), true, ctx.labels[w].g);
  };
  const auto flush = [&]() {
    waits.assign(queries.size(), 0);
    if (!queries.empty()) {
      oracle.ExpectedWait(queries, waits);
      ++ctx.stats.oracle_batches;
      ctx.stats.oracle_queries += queries.size();
    }
    size_t q = 0;
    for (Candidate& c : candidates) {
      const bool next_is_station = c.to < ctx.station_count;
      const double wait = next_is_station ? std::max(0.0, waits[q++]) : 0;
      Context::Label& lw = ctx.labels[c.to];
      const double limit = c.estimate ? c.limit : lw.g;
      const double partial = c.g_ready + c.charge_s + Seconds(c.route.cost.time_ms) + wait;
      if (lw.settled || partial >= limit) continue;  // the placeholder only adds
      const double placeholder = next_is_station ? curve(c.to).SecondsToFull(c.soc_at_next) : 0;
      const double g = partial + (std::isfinite(placeholder) ? placeholder : 0);
      if (g >= limit) continue;
      if (c.estimate) {
        // Estimates come only from expanding c.from, one flush per expansion.
        if (defer) {
          open.PushEstimate(g + ctx.heuristic_s[c.to], c.to, c.from);
        } else {
          pending.push_back({g + ctx.heuristic_s[c.to], c.to, {}, 0});
        }
        continue;
      }
      lw.g = g;
      lw.arrival_s = c.arrival_s;
      lw.wait_s = wait;
      lw.soc_in = c.soc_at_next;
      lw.parent = c.from;
      lw.route = std::move(c.route);
      lw.parent_soc_out = c.soc_out;
      lw.parent_charge_s = c.charge_s;
      open.PushExact(g + ctx.heuristic_s[c.to], c.to);
    }
    if (!pending.empty()) open.AddBatch(candidates.front().from, false, &pending);
    candidates.clear();
    queries.clear();
  };

  std::vector<ParetoRoute> exact_routes;
  std::vector<uint64_t>& least_energy = least_energy_;
  std::vector<uint64_t>& least_time = least_time_;
  const std::vector<bool> no_targets(node_count, false);
  std::vector<bool> is_target(node_count, false);
  while (!open.empty()) {
    if (request.interrupt != nullptr) {
      if (absl::Status status = request.interrupt->Check(); !status.ok()) return status;
    }
    const PlannerOpenList::Entry top = open.Pop();
    const double key = top.key;
    const uint32_t u = top.node;
    Context::Label& lu = ctx.labels[u];
    if (lu.settled) continue;
    if (top.kind == Kind::kBound) {
      // Weigh the bound into its estimate, whose key is no lower.
      ParetoRoute r{top.bound, 0, {}};
      collect(expansion(top.parent), u, std::span<ParetoRoute>(&r, 1), true, top.limit);
      flush();
      continue;
    }
    if (top.kind == Kind::kEstimate) {
      const uint32_t lazy_parent = top.parent;
      // A lazy estimate reached the top: evaluate its edge exactly and re-insert, together with
      // the lazy estimates right below it (up to lazy_batch).
      uint32_t head = u, parent = lazy_parent;
      for (size_t taken = 0;;) {
        const Expansion e = expansion(parent);
        exact_routes = EdgeRoutes(ctx, parent, head, e.budget, false);
        if (!ctx.interrupted.ok()) return ctx.interrupted;
        ++ctx.stats.exact_evaluations;
        collect(e, head, exact_routes, false, ctx.labels[head].g);
        if (++taken >= lazy_batch) break;
        while (!open.empty() && open.top_kind() == Kind::kEstimate && ctx.labels[open.top_node()].settled) {
          open.Pop();
        }
        if (open.empty() || open.top_kind() != Kind::kEstimate) break;
        const PlannerOpenList::Entry next = open.Pop();
        head = next.node;
        parent = next.parent;
      }
      flush();
      continue;
    }
    if (key > lu.g + ctx.heuristic_s[u]) continue;
    lu.settled = true;
    ++ctx.stats.expanded;
    if (u == ctx.destination()) {
      Finish(ctx, u, &plan);
      plan.stats = ctx.stats;
      return plan;
    }
    if (u < ctx.station_count) ++reached_stations;
    const Expansion e = expansion(u);

    // Every branch below writes all of least_energy; least_time is read only in lazy mode.
    least_energy.resize(ctx.station_count);
    least_time.resize(ctx.station_count);
    uint64_t dest_energy = kInfDistance, dest_time = kInfDistance;
    if (distances_ != nullptr) {
      const auto widen = [](uint32_t d) { return d == StationDistances::kUnreachable ? kInfDistance : uint64_t{d}; };
      if (e.at_station) {
        for (uint32_t w = 0; w < ctx.station_count; ++w) {
          least_energy[w] = widen(distances_->energy_mwh(u, w));
          least_time[w] = widen(distances_->time_ms(u, w));
        }
        dest_energy = energy_to_dest[u];
        dest_time = to_dest[u];
      } else {
        std::copy_n(origin_energy.begin(), ctx.station_count, least_energy.begin());
        std::copy_n(origin_time.begin(), ctx.station_count, least_time.begin());
        dest_energy = origin_energy[ctx.station_count];
        dest_time = origin_time[ctx.station_count];
      }
      if (dest_energy > e.budget) dest_energy = kInfDistance;
    } else {
      // Targets in range: the destination and every unsettled station whose least energy fits.
      // One energy search bounded by the budget finds them; in lazy mode one time search, stopped
      // once all of them are settled, gives the time half of the estimates.
      Search(e.from_node, true, e.budget, no_targets, 1);
      uint32_t in_range = 0;
      for (uint32_t w = 0; w < ctx.station_count; ++w) {
        least_energy[w] = dist_[station_nodes_[w]];
        if (least_energy[w] != kInfDistance && !is_target[station_nodes_[w]]) {
          is_target[station_nodes_[w]] = true;
          ++in_range;
        }
      }
      dest_energy = dist_[request.destination];
      if (dest_energy != kInfDistance && !is_target[request.destination]) {
        is_target[request.destination] = true;
        ++in_range;
      }
      if (request.lazy) {
        Search(e.from_node, false, kInfDistance, is_target, in_range);
        for (uint32_t w = 0; w < ctx.station_count; ++w) least_time[w] = dist_[station_nodes_[w]];
        dest_time = dist_[request.destination];
      }
      for (uint32_t w = 0; w < ctx.station_count; ++w) is_target[station_nodes_[w]] = false;
      is_target[request.destination] = false;
    }
    if (request.lazy) {
      // Cheap estimates: the least time and the least energy of the edge as if one route had both
      // (a lower bound on both criteria).
      if (dest_energy <= e.budget && dest_time != kInfDistance) {
        add_estimate(e, ctx.destination(), {dest_time, dest_energy});
      }
    } else {
      exact_routes = EdgeRoutes(ctx, u, ctx.destination(), e.budget, false);
      ++ctx.stats.exact_evaluations;
      collect(e, ctx.destination(), exact_routes, false, ctx.labels[ctx.destination()].g);
    }
    for (uint32_t w = 0; w < ctx.station_count; ++w) {
      if (w == u || ctx.labels[w].settled || least_energy[w] > e.budget || ctx.heuristic_s[w] == kInf ||
          excluded(w)) {
        continue;
      }
      // Stopping at the station the trip starts from is its own start label, not an edge.
      if (request.origin_station == w) continue;
      if (request.lazy) {
        if (least_time[w] == kInfDistance) continue;
        add_estimate(e, w, {least_time[w], least_energy[w]});
      } else {
        exact_routes = EdgeRoutes(ctx, u, w, e.budget, false);
        ++ctx.stats.exact_evaluations;
        collect(e, w, exact_routes, false, ctx.labels[w].g);
      }
    }
    if (!ctx.interrupted.ok()) return ctx.interrupted;
    flush();
    open.AddBatch(u, true, &bounds);
  }

  plan.stats = ctx.stats;
  const uint64_t least = ch_energy_.Distance(origin_node, request.destination);
  if (reached_stations == 0) {
    plan.reason = absl::StrFormat(
        "no charging station within range of the origin: %.1f kWh usable at departure, and the destination needs "
        "at least %.1f kWh",
        car.UsableKwh(car.initial_soc), Kwh(least));
  } else {
    plan.reason = absl::StrFormat(
        "no sequence of charging stops reaches the destination: %u stations reachable, but a %.1f kWh battery "
        "(%.1f kWh usable from a full charge) cannot bridge the remaining gaps",
        reached_stations, cap, car.UsableKwh(max_soc_anywhere));
  }
  return plan;
}

void Planner::Finish(Context& ctx, uint32_t dest_label, Plan* plan) {
  std::vector<uint32_t> path;
  for (uint32_t v = dest_label; v != kNone; v = ctx.labels[v].parent) path.push_back(v);
  std::reverse(path.begin(), path.end());
  const auto node_of = [&](uint32_t g) {
    return g < ctx.station_count ? station_nodes_[g] : g == ctx.origin() ? ctx.origin_node : ctx.request.destination;
  };
  const double cap = ctx.request.vehicle.battery_kwh;
  plan->status = PlanStatus::kOk;
  if (path.front() < ctx.station_count) {
    // The trip starts with a stop at the station the vehicle stands at: an empty first leg keeps
    // stops[i] between legs[i] and legs[i + 1].
    PlanLeg leg;
    leg.from_node = leg.to_node = station_nodes_[path.front()];
    leg.departure_s = leg.arrival_s = ctx.request.departure_s;
    leg.soc_start = leg.soc_end = ctx.request.vehicle.initial_soc;
    plan->legs.push_back(std::move(leg));
  }
  for (size_t i = 1; i < path.size(); ++i) {
    const uint32_t from = path[i - 1], to = path[i];
    const Context::Label& lf = ctx.labels[from];
    const Context::Label& lt = ctx.labels[to];
    if (from < ctx.station_count) {
      PlanStop stop;
      stop.station = from;
      stop.arrival_s = lf.arrival_s;
      stop.wait_s = lf.wait_s;
      stop.soc_in = lf.soc_in;
      stop.soc_out = lt.parent_soc_out;
      stop.charge_s = lt.parent_charge_s;
      stop.departure_s = stop.arrival_s + stop.wait_s + stop.charge_s;
      plan->waiting_s += stop.wait_s;
      plan->charging_s += stop.charge_s;
      plan->stops.push_back(stop);
    }
    PlanLeg leg;
    leg.from_node = node_of(from);
    leg.to_node = node_of(to);
    leg.cost = lt.route.cost;
    leg.level = lt.route.level;
    leg.departure_s = from < ctx.station_count ? plan->stops.back().departure_s : ctx.request.departure_s;
    leg.arrival_s = leg.departure_s + Seconds(leg.cost.time_ms);
    leg.soc_start = lt.parent_soc_out;
    leg.soc_end = leg.soc_start - Kwh(leg.cost.energy_mwh) / cap;
    if (ctx.request.with_paths) {
      for (ParetoRoute& r : EdgeRoutes(ctx, from, to, leg.cost.energy_mwh, true)) {
        if (r.cost == leg.cost && r.level == leg.level) {
          leg.steps = std::move(r.steps);
          break;
        }
      }
    }
    plan->driving_s += Seconds(leg.cost.time_ms);
    plan->legs.push_back(std::move(leg));
  }
  plan->arrival_s = plan->legs.empty() ? ctx.request.departure_s : plan->legs.back().arrival_s;
  plan->total_s = plan->arrival_s - ctx.request.departure_s;
  plan->stats = ctx.stats;
}

}  // namespace evr
