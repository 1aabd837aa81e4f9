cmake_minimum_required(VERSION 3.25)
project(evroute VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  # -O2 with debug info: fast enough for the benchmarks, still debuggable.
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O2 -g1 -DNDEBUG")

option(EVR_WERROR "Treat warnings as errors" ON)
option(EVR_BUILD_TESTS "Build the Catch2 tests and benchmarks" ON)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(Ccache)
include(Warnings)
include(Sanitizers)
include(Fuzz)
include(Dependencies)

# proto/ (generated gRPC code, a library of its own), csdb/ (CSDB core), server/ and client/
# (gRPC mains) join as they are written; dependencies point one way: server/client -> proto + cores.
add_subdirectory(router)
foreach(dir proto csdb server client)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

if(EVR_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(EVR_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
