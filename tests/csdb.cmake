# The CSDB's tests (core, store, gRPC service, durability): a binary of their own, since they link
# the CSDB core and, for the service tests, gRPC.
set(EVR_CSDB_TEST_SOURCES)
foreach(unit cli concurrency database durability grpc plugs plugs_grpc store timeline tls watch)
  list(APPEND EVR_CSDB_TEST_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/csdb_${unit}_test.cc)
endforeach()
if(TARGET evr_csdb AND EVR_CSDB_TEST_SOURCES)
  add_executable(evr_csdb_tests ${EVR_CSDB_TEST_SOURCES})
  target_link_libraries(evr_csdb_tests PRIVATE evr_csdb evr_test_main Threads::Threads)
  # csdb_plugs_test writes a store of the old schema itself.
  find_package(SQLite3 REQUIRED)
  target_link_libraries(evr_csdb_tests PRIVATE SQLite::SQLite3)
  if(TARGET evr_csdb_service)
    target_link_libraries(evr_csdb_tests PRIVATE evr_csdb_service)
    target_compile_definitions(evr_csdb_tests PRIVATE EVR_CSDB_SERVICE=1
                               EVR_CSDB_SERVER_BINARY="$<TARGET_FILE:csdb-server>"
                               EVR_CSDB_CALL_BINARY="$<TARGET_FILE:csdb-call>")
    add_dependencies(evr_csdb_tests csdb-server csdb-call)
  endif()
  target_compile_definitions(evr_csdb_tests PRIVATE EVR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  evr_set_warnings(evr_csdb_tests)
  catch_discover_tests(evr_csdb_tests TEST_PREFIX "csdb: " PROPERTIES ENVIRONMENT "EVR_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endif()

# The bound on calls in progress (--max-queue): a binary of its own, with a store that holds writes.
if(TARGET evr_csdb_service)
  add_executable(evr_csdb_overload_tests ${CMAKE_CURRENT_SOURCE_DIR}/csdb_overload_test.cc)
  target_link_libraries(evr_csdb_overload_tests PRIVATE evr_csdb_service evr_test_main Threads::Threads)
  target_compile_definitions(evr_csdb_overload_tests PRIVATE EVR_CSDB_SERVICE=1)
  evr_set_warnings(evr_csdb_overload_tests)
  catch_discover_tests(evr_csdb_overload_tests TEST_PREFIX "csdb: ")
endif()

# The bearer token out of the command line, protected vehicle reads and oversized station rows,
# with the real programs.
if(TARGET csdb-server AND TARGET csdb-call)
  add_test(NAME token_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/token_cli_test.sh $<TARGET_FILE:csdb-server>
           $<TARGET_FILE:csdb-call>)
endif()

# docker/entrypoint.sh hands the token over as a file, never on a command line.
add_test(NAME docker_entrypoint COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/entrypoint_test.sh
         ${PROJECT_SOURCE_DIR}/docker/entrypoint.sh)
