# Shared test fixtures and helpers (never copied between test files).
add_library(riskplan_test_support STATIC support.cpp vehicles.cpp hostile.cpp flyability.cpp
  geotiff_missions.cpp gdal_files.cpp)
target_include_directories(riskplan_test_support PUBLIC include)
target_link_libraries(riskplan_test_support PUBLIC riskplan::core riskplan::primitives GTest::gtest
  PRIVATE riskplan_build_flags GDAL::GDAL)
target_compile_definitions(riskplan_test_support PRIVATE
  RISKPLAN_SOURCE_DIR_DEFAULT="${PROJECT_SOURCE_DIR}"
  RISKPLAN_BINARY_DIR_DEFAULT="${PROJECT_BINARY_DIR}")
