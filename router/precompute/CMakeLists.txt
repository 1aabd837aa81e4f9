# What evr-prepare computes once: CH and Pareto CH contraction, station trees, station table.
evr_router_module(precompute
  SOURCES ch_build.cc pareto_ch_build.cc precompute_routing.cc station_pairs_build.cc station_table_build.cc
          station_trees_build.cc
  DEPS evr_base evr_network evr_search evr_storage
  PRIVATE_LIBS Threads::Threads)
