#include "router/network/speed_levels.h"

#include <algorithm>
#include <numeric>

namespace evr {

LevelNetwork::LevelNetwork(const RoadNetworkView& base, float cap_kmh) : view_(base) {
  const uint32_t m = base.arc_count();
  first_alternative_.resize(m + 1);
  std::iota(first_alternative_.begin(), first_alternative_.end(), 0u);
  base_alternative_.resize(m);
  speed_.resize(m);
  time_.resize(m);
  energy_.resize(m);
  for (uint32_t a = 0; a < m; ++a) {
    // Alternatives run from free flow downwards: take the first within the cap, else the slowest.
    uint32_t pick = base.first_alternative[a + 1] - 1;
    for (uint32_t k = base.first_alternative[a]; k < base.first_alternative[a + 1]; ++k) {
      if (cap_kmh == 0 || base.alternative_speed_kmh[k] <= cap_kmh) {
        pick = k;
        break;
      }
    }
    base_alternative_[a] = pick;
    speed_[a] = base.alternative_speed_kmh[pick];
    time_[a] = base.alternative_time_ms[pick];
    energy_[a] = base.alternative_energy_mwh[pick];
  }
  view_.first_alternative = first_alternative_;
  view_.alternative_speed_kmh = speed_;
  view_.alternative_time_ms = time_;
  view_.alternative_energy_mwh = energy_;
  view_.time_ms = time_;
  view_.energy_mwh = energy_;
  view_.speed_kmh = speed_;
}

}  // namespace evr
