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

# The module as `cmake --install` lays it out, imported from outside both trees.
add_test(NAME python_installed_module_imports_and_evaluates
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install -DINSTALL_DIR=${RISKPLAN_PYTHON_INSTALL_DIR}
    -DPYTHON=${Python3_EXECUTABLE} -P ${CMAKE_CURRENT_SOURCE_DIR}/install_module_test.cmake)
set_tests_properties(python_installed_module_imports_and_evaluates PROPERTIES
  LABELS "python;install" RUN_SERIAL TRUE)

# The examples of examples/python write their figures into <build>/examples/python (CI runs them
# with the tests); they need matplotlib (python3-matplotlib).
execute_process(COMMAND "${Python3_EXECUTABLE}" -c "import matplotlib"
  RESULT_VARIABLE riskplan_matplotlib_missing OUTPUT_QUIET ERROR_QUIET)
if(riskplan_matplotlib_missing)
  message(STATUS "riskplan: no matplotlib for ${Python3_EXECUTABLE} (python3-matplotlib): the "
                 "Python examples are not run as tests")
  return()
endif()
foreach(example risk_vs_altitude risk_map plan)
  add_test(NAME python_example_${example}
    COMMAND "${Python3_EXECUTABLE}" "${PROJECT_SOURCE_DIR}/examples/python/${example}.py"
      "${PROJECT_BINARY_DIR}/examples/python"
    WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}")
  set_tests_properties(python_example_${example} PROPERTIES
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;MPLBACKEND=Agg;PYTHONDONTWRITEBYTECODE=1;MPLCONFIGDIR=${PROJECT_BINARY_DIR}/examples/mplconfig"
    LABELS python)
endforeach()
