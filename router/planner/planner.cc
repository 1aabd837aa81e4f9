#include "router/planner/planner.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <utility>

#include "absl/strings/str_cat.h"
#include "router/planner/plan_search.h"

namespace evr {

void ZeroOracle::ExpectedWait(std::span<const WaitQuery> queries, std::span<double> wait_s) const {
  for (size_t i = 0; i < queries.size() && i < wait_s.size(); ++i) wait_s[i] = 0;
}

const char* StrategyName(Strategy strategy) {
  switch (strategy) {
    case Strategy::kAdaptive:
      return "adaptive";
    case Strategy::kMinCharge:
      return "min-charge";
    case Strategy::kCharge80:
      return "charge-80";
    case Strategy::kFullCharge:
      return "full-charge";
    case Strategy::kFastest:
      return "fastest";
    case Strategy::kEconomic:
      return "economic";
  }
  return "unknown";
}

Planner::Planner(const RoutingData& data, std::shared_ptr<const StationDistances> distances)
    : data_(data),
      router_(data),
      ch_time_(data.ch_time),
      ch_energy_(data.ch_energy),
      station_nodes_(data.network.station_node.begin(), data.network.station_node.end()),
      distances_(distances != nullptr && distances->station_count() == data.network.station_count()
                     ? std::move(distances)
                     : StationDistances::Build(data)) {
  const RoadNetworkView& n = data_.network;
  IndexStationPowers(n.station_max_kw, &distinct_kw_, &station_kw_index_);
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

void IndexStationPowers(std::span<const float> kw, std::vector<double>* distinct, std::vector<uint32_t>* index) {
  // A NaN power (which the import rejects) would break the sort: such stations share one
  // entry at the end, whose curve cannot charge, as ChargingModel answers for NaN. So do
  // stations where no point fits, which the planner never stops at.
  auto unusable = [](double p) { return std::isnan(p) || p < 0; };
  distinct->clear();
  index->clear();
  for (double p : kw) {
    if (!unusable(p)) distinct->push_back(p);
  }
  std::sort(distinct->begin(), distinct->end());
  distinct->erase(std::unique(distinct->begin(), distinct->end()), distinct->end());
  const uint32_t nan_index = static_cast<uint32_t>(distinct->size());
  for (double p : kw) {
    index->push_back(unusable(p) ? nan_index
                                 : static_cast<uint32_t>(std::lower_bound(distinct->begin(), distinct->end(), p) -
                                                         distinct->begin()));
  }
  distinct->push_back(std::numeric_limits<double>::quiet_NaN());
}

double VehicleStationKw(const RoadNetworkView& n, uint32_t s, const Vehicle& vehicle) {
  if (vehicle.TakesEveryPoint()) return n.station_max_kw[s];
  if (!n.has_plugs())
    return n.station_points[s] > 0 ? vehicle.PointKw(kAnyConnector, static_cast<double>(n.station_max_kw[s])) : -1;
  double best = -1;  // no allocation per station, as StationPlugs would make: this runs per plan
  for (uint32_t g = n.station_first_plug[s]; g < n.station_first_plug[s + 1]; ++g) {
    if (n.plug_points[g] > 0)
      best = std::max(best, vehicle.PointKw(n.plug_connectors[g], static_cast<double>(n.plug_kw[g])));
  }
  return best;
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

absl::StatusOr<Plan> Planner::PlanTrip(const PlanRequest& request, const WaitingOracle& oracle) {
  const uint32_t node_count = data_.network.node_count();
  if (request.origin >= node_count || request.destination >= node_count) {
    return absl::InvalidArgumentError(absl::StrCat("plan: origin ", request.origin, " or destination ",
                                                   request.destination, " is not a node (the network has ", node_count,
                                                   ")"));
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
  if (!std::isfinite(request.stop_overhead_s) || request.stop_overhead_s < 0) {
    return absl::InvalidArgumentError(
        absl::StrCat("plan: stop_overhead_s must be a finite number >= 0 (seconds), got ", request.stop_overhead_s));
  }
  absl::StatusOr<ChargingModel> model = ChargingModel::Create(request.vehicle);
  if (!model.ok()) return model.status();
  router_.set_interrupt(request.interrupt);
  absl::StatusOr<Plan> plan =
      request.vias.empty() ? PlanSearch(*this, request, oracle, *model).Run() : PlanWithVias(request, oracle);
  if (!plan.ok() || request.alternatives == 0 || plan->status != PlanStatus::kOk) return plan;
  if (absl::Status s = AddAlternatives(request, oracle, &*plan); !s.ok()) return s;
  return plan;
}

}  // namespace evr
