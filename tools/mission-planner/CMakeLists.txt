# mission-planner: the command-line tool. Each subcommand lives in its own <name>_command.cpp and
# registers itself in main.cpp; shared output conventions are in cli_common.{hpp,cpp}.
add_executable(mission-planner
  main.cpp
  cli_common.cpp
  check_command.cpp
  descent_command.cpp
  progress.cpp
  evaluate_command.cpp
  figures.cpp
  sora_section.cpp
  report_command.cpp
  evaluator_setup.cpp
  map_command.cpp
  plan_command.cpp
  study_command.cpp
  export_command.cpp
  route_json.cpp
  plan_baselines.cpp
  mpi_session.cpp)
target_compile_definitions(mission-planner PRIVATE RISKPLAN_VERSION="${PROJECT_VERSION}")
target_link_libraries(mission-planner PRIVATE riskplan_build_flags riskplan::missions riskplan::optimizer riskplan::risk riskplan::plot
  riskplan::primitives riskplan::core CLI11::CLI11 nlohmann_json::nlohmann_json)

# export and import (issue 7): the file formats live in the exchange library.
target_sources(mission-planner PRIVATE import_command.cpp)
target_link_libraries(mission-planner PRIVATE riskplan::exchange riskplan::api)

# report (issue 15): Leaflet from Debian's libjs-leaflet is inlined into the HTML.
set(RISKPLAN_LEAFLET_DIR "/usr/share/javascript/leaflet" CACHE PATH
  "Folder holding leaflet.js and leaflet.css (Debian libjs-leaflet)")
target_compile_definitions(mission-planner PRIVATE RISKPLAN_LEAFLET_DIR="${RISKPLAN_LEAFLET_DIR}")

# MPI (issue 17): `mpirun -np N mission-planner map ...` distributes the map's tiles. Optional:
# RISKPLAN_MPI (on when Debian libopenmpi-dev is found); without it mission-planner is one process.
if(RISKPLAN_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
  target_compile_definitions(mission-planner PRIVATE RISKPLAN_HAVE_MPI=1)
  target_link_libraries(mission-planner PRIVATE MPI::MPI_CXX)
endif()
