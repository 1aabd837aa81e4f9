#include "router/planner/station_distances.h"

#include <algorithm>
#include <atomic>
#include <span>
#include <thread>

#include "router/search/contraction_hierarchy.h"

namespace evr {

std::shared_ptr<const StationDistances> StationDistances::Build(const RoutingData& data, int threads) {
  const uint32_t s = data.network.station_count();
  if (s > kMaxStations) return nullptr;
  auto d = std::make_shared<StationDistances>();
  d->stations_ = s;
  d->time_ms_.assign(static_cast<size_t>(s) * s, kUnreachable);
  d->energy_mwh_.assign(static_cast<size_t>(s) * s, kUnreachable);
  const std::span<const uint32_t> nodes = data.network.station_node;
  {
    ContractionHierarchyQuery time_query(data.ch_time), energy_query(data.ch_energy);
    d->to_time_ = time_query.MakeBuckets(nodes, true);
    d->from_time_ = time_query.MakeBuckets(nodes, false);
    d->to_energy_ = energy_query.MakeBuckets(nodes, true);
    d->from_energy_ = energy_query.MakeBuckets(nodes, false);
  }
  std::atomic<uint32_t> next{0};
  auto worker = [&] {
    ContractionHierarchyQuery time_query(data.ch_time), energy_query(data.ch_energy);
    std::vector<uint64_t> t(s), e(s);
    for (uint32_t from = next++; from < s; from = next++) {
      d->FromNode(time_query, false, nodes[from], t);
      d->FromNode(energy_query, true, nodes[from], e);
      for (uint32_t to = 0; to < s; ++to) {
        // Distances beyond 32 bits (49 days, 4,295 kWh) are unreachable for any car.
        d->time_ms_[d->Index(from, to)] = static_cast<uint32_t>(std::min<uint64_t>(t[to], kUnreachable));
        d->energy_mwh_[d->Index(from, to)] = static_cast<uint32_t>(std::min<uint64_t>(e[to], kUnreachable));
      }
    }
  };
  std::vector<std::thread> pool;
  for (int i = 1; i < threads; ++i) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  return d;
}

}  // namespace evr
