# Run by ctest (tests/python/CMakeLists.txt): `cmake --install` into WORK_DIR/prefix, then the
# installed module imported from outside the source and build trees, by its install folder alone.

execute_process(COMMAND ${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${WORK_DIR}/prefix"
  RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "cmake --install failed (${rc}): ${err}")
endif()
file(GLOB module "${WORK_DIR}/prefix/${INSTALL_DIR}/riskplan*.so")
if(NOT module)
  message(FATAL_ERROR "the install lacks ${INSTALL_DIR}/riskplan*.so")
endif()
execute_process(
  COMMAND ${CMAKE_COMMAND} -E env "PYTHONPATH=${WORK_DIR}/prefix/${INSTALL_DIR}" PYTHONDONTWRITEBYTECODE=1
    "${PYTHON}" -c "import riskplan; m = riskplan.load_mission('${SOURCE_DIR}/missions/examples/coastal_town.yaml'); print(riskplan.__file__); print(riskplan.evaluate(m)[0].name)"
  WORKING_DIRECTORY "${WORK_DIR}"
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "import of the installed module failed (${rc}):\n${out}\n${err}")
endif()
if(NOT out MATCHES "^${WORK_DIR}/prefix/" OR NOT out MATCHES "\nA\n")
  message(FATAL_ERROR "the installed module was not the one imported, or evaluated wrong:\n${out}")
endif()
