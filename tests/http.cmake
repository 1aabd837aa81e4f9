# HTTP/JSON, OpenAPI, /metrics (http_api_test.py) and the map page in headless Chromium
# (http_browser_test.py) against real server processes on the Heidelberg data set (issue #17).
# Both skip (and pass) when the data set's inputs are absent; the browser test also without
# chromium, chromedriver or python3-selenium.
# Debian's python3 first: python3-selenium and python3-yaml are installed for it, not for a python3
# that comes earlier on PATH (pyenv and the like).
find_program(EVR_SYSTEM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
find_program(EVR_SYSTEM_PYTHON NAMES python3)
if(TARGET router-server AND TARGET csdb-server AND TARGET evr-query AND EVR_SYSTEM_PYTHON)
  set(EVR_HTTP_DATASET ${PROJECT_BINARY_DIR}/testdata/heidelberg.evr)
  add_test(NAME http_api
           COMMAND ${EVR_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/http_api_test.py $<TARGET_FILE:router-server>
                   $<TARGET_FILE:csdb-server> $<TARGET_FILE:evr-query> ${EVR_HTTP_DATASET}
                   ${PROJECT_SOURCE_DIR}/docs/openapi.yaml)
  set_tests_properties(http_api PROPERTIES TIMEOUT 300 FIXTURES_REQUIRED heidelberg_dataset
                       ENVIRONMENT "EVR_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  add_test(NAME http_browser
           COMMAND ${EVR_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/http_browser_test.py $<TARGET_FILE:router-server>
                   $<TARGET_FILE:csdb-server> ${EVR_HTTP_DATASET} ${PROJECT_SOURCE_DIR}/server/web
                   ${CMAKE_CURRENT_BINARY_DIR}/http_browser)
  set_tests_properties(http_browser PROPERTIES TIMEOUT 300 FIXTURES_REQUIRED heidelberg_dataset
                       ENVIRONMENT "EVR_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endif()

# The HTTP layer's pieces without a socket (status table, error bodies, parsing, metrics, the
# map's network simplification).
if(TARGET evr_router_http)
  add_executable(evr_server_http_tests ${CMAKE_CURRENT_LIST_DIR}/server_http_test.cc)
  target_link_libraries(evr_server_http_tests PRIVATE evr_router_http evr_build evr_import evr_test_main)
  evr_set_warnings(evr_server_http_tests)
  catch_discover_tests(evr_server_http_tests TEST_PREFIX "http: "
                       PROPERTIES ENVIRONMENT "EVR_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endif()
