// Alternative plans (issue #18 item 6): other stop sequences, found by planning again with the
// stations of the plans found so far excluded, one more each time (as Yen's k shortest paths
// branch on a path's arcs, here on a plan's stations).
#include <algorithm>
#include <set>
#include <utility>
#include <vector>

#include "router/planner/planner.h"

namespace evr {
namespace {

// The stations a plan charges at, sorted: what tells two plans apart. A via that is a station
// counts only if the plan charges there.
std::vector<uint32_t> ChargingStations(const Plan& plan) {
  std::vector<uint32_t> stations;
  for (const PlanStop& stop : plan.stops) {
    if (stop.station != PlanStop::kNoStation && (stop.via < 0 || stop.charge_s > 0)) stations.push_back(stop.station);
  }
  std::sort(stations.begin(), stations.end());
  stations.erase(std::unique(stations.begin(), stations.end()), stations.end());
  return stations;
}

}  // namespace

// Each plan found branches into one re-plan per station it charges at, with that station
// excluded on top of the plan's own exclusions; the fastest new station set not seen yet is the
// next alternative. At most (alternatives + 1) x stops re-plans, each a whole PlanTrip.
absl::Status Planner::AddAlternatives(const PlanRequest& request, const WaitingOracle& oracle, Plan* best) {
  struct Candidate {
    Plan plan;
    std::vector<uint32_t> excluded;  // on top of the request's
  };
  const uint32_t station_count = data_.network.station_count();
  std::set<std::vector<uint32_t>> seen = {ChargingStations(*best)};
  std::set<std::vector<uint32_t>> tried;
  std::vector<Candidate> candidates;
  PlanRequest again = request;
  again.alternatives = 0;
  const auto branch = [&](const Plan& from, const std::vector<uint32_t>& excluded) -> absl::Status {
    for (uint32_t s : ChargingStations(from)) {
      std::vector<uint32_t> more = excluded;
      more.push_back(s);
      std::sort(more.begin(), more.end());
      if (!tried.insert(more).second) continue;
      again.station_excluded = request.station_excluded;
      again.station_excluded.resize(station_count, false);
      for (uint32_t x : more) again.station_excluded[x] = true;
      absl::StatusOr<Plan> plan = PlanTrip(again, oracle);
      if (!plan.ok()) return plan.status();
      if (plan->status != PlanStatus::kOk || !seen.insert(ChargingStations(*plan)).second) continue;
      candidates.push_back({*std::move(plan), std::move(more)});
    }
    return absl::OkStatus();
  };
  if (absl::Status s = branch(*best, {}); !s.ok()) return s;
  while (best->alternatives.size() < request.alternatives && !candidates.empty()) {
    const auto next =
        std::min_element(candidates.begin(), candidates.end(),
                         [](const Candidate& a, const Candidate& b) { return a.plan.total_s < b.plan.total_s; });
    Candidate c = std::move(*next);
    candidates.erase(next);
    if (absl::Status s = branch(c.plan, c.excluded); !s.ok()) return s;
    best->alternatives.push_back(std::move(c.plan));
  }
  // A re-plan with more exclusions is no faster for an exact planner, but the strategies are
  // heuristics: sort, so that the order is the promised one.
  std::stable_sort(best->alternatives.begin(), best->alternatives.end(),
                   [](const Plan& a, const Plan& b) { return a.total_s < b.total_s; });
  return absl::OkStatus();
}

}  // namespace evr
