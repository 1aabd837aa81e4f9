#ifndef EVROUTE_TESTS_PLANNER_BRUTE_FORCE_H_
#define EVROUTE_TESTS_PLANNER_BRUTE_FORCE_H_

// The slow, obviously right reference for the charging-route planner on small instances: every
// sequence of at most `max_stops` distinct stations, every Pareto route of every leg, and charge
// targets on a fine SOC grid plus the exact "just enough for this route" values. Per sequence a
// label front (time, SOC) is carried from stop to stop; a label is dropped only when another is
// no later and has no less charge, which is exact when waits do not depend on the arrival time
// (use a time-independent oracle: with time-dependent waits arriving later can pay off).

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "router/model/charging_model.h"
#include "router/planner/planner.h"
#include "router/search/pareto_router.h"
#include "router/search/routing_data.h"

namespace evr::testing {

struct BruteForceResult {
  bool reachable = false;
  double total_s = std::numeric_limits<double>::infinity();
  std::vector<uint32_t> stations;  // the best sequence
  uint64_t sequences = 0;
};

namespace brute_force_internal {

struct Label {
  double t;  // seconds since departure
  double soc;
};

// Keeps the labels no other label beats in both time and SOC.
inline std::vector<Label> Front(std::vector<Label> labels) {
  std::sort(labels.begin(), labels.end(),
            [](const Label& a, const Label& b) { return a.t != b.t ? a.t < b.t : a.soc > b.soc; });
  std::vector<Label> kept;
  for (const Label& l : labels) {
    if (kept.empty() || l.soc > kept.back().soc + 1e-12) kept.push_back(l);
  }
  return kept;
}

}  // namespace brute_force_internal

// `candidates`: the stations to combine (keep it small: sequences grow as candidates^max_stops).
inline BruteForceResult BruteForcePlan(const RoutingData& data, ParetoRouter& router, const PlanRequest& req,
                                       const WaitingOracle& oracle, std::span<const uint32_t> candidates,
                                       int max_stops = 3, double grid = 0.01) {
  using brute_force_internal::Label;
  const Vehicle& car = req.vehicle;
  const ChargingModel model = *ChargingModel::Create(car);
  const RoadNetworkView& n = data.network;
  const size_t c = candidates.size();
  // Points: candidates 0..c-1, origin c, destination c + 1.
  const auto node_of = [&](size_t p) {
    return p < c ? n.station_node[candidates[p]] : p == c ? req.origin : req.destination;
  };
  const uint64_t budget =
      static_cast<uint64_t>(std::floor(car.UsableKwh(std::max(car.initial_soc, car.end_soc)) * 1e6));
  std::vector<std::vector<std::vector<ParetoRoute>>> routes(c + 2, std::vector<std::vector<ParetoRoute>>(c + 2));
  for (size_t a = 0; a <= c; ++a) {
    for (size_t b = 0; b < c + 2; ++b) {
      if (a != b && b != c) routes[a][b] = router.Routes(node_of(a), node_of(b), budget);
    }
  }
  const auto used_soc = [&](const ParetoRoute& r) {
    return static_cast<double>(r.cost.energy_mwh) / 1e6 / car.battery_kwh;
  };
  const double slack = 1e-9;

  BruteForceResult best;
  std::vector<size_t> seq;
  // Labels on arrival at the last point of `seq` (or at the origin, before any leg).
  const auto extend = [&](auto&& self, size_t at, const std::vector<Label>& arrived) -> void {
    // Leave `at` towards every next point; at a station, charge first.
    std::vector<Label> leaving;
    if (at == c) {
      leaving = arrived;
    } else {
      const uint32_t station = candidates[at];
      const double kw = n.station_max_kw[station];
      for (const Label& l : arrived) {
        const WaitQuery q{station, req.departure_s + l.t};
        double wait = 0;
        oracle.ExpectedWait({&q, 1}, {&wait, 1});
        const double ready = l.t + std::max(0.0, wait);
        const double top = std::max(l.soc, car.end_soc);
        std::vector<double> targets = {l.soc};
        for (double g = std::ceil(l.soc / grid) * grid; g <= top + slack; g += grid) {
          if (g > l.soc) targets.push_back(std::min(g, top));
        }
        targets.push_back(top);
        for (size_t next = 0; next < c + 2; ++next) {
          for (const ParetoRoute& r : routes[at][next]) {
            const double need = car.reserve_soc + used_soc(r) + slack;
            if (need > l.soc && need <= top) targets.push_back(need);
          }
        }
        for (double target : targets) {
          const double charge = target > l.soc ? model.SecondsToCharge(l.soc, target, kw) : 0.0;
          if (std::isfinite(charge)) leaving.push_back({ready + charge, target});
        }
      }
      leaving = brute_force_internal::Front(std::move(leaving));
    }
    for (size_t next = 0; next < c + 2; ++next) {
      if (next == c || next == at || std::find(seq.begin(), seq.end(), next) != seq.end()) continue;
      const bool to_destination = next == c + 1;
      if (!to_destination && static_cast<int>(seq.size()) >= max_stops) continue;
      std::vector<Label> reached;
      for (const Label& l : leaving) {
        for (const ParetoRoute& r : routes[at][next]) {
          const double soc = l.soc - used_soc(r);
          if (soc < car.reserve_soc - slack) continue;
          reached.push_back({l.t + static_cast<double>(r.cost.time_ms) / 1000, soc});
        }
      }
      if (reached.empty()) continue;
      if (to_destination) {
        ++best.sequences;
        for (const Label& l : reached) {
          if (l.t < best.total_s) {
            best.total_s = l.t;
            best.reachable = true;
            best.stations.clear();
            for (size_t p : seq) best.stations.push_back(candidates[p]);
          }
        }
        continue;
      }
      seq.push_back(next);
      self(self, next, brute_force_internal::Front(std::move(reached)));
      seq.pop_back();
    }
  };
  if (req.origin == req.destination) {
    best.reachable = true;
    best.total_s = 0;
    return best;
  }
  extend(extend, c, {Label{0, car.initial_soc}});
  return best;
}

}  // namespace evr::testing

#endif  // EVROUTE_TESTS_PLANNER_BRUTE_FORCE_H_
