# evr-bench: all benchmark families, each a .cc here that registers itself with EVR_BENCH.
# Families needing more than the routing core link their libraries via bench_<area>.cmake files.
file(GLOB EVR_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_executable(evr-bench ${EVR_BENCH_SOURCES})
target_link_libraries(evr-bench PRIVATE evr_router Threads::Threads)
# The test fixtures some families reuse (random networks, the planner reference) locate data this way.
target_compile_definitions(evr-bench PRIVATE EVR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
evr_set_warnings(evr-bench)
file(GLOB EVR_BENCH_AREAS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
foreach(area ${EVR_BENCH_AREAS})
  include(${area})
endforeach()
