# libFuzzer targets (-DEVR_FUZZ=ON with clang; cmake/Fuzz.cmake): one file and one binary per
# input the project parses. scripts/fuzz builds and runs them; scripts/test runs a short round.
function(evr_fuzz_target name)
  add_executable(${name} ${CMAKE_CURRENT_SOURCE_DIR}/${name}.cc)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${ARGN})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  evr_set_warnings(${name})
endfunction()

evr_fuzz_target(fuzz_station_csv evr_router)
evr_fuzz_target(fuzz_graphml_import evr_router)
evr_fuzz_target(fuzz_osm_import evr_router)
evr_fuzz_target(fuzz_dataset_load evr_router)
if(TARGET evr_router_service AND TARGET evr_csdb_service)
  evr_fuzz_target(fuzz_json_request evr_router_service evr_csdb_service evr_http_server)
endif()
