# Every external dependency is found here, once. All come from Debian bookworm packages
# (scripts/setup installs them); nothing is downloaded at build time.
find_package(Threads REQUIRED)
find_package(absl REQUIRED CONFIG)
find_package(EXPAT REQUIRED)
find_package(ZLIB REQUIRED)
find_package(BZip2 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(XXHASH REQUIRED IMPORTED_TARGET libxxhash)

# libosmium and protozero are header-only; Debian puts them in /usr/include.
find_path(OSMIUM_INCLUDE_DIR osmium/osm.hpp REQUIRED)
find_path(PROTOZERO_INCLUDE_DIR protozero/pbf_reader.hpp REQUIRED)
add_library(evr_osmium INTERFACE)
target_include_directories(evr_osmium SYSTEM INTERFACE ${OSMIUM_INCLUDE_DIR} ${PROTOZERO_INCLUDE_DIR})
target_link_libraries(evr_osmium INTERFACE EXPAT::EXPAT ZLIB::ZLIB BZip2::BZip2 Threads::Threads)

find_package(spdlog REQUIRED CONFIG)
find_package(fmt REQUIRED CONFIG)
# Header-only command-line parser; only router/tools/flags.cc includes it.
find_package(CLI11 REQUIRED CONFIG)

if(EVR_BUILD_TESTS)
  find_package(Catch2 2 REQUIRED CONFIG)
  include(Catch)
endif()
