# End-to-end tests of the command-line tools: they run the built programs as a user would.
riskplan_add_test(mission_planner_tests
  SOURCES
    mission-planner/main_test.cpp
    mission-planner/check_command_test.cpp
    mission-planner/descent_command_test.cpp
    mission-planner/evaluate_command_test.cpp
    mission-planner/map_command_test.cpp
    mission-planner/plan_command_test.cpp
    mission-planner/study_command_test.cpp
    mission-planner/export_command_test.cpp
    mission-planner/examples_test.cpp
    mission-planner/hostile_input_test.cpp
    mission-planner/plan_methods_test.cpp
    mission-planner/report_command_test.cpp
  DEPS nlohmann_json::nlohmann_json GTest::gmock riskplan::missions riskplan::risk riskplan::plot)
target_compile_definitions(mission_planner_tests PRIVATE
  MISSION_PLANNER_EXE="$<TARGET_FILE:mission-planner>")
add_dependencies(mission_planner_tests mission-planner)

# The plotting module: maps, charts and their PNG, SVG and PDF output (PNGs read back with Cairo).
riskplan_add_test(plot_tests
  SOURCES
    plot/png_writer_test.cpp
    plot/map_plot_test.cpp
    plot/canvas_test.cpp
    plot/chart_support_test.cpp
    plot/figure_test.cpp
    plot/chart_test.cpp
  DEPS riskplan::plot)

# The exchange library (exports and route importers).
add_subdirectory(exchange)

# `mission-planner import` (issue 7), next to the other subcommand tests.
target_sources(mission_planner_tests PRIVATE mission-planner/import_command_test.cpp)

# Route rules end to end (issue 11): check's violations, plan's baselines, evaluate's lost mass.
target_sources(mission_planner_tests PRIVATE mission-planner/route_rules_test.cpp)

# The safe command-line boundary and output safety (issue 13 parts 2, 4, 5). cli_common_test
# calls the option parsers and the exception boundary directly, so cli_common.cpp is built in.
target_sources(mission_planner_tests PRIVATE
  mission-planner/cli_common_test.cpp
  mission-planner/output_safety_test.cpp
  ${PROJECT_SOURCE_DIR}/tools/mission-planner/cli_common.cpp)
target_include_directories(mission_planner_tests PRIVATE ${PROJECT_SOURCE_DIR}/tools/mission-planner)
target_link_libraries(mission_planner_tests PRIVATE riskplan::missions CLI11::CLI11)

# The plot module's private helpers (canvas, ticks and legend) are tested through their headers.
target_include_directories(plot_tests PRIVATE ${PROJECT_SOURCE_DIR}/tools/plot/src)
target_link_libraries(plot_tests PRIVATE PkgConfig::CAIRO)

# mpirun -np 2 mission-planner map and study (issue 17), in a build with MPI (RISKPLAN_MPI).
if(RISKPLAN_MPI)
  riskplan_add_test(mission_planner_mpi_tests
    SOURCES
      mission-planner/mpi_map_test.cpp
      mission-planner/mpi_study_test.cpp
    DEPS nlohmann_json::nlohmann_json)
  target_compile_definitions(mission_planner_mpi_tests PRIVATE
    MISSION_PLANNER_EXE="$<TARGET_FILE:mission-planner>")
  add_dependencies(mission_planner_mpi_tests mission-planner)
endif()

# tools/run-mutations.py (CI's edge-value stage): what fails a run, which keys it mutates, and a
# fake planner that crashes on one value (pytest and python3-yaml).
if(Python3_EXECUTABLE)
  execute_process(COMMAND "${Python3_EXECUTABLE}" -c "import pytest, yaml"
    RESULT_VARIABLE riskplan_mutations_test_missing OUTPUT_QUIET ERROR_QUIET)
  if(riskplan_mutations_test_missing)
    message(STATUS "riskplan: ${Python3_EXECUTABLE} lacks pytest or yaml (python3-pytest, "
                   "python3-yaml): tools/run-mutations.py is not tested")
  else()
    add_test(NAME tools_run_mutations
      COMMAND "${Python3_EXECUTABLE}" -m pytest -q -p no:cacheprovider
        "${CMAKE_CURRENT_SOURCE_DIR}/test_run_mutations.py"
      WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}")
    set_tests_properties(tools_run_mutations PROPERTIES
      ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1" LABELS python)
  endif()
endif()
