#include "router/network/metric.h"

namespace evr {

uint32_t BestAlternative(const RoadNetworkView& n, uint32_t arc, Metric metric) {
  const uint32_t first = n.first_alternative[arc], last = n.first_alternative[arc + 1];
  uint32_t best = first;
  for (uint32_t k = first + 1; k < last; ++k) {
    const bool better = metric == Metric::kTime ? n.alternative_time_ms[k] < n.alternative_time_ms[best]
                                                : n.alternative_energy_mwh[k] < n.alternative_energy_mwh[best];
    if (better) best = k;
  }
  return best;
}

std::vector<uint32_t> ArcWeights(const RoadNetworkView& n, Metric metric) {
  std::vector<uint32_t> w(n.arc_count());
  for (uint32_t a = 0; a < n.arc_count(); ++a) {
    const uint32_t k = BestAlternative(n, a, metric);
    w[a] = metric == Metric::kTime ? n.alternative_time_ms[k] : n.alternative_energy_mwh[k];
  }
  return w;
}

}  // namespace evr
