# Catch2 tests, one file per unit; ctest sees each TEST_CASE. One shared Catch2 main.
add_library(evr_test_main STATIC test_main.cc)
target_link_libraries(evr_test_main PUBLIC Catch2::Catch2)
target_compile_definitions(evr_test_main PUBLIC EVR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
evr_set_warnings(evr_test_main)

# The routing core's tests mirror its modules: tests/router/<module>/, one binary per module.
add_subdirectory(router)

add_test(NAME check_includes COMMAND ${PROJECT_SOURCE_DIR}/scripts/check-includes)
add_test(NAME check_includes_rules COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_includes_test.sh
         ${PROJECT_SOURCE_DIR}/scripts/check-includes)
add_test(NAME evr_prepare_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/prepare_cli_test.sh $<TARGET_FILE:evr-prepare>)

# Per-area test binaries and script tests join here (one include file per area).
foreach(area datasets csdb server_router server_limits client_fleet client_experiments export health_probe http)
  include(${CMAKE_CURRENT_SOURCE_DIR}/${area}.cmake)
endforeach()

add_subdirectory(bench)

# After bench/, so that evr-bench is a target by now.
include(${CMAKE_CURRENT_SOURCE_DIR}/programs.cmake)
