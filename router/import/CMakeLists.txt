# Reading inputs: OSM (libosmium), GraphML, station registers and lists, road profiles.
evr_router_module(import
  SOURCES graphml_import.cc osm_import.cc profile.cc station_import.cc
  DEPS evr_base evr_network
  LIBS absl::flat_hash_map absl::flat_hash_set
  PRIVATE_LIBS evr_osmium EXPAT::EXPAT)
