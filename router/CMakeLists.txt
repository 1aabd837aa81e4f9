# The routing core: no gRPC, no protobuf. One static library per module folder (evr_<module>),
# each declaring the modules it uses; docs/modules.md says which module may use which, and
# scripts/check-includes checks it on every test run.
function(evr_router_module name)
  cmake_parse_arguments(M "" "" "SOURCES;DEPS;PRIVATE_DEPS;LIBS;PRIVATE_LIBS" ${ARGN})
  add_library(evr_${name} STATIC ${M_SOURCES})
  target_include_directories(evr_${name} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(evr_${name}
    PUBLIC ${M_DEPS} ${M_LIBS} absl::status absl::statusor absl::strings absl::str_format absl::span
    PRIVATE ${M_PRIVATE_DEPS} ${M_PRIVATE_LIBS})
  evr_set_warnings(evr_${name})
endfunction()

# Lowest first: a module uses only modules listed before it (docs/modules.md).
set(EVR_ROUTER_MODULES base network model import build search storage precompute planner export synth prepare)
foreach(module ${EVR_ROUTER_MODULES})
  add_subdirectory(${module})
endforeach()

# All of the core in one name, for tests and benchmarks that exercise every module.
add_library(evr_router INTERFACE)
list(TRANSFORM EVR_ROUTER_MODULES PREPEND evr_ OUTPUT_VARIABLE EVR_ROUTER_LIBRARIES)
target_link_libraries(evr_router INTERFACE ${EVR_ROUTER_LIBRARIES})

add_subdirectory(tools)
