// `mission-planner import MISSION FILE --name NAME [--airspeed-mps X] --out NEW.yaml`: adds a
// route from a QGroundControl .plan, a `QGC WPL 110` text mission or a GeoJSON LineString to the
// mission as a `waypoints` trajectory and saves the mission under a new name.

#include <iostream>
#include <memory>
#include <numbers>
#include <optional>
#include <string>

#include "cli_common.hpp"
#include "commands.hpp"
#include "riskplan/core/error.hpp"
#include "riskplan/exchange/import.hpp"

namespace riskplan::cli {
namespace {

struct ImportArgs {
  std::string mission_file;
  std::string route_file;
  std::string name;
  std::string out;
  std::optional<double> airspeed_mps;
  double turn_rate_deg_s = 11.459155902616464;  // 0.2 rad/s, the mission format's default
  CommonOptions common;
};

int run_import(ImportArgs& args) {
  Mission mission = load_mission(args.mission_file);
  if (mission.find_trajectory(args.name))
    throw InputError(args.mission_file + ": the mission already has a trajectory named '" +
                     args.name + "' (choose another --name)");
  const exchange::ImportedRoute route = exchange::read_route(args.route_file);
  WaypointOptions options;
  options.airspeed_mps =
      args.airspeed_mps.value_or(route.airspeed_mps.value_or(mission.vehicle.cruise_speed_mps));
  options.turn_rate_radps = args.turn_rate_deg_s * std::numbers::pi / 180.0;
  mission.trajectories.push_back(
      exchange::route_to_trajectory(route, mission.frame, args.name, options));
  // Check the new mission as load_mission would (map, altitude limits) before writing it.
  const std::filesystem::path out = std::filesystem::absolute(args.out);
  parse_mission(mission_to_yaml(mission, out.parent_path()), out.parent_path(), out.string());
  save_mission(mission, out);
  const Trajectory& t = mission.trajectories.back().trajectory;
  if (args.common.json) {
    print_json({{"mission", mission.name},
                {"route_file", args.route_file},
                {"name", args.name},
                {"waypoints", route.waypoints.size()},
                {"ignored_items", route.ignored_items},
                {"airspeed_mps", options.airspeed_mps},
                {"primitives", t.size()},
                {"duration_s", t.duration_s()},
                {"length_m", t.length_m()},
                {"out", out.string()}});
  } else if (!args.common.quiet) {
    std::cout << "Imported " << route.waypoints.size() << " waypoints from " << args.route_file
              << " as trajectory " << args.name << " (" << format_number(t.length_m()) << " m, "
              << format_number(t.duration_s()) << " s at " << format_number(options.airspeed_mps)
              << " m/s)\n";
    if (route.ignored_items > 0)
      std::cout << "  " << route.ignored_items
                << " items without a waypoint were not used (e.g. later speed changes)\n";
    std::cout << "Wrote " << out.string() << "\n";
  }
  return kOk;
}

}  // namespace

void register_import_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<ImportArgs>();
  CLI::App* cmd = app.add_subcommand(
      "import",
      "Add a route (.plan, QGC WPL 110 or GeoJSON LineString) to a mission as a waypoints "
      "trajectory and save it as a new mission file (exit 0 ok, 2 bad input)");
  cmd->add_option("mission", args->mission_file, "Mission file (riskplan-mission/1 YAML)")
      ->required();
  cmd->add_option("file", args->route_file, "Route file")->required();
  cmd->add_option("--name", args->name, "Name of the new trajectory")->required();
  cmd->add_option("--out", args->out, "Mission file to write")->required();
  cmd->add_option_function<double>(
         "--airspeed-mps", [args](double v) { args->airspeed_mps = v; },
         "Airspeed along the route [m/s] (default: the file's first speed, else the vehicle's "
         "cruise speed)")
      ->check(CLI::PositiveNumber)
      ->check(in_range(ranges::speed_mps));
  cmd->add_option("--turn-rate-deg-s", args->turn_rate_deg_s,
                  "Turn rate of the fly-by arcs [deg/s]")
      ->check(CLI::PositiveNumber)
      ->check(in_range({0.0, ranges::turn_rate_deg_s.hi, "deg/s", true}))
      ->capture_default_str();
  add_common_options(*cmd, args->common);
  cmd->footer(
      "Example:\n  mission-planner import missions/examples/coastal_town.yaml route.plan "
      "--name D --out coastal_with_d.yaml");
  cmd->callback([args, &exit_code] {
    exit_code = run_guarded(args->common, [&] { return run_import(*args); });
  });
}

}  // namespace riskplan::cli
