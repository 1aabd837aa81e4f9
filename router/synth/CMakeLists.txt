# The generated country-sized test network, written as .osm.pbf.
evr_router_module(synth
  SOURCES synth.cc
  DEPS evr_base evr_network
  PRIVATE_LIBS evr_osmium)
