# From imported roads and stations to a RoadNetwork: components, chain compression, station attachment.
evr_router_module(build
  SOURCES graph_compress.cc network_build.cc station_attach.cc
  DEPS evr_base evr_import evr_model evr_network)
