// mission-planner: plans and scores drone missions by ground risk. See README.md.

#include <iostream>

#include "cli_common.hpp"
#include "commands.hpp"

namespace {

constexpr const char* kExampleCommand = "mission-planner check missions/examples/coastal_town.yaml";

void print_short_usage() {
  std::cout << "mission-planner " << RISKPLAN_VERSION
            << ": plan and score drone missions by the risk they pose to people on the ground.\n\n"
               "Usage: mission-planner SUBCOMMAND MISSION [options]   (--help for details)\n"
               "  check     validate a mission and the feasibility of its trajectories\n"
               "  descent   where and how hard a vehicle hits the ground after a failure\n"
               "  evaluate  risk per primitive and per mission (dla, sif, pof or map method)\n"
               "  map       risk map of an area, per descent event and in total (001)\n"
               "  plan      minimum-risk trajectory: lattice search, then NLP refinement\n"
               "  study     risk over a grid of altitudes, speeds, winds and vehicles\n"
               "  export    a trajectory as GeoJSON, KML, CSV, QGroundControl .plan or waypoints\n"
               "  import    a .plan, waypoint or GeoJSON route as a mission trajectory\n\n"
               "Example:\n  "
            << kExampleCommand << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  if (argc <= 1) {
    print_short_usage();
    return riskplan::cli::kOk;
  }
  CLI::App app{"mission-planner: plan and score drone missions by ground risk"};
  app.set_version_flag("--version", std::string("mission-planner ") + RISKPLAN_VERSION);
  app.require_subcommand(1);
  app.footer(std::string("Example:\n  ") + kExampleCommand);
  int exit_code = riskplan::cli::kOk;
  riskplan::cli::register_check_command(app, exit_code);
  riskplan::cli::register_descent_command(app, exit_code);
  riskplan::cli::register_evaluate_command(app, exit_code);
  riskplan::cli::register_map_command(app, exit_code);
  riskplan::cli::register_plan_command(app, exit_code);
  riskplan::cli::register_study_command(app, exit_code);
  riskplan::cli::register_export_command(app, exit_code);
  riskplan::cli::register_import_command(app, exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? riskplan::cli::kOk : riskplan::cli::kBadInput;
  }
  return exit_code;
}
