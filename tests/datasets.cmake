# Real data sets for the script tests that start servers (fleet, experiments): prepared once per
# ctest run by a fixture, into the build tree, so that a clean clone tests them too.
set(EVR_TEST_DATASET_DIR ${PROJECT_BINARY_DIR}/testdata)
add_test(NAME prepare_heidelberg_dataset
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/prepare_test_dataset.sh $<TARGET_FILE:evr-prepare> heidelberg
                 ${EVR_TEST_DATASET_DIR}/heidelberg.evr)
set_tests_properties(prepare_heidelberg_dataset PROPERTIES FIXTURES_SETUP heidelberg_dataset
                     ENVIRONMENT "EVR_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
