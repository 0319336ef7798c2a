riskplan_add_test(core_tests
  SOURCES
    error_test.cpp
    enum_names_test.cpp
    format_test.cpp
    csv_writer_test.cpp
    types_test.cpp
    atmosphere_test.cpp
    random_test.cpp
    wind_test.cpp
    geo_frame_test.cpp
    memory_budget_test.cpp
    parallel_test.cpp
    physical_ranges_test.cpp
    file_io_test.cpp
    grid_test.cpp
    raster_io_test.cpp
    vector_io_test.cpp
    layers_test.cpp
    vehicle_test.cpp
    geoid_test.cpp
  # GDAL directly: raster_io_test and vector_io_test write files riskplan would refuse to write.
  DEPS riskplan::core GDAL::GDAL)
