# Queries: reference searches, BOA*, CH, Pareto CH, station trees and table, the Pareto router.
evr_router_module(search
  SOURCES boa_star.cc ch_query.cc pareto_ch_query.cc pareto_router.cc pareto_sweep.cc reference_search.cc
          station_pairs.cc station_table.cc station_trees.cc
  DEPS evr_base evr_network
  PRIVATE_LIBS Threads::Threads)
