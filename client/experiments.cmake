# evr-experiments: the paper's experiment grid over evr-fleet processes, and the report with its
# five figures (gnuplot). The library reads evr-fleet's output files only; it links evr_base
# for the CSV reader, not gRPC.
add_library(evr_experiments STATIC
  ${CMAKE_CURRENT_SOURCE_DIR}/experiments_config.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/experiments_figures.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/experiments_grid.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/experiments_json.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/experiments_report.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/experiments_results.cc)
target_include_directories(evr_experiments PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(evr_experiments PUBLIC evr_base spdlog::spdlog fmt::fmt)
evr_set_warnings(evr_experiments)

add_executable(evr-experiments ${CMAKE_CURRENT_SOURCE_DIR}/experiments_main.cc)
target_link_libraries(evr-experiments PRIVATE evr_experiments evr_flags)
evr_set_warnings(evr-experiments)
