# The router server's end-to-end tests (gRPC on loopback, with a real CSDB) and its CLI test.
if(TARGET evr_router_service AND TARGET evr_csdb_service)
  add_executable(evr_server_router_tests ${CMAKE_CURRENT_LIST_DIR}/server_router_test.cc)
  target_link_libraries(evr_server_router_tests PRIVATE evr_router_service evr_csdb_service evr_test_main
                        Threads::Threads)
  target_compile_definitions(evr_server_router_tests PRIVATE EVR_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             EVR_PREPARE_BINARY="$<TARGET_FILE:evr-prepare>")
  add_dependencies(evr_server_router_tests evr-prepare)
  evr_set_warnings(evr_server_router_tests)
  catch_discover_tests(evr_server_router_tests TEST_PREFIX "router server: "
                       PROPERTIES ENVIRONMENT "EVR_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  add_executable(evr_server_router_pareto_tests ${CMAKE_CURRENT_LIST_DIR}/server_router_pareto_test.cc)
  target_link_libraries(evr_server_router_pareto_tests PRIVATE evr_router_service evr_test_main Threads::Threads)
  target_compile_definitions(evr_server_router_pareto_tests PRIVATE EVR_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             EVR_PREPARE_BINARY="$<TARGET_FILE:evr-prepare>")
  add_dependencies(evr_server_router_pareto_tests evr-prepare)
  evr_set_warnings(evr_server_router_pareto_tests)
  catch_discover_tests(evr_server_router_pareto_tests TEST_PREFIX "router server pareto: "
                       PROPERTIES ENVIRONMENT "EVR_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  add_executable(evr_server_router_vehicle_tests ${CMAKE_CURRENT_LIST_DIR}/server_router_vehicle_test.cc)
  target_link_libraries(evr_server_router_vehicle_tests PRIVATE evr_router_service evr_test_main Threads::Threads)
  target_compile_definitions(evr_server_router_vehicle_tests PRIVATE EVR_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             EVR_PREPARE_BINARY="$<TARGET_FILE:evr-prepare>")
  add_dependencies(evr_server_router_vehicle_tests evr-prepare)
  evr_set_warnings(evr_server_router_vehicle_tests)
  catch_discover_tests(evr_server_router_vehicle_tests TEST_PREFIX "router server vehicle: "
                       PROPERTIES ENVIRONMENT "EVR_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  add_executable(evr_server_router_overload_tests ${CMAKE_CURRENT_LIST_DIR}/server_router_overload_test.cc)
  target_link_libraries(evr_server_router_overload_tests PRIVATE evr_router_service evr_test_main Threads::Threads)
  target_compile_definitions(evr_server_router_overload_tests PRIVATE EVR_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             EVR_PREPARE_BINARY="$<TARGET_FILE:evr-prepare>")
  add_dependencies(evr_server_router_overload_tests evr-prepare)
  evr_set_warnings(evr_server_router_overload_tests)
  catch_discover_tests(evr_server_router_overload_tests TEST_PREFIX "router server overload: "
                       PROPERTIES ENVIRONMENT "EVR_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  if(TARGET evr-query)
    add_test(NAME router_cli COMMAND ${CMAKE_CURRENT_LIST_DIR}/router_cli_test.sh $<TARGET_FILE:router-server>
             $<TARGET_FILE:csdb-server> $<TARGET_FILE:evr-query> $<TARGET_FILE:evr-prepare>)
    set_tests_properties(router_cli PROPERTIES ENVIRONMENT "EVR_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  endif()
endif()
