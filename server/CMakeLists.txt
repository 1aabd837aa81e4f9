# Thin gRPC services and their mains. Each translates proto <-> core types only.
find_package(gRPC CONFIG REQUIRED)

# What the two server mains share: their common flags, the port file and the SIGTERM drain.
add_library(evr_server_main STATIC server_main.cc)
target_include_directories(evr_server_main PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(evr_server_main PUBLIC evr_flags PRIVATE spdlog::spdlog fmt::fmt absl::strings Threads::Threads)
evr_set_warnings(evr_server_main)

# The limits both services put on their input and the helpers that check them (input_limits.h).
add_library(evr_server_limits STATIC input_limits.cc)
target_include_directories(evr_server_limits PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(evr_server_limits PUBLIC absl::status absl::strings)
evr_set_warnings(evr_server_limits)

# --- CSDB ---------------------------------------------------------------------------------------
if(TARGET evr_csdb)
  add_library(evr_csdb_service STATIC csdb_service.cc csdb_server.cc csdb_stations.cc)
  target_include_directories(evr_csdb_service PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(evr_csdb_service PUBLIC evr_csdb evr_proto evr_storage evr_import evr_server_limits gRPC::grpc++ gRPC::grpc++_reflection)
  evr_set_warnings(evr_csdb_service)

  add_executable(csdb-server csdb_main.cc)
  target_link_libraries(csdb-server PRIVATE evr_csdb_service evr_server_main spdlog::spdlog fmt::fmt)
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
