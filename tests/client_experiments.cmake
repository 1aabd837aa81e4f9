# evr-experiments' library (grid, runner, aggregation, report): a test binary of its own, since
# client_* tests stay out of evr_tests. The CLI test runs the binary with a fake evr-fleet.
if(TARGET evr_experiments)
  add_executable(evr_client_experiments_tests ${CMAKE_CURRENT_SOURCE_DIR}/client_experiments_test.cc)
  target_link_libraries(evr_client_experiments_tests PRIVATE evr_experiments evr_test_main)
  evr_set_warnings(evr_client_experiments_tests)
  catch_discover_tests(evr_client_experiments_tests TEST_PREFIX "experiments: ")
  # With evr-fleet and both servers built, the script also runs a tiny real grid on Heidelberg
  # (prepared by the heidelberg_dataset fixture of datasets.cmake; skipped when the inputs are absent).
  set(EVR_EXPERIMENTS_REAL_ARGS)
  if(TARGET evr-fleet AND TARGET router-server AND TARGET csdb-server)
    set(EVR_EXPERIMENTS_DATASET ${PROJECT_BINARY_DIR}/testdata/heidelberg.evr)
    set(EVR_EXPERIMENTS_REAL_ARGS $<TARGET_FILE:evr-fleet> $<TARGET_FILE:router-server>
                                  $<TARGET_FILE:csdb-server> ${EVR_EXPERIMENTS_DATASET})
  endif()
  add_test(NAME evr_experiments_cli
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/experiments_cli_test.sh $<TARGET_FILE:evr-experiments>
                   ${EVR_EXPERIMENTS_REAL_ARGS})
  set_tests_properties(evr_experiments_cli PROPERTIES TIMEOUT 300 FIXTURES_REQUIRED heidelberg_dataset)
endif()
