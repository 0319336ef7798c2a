#pragma once
// Registration of the mission-planner subcommands; each is defined in <name>_command.cpp.

#include <CLI/CLI.hpp>

namespace riskplan::cli {

/// `check MISSION [--json]`: validates a mission and the feasibility of its trajectories.
/// Sets `exit_code` when the subcommand runs.
void register_check_command(CLI::App& app, int& exit_code);

/// `descent MODEL [options]`: one descent, or a Monte Carlo summary with --samples.
void register_descent_command(CLI::App& app, int& exit_code);

/// `evaluate MISSION [--method dla|sif] ...`: per-primitive and total risk of the trajectories.
void register_evaluate_command(CLI::App& app, int& exit_code);

}  // namespace riskplan::cli
