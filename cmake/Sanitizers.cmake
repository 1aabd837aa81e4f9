# -DEVR_SANITIZE=address,undefined (or thread) builds everything with those sanitizers.
set(EVR_SANITIZE "" CACHE STRING "Comma-separated sanitizers: address, undefined, thread")
if(EVR_SANITIZE)
  add_compile_options(-fsanitize=${EVR_SANITIZE} -fno-omit-frame-pointer)
  # GCC 12 reports false maybe-uninitialized warnings inside <regex> (Catch2) under ASan.
  add_compile_options(-Wno-maybe-uninitialized)
  add_link_options(-fsanitize=${EVR_SANITIZE})
  if(EVR_SANITIZE MATCHES "thread" AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # Our protobuf inline code must keep the uninstrumented libprotobuf's layout; the header says why.
    add_compile_options("$<$<COMPILE_LANGUAGE:CXX>:SHELL:-include ${CMAKE_SOURCE_DIR}/tests/sanitize/protobuf_tsan_abi.h>")
  endif()
endif()
