# The generated country-sized test network, written as .osm.pbf.
evr_router_module(synth
  SOURCES synth.cc synth_real.cc
  DEPS evr_base evr_network evr_import
  PRIVATE_LIBS evr_osmium)
