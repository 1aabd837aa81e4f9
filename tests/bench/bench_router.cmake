# evr-bench router: the router gRPC service on loopback against the core in process.
if(TARGET evr_router_service)
  target_link_libraries(evr-bench PRIVATE evr_router_service)
endif()
