# evr-health: a grpc.health.v1 probe for container HEALTHCHECKs (docker/) and scripts. It needs
# only gRPC, no project library, so that it works against any of our servers.
add_executable(evr-health ${CMAKE_CURRENT_LIST_DIR}/health_probe_main.cc)
target_link_libraries(evr-health PRIVATE gRPC::grpc++ spdlog::spdlog fmt::fmt)
evr_set_warnings(evr-health)
