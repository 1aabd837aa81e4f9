# One test binary per router module (evr_router_<module>_tests), its files listed here. Tests may
# use any module (their fixtures import and build networks); only the libraries are layered.
function(evr_router_tests module)
  set(target evr_router_${module}_tests)
  list(TRANSFORM ARGN PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/${module}/)
  add_executable(${target} ${ARGN})
  target_link_libraries(${target} PRIVATE evr_router evr_test_main)
  evr_set_warnings(${target})
  catch_discover_tests(${target} PROPERTIES ENVIRONMENT "EVR_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endfunction()

evr_router_tests(base connectors_test.cc csv_test.cc indexed_heap_test.cc radix_heap_test.cc)
evr_router_tests(network node_snap_test.cc)
evr_router_tests(model charging_model_test.cc vehicle_test.cc)
evr_router_tests(import graphml_import_test.cc osm_import_test.cc profile_test.cc station_import_test.cc
                 station_plugs_test.cc)
evr_router_tests(build network_build_test.cc real_maps_test.cc)
evr_router_tests(search boa_star_test.cc contraction_hierarchy_test.cc pareto_ch_test.cc pareto_sweep_test.cc
                 pareto_router_test.cc station_pairs_test.cc routing_data_test.cc)
evr_router_tests(storage dataset_test.cc routing_sections_test.cc)
evr_router_tests(export network_export_test.cc route_geometry_test.cc)
evr_router_tests(planner planner_test.cc planner_brute_force_test.cc planner_open_list_test.cc planner_pairs_test.cc
                 planner_trip_options_test.cc planner_departure_test.cc planner_plugs_test.cc reachable_range_test.cc
                 planner_time_cut_test.cc)
evr_router_tests(synth synth_test.cc synth_real_test.cc)
evr_router_tests(prepare prepare_test.cc)
evr_router_tests(tools flags_test.cc terminal_progress_test.cc token_flags_test.cc)
target_link_libraries(evr_router_tools_tests PRIVATE evr_flags evr_cli)
