#ifndef EVROUTE_ROUTER_PLANNER_STATION_DISTANCES_H_
#define EVROUTE_ROUTER_PLANNER_STATION_DISTANCES_H_

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "router/search/contraction_hierarchy.h"
#include "router/search/routing_data.h"

namespace evr {

// Least driving time and least energy between every ordered pair of stations, each over the
// cheapest alternative of every arc (so a lower bound for every Pareto route of every speed
// level). The planner's per-step range and estimate searches become lookups. Immutable: one
// object can serve every planner (thread) over the same data set.
class StationDistances {
 public:
  // Above this many stations the matrix (8 bytes per pair) is not worth its memory; Build
  // returns nullptr and the planner searches instead.
  static constexpr uint32_t kMaxStations = 4096;

  // Bucket many-to-many per metric (one upward search per station and direction), the rows on
  // `threads` threads.
  static std::shared_ptr<const StationDistances> Build(const RoutingData& data, int threads = 1);

  static constexpr uint32_t kUnreachable = ~uint32_t{0};
  uint32_t time_ms(uint32_t from, uint32_t to) const { return time_ms_[Index(from, to)]; }
  uint32_t energy_mwh(uint32_t from, uint32_t to) const { return energy_mwh_[Index(from, to)]; }
  uint32_t station_count() const { return stations_; }

  // Least time or energy from `node` to every station (`out`, one per station), or from every
  // station to `node`: one upward search that scans the stations' buckets. For a plan's origin
  // row and destination column. `query` must be over the metric's CH (data.ch_time/ch_energy).
  void FromNode(ContractionHierarchyQuery& query, bool energy, uint32_t node, std::span<uint64_t> out) const {
    query.ScanBuckets(node, energy ? to_energy_ : to_time_, out);
  }
  void ToNode(ContractionHierarchyQuery& query, bool energy, uint32_t node, std::span<uint64_t> out) const {
    query.ScanBuckets(node, energy ? from_energy_ : from_time_, out);
  }

 private:
  size_t Index(uint32_t from, uint32_t to) const { return static_cast<size_t>(from) * stations_ + to; }
  uint32_t stations_ = 0;
  std::vector<uint32_t> time_ms_, energy_mwh_;
  ChBuckets to_time_, to_energy_, from_time_, from_energy_;  // toward / from the stations
};

}  // namespace evr

#endif  // EVROUTE_ROUTER_PLANNER_STATION_DISTANCES_H_
