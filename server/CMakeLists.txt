# Thin gRPC services and their mains. Each translates proto <-> core types only.
find_package(gRPC CONFIG REQUIRED)

# What the two server mains share: their common flags, the port file and the SIGTERM drain.
add_library(evr_server_main STATIC server_main.cc)
target_include_directories(evr_server_main PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(evr_server_main PUBLIC evr_flags absl::status absl::statusor PRIVATE spdlog::spdlog fmt::fmt absl::strings Threads::Threads)
evr_set_warnings(evr_server_main)

# The limits both services put on their input and the helpers that check them (input_limits.h).
add_library(evr_server_limits STATIC input_limits.cc)
target_include_directories(evr_server_limits PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(evr_server_limits PUBLIC absl::status absl::strings)
evr_set_warnings(evr_server_limits)
# HTTP/JSON beside gRPC and Prometheus metrics (issue #17): Debian's cpp-httplib (a shared library
# with its build's feature macros, hence pkg-config) and prometheus-cpp's core.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CPP_HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
find_package(prometheus-cpp CONFIG REQUIRED)
# Metrics (prometheus-cpp) and the gRPC interceptor that counts calls: both servers link it.
add_library(evr_server_metrics STATIC metrics.cc grpc_metrics.cc)
target_include_directories(evr_server_metrics PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(evr_server_metrics PUBLIC evr_proto gRPC::grpc++ prometheus-cpp::core PRIVATE absl::strings)
evr_set_warnings(evr_server_metrics)
add_library(evr_http_server STATIC http_server.cc)
target_include_directories(evr_http_server PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(evr_http_server PUBLIC evr_server_metrics evr_server_main evr_proto gRPC::grpc++ absl::status absl::statusor
                      PRIVATE PkgConfig::CPP_HTTPLIB spdlog::spdlog fmt::fmt absl::strings absl::flat_hash_set)
evr_set_warnings(evr_http_server)

# --- CSDB ---------------------------------------------------------------------------------------
if(TARGET evr_csdb)
  add_library(evr_csdb_service STATIC csdb_service.cc csdb_server.cc csdb_stations.cc)
  target_include_directories(evr_csdb_service PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(evr_csdb_service PUBLIC evr_csdb evr_proto evr_storage evr_import evr_server_limits
                        evr_server_metrics evr_server_main gRPC::grpc++ gRPC::grpc++_reflection)
  evr_set_warnings(evr_csdb_service)

  add_library(evr_csdb_http STATIC csdb_http.cc)
  target_link_libraries(evr_csdb_http PUBLIC evr_csdb_service evr_http_server)
  evr_set_warnings(evr_csdb_http)

  add_executable(csdb-server csdb_main.cc)
  target_link_libraries(csdb-server PRIVATE evr_csdb_service evr_csdb_http evr_server_main spdlog::spdlog fmt::fmt)
  evr_set_warnings(csdb-server)

  add_executable(csdb-call csdb_call_main.cc)
  target_link_libraries(csdb-call PRIVATE evr_proto evr_flags)
  evr_set_warnings(csdb-call)
endif()

# Other services (router) add their targets below or in files of their own.
file(GLOB EVR_SERVER_AREAS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
foreach(area ${EVR_SERVER_AREAS})
  include(${area})
endforeach()
