# The whole offline pipeline behind evr-prepare, as one library call.
evr_router_module(prepare
  SOURCES prepare.cc
  DEPS evr_base evr_import evr_precompute
  PRIVATE_DEPS evr_build evr_model evr_storage)
