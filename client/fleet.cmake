# The fleet load generator: evr_fleet (simulation core, trip drawing, outputs, gRPC clients) and
# the evr-fleet command.
file(GLOB EVR_FLEET_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fleet_*.cc)
list(REMOVE_ITEM EVR_FLEET_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/fleet_main.cc)
add_library(evr_fleet STATIC ${EVR_FLEET_SOURCES})
target_include_directories(evr_fleet PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(evr_fleet PUBLIC evr_model evr_storage evr_proto gRPC::grpc++ spdlog::spdlog fmt::fmt Threads::Threads)
evr_set_warnings(evr_fleet)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/fleet_main.cc)
  add_executable(evr-fleet fleet_main.cc)
  target_link_libraries(evr-fleet PRIVATE evr_fleet evr_flags)
  evr_set_warnings(evr-fleet)
endif()
