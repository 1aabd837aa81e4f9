# Geometry, costs and Pareto sets, progress and interrupt hooks, CSV reading: what every module uses.
evr_router_module(base
  SOURCES connectors.cc csv.cc geo.cc
  LIBS absl::status absl::statusor absl::strings absl::str_format absl::span)
