# Charging-route planning over station legs: the open list, the station matrix, the planner.
evr_router_module(planner
  SOURCES plan_alternatives.cc plan_departure.cc plan_search.cc plan_vias.cc planner.cc reachable_range.cc
          station_distances.cc
  DEPS evr_base evr_model evr_network evr_search
  PRIVATE_LIBS Threads::Threads)
