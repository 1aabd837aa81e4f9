# Network and route output: DIMACS, GeoJSON, route geometry (polyline6).
evr_router_module(export
  SOURCES network_export.cc route_geometry.cc
  DEPS evr_base evr_network evr_storage)
