#include "router/planner/plan_search.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"

namespace evr {

namespace {

constexpr double kMwhPerKwh = 1e6;
// Guards SOC arithmetic against rounding so that "exactly enough" never lands below the reserve.
constexpr double kSocSlack = 1e-9;

double Seconds(uint64_t ms) { return static_cast<double>(ms) / 1000.0; }
double Kwh(uint64_t mwh) { return static_cast<double>(mwh) / kMwhPerKwh; }
uint64_t BudgetMwh(double kwh) { return kwh <= 0 ? 0 : static_cast<uint64_t>(std::floor(kwh * kMwhPerKwh)); }
uint64_t Widen(uint32_t d) { return d == StationDistances::kUnreachable ? kInfDistance : uint64_t{d}; }

}  // namespace

Planner::PlanSearch::PlanSearch(Planner& planner, const PlanRequest& request, const WaitingOracle& oracle,
                                const ChargingModel& model)
    : planner_(planner),
      request_(request),
      oracle_(oracle),
      model_(model),
      car_(request.vehicle),
      cap_(request.vehicle.battery_kwh),
      node_count_(planner.data_.network.node_count()),
      station_count_(planner.data_.network.station_count()),
      origin_node_(request.origin_station.has_value() ? planner.station_nodes_[*request.origin_station]
                                                      : request.origin),
      extras_(request.vehicle.HasConsumptionExtras()),
      open_(planner.open_),
      curves_(planner.curves_),
      least_energy_(planner.least_energy_),
      least_time_(planner.least_time_) {
  const RoadNetworkView& n = planner.data_.network;
  if (car_.TakesEveryPoint()) {
    station_kw_ = n.station_max_kw;
    kw_index_ = planner.station_kw_index_;
    distinct_kw_ = &planner.distinct_kw_;
    return;
  }
  planner.vehicle_kw_.resize(station_count_);
  for (uint32_t s = 0; s < station_count_; ++s) {
    planner.vehicle_kw_[s] = static_cast<float>(VehicleStationKw(n, s, car_));
  }
  IndexStationPowers(planner.vehicle_kw_, &planner.vehicle_distinct_kw_, &planner.vehicle_kw_index_);
  station_kw_ = planner.vehicle_kw_;
  kw_index_ = planner.vehicle_kw_index_;
  distinct_kw_ = &planner.vehicle_distinct_kw_;
}

absl::StatusOr<Plan> Planner::PlanSearch::Run() {
  Plan plan;
  if (origin_node_ == request_.destination) {
    plan.status = PlanStatus::kOk;
    plan.arrival_s = request_.departure_s;
    return plan;
  }
  ComputeHeuristic();
  if (heuristic_s_[origin()] == kInf) {
    plan.reason = absl::StrCat("no road path from node ", origin_node_, " to node ", request_.destination);
    return plan;
  }
  absl::StatusOr<bool> direct = TryDirectDrive(&plan);
  if (!direct.ok()) return direct.status();
  if (*direct) return plan;

  StartLabels();
  MakeCurves();
  no_targets_.assign(node_count_, false);
  is_target_.assign(node_count_, false);
  while (!open_.empty()) {
    if (request_.interrupt != nullptr) {
      if (absl::Status status = request_.interrupt->Check(); !status.ok()) return status;
    }
    const PlannerOpenList::Entry top = open_.Pop();
    const uint32_t u = top.node;
    Label& lu = labels_[u];
    if (lu.settled) continue;
    if (top.kind == Kind::kBound) {
      WeighBound(top);
      continue;
    }
    if (top.kind == Kind::kEstimate) {
      if (absl::Status status = EvaluateEstimates(top); !status.ok()) return status;
      continue;
    }
    if (top.key > lu.g + heuristic_s_[u]) continue;  // a label improved since
    lu.settled = true;
    ++stats_.expanded;
    if (u == destination()) {
      Finish(u, &plan);
      if (!interrupted_.ok()) return interrupted_;  // the legs' paths were cut short
      plan.stats = stats_;
      return plan;
    }
    if (u < station_count_) ++reached_stations_;
    if (absl::Status status = Expand(u); !status.ok()) return status;
  }
  plan.stats = stats_;
  plan.reason = UnreachableReason();
  return plan;
}

uint32_t Planner::PlanSearch::NodeOf(uint32_t g) const {
  return g < station_count_ ? planner_.station_nodes_[g] : g == origin() ? origin_node_ : request_.destination;
}

// Heuristic: single-criterion CH driving time to the destination, admissible for driving time.
// With the station matrix, the range and estimate searches of each step become lookups; only the
// origin's row and the destination's column are searched, once per plan, by one upward search
// each against the stations' buckets.
void Planner::PlanSearch::ComputeHeuristic() {
  ContractionHierarchyQuery& ch_time = planner_.ch_time_;
  ContractionHierarchyQuery& ch_energy = planner_.ch_energy_;
  if (planner_.distances_ != nullptr) {
    const uint32_t s = station_count_;
    to_dest_.resize(s + 1);
    energy_to_dest_.resize(s + 1);
    origin_time_.resize(s + 1);
    origin_energy_.resize(s + 1);
    const StationDistances& d = *planner_.distances_;
    d.ToNode(ch_time, false, request_.destination, std::span<uint64_t>(to_dest_).first(s));
    d.ToNode(ch_energy, true, request_.destination, std::span<uint64_t>(energy_to_dest_).first(s));
    d.FromNode(ch_time, false, origin_node_, std::span<uint64_t>(origin_time_).first(s));
    d.FromNode(ch_energy, true, origin_node_, std::span<uint64_t>(origin_energy_).first(s));
    to_dest_[s] = origin_time_[s] = ch_time.Distance(origin_node_, request_.destination);
    energy_to_dest_[s] = origin_energy_[s] = ch_energy.Distance(origin_node_, request_.destination);
  } else {
    std::vector<uint32_t> sources = planner_.station_nodes_;
    sources.push_back(origin_node_);
    // Many ends against one: a PHAST sweep when the ends are many for the network's size.
    const bool sweep = static_cast<uint64_t>(node_count_) < 64 * uint64_t{sources.size()};
    if (!sweep) {
      to_dest_ = ch_time.ManyToOne(sources, request_.destination);
    } else {
      const std::vector<uint64_t> all = ch_time.AllToOne(request_.destination);
      for (uint32_t v : sources) to_dest_.push_back(all[v]);
    }
  }
  heuristic_s_.resize(station_count_ + 2, 0);
  for (uint32_t i = 0; i <= station_count_; ++i) {
    heuristic_s_[i] = to_dest_[i] == kInfDistance ? kInf : Seconds(to_dest_[i]);
  }
}

// Direct drive when the battery suffices: true with the plan made, false to search.
absl::StatusOr<bool> Planner::PlanSearch::TryDirectDrive(Plan* plan) {
  // Down to the destination's floor (the reserve unless min_arrival_soc is above it).
  const double floor = car_.ArrivalFloorSoc(false);
  const double usable = car_.initial_soc > floor ? (car_.initial_soc - floor) * cap_ : 0.0;
  std::vector<ParetoRoute> direct = EdgeRoutes(origin(), destination(), BudgetMwh(usable), false);
  if (!interrupted_.ok()) return interrupted_;
  if (direct.empty()) return false;
  labels_.resize(station_count_ + 2);
  Label& d = labels_[destination()];
  // Sorted by time: the front is the fastest, the back the most economic.
  d.route = request_.strategy == Strategy::kEconomic ? direct.back() : direct.front();
  d.parent = origin();
  d.arrival_s = request_.departure_s + Seconds(d.route.cost.time_ms);
  labels_[origin()].soc_in = car_.initial_soc;
  labels_[origin()].arrival_s = request_.departure_s;
  d.parent_soc_out = car_.initial_soc;
  Finish(destination(), plan);
  if (!interrupted_.ok()) return interrupted_;  // the legs' paths were cut short
  return true;
}

void Planner::PlanSearch::StartLabels() {
  labels_.assign(station_count_ + 2, {});
  Label& start = labels_[origin()];
  start.g = 0;
  start.arrival_s = request_.departure_s;
  start.soc_in = car_.initial_soc;
  open_.Reset(station_count_ + 2);
  // A remote oracle pays per call: evaluate that many lazy edges from the top of the open list
  // with one call. Evaluating an edge early never settles a label too soon, since every exact
  // entry it adds has a key no smaller than its estimate's, which was on top.
  lazy_batch_ = std::max<size_t>(1, oracle_.PreferredBatch());
  // With one edge per call, estimates first go on the open list as bounds (AddBound) and meet
  // the charging model and the oracle only if they come to the top: most never do. Batched
  // oracles weigh estimates at once, so that their calls stay one per batch.
  defer_ = lazy_batch_ == 1 && request_.defer_estimates;
  open_.PushExact(heuristic_s_[origin()], origin());
  if (request_.origin_station.has_value() && !Excluded(*request_.origin_station) &&
      heuristic_s_[*request_.origin_station] != kInf) {
    StartAtOriginStation();
  }
  reached_stations_ = 0;
  max_soc_anywhere_ = std::max(car_.initial_soc, car_.end_soc);
}

// Standing at a station: stopping here is a start of its own, after the wait for now.
void Planner::PlanSearch::StartAtOriginStation() {
  const uint32_t s0 = *request_.origin_station;
  const WaitQuery q{s0, request_.departure_s};
  double wait = 0;
  oracle_.ExpectedWait(std::span<const WaitQuery>(&q, 1), std::span<double>(&wait, 1));
  ++stats_.oracle_batches;
  ++stats_.oracle_queries;
  Label& ls = labels_[s0];
  ls.wait_s = std::max(0.0, wait);
  ls.g = ls.wait_s;
  ls.arrival_s = request_.departure_s;
  ls.soc_in = car_.initial_soc;
  open_.PushExact(ls.g + heuristic_s_[s0], s0);
}

// The charging curve of every distinct station power, for this vehicle.
void Planner::PlanSearch::MakeCurves() {
  curves_.clear();
  for (double kw : *distinct_kw_) curves_.push_back(model_.Curve(kw));
}

// A bound reached the top: weigh it into its estimate, whose key is no lower.
void Planner::PlanSearch::WeighBound(const PlannerOpenList::Entry& top) {
  ParetoRoute r{top.bound, 0, {}};
  Collect(ExpansionOf(top.parent), top.node, std::span<ParetoRoute>(&r, 1), true, top.limit);
  Flush();
}

// A lazy estimate reached the top: evaluate its edge exactly and re-insert, together with the
// lazy estimates right below it (up to lazy_batch_).
absl::Status Planner::PlanSearch::EvaluateEstimates(const PlannerOpenList::Entry& top) {
  uint32_t head = top.node, parent = top.parent;
  for (size_t taken = 0;;) {
    const Expansion e = ExpansionOf(parent);
    exact_routes_ = ExactRoutes(e, head);
    if (!interrupted_.ok()) return interrupted_;
    ++stats_.exact_evaluations;
    Collect(e, head, exact_routes_, false, labels_[head].g);
    if (++taken >= lazy_batch_) break;
    while (!open_.empty() && open_.top_kind() == Kind::kEstimate && labels_[open_.top_node()].settled) {
      open_.Pop();
    }
    if (open_.empty() || open_.top_kind() != Kind::kEstimate) break;
    const PlannerOpenList::Entry next = open_.Pop();
    head = next.node;
    parent = next.parent;
  }
  Flush();
  return absl::OkStatus();
}

// u was settled: its edges to the destination and to every unsettled station in range.
absl::Status Planner::PlanSearch::Expand(uint32_t u) {
  const Expansion e = ExpansionOf(u);
  uint64_t dest_energy = kInfDistance, dest_time = kInfDistance;
  LeastCosts(e, &dest_energy, &dest_time);
  AddEdges(e, dest_energy, dest_time);
  if (!interrupted_.ok()) return interrupted_;
  Flush();
  open_.AddBatch(u, true, &bounds_);
  return absl::OkStatus();
}

// Fills least_energy_ for every station (and least_time_ in lazy mode) and the destination's
// pair, from the matrix or by searches.
void Planner::PlanSearch::LeastCosts(const Expansion& e, uint64_t* dest_energy, uint64_t* dest_time) {
  // Every branch below writes all of least_energy_; least_time_ is read only in lazy mode.
  least_energy_.resize(station_count_);
  least_time_.resize(station_count_);
  if (planner_.distances_ == nullptr) {
    LeastCostsBySearch(e, dest_energy, dest_time);
    if (extras_) AdjustLeastCosts(dest_energy, dest_time);
    return;
  }
  if (e.at_station) {
    const StationDistances& d = *planner_.distances_;
    for (uint32_t w = 0; w < station_count_; ++w) {
      least_energy_[w] = Widen(d.energy_mwh(e.u, w));
      least_time_[w] = Widen(d.time_ms(e.u, w));
    }
    *dest_energy = energy_to_dest_[e.u];
    *dest_time = to_dest_[e.u];
  } else {
    std::copy_n(origin_energy_.begin(), station_count_, least_energy_.begin());
    std::copy_n(origin_time_.begin(), station_count_, least_time_.begin());
    *dest_energy = origin_energy_[station_count_];
    *dest_time = origin_time_[station_count_];
  }
  if (extras_) AdjustLeastCosts(dest_energy, dest_time);
  if (*dest_energy > e.budget) *dest_energy = kInfDistance;
}

// With consumption extras: least energy f E_min + a T_min, a lower bound of every route's, since
// the adjusted energy grows with both. Without lazy evaluation no times are known: T_min = 0.
void Planner::PlanSearch::AdjustLeastCosts(uint64_t* dest_energy, uint64_t* dest_time) {
  for (uint32_t w = 0; w < station_count_; ++w) {
    least_energy_[w] = AdjustedBound(least_energy_[w], request_.lazy ? least_time_[w] : 0);
  }
  *dest_energy = AdjustedBound(*dest_energy, *dest_time == kInfDistance ? 0 : *dest_time);
}

// Targets in range: the destination and every unsettled station whose least energy fits. One
// energy search bounded by the budget finds them; in lazy mode one time search, stopped once all
// of them are settled, gives the time half of the estimates.
void Planner::PlanSearch::LeastCostsBySearch(const Expansion& e, uint64_t* dest_energy, uint64_t* dest_time) {
  const std::vector<uint64_t>& dist = planner_.dist_;
  const std::vector<uint32_t>& station_nodes = planner_.station_nodes_;
  planner_.Search(e.from_node, true, extras_ ? car_.RawBudgetMwh(e.budget) : e.budget, no_targets_, 1);
  uint32_t in_range = 0;
  for (uint32_t w = 0; w < station_count_; ++w) {
    least_energy_[w] = dist[station_nodes[w]];
    if (least_energy_[w] != kInfDistance && !is_target_[station_nodes[w]]) {
      is_target_[station_nodes[w]] = true;
      ++in_range;
    }
  }
  *dest_energy = dist[request_.destination];
  if (*dest_energy != kInfDistance && !is_target_[request_.destination]) {
    is_target_[request_.destination] = true;
    ++in_range;
  }
  if (request_.lazy) {
    planner_.Search(e.from_node, false, kInfDistance, is_target_, in_range);
    for (uint32_t w = 0; w < station_count_; ++w) least_time_[w] = dist[station_nodes[w]];
    *dest_time = dist[request_.destination];
  }
  for (uint32_t w = 0; w < station_count_; ++w) is_target_[station_nodes[w]] = false;
  is_target_[request_.destination] = false;
}

// One estimate (lazy) or exact evaluation per edge from e.u: the destination first, then the
// stations in order.
void Planner::PlanSearch::AddEdges(const Expansion& e, uint64_t dest_energy, uint64_t dest_time) {
  if (request_.lazy) {
    // Cheap estimates: the least time and the least energy of the edge as if one route had both
    // (a lower bound on both criteria).
    if (dest_energy <= e.budget && dest_time != kInfDistance) {
      AddEstimate(e, destination(), {dest_time, dest_energy});
    }
  } else {
    EvaluateExactly(e, destination());
  }
  for (uint32_t w = 0; w < station_count_; ++w) {
    if (w == e.u || labels_[w].settled || least_energy_[w] > e.budget || heuristic_s_[w] == kInf || Excluded(w)) {
      continue;
    }
    // Stopping at the station the trip starts from is its own start label, not an edge.
    if (request_.origin_station == w) continue;
    if (request_.lazy) {
      if (least_time_[w] == kInfDistance) continue;
      AddEstimate(e, w, {least_time_[w], least_energy_[w]});
    } else {
      EvaluateExactly(e, w);
    }
  }
}

// Without lazy evaluation: the edge e.u -> w on its Pareto set. An interrupt shows in
// interrupted_, which Expand checks once all edges are collected.
void Planner::PlanSearch::EvaluateExactly(const Expansion& e, uint32_t w) {
  exact_routes_ = ExactRoutes(e, w);
  ++stats_.exact_evaluations;
  Collect(e, w, exact_routes_, false, labels_[w].g);
}

Planner::PlanSearch::Expansion Planner::PlanSearch::ExpansionOf(uint32_t u) const {
  const Label& lu = labels_[u];
  Expansion e;
  e.u = u;
  e.at_station = u < station_count_;
  e.station_kw = e.at_station ? station_kw_[u] : 0;
  e.soc_in = lu.soc_in;
  e.max_soc = e.at_station ? std::max(lu.soc_in, car_.end_soc) : lu.soc_in;
  e.budget = BudgetMwh(car_.UsableKwh(e.max_soc));
  e.ready_s = lu.arrival_s + lu.wait_s;
  if (e.at_station) e.ready_s += request_.stop_overhead_s;  // plugging in, paying
  e.from_node = e.at_station ? planner_.station_nodes_[u] : origin_node_;
  return e;
}

// The edge e.u -> w's routes for Collect at w's label: its Pareto set, cut at the longest drive
// that could still matter (TimeCapMs), less what every route adds beyond its drive (LeastExtraS).
// When the oracle answers locally, each route the search finds tells the label it would give w
// (LabelOf), and the cut falls to the best of them: a slower route's label is at least its drive
// time plus that least extra, so it cannot beat that one (nor tie it, as it would come after
// it). Not with consumption extras (their energies are set after the search, which may drop the
// route that set the cut) nor the economic strategy (it keeps the last route of the set).
std::vector<ParetoRoute> Planner::PlanSearch::ExactRoutes(const Expansion& e, uint32_t w) {
  const double limit = labels_[w].g;
  if (extras_ || request_.strategy == Strategy::kEconomic || !planner_.cut_leg_searches_) {
    return EdgeRoutes(e.u, w, e.budget, false, TimeCapMs(e, w, limit));
  }
  const double extra_s = LeastExtraS(e, w);
  const uint64_t first_cap = TimeCapMs(e, w, limit, extra_s);
  if (!oracle_.AnswersLocally()) return EdgeRoutes(e.u, w, e.budget, false, first_cap);
  double best = limit;
  bool cut = false;
  const TimeCapUpdate tighten = [&](const Cost& c) {
    uint64_t cap = c.time_ms;  // Collect keeps the fastest strategy's first route only
    if (request_.strategy != Strategy::kFastest) {
      best = std::min(best, LabelOf(e, w, c));
      cap = TimeCapMs(e, w, best, extra_s);
    }
    cut = cut || cap < first_cap;
    return cap;
  };
  std::vector<ParetoRoute> routes = EdgeRoutes(e.u, w, e.budget, false, first_cap, tighten);
  if (cut) ++stats_.cut_evaluations;
  return routes;
}

// A lower bound on what every route of the edge e.u -> w adds to w's label beyond its drive time
// (the charge at e.u and the placeholder at w; the wait counted 0): both taken at the edge's
// least energy (a bound for every level), where both are least. That holds where both grow with
// a route's energy: out of the origin (no charge there, and the SOC at w falls with the energy)
// and into the destination (no placeholder, and the charge grows with the need). Elsewhere 0: a
// strategy may raise a station's charge for a thirstier route, which lowers the placeholder at
// the next.
double Planner::PlanSearch::LeastExtraS(const Expansion& e, uint32_t w) {
  if (e.at_station && w != destination()) return 0;
  const uint64_t least = LeastEdgeEnergyMwh(e, w);
  if (least == kInfDistance) return 0;
  const std::optional<ChargeAndPlaceholder> x = ExtrasOf(e, w, Kwh(least) / cap_);
  if (!x.has_value()) return 0;
  // An infinite charge drops every route.
  return (std::isfinite(x->charge_s) ? x->charge_s : 0) + x->placeholder_s;
}

// The least energy of the edge e.u -> w out of the origin or into the destination: the plan's
// origin row or destination column when the station matrix made them (ComputeHeuristic), else
// the energy CH's distance (the same number).
uint64_t Planner::PlanSearch::LeastEdgeEnergyMwh(const Expansion& e, uint32_t w) {
  if (planner_.distances_ != nullptr) {
    if (!e.at_station) return origin_energy_[std::min(w, station_count_)];  // the destination last
    if (w == destination()) return energy_to_dest_[e.u];
  }
  return planner_.ch_energy_.Distance(e.from_node, NodeOf(w));
}

// What a route that uses `used` of the battery on the edge e.u -> w adds besides its drive and
// wait, as Collect and Flush weigh it: the charge at e.u to the strategy's target (infinite when
// that cannot be charged) and the placeholder at w (0 at the destination, and 0 where infinite,
// as Flush counts it). nullopt when the route does not fit.
std::optional<Planner::PlanSearch::ChargeAndPlaceholder> Planner::PlanSearch::ExtrasOf(const Expansion& e, uint32_t w,
                                                                                       double used) const {
  const double target = ChargeTarget(e, w, used);
  if (std::isnan(target)) return std::nullopt;
  ChargeAndPlaceholder x;
  x.charge_s = e.at_station ? Curve(e.u).SecondsToCharge(e.soc_in, target) : 0;
  const double placeholder = w < station_count_ ? Curve(w).SecondsToFull(target - used) : 0;
  x.placeholder_s = std::isfinite(placeholder) ? placeholder : 0;
  return x;
}

// The label Collect and Flush would give w from the route `cost` of the edge e.u -> w (kInf when
// they would drop it; no limit applied), with the oracle asked for that route's wait alone.
double Planner::PlanSearch::LabelOf(const Expansion& e, uint32_t w, const Cost& cost) {
  const double g_ready = e.ready_s - request_.departure_s;
  const double drive_s = Seconds(cost.time_ms);
  const std::optional<ChargeAndPlaceholder> x = ExtrasOf(e, w, Kwh(cost.energy_mwh) / cap_);
  if (!x.has_value() || !std::isfinite(x->charge_s)) return kInf;
  if (w >= station_count_) return g_ready + x->charge_s + drive_s;
  const WaitQuery query{w, e.ready_s + x->charge_s + drive_s};
  double wait = 0;
  oracle_.ExpectedWait(std::span<const WaitQuery>(&query, 1), std::span<double>(&wait, 1));
  ++stats_.oracle_queries;
  return g_ready + x->charge_s + drive_s + std::max(0.0, wait) + x->placeholder_s;
}

// Two reasons to stop an edge's search at a drive time, each a millisecond over against rounding:
// - Collect drops every route with g_ready + drive >= limit (the head's label only improves
//   until Collect runs, so a cap taken before the search still holds there);
// - a label at w with g + h(w) above the destination's g would come off the open list only after
//   the destination, which ends the search, and g >= g_ready + drive (charging, wait and the
//   placeholder add). The destination's g only falls, so that cap holds too.
// `extra_s`: a lower bound on what the charging, wait and placeholder add (LeastExtraS).
uint64_t Planner::PlanSearch::TimeCapMs(const Expansion& e, uint32_t w, double limit, double extra_s) const {
  const double g_ready = e.ready_s - request_.departure_s + extra_s;
  double cap_s = limit - g_ready;
  if (const double dest_g = labels_[destination()].g; w != destination() && dest_g != kInf) {
    cap_s = std::min(cap_s, dest_g - heuristic_s_[w] - g_ready);
  }
  const double cap_ms = cap_s * 1000;
  if (!(cap_ms < 1e15)) return kInfDistance;  // no limit yet (or none that fits)
  return cap_ms <= 0 ? 0 : static_cast<uint64_t>(std::ceil(cap_ms)) + 1;
}

// What to charge to at e.u before driving a route that uses `used` of the battery to w, by the
// strategy; NaN when the route does not fit.
double Planner::PlanSearch::ChargeTarget(const Expansion& e, uint32_t w, double used) const {
  const double need = car_.ArrivalFloorSoc(w < station_count_) + used + kSocSlack;
  double target = std::max(e.soc_in, need);
  if (target > e.max_soc + kSocSlack) return std::numeric_limits<double>::quiet_NaN();
  if (!e.at_station) return std::min(target, e.max_soc);  // no charging here; the slack stays
  switch (request_.strategy) {
    case Strategy::kMinCharge:
      break;
    case Strategy::kCharge80:
      target = std::max(target, 0.8);
      break;
    case Strategy::kFullCharge:
      target = std::max(target, car_.end_soc);
      break;
    case Strategy::kAdaptive:
    case Strategy::kFastest:
    case Strategy::kEconomic:
      // Keep charging while the next station would charge slower than this one does now.
      if (w < station_count_) {
        const double next_kw = model_.ChargeKw(station_kw_[w]);
        if (model_.PowerAt(target, e.station_kw) > next_kw) {
          const double lo = std::max(target, ChargingModel::kPhaseSwitchSoc);
          target = model_.PowerAt(lo, e.station_kw) <= next_kw
                       ? lo
                       : std::max(lo, model_.SocWherePowerFallsTo(next_kw, e.station_kw));
        }
      }
      break;
  }
  return std::min(target, e.max_soc);
}

// Weighs every route of one edge e.u -> w; after all edges of one expansion, Flush asks the
// oracle once for all that were collected and keeps, per head, the best. Exact edges update the
// head's label; estimates only go on the open list, if below `limit`.
void Planner::PlanSearch::Collect(const Expansion& e, uint32_t w, std::span<ParetoRoute> routes, bool estimate,
                                  double limit) {
  if (routes.empty() || labels_[w].settled) return;
  if (request_.strategy == Strategy::kFastest) routes = routes.first(1);
  if (request_.strategy == Strategy::kEconomic) routes = routes.last(1);
  const double g_ready = e.ready_s - request_.departure_s;
  for (ParetoRoute& r : routes) {
    // Flush keeps only weights below the limit, and the weight is at least the sum so far (the
    // terms left are >= 0, and rounded sums are monotone): skip the charging model.
    const double drive_s = Seconds(r.cost.time_ms);
    if (g_ready + drive_s >= limit) continue;
    const double used = Kwh(r.cost.energy_mwh) / cap_;
    const double target = ChargeTarget(e, w, used);
    if (std::isnan(target)) continue;
    ++stats_.routes_considered;
    const double charge_s = e.at_station ? Curve(e.u).SecondsToCharge(e.soc_in, target) : 0;
    if (!std::isfinite(charge_s) || g_ready + charge_s + drive_s >= limit) continue;
    const double arrival = e.ready_s + charge_s + drive_s;
    candidates_.push_back({e.u, w, std::move(r), g_ready, target, charge_s, arrival, target - used, estimate, limit});
    if (w < station_count_) queries_.push_back({w, arrival});
  }
}

// A lower bound, without the charging model's exp/log, on the key Collect and Flush would give
// the estimate e.u -> w over `bound` (ChargingCurve::LeastSeconds for both charging times; the
// wait counts 0). Nothing when the estimate would be dropped.
void Planner::PlanSearch::AddBound(const Expansion& e, uint32_t w, const Cost& bound) {
  const double limit = labels_[w].g;
  const double g_ready = e.ready_s - request_.departure_s;
  const double drive_s = Seconds(bound.time_ms);
  if (g_ready + drive_s >= limit) return;
  const double used = Kwh(bound.energy_mwh) / cap_;
  const double target = ChargeTarget(e, w, used);
  if (std::isnan(target)) return;
  const double charge_lb = e.at_station ? Curve(e.u).LeastSeconds(e.soc_in, target) : 0;
  if (!std::isfinite(charge_lb) || g_ready + charge_lb + drive_s >= limit) return;
  double full_lb = w < station_count_ ? Curve(w).LeastSeconds(target - used, car_.end_soc) : 0;
  if (!std::isfinite(full_lb)) full_lb = 0;  // the placeholder counts 0 there
  bounds_.push_back({g_ready + charge_lb + drive_s + full_lb + heuristic_s_[w], w, bound, limit});
}

// An expansion's estimate of the edge e.u -> w, from its least time and least energy.
void Planner::PlanSearch::AddEstimate(const Expansion& e, uint32_t w, const Cost& bound) {
  if (defer_) return AddBound(e, w, bound);
  ParetoRoute r{bound, 0, {}};
  Collect(e, w, std::span<ParetoRoute>(&r, 1), true, labels_[w].g);
}

// One oracle call for every collected candidate; then each candidate below its limit updates
// its head's label (exact) or goes on the open list (estimate).
void Planner::PlanSearch::Flush() {
  waits_.assign(queries_.size(), 0);
  if (!queries_.empty()) {
    oracle_.ExpectedWait(queries_, waits_);
    ++stats_.oracle_batches;
    stats_.oracle_queries += queries_.size();
  }
  size_t q = 0;
  for (Candidate& c : candidates_) {
    const bool next_is_station = c.to < station_count_;
    const double wait = next_is_station ? std::max(0.0, waits_[q++]) : 0;
    Label& lw = labels_[c.to];
    const double limit = c.estimate ? c.limit : lw.g;
    const double partial = c.g_ready + c.charge_s + Seconds(c.route.cost.time_ms) + wait;
    if (lw.settled || partial >= limit) continue;  // the placeholder only adds
    const double placeholder = next_is_station ? Curve(c.to).SecondsToFull(c.soc_at_next) : 0;
    const double g = partial + (std::isfinite(placeholder) ? placeholder : 0);
    if (g >= limit) continue;
    if (c.estimate) {
      // Estimates come only from expanding c.from, one flush per expansion.
      if (defer_) {
        open_.PushEstimate(g + heuristic_s_[c.to], c.to, c.from);
      } else {
        pending_.push_back({g + heuristic_s_[c.to], c.to, {}, 0});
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
    open_.PushExact(g + heuristic_s_[c.to], c.to);
  }
  if (!pending_.empty()) open_.AddBatch(candidates_.front().from, false, &pending_);
  candidates_.clear();
  queries_.clear();
}

std::string Planner::PlanSearch::UnreachableReason() {
  const uint64_t least = planner_.ch_energy_.Distance(origin_node_, request_.destination);
  if (reached_stations_ == 0) {
    return absl::StrFormat(
        "no charging station within range of the origin: %.1f kWh usable at departure, and the destination needs "
        "at least %.1f kWh%s",
        car_.UsableKwh(car_.initial_soc), Kwh(least), TargetsNote());
  }
  return absl::StrFormat(
      "no sequence of charging stops reaches the destination: %u stations reachable, but a %.1f kWh battery "
      "(%.1f kWh usable from a full charge) cannot bridge the remaining gaps%s",
      reached_stations_, cap_, car_.UsableKwh(max_soc_anywhere_), TargetsNote());
}

// The SOC targets beyond the reserve, for an unreachable plan's reason.
std::string Planner::PlanSearch::TargetsNote() const {
  std::string note;
  if (car_.min_arrival_soc > car_.reserve_soc) {
    absl::StrAppendFormat(&note, " min_arrival_soc %g at the destination", car_.min_arrival_soc);
  }
  if (car_.min_charger_arrival_soc > car_.reserve_soc) {
    absl::StrAppendFormat(&note, "%s min_charger_arrival_soc %g at stations", note.empty() ? "" : " and",
                          car_.min_charger_arrival_soc);
  }
  if (note.empty()) return note;
  return absl::StrFormat(" under the SOC targets%s (stops charge to end_soc %g at most)", note, car_.end_soc);
}

std::vector<ParetoRoute> Planner::PlanSearch::EdgeRoutes(uint32_t from, uint32_t to, uint64_t budget_mwh,
                                                         bool with_paths, uint64_t max_time_ms,
                                                         const TimeCapUpdate& tighten) {
  ++stats_.pareto_queries;
  ParetoRouter& router = planner_.router_;
  const std::vector<StationTreesView>& trees = planner_.data_.trees;
  std::vector<ParetoRoute> routes;
  // With consumption extras, every route fitting the budget has a B(v) energy within raw_budget:
  // the B(v) sets up to it, adjusted, are the exact sets of the vehicle's energy.
  const uint64_t adjusted_budget = budget_mwh;
  if (extras_) budget_mwh = car_.RawBudgetMwh(budget_mwh);
  // Station pairs or trees answer station -> station within their budget; the ends' legs need
  // the trees.
  const bool station_sets = router.station_sets_budget() > 0 && router.station_sets_budget() >= budget_mwh;
  const bool station_trees = !trees.empty() && trees[0].budget() >= budget_mwh;
  if (from < station_count_ && to < station_count_ && station_sets) {
    routes = router.StationRoutes(from, to, with_paths, kInfDistance, max_time_ms);
    if (!router.interrupted().ok()) interrupted_ = router.interrupted();
  } else if (from == origin() && to < station_count_ && station_trees && !with_paths) {
    if (!MakeTrees(origin_trees_, origin_trees_budget_, true, origin_node_, budget_mwh)) return {};
    routes = router.RoutesFromTrees(origin_trees_, to, budget_mwh);
  } else if (from < station_count_ && to == destination() && station_trees && !with_paths) {
    if (!MakeTrees(destination_trees_, destination_trees_budget_, false, request_.destination, budget_mwh)) return {};
    routes = router.RoutesToTrees(from, destination_trees_, budget_mwh);
  } else if (from == origin() && to != destination()) {
    // Every leg out of the origin shares its source: one pair of bound sweeps from it serves them.
    routes = router.RoutesFromSource(origin_node_, NodeOf(to), budget_mwh, max_time_ms, with_paths, tighten);
    if (!router.interrupted().ok()) interrupted_ = router.interrupted();
  } else {
    routes = router.Routes(NodeOf(from), NodeOf(to), budget_mwh, 0, with_paths, max_time_ms, tighten);
    if (!router.interrupted().ok()) interrupted_ = router.interrupted();
  }
  std::erase_if(routes, [&](const ParetoRoute& r) { return r.cost.energy_mwh > budget_mwh; });
  if (extras_) AdjustRoutes(routes, adjusted_budget);
  return routes;
}

void Planner::PlanSearch::AdjustRoutes(std::vector<ParetoRoute>& routes, uint64_t budget_mwh) const {
  for (ParetoRoute& r : routes) r.cost.energy_mwh = car_.AdjustedEnergyMwh(r.cost.energy_mwh, r.cost.time_ms);
  // Sorted by time; a route stays if it uses less than every faster one.
  uint64_t least = kInfDistance;
  std::erase_if(routes, [&](const ParetoRoute& r) {
    if (r.cost.energy_mwh > budget_mwh || r.cost.energy_mwh >= least) return true;
    least = r.cost.energy_mwh;
    return false;
  });
}

uint64_t Planner::PlanSearch::AdjustedBound(uint64_t energy_mwh, uint64_t time_ms) const {
  if (energy_mwh == kInfDistance || time_ms == kInfDistance) return kInfDistance;
  return car_.AdjustedEnergyMwh(energy_mwh, time_ms);
}

// The origin's or destination's trees for at least `budget_mwh`; false (interrupted_ set) when
// the interrupt stopped their search.
bool Planner::PlanSearch::MakeTrees(std::vector<SearchTree>& trees, std::optional<uint64_t>& made_budget, bool forward,
                                    uint32_t node, uint64_t budget_mwh) {
  if (made_budget.has_value() && *made_budget >= budget_mwh) return true;
  // A larger budget's trees hold every route of a smaller one; CombineTrees cuts at the budget.
  ParetoRouter& router = planner_.router_;
  trees = forward ? router.ForwardTrees(node, budget_mwh) : router.BackwardTrees(node, budget_mwh);
  if (!router.interrupted().ok()) {
    interrupted_ = router.interrupted();
    return false;
  }
  made_budget = budget_mwh;
  return true;
}

void Planner::PlanSearch::Finish(uint32_t dest_label, Plan* plan) {
  std::vector<uint32_t> path;
  for (uint32_t v = dest_label; v != kNone; v = labels_[v].parent) path.push_back(v);
  std::reverse(path.begin(), path.end());
  plan->status = PlanStatus::kOk;
  if (path.front() < station_count_) {
    // The trip starts with a stop at the station the vehicle stands at: an empty first leg keeps
    // stops[i] between legs[i] and legs[i + 1].
    PlanLeg leg;
    leg.from_node = leg.to_node = planner_.station_nodes_[path.front()];
    leg.departure_s = leg.arrival_s = request_.departure_s;
    leg.soc_start = leg.soc_end = car_.initial_soc;
    plan->legs.push_back(std::move(leg));
  }
  for (size_t i = 1; i < path.size(); ++i) AddStopAndLeg(path[i - 1], path[i], plan);
  plan->arrival_s = plan->legs.empty() ? request_.departure_s : plan->legs.back().arrival_s;
  plan->total_s = plan->arrival_s - request_.departure_s;
  plan->stats = stats_;
}

// The stop at `from` (if a station) and the leg from -> to, as the labels chose them.
void Planner::PlanSearch::AddStopAndLeg(uint32_t from, uint32_t to, Plan* plan) {
  const Label& lf = labels_[from];
  const Label& lt = labels_[to];
  if (from < station_count_) {
    PlanStop stop;
    stop.station = from;
    stop.arrival_s = lf.arrival_s;
    stop.wait_s = lf.wait_s;
    stop.soc_in = lf.soc_in;
    stop.soc_out = lt.parent_soc_out;
    stop.charge_s = lt.parent_charge_s;
    stop.overhead_s = request_.stop_overhead_s;
    stop.power_kw = static_cast<double>(station_kw_[from]);
    stop.departure_s = stop.arrival_s + stop.wait_s + stop.overhead_s + stop.charge_s;
    plan->waiting_s += stop.wait_s;
    plan->overhead_s += stop.overhead_s;
    plan->charging_s += stop.charge_s;
    plan->stops.push_back(stop);
  }
  PlanLeg leg;
  leg.from_node = NodeOf(from);
  leg.to_node = NodeOf(to);
  leg.cost = lt.route.cost;
  leg.level = lt.route.level;
  leg.departure_s = from < station_count_ ? plan->stops.back().departure_s : request_.departure_s;
  leg.arrival_s = leg.departure_s + Seconds(leg.cost.time_ms);
  leg.soc_start = lt.parent_soc_out;
  leg.soc_end = leg.soc_start - Kwh(leg.cost.energy_mwh) / cap_;
  if (request_.with_paths) {
    // The route's steps: its edge again, with paths, and the route of the same cost and level.
    // Cut at the route's energy and time, the search stays inside the route's box.
    for (ParetoRoute& r : EdgeRoutes(from, to, leg.cost.energy_mwh, true, leg.cost.time_ms)) {
      if (r.cost == leg.cost && r.level == leg.level) {
        leg.steps = std::move(r.steps);
        break;
      }
    }
  }
  plan->driving_s += Seconds(leg.cost.time_ms);
  plan->legs.push_back(std::move(leg));
}

}  // namespace evr
