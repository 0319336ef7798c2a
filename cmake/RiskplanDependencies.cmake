# Finds every third-party dependency. Each one comes from a Debian package that
# tools/setup.sh installs; a missing one stops the configure step with the package name.

function(riskplan_require found_var what debian_package)
  if(NOT ${found_var})
    message(FATAL_ERROR
      "riskplan needs ${what}, which was not found. Install the Debian package "
      "'${debian_package}' (or run tools/setup.sh, which installs everything).")
  endif()
endfunction()

find_package(PkgConfig)
riskplan_require(PKG_CONFIG_FOUND "pkg-config" "pkg-config")

find_package(Eigen3 3.3 QUIET NO_MODULE)
riskplan_require(Eigen3_FOUND "Eigen 3" "libeigen3-dev")

find_package(GeographicLib QUIET)
if(NOT GeographicLib_FOUND)
  pkg_check_modules(GEOGRAPHICLIB QUIET IMPORTED_TARGET geographiclib)
  riskplan_require(GEOGRAPHICLIB_FOUND "GeographicLib" "libgeographiclib-dev")
  add_library(riskplan_geographiclib INTERFACE)
  target_link_libraries(riskplan_geographiclib INTERFACE PkgConfig::GEOGRAPHICLIB)
else()
  add_library(riskplan_geographiclib INTERFACE)
  target_link_libraries(riskplan_geographiclib INTERFACE ${GeographicLib_LIBRARIES})
  target_include_directories(riskplan_geographiclib INTERFACE ${GeographicLib_INCLUDE_DIRS})
endif()

find_package(GDAL QUIET CONFIG)
if(NOT GDAL_FOUND)
  find_package(GDAL QUIET)
endif()
riskplan_require(GDAL_FOUND "GDAL (GeoTIFF rasters, GeoJSON/KML/Shapefile vectors)" "libgdal-dev")

find_package(yaml-cpp QUIET)
riskplan_require(yaml-cpp_FOUND "yaml-cpp" "libyaml-cpp-dev")

find_package(Boost 1.71 QUIET)
riskplan_require(Boost_FOUND "Boost (Graph, Geometry)" "libboost-graph-dev")

find_package(NLopt QUIET)
riskplan_require(NLopt_FOUND "NLopt" "libnlopt-cxx-dev")

pkg_check_modules(IPOPT QUIET IMPORTED_TARGET ipopt)
riskplan_require(IPOPT_FOUND "Ipopt" "coinor-libipopt-dev")

pkg_check_modules(FFTW3 QUIET IMPORTED_TARGET fftw3)
riskplan_require(FFTW3_FOUND "FFTW 3" "libfftw3-dev")

pkg_check_modules(CAIRO QUIET IMPORTED_TARGET cairo cairo-svg cairo-pdf cairo-png)
riskplan_require(CAIRO_FOUND "Cairo (PNG, SVG, PDF surfaces)" "libcairo2-dev")

find_package(CLI11 QUIET CONFIG)
riskplan_require(CLI11_FOUND "CLI11" "libcli11-dev")

find_package(nlohmann_json 3 QUIET)
riskplan_require(nlohmann_json_FOUND "nlohmann-json" "nlohmann-json3-dev")

find_package(Threads REQUIRED)

if(RISKPLAN_BUILD_TESTS)
  find_package(GTest QUIET)
  riskplan_require(GTest_FOUND "GoogleTest" "libgtest-dev")
endif()
if(RISKPLAN_BUILD_BENCHMARKS)
  find_package(benchmark QUIET)
  riskplan_require(benchmark_FOUND "Google Benchmark" "libbenchmark-dev")
endif()
