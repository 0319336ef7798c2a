// mission-planner: plans and scores drone missions by ground risk. See README.md.

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <iostream>
#include <new>

#include "cli_common.hpp"
#include "commands.hpp"
#include "mpi_session.hpp"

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

// The last line of the error boundary: an exception that escapes a thread or a noexcept
// function ends the process with the documented internal-error code, never with SIGABRT.
[[noreturn]] void on_terminate() {
  std::string what = "terminated without an exception";
  if (const std::exception_ptr e = std::current_exception()) {
    try {
      std::rethrow_exception(e);
    } catch (const std::exception& x) {
      what = x.what();
    } catch (...) {
      what = "an exception of unknown type";
    }
  }
  std::cerr << "mission-planner: internal error: " << what << "\n";
  std::_Exit(riskplan::cli::kInternalError);
}

int run(int argc, char** argv) {
  if (argc <= 1) {
    print_short_usage();
    return riskplan::cli::kOk;
  }
  CLI::App app{"mission-planner: plan and score drone missions by ground risk"};
  app.set_version_flag("--version", std::string("mission-planner ") + RISKPLAN_VERSION);
  app.require_subcommand(1);
  app.footer(std::string("Example:\n  ") + kExampleCommand + "\n\n" +
             riskplan::cli::exit_code_help());
  int exit_code = riskplan::cli::kOk;
  riskplan::cli::register_check_command(app, exit_code);
  riskplan::cli::register_descent_command(app, exit_code);
  riskplan::cli::register_evaluate_command(app, exit_code);
  riskplan::cli::register_map_command(app, exit_code);
  riskplan::cli::register_plan_command(app, exit_code);
  riskplan::cli::register_study_command(app, exit_code);
  riskplan::cli::register_export_command(app, exit_code);
  riskplan::cli::register_import_command(app, exit_code);
  riskplan::cli::register_report_command(app, exit_code);
  for (CLI::App* sub : app.get_subcommands({}))
    sub->footer([] { return std::string(riskplan::cli::exit_code_help()) + "\n"; });
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    if (code == 0)
      return riskplan::cli::kOk;  // --help, --version
    // A caller that asked for --json reads stdout: it gets the refusal as the one object there,
    // as for bad input found later.
    if (std::any_of(argv + 1, argv + argc,
                    [](const char* a) { return std::strcmp(a, "--json") == 0; }))
      riskplan::cli::print_json({{"valid", false},
                                 {"error", std::string(e.what())},
                                 {"exit_code", riskplan::cli::kBadInput}});
    return riskplan::cli::kBadInput;
  }
  // Under mpirun, a rank that failed would leave the others waiting for its tiles.
  // (kOutsideLimits is a finished run: every rank has done its part.)
  if (exit_code != riskplan::cli::kOk && exit_code != riskplan::cli::kOutsideLimits)
    riskplan::cli::mpi::abort_all(exit_code);
  return exit_code;
}

}  // namespace

int main(int argc, char** argv) {
  std::set_terminate(on_terminate);
  const riskplan::cli::mpi::Session mpi(argc, argv);  // MPI_Init when built with MPI
  try {
    return run(argc, argv);
  } catch (const std::bad_alloc&) {
    std::cerr << "mission-planner: out of memory\n";
    return riskplan::cli::kBadInput;
  } catch (const std::exception& e) {
    std::cerr << "mission-planner: internal error: " << e.what() << "\n";
    return riskplan::cli::kInternalError;
  }
}
