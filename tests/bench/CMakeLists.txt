# evr-bench: all benchmark families, each a .cc here that registers itself with EVR_BENCH.
# Families needing more than the routing core link their libraries via bench_<area>.cmake files.
add_executable(evr-bench bench_main.cc charging_bench.cc dataset_bench.cc planner_bench.cc planner_gap_bench.cc
                         routing_bench.cc sweep_bench.cc ch_bench.cc csdb_bench.cc router_rpc_bench.cc
                         pareto_rpc_bench.cc overload_bench.cc)
target_link_libraries(evr-bench PRIVATE evr_router evr_flags Threads::Threads)
# The test fixtures some families reuse (random networks, the planner reference) locate data this way.
target_compile_definitions(evr-bench PRIVATE EVR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
evr_set_warnings(evr-bench)
foreach(area bench_csdb bench_router)
  include(${CMAKE_CURRENT_SOURCE_DIR}/${area}.cmake)
endforeach()
