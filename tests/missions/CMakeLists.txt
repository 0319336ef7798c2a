# Tests of the missions module: one file per source file, plus the shared mission fixture.
# The internal headers in missions/src are visible to the tests of the helpers they declare.
riskplan_add_test(missions_tests
  SOURCES
    mission_fixture.cpp
    yaml_support_test.cpp
    vehicle_yaml_test.cpp
    vehicle_catalogue_test.cpp
    mission_test.cpp
    mission_load_test.cpp
    mission_save_test.cpp
    mission_check_test.cpp
    route_check_test.cpp
    mission_settings_test.cpp
    layer_windows_test.cpp
  DEPS riskplan::missions yaml-cpp GTest::gmock)
target_include_directories(missions_tests PRIVATE "${PROJECT_SOURCE_DIR}/missions/src")
