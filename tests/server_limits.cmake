# Issue #20's limits through both servers on loopback (router: snap, strings, times, powers, the
# CSDB allow-list; CSDB: documented limits, strings, times, tokens, stations from a data set).
if(TARGET evr_router_service AND TARGET evr_csdb_service)
  add_executable(evr_server_limits_tests ${CMAKE_CURRENT_LIST_DIR}/router_limits_test.cc
                 ${CMAKE_CURRENT_LIST_DIR}/csdb_limits_test.cc)
  target_link_libraries(evr_server_limits_tests PRIVATE evr_router_service evr_csdb_service evr_router evr_test_main
                        Threads::Threads)
  evr_set_warnings(evr_server_limits_tests)
  catch_discover_tests(evr_server_limits_tests TEST_PREFIX "server limits: "
                       PROPERTIES ENVIRONMENT "EVR_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endif()
