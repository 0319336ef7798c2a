#pragma once
// Registration of the mission-planner subcommands; each is defined in <name>_command.cpp.

#include <CLI/CLI.hpp>

namespace riskplan::cli {

/// `check MISSION [--json]`: validates a mission and the feasibility of its trajectories.
/// Sets `exit_code` when the subcommand runs.
void register_check_command(CLI::App& app, int& exit_code);

/// `descent MODEL [options]`: one descent, or a Monte Carlo summary with --samples.
void register_descent_command(CLI::App& app, int& exit_code);

/// `evaluate MISSION [--method dla|sif|pof|map] ...`: per-primitive and total risk of the
/// trajectories.
void register_evaluate_command(CLI::App& app, int& exit_code);

/// `map MISSION --out DIR [--cell-m X]`: the risk map of 001 (per event and final) as GeoTIFF
/// and PNG, with a summary.
void register_map_command(CLI::App& app, int& exit_code);

/// `plan MISSION [--method ...] [--solver ...] [--lambda X | --risk-budget X]`: a minimum-risk
/// trajectory from the lattice search, refined by the NLP.
void register_plan_command(CLI::App& app, int& exit_code);

/// `study MISSION --vary NAME=LO:HI:STEP ... [--vehicle NAME ...]`: risk over a parameter grid.
void register_study_command(CLI::App& app, int& exit_code);

/// `export MISSION --trajectory NAME --to FORMAT FILE`: GeoJSON, KML, CSV, QGroundControl .plan
/// or MAVLink waypoints.
void register_export_command(CLI::App& app, int& exit_code);

/// `import MISSION FILE --name NAME --out NEW.yaml`: a .plan, QGC WPL or GeoJSON route added as
/// a waypoints trajectory.
void register_import_command(CLI::App& app, int& exit_code);

/// `report MISSION --out report.html [--json]`: the self-contained HTML risk report (issue 15).
void register_report_command(CLI::App& app, int& exit_code);

}  // namespace riskplan::cli
