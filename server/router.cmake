# --- Router -------------------------------------------------------------------------------------
# evr_router_service: the Router gRPC service, its server wrapper and the CSDB waiting-time oracle.
add_library(evr_router_service STATIC
  ${CMAKE_CURRENT_LIST_DIR}/router_service.cc
  ${CMAKE_CURRENT_LIST_DIR}/router_server.cc
  ${CMAKE_CURRENT_LIST_DIR}/csdb_oracle.cc)
target_include_directories(evr_router_service PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(evr_router_service PUBLIC evr_planner evr_storage evr_export evr_proto evr_server_limits gRPC::grpc++ gRPC::grpc++_reflection
                      Threads::Threads)
evr_set_warnings(evr_router_service)

add_executable(router-server ${CMAKE_CURRENT_LIST_DIR}/router_main.cc)
target_link_libraries(router-server PRIVATE evr_router_service evr_server_main spdlog::spdlog fmt::fmt)
evr_set_warnings(router-server)
