# The fleet load generator's tests: the simulation core against fakes, the gRPC clients against an
# in-process CSDB server, and the command line (fleet_cli_test.sh) against real server processes.
set(EVR_CLIENT_FLEET_TEST_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/client_fleet_sim_test.cc)
if(TARGET evr_fleet AND EVR_CLIENT_FLEET_TEST_SOURCES)
  add_executable(evr_client_fleet_tests ${EVR_CLIENT_FLEET_TEST_SOURCES})
  target_link_libraries(evr_client_fleet_tests PRIVATE evr_fleet evr_test_main Threads::Threads)
  if(TARGET evr_csdb_service)
    target_link_libraries(evr_client_fleet_tests PRIVATE evr_csdb_service)
    target_compile_definitions(evr_client_fleet_tests PRIVATE EVR_CSDB_SERVICE=1)
  endif()
  target_compile_definitions(evr_client_fleet_tests PRIVATE EVR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  evr_set_warnings(evr_client_fleet_tests)
  catch_discover_tests(evr_client_fleet_tests TEST_PREFIX "client: " PROPERTIES ENVIRONMENT "EVR_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endif()
if(TARGET evr-fleet)
  add_test(NAME evr_fleet_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fleet_cli_test.sh $<TARGET_FILE:evr-fleet>
           ${PROJECT_BINARY_DIR}/server/router-server ${PROJECT_BINARY_DIR}/server/csdb-server
           ${PROJECT_BINARY_DIR}/testdata/heidelberg.evr)
  set_tests_properties(evr_fleet_cli PROPERTIES ENVIRONMENT "EVR_SOURCE_DIR=${PROJECT_SOURCE_DIR}" TIMEOUT 300
                                   FIXTURES_REQUIRED heidelberg_dataset)
endif()
