# Run by ctest (tests/install/CMakeLists.txt): installs the built tree into WORK_DIR/prefix,
# builds tools/examples against it as an outside project would, runs ground_station on the
# coastal example and checks its output.

function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${out}\n${err}")
  endif()
  set(last_output "${out}" PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE "${WORK_DIR}")
set(prefix "${WORK_DIR}/prefix")
run("cmake --install" ${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${prefix}")

foreach(file IN ITEMS include/riskplan/api/api.hpp include/riskplan/core/grid.hpp
                      include/riskplan/exchange/export.hpp)
  if(NOT EXISTS "${prefix}/${file}")
    message(FATAL_ERROR "the install lacks ${file}")
  endif()
endforeach()
file(GLOB_RECURSE config "${prefix}/*/riskplanConfig.cmake")
if(NOT config)
  message(FATAL_ERROR "the install lacks riskplanConfig.cmake")
endif()

# Sanitized libraries need the sanitizer runtimes in the consumer's link.
set(extra)
if(SANITIZE)
  list(APPEND extra "-DCMAKE_EXE_LINKER_FLAGS=-fsanitize=address,undefined")
endif()
if(BUILD_TYPE)
  list(APPEND extra "-DCMAKE_BUILD_TYPE=${BUILD_TYPE}")
endif()
run("configuring tools/examples" ${CMAKE_COMMAND} -S "${SOURCE_DIR}/tools/examples"
    -B "${WORK_DIR}/build" -G "${GENERATOR}" "-DCMAKE_CXX_COMPILER=${CXX_COMPILER}"
    "-DCMAKE_PREFIX_PATH=${prefix}" -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF ${extra})
run("building tools/examples" ${CMAKE_COMMAND} --build "${WORK_DIR}/build")
run("ground_station" "${WORK_DIR}/build/ground_station"
    "${SOURCE_DIR}/missions/examples/coastal_town.yaml")

# One header and one table row per primitive for each of the three coastal routes.
foreach(expected IN ITEMS "Mission Coastal town" "Trajectory A:" "Trajectory B:" "Trajectory C:"
                          "fatalities/mission")
  string(FIND "${last_output}" "${expected}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "ground_station output lacks '${expected}':\n${last_output}")
  endif()
endforeach()
message(STATUS "ground_station output:\n${last_output}")

file(REMOVE_RECURSE "${WORK_DIR}")
