# evr-health: a grpc.health.v1 probe for container HEALTHCHECKs (docker/) and scripts. It needs
# only gRPC and the shared flag parser (no router or proto library), so that it works against any
# of our servers.
add_executable(evr-health ${CMAKE_CURRENT_LIST_DIR}/health_probe_main.cc)
target_link_libraries(evr-health PRIVATE evr_flags gRPC::grpc++ spdlog::spdlog fmt::fmt)
evr_set_warnings(evr-health)
