cmake_minimum_required(VERSION 3.22)
project(riskplan VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(RISKPLAN_BUILD_TESTS "Build the GoogleTest suite" ON)
option(RISKPLAN_BUILD_BENCHMARKS "Build the programs under tools/bench" ON)
option(RISKPLAN_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(RISKPLAN_WERROR "Treat compiler warnings as errors" ON)
option(RISKPLAN_FUZZ "Build only the libFuzzer targets of tests/fuzz (clang; tools/run-fuzz.sh)" OFF)
# MPI (issue 17): on by default when Open MPI's development files are found (tools/setup.sh
# installs them), off under the sanitizers, whose leak checker reports Open MPI's own allocations.
set(riskplan_mpi_default OFF)
if(NOT DEFINED RISKPLAN_MPI AND NOT RISKPLAN_SANITIZE AND NOT RISKPLAN_FUZZ)
  find_package(MPI QUIET COMPONENTS CXX)
  if(MPI_CXX_FOUND)
    set(riskplan_mpi_default ON)
  endif()
endif()
option(RISKPLAN_MPI "Build mission-planner with MPI: mpirun -np N mission-planner map distributes tiles (Debian libopenmpi-dev)" ${riskplan_mpi_default})

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(RiskplanDependencies)
include(RiskplanModule)
include(RiskplanPython)

# The fuzz build is small: only the readers' modules and the targets (tests/fuzz/README.md).
if(RISKPLAN_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "RISKPLAN_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_subdirectory(core)
  add_subdirectory(primitives)
  add_subdirectory(risk)
  add_subdirectory(missions)
  add_subdirectory(tools/exchange)
  add_subdirectory(tests/fuzz)
  return()
endif()

# Order matters: a module may use only the modules added before it (DESIGN.md).
add_subdirectory(core)
add_subdirectory(primitives)
add_subdirectory(risk)
add_subdirectory(optimizer)
add_subdirectory(missions)
add_subdirectory(api)
add_subdirectory(tools)
if(RISKPLAN_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(RISKPLAN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# Install: headers, the module libraries, mission-planner and the CMake package riskplan
# (cmake --install; see tools/examples for a consumer).
riskplan_install_package()
install(TARGETS mission-planner RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
