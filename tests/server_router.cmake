# The router server's end-to-end tests (gRPC on loopback, with a real CSDB) and its CLI test.
# One binary per file, each with evr-prepare to make its data sets.
function(evr_server_router_test target file prefix)
  add_executable(${target} ${CMAKE_CURRENT_LIST_DIR}/${file})
  target_link_libraries(${target} PRIVATE evr_router_service evr_test_main Threads::Threads ${ARGN})
  target_compile_definitions(${target} PRIVATE EVR_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             EVR_PREPARE_BINARY="$<TARGET_FILE:evr-prepare>")
  add_dependencies(${target} evr-prepare)
  evr_set_warnings(${target})
  catch_discover_tests(${target} TEST_PREFIX "${prefix}: " PROPERTIES ENVIRONMENT "EVR_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endfunction()

if(TARGET evr_router_service AND TARGET evr_csdb_service)
  evr_server_router_test(evr_server_router_tests server_router_test.cc "router server" evr_csdb_service)
  evr_server_router_test(evr_server_router_pareto_tests server_router_pareto_test.cc "router server pareto")
  evr_server_router_test(evr_server_router_vehicle_tests server_router_vehicle_test.cc "router server vehicle")
  evr_server_router_test(evr_server_router_overload_tests server_router_overload_test.cc "router server overload")
  evr_server_router_test(evr_server_router_trip_tests server_router_trip_test.cc "router server trip")
  evr_server_router_test(evr_server_router_depart_tests server_router_depart_test.cc "router server departure"
                         evr_csdb_service)
  evr_server_router_test(evr_server_router_plugs_tests server_router_plugs_test.cc "router server plugs")
  evr_server_router_test(evr_server_router_plugs_waits_tests server_router_plugs_waits_test.cc
                         "router server plugs waits" evr_csdb_service)
  evr_server_router_test(evr_server_router_range_tests server_router_range_test.cc "router server range")
  if(TARGET evr-query)
    add_test(NAME router_cli COMMAND ${CMAKE_CURRENT_LIST_DIR}/router_cli_test.sh $<TARGET_FILE:router-server>
             $<TARGET_FILE:csdb-server> $<TARGET_FILE:evr-query> $<TARGET_FILE:evr-prepare>)
    set_tests_properties(router_cli PROPERTIES ENVIRONMENT "EVR_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  endif()
  # Data sets with valid checksums but broken indices, refused by --verify and both servers.
  add_executable(evr-corrupt-dataset ${CMAKE_CURRENT_LIST_DIR}/corrupt_dataset.cc)
  target_link_libraries(evr-corrupt-dataset PRIVATE evr_router)
  evr_set_warnings(evr-corrupt-dataset)
  add_test(NAME dataset_corrupt_cli COMMAND ${CMAKE_CURRENT_LIST_DIR}/dataset_corrupt_cli_test.sh
           $<TARGET_FILE:evr-prepare> $<TARGET_FILE:evr-corrupt-dataset> $<TARGET_FILE:router-server>
           $<TARGET_FILE:csdb-server>)
endif()
