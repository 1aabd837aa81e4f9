# --- Router -------------------------------------------------------------------------------------
# evr_router_service: the Router gRPC service, its server wrapper and the CSDB waiting-time oracle.
add_library(evr_router_service STATIC
  ${CMAKE_CURRENT_LIST_DIR}/router_service.cc
  ${CMAKE_CURRENT_LIST_DIR}/router_trip.cc
  ${CMAKE_CURRENT_LIST_DIR}/router_vehicle.cc
  ${CMAKE_CURRENT_LIST_DIR}/router_depart.cc
  ${CMAKE_CURRENT_LIST_DIR}/router_plugs.cc
  ${CMAKE_CURRENT_LIST_DIR}/router_range.cc
  ${CMAKE_CURRENT_LIST_DIR}/router_server.cc
  ${CMAKE_CURRENT_LIST_DIR}/csdb_oracle.cc)
target_include_directories(evr_router_service PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(evr_router_service PUBLIC evr_planner evr_storage evr_export evr_proto evr_server_limits
                      evr_server_metrics gRPC::grpc++ gRPC::grpc++_reflection Threads::Threads)
evr_set_warnings(evr_router_service)

# The router's HTTP routes and map page; the page's files are found in the source tree by default.
add_library(evr_router_http STATIC ${CMAKE_CURRENT_LIST_DIR}/router_http.cc)
target_link_libraries(evr_router_http PUBLIC evr_router_service evr_http_server PRIVATE absl::strings)
target_compile_definitions(evr_router_http PRIVATE EVR_DEFAULT_WEB_DIR="${CMAKE_CURRENT_LIST_DIR}/web")
evr_set_warnings(evr_router_http)

add_executable(router-server ${CMAKE_CURRENT_LIST_DIR}/router_main.cc)
target_link_libraries(router-server PRIVATE evr_router_service evr_router_http evr_server_main spdlog::spdlog fmt::fmt)
evr_set_warnings(router-server)
