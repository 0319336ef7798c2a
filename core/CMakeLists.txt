# core: units, frames and geodesy, rasters and their I/O, layers, vehicles, wind, errors, random
# numbers. Depends on Eigen publicly; GeographicLib and GDAL stay private to its sources.
riskplan_add_module(core
  SOURCES
    src/error.cpp
    src/format.cpp
    src/csv_writer.cpp
    src/types.cpp
    src/atmosphere.cpp
    src/random.cpp
    src/wind.cpp
    src/geo_frame.cpp
    src/memory_budget.cpp
    src/parallel.cpp
    src/physical_ranges.cpp
    src/file_io.cpp
    src/grid.cpp
    src/raster_io.cpp
    src/vector_io.cpp
    src/layers.cpp
    src/vehicle.cpp
    src/geoid.cpp
  PUBLIC_DEPS Eigen3::Eigen
  PRIVATE_DEPS riskplan_geographiclib GDAL::GDAL Threads::Threads)
