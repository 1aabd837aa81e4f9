# The data set file (sections, checksums, mmap) and every section's layout on disk.
evr_router_module(storage
  SOURCES dataset.cc network_io.cc routing_sections.cc
  DEPS evr_network evr_search
  PRIVATE_LIBS PkgConfig::XXHASH)
