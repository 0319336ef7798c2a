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
#include "riskplan/core/file_io.hpp"
#include "riskplan/exchange/import.hpp"

namespace riskplan::cli {
namespace {

struct ImportArgs {
  std::string mission_file;
  std::string route_file;
  std::string name;
  std::string out;
  std::optional<double> airspeed_mps;
  std::string geoid_file = kDefaultGeoidFile;
  double turn_rate_deg_s = 11.459155902616464;  // 0.2 rad/s, the mission format's default
  CommonOptions common;
};

int run_import(ImportArgs& args) {
  args.common.stage("loading the mission");
  Mission mission = load_mission(args.mission_file);
  args.common.run->add_input(args.route_file);
  OutputSet(inputs_of(mission, args.common)).require_not_input(args.out);
  if (mission.find_trajectory(args.name))
    throw InputError(args.mission_file + ": the mission already has a trajectory named '" +
                     args.name + "' (choose another --name)");
  args.common.stage("reading the route " + args.route_file);
  const exchange::ImportedRoute route = exchange::read_route(args.route_file);
  WaypointOptions options;
  options.airspeed_mps =
      args.airspeed_mps.value_or(route.airspeed_mps.value_or(mission.vehicle.cruise_speed_mps));
  options.turn_rate_radps = args.turn_rate_deg_s * std::numbers::pi / 180.0;
  exchange::RouteDatum datum{mission.frame, nullptr, mission.layers.terrain_height_m};
  if (exchange::needs_geoid(route))
    datum.geoid = std::make_shared<const Geoid>(Geoid::load(args.geoid_file));
  mission.trajectories.push_back(exchange::route_to_trajectory(route, datum, args.name, options));
  // Check the new mission as load_mission would (map, altitude limits) before writing it.
  const std::filesystem::path out = std::filesystem::absolute(args.out);
  const std::string yaml = mission_to_yaml(mission, out.parent_path());
  try {
    parse_mission(yaml, out.parent_path(), out.string());
  } catch (const InputError& e) {
    // The place named is in the file this run would have written: say so, and name the route.
    throw InputError(args.route_file + ": the route cannot join the mission as trajectory '" +
                     args.name + "', so " + out.string() + " was not written: " + e.what());
  }
  args.common.stage("writing " + out.string());
  OutputSet outputs(inputs_of(mission, args.common));
  outputs.stage_text(out, yaml);
  outputs.commit();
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
  add_number_option(*cmd, "--airspeed-mps", args->airspeed_mps,
                    "Airspeed along the route [m/s] (default: the file's first speed, else the "
                    "vehicle's cruise speed)",
                    Domain::positive)
      ->check(in_range(ranges::speed_mps));
  add_number_option(*cmd, "--turn-rate-deg-s", args->turn_rate_deg_s,
                    "Turn rate of the fly-by arcs [deg/s]", Domain::positive)
      ->check(in_range({0.0, ranges::turn_rate_deg_s.hi, "deg/s", true}))
      ->capture_default_str();
  cmd->add_option("--geoid", args->geoid_file,
                  "EGM96 geoid grid for items in AMSL or relative to an AMSL home (frames 0, 3)")
      ->capture_default_str();
  add_common_options(*cmd, args->common);
  cmd->footer(
      "Each item's altitude is read in the frame it declares: 0/5 AMSL (EGM96), 3/6 relative to "
      "the file's home (AMSL), 10/11 above the mission's terrain layer; GeoJSON heights are "
      "above the ellipsoid.\nExample:\n  mission-planner import "
      "missions/examples/coastal_town.yaml route.plan "
      "--name D --out coastal_with_d.yaml");
  cmd->callback([args, &exit_code] {
    exit_code = run_guarded(args->common, [&] { return run_import(*args); });
  });
}

}  // namespace riskplan::cli
