# The installed package as a consumer sees it: `cmake --install` into a fresh prefix, then
# tools/examples configured with find_package(riskplan), built and run on the coastal example.
add_test(NAME install.ground_station_example_builds_and_runs_against_the_installed_package
  COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${PROJECT_BINARY_DIR}
    -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work
    -DGENERATOR=${CMAKE_GENERATOR}
    -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
    -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
    -DSANITIZE=${RISKPLAN_SANITIZE}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/install_consumer_test.cmake)
set_tests_properties(install.ground_station_example_builds_and_runs_against_the_installed_package
  PROPERTIES TIMEOUT 900 LABELS install RUN_SERIAL TRUE)
