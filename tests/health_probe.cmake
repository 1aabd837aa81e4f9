# evr-health (server/health_probe_main.cc) against a real csdb-server, through the command line.
if(TARGET evr-health AND TARGET csdb-server)
  add_test(NAME evr_health_cli
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/health_probe_cli_test.sh $<TARGET_FILE:evr-health>
                   $<TARGET_FILE:csdb-server>)
  set_tests_properties(evr_health_cli PROPERTIES TIMEOUT 60)
endif()
