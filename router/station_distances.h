#ifndef EVROUTE_ROUTER_STATION_DISTANCES_H_
#define EVROUTE_ROUTER_STATION_DISTANCES_H_

#include <cstdint>
#include <memory>
#include <vector>

#include "router/routing_data.h"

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

  // One CH one-to-many search per station and metric, on `threads` threads.
  static std::shared_ptr<const StationDistances> Build(const RoutingData& data, int threads = 1);

  static constexpr uint32_t kUnreachable = ~uint32_t{0};
  uint32_t time_ms(uint32_t from, uint32_t to) const { return time_ms_[Index(from, to)]; }
  uint32_t energy_mwh(uint32_t from, uint32_t to) const { return energy_mwh_[Index(from, to)]; }
  uint32_t station_count() const { return stations_; }

 private:
  size_t Index(uint32_t from, uint32_t to) const { return static_cast<size_t>(from) * stations_ + to; }
  uint32_t stations_ = 0;
  std::vector<uint32_t> time_ms_, energy_mwh_;
};

}  // namespace evr

#endif  // EVROUTE_ROUTER_STATION_DISTANCES_H_
