# evr-query: single router calls from the shell.
add_executable(evr-query ${CMAKE_CURRENT_LIST_DIR}/evr_query_main.cc)
target_link_libraries(evr-query PRIVATE evr_proto evr_flags absl::strings absl::str_format absl::statusor)
evr_set_warnings(evr-query)
