# -DEVR_FUZZ=ON (clang only) builds everything for libFuzzer with ASan and UBSan (UBSan aborts, so
# that the fuzzer sees each report as a crash) and adds the targets in tests/fuzz/. The normal
# build is untouched; scripts/fuzz makes such a build in a directory of its own.
option(EVR_FUZZ "Build the libFuzzer targets (clang)" OFF)
if(EVR_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "EVR_FUZZ needs clang (e.g. -DCMAKE_CXX_COMPILER=clang++-14)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
