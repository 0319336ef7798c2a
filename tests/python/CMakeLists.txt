# pytest tests of the Python module (python/), one CTest test per file so they run in parallel.
# They import riskplan from <build>/python and compare with the mission-planner built here.
execute_process(COMMAND "${Python3_EXECUTABLE}" -c "import pytest, numpy"
  RESULT_VARIABLE riskplan_pytest_missing OUTPUT_QUIET ERROR_QUIET)
if(riskplan_pytest_missing)
  message(STATUS "riskplan: ${Python3_EXECUTABLE} lacks pytest or numpy (python3-pytest, "
                 "python3-numpy): the Python tests are not added")
  return()
endif()
file(GLOB riskplan_python_tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/test_*.py")
foreach(file ${riskplan_python_tests})
  get_filename_component(name "${file}" NAME_WE)
  add_test(NAME python_${name}
    COMMAND "${Python3_EXECUTABLE}" -m pytest -q -p no:cacheprovider "${file}"
    WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}")
  set_tests_properties(python_${name} PROPERTIES
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;RISKPLAN_CLI=$<TARGET_FILE:mission-planner>;PYTHONDONTWRITEBYTECODE=1"
    LABELS python)
endforeach()
