#ifndef EVROUTE_ROUTER_NETWORK_SPEED_LEVELS_H_
#define EVROUTE_ROUTER_NETWORK_SPEED_LEVELS_H_

#include <cstdint>
#include <vector>

#include "router/network/road_network.h"

namespace evr {

// Speed choice as a cruising speed per leg. Letting every arc pick its own speed makes the exact
// Pareto set explode: all arcs trade time for energy at the same rate per km, so every mix of
// speeds over a route lies on one line and none dominates another (on the Autobahn skeleton a
// single 30 km query did not finish in 100 s). A driver instead sets one cruising speed for a
// leg, so the searches run once per speed level, each arc at the fastest of its alternatives
// not above the level's cap, and the levels' Pareto sets are merged.
//
// The caps of the levels come from the import profile: SpeedLevelCaps in import/profile.h.

// A network whose arcs each carry one alternative: the base arc's alternative for the cap.
// Topology and geometry spans point into `base`; weights live here.
class LevelNetwork {
 public:
  LevelNetwork(const RoadNetworkView& base, float cap_kmh);
  // The view points into this object's own vectors: moving keeps them, copying would not.
  LevelNetwork(const LevelNetwork&) = delete;
  LevelNetwork& operator=(const LevelNetwork&) = delete;
  LevelNetwork(LevelNetwork&&) = default;
  const RoadNetworkView& view() const { return view_; }
  // The base network's alternative index for an arc of this level.
  uint32_t base_alternative(uint32_t arc) const { return base_alternative_[arc]; }

 private:
  RoadNetworkView view_;
  std::vector<uint32_t> first_alternative_, base_alternative_;
  std::vector<float> speed_;
  std::vector<TimeMs> time_;
  std::vector<EnergyMwh> energy_;
};

}  // namespace evr

#endif  // EVROUTE_ROUTER_NETWORK_SPEED_LEVELS_H_
