# The gRPC clients: evr-query (single calls from the shell) and the fleet load generator
# (evr-fleet, evr-experiments). They talk to the servers only through proto/; they may use the
# cores for models (charging) and for reading a data set, never server/.
find_package(gRPC CONFIG REQUIRED)

# Each tool adds its targets in a file of its own (query.cmake, fleet.cmake, ...).
file(GLOB EVR_CLIENT_AREAS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
foreach(area ${EVR_CLIENT_AREAS})
  include(${area})
endforeach()
