# The road network the router searches (road classes, arcs with speed alternatives, metrics, speed levels, snapping, figures).
evr_router_module(network
  SOURCES metric.cc network_summary.cc node_snap.cc road_class.cc road_network.cc speed_levels.cc
  DEPS evr_base
  LIBS absl::flat_hash_map)
