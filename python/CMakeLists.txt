# python: the pybind11 module `riskplan` over api/, the exports of tools/exchange and the batched
# descent models of risk/
# (python/README.md). Built into <build>/python, so PYTHONPATH=build/python finds it; installed
# by `cmake --install` into RISKPLAN_PYTHON_INSTALL_DIR.
# NO_EXTRAS: no link-time optimisation (the libraries it links are not LTO objects, so it only
# slows the link) and no stripping; hidden visibility stays.
pybind11_add_module(riskplan_python MODULE NO_EXTRAS
  src/module.cpp
  src/errors.cpp
  src/evaluator_settings.cpp
  src/mission_bindings.cpp
  src/evaluate_bindings.cpp
  src/map_bindings.cpp
  src/plan_bindings.cpp
  src/study_bindings.cpp
  src/descent_bindings.cpp
  src/export_bindings.cpp)
target_link_libraries(riskplan_python PRIVATE riskplan_build_flags riskplan::api riskplan::exchange riskplan::missions
  riskplan::optimizer riskplan::risk riskplan::primitives riskplan::core)
set_target_properties(riskplan_python PROPERTIES
  OUTPUT_NAME riskplan
  LIBRARY_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/python")
install(TARGETS riskplan_python LIBRARY DESTINATION "${RISKPLAN_PYTHON_INSTALL_DIR}")
