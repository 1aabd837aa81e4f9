# Every program's --help, --version and unknown-flag handling (router/tools/flags.h), in one script.
set(EVR_PROGRAMS evr-prepare evr-synth router-server csdb-server csdb-call evr-health evr-query evr-fleet
                 evr-experiments evr-bench)
set(EVR_PROGRAM_ARGS)
foreach(program ${EVR_PROGRAMS})
  if(TARGET ${program})
    list(APPEND EVR_PROGRAM_ARGS "${program}=$<TARGET_FILE:${program}>")
  endif()
endforeach()
add_test(NAME programs_cli
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/programs_cli_test.sh ${PROJECT_VERSION} ${EVR_PROGRAM_ARGS})
set_tests_properties(programs_cli PROPERTIES TIMEOUT 120)
