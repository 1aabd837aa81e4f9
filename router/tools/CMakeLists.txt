# The routing core's programs and the terminal helpers the other mains share.
add_library(evr_cli STATIC terminal_progress.cc)
target_include_directories(evr_cli PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(evr_cli PUBLIC absl::strings fmt::fmt PRIVATE spdlog::spdlog)
evr_set_warnings(evr_cli)

# Every program's command line: CLI11 behind router/tools/flags.h. It links no router module
# (dataset.h is read for its format number only), so csdb-call and evr-health can use it too.
add_library(evr_flags STATIC flags.cc token_flags.cc)
target_include_directories(evr_flags PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(evr_flags PRIVATE EVR_VERSION="${PROJECT_VERSION}")
target_link_libraries(evr_flags PUBLIC absl::status absl::strings PRIVATE CLI11::CLI11)
evr_set_warnings(evr_flags)

add_executable(evr-prepare prepare_main.cc)
target_link_libraries(evr-prepare PRIVATE evr_prepare evr_export evr_cli evr_flags spdlog::spdlog fmt::fmt)
evr_set_warnings(evr-prepare)

# evr-synth: a generated country-sized network as .osm.pbf (libosmium's writer, via evr_osmium).
add_executable(evr-synth synth_main.cc)
target_link_libraries(evr-synth PRIVATE evr_synth evr_cli evr_flags spdlog::spdlog fmt::fmt)
evr_set_warnings(evr-synth)

# The programs stay at build/router/ (the README's and the scripts' paths).
set_target_properties(evr-prepare evr-synth PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/router)
