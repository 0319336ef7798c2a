// `mission-planner export MISSION --trajectory NAME --to FORMAT FILE [--method M ...]`: one of
// the mission's trajectories as GeoJSON, KML, CSV, a QGroundControl .plan or a `QGC WPL 110`
// text mission (riskplan::exchange). With --method the per-primitive risk (and for the
// corridor methods the corridors, in GeoJSON and KML) goes into the export. Turns become enough
// waypoints to stay within --tolerance-m of the scored path; a route through a no-fly cell,
// below an obstacle's top or off the map is refused (exit 1) unless --allow-violations.

#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "cli_common.hpp"
#include "commands.hpp"
#include "evaluator_setup.hpp"
#include "riskplan/core/error.hpp"
#include "riskplan/core/file_io.hpp"
#include "riskplan/exchange/export.hpp"

namespace riskplan::cli {
namespace {

struct ExportArgs {
  std::string mission_file;
  std::string trajectory;
  std::string format;
  std::string file;
  std::string geofence = "merged";
  std::string firmware = "px4";
  double sample_step_m = 10.0;
  std::string altitude_frame = "relative";
  double tolerance_m = 1.0;
  bool allow_violations = false;
  std::string geoid_file = kDefaultGeoidFile;
  bool with_risk = false;  // --method was given
  EvaluatorArgs evaluator;
  CommonOptions common;
};

const NamedTrajectory& find_named(const Mission& m, const std::string& name) {
  if (const NamedTrajectory* t = m.find_trajectory(name))
    return *t;
  std::string names;
  for (const NamedTrajectory& n : m.trajectories)
    names += (names.empty() ? "" : ", ") + n.name;
  throw InputError(m.file.string() + ": no trajectory named '" + name +
                   "' (the mission has: " + (names.empty() ? std::string("none") : names) + ")");
}

// Risk and corridors of the trajectory by the evaluator of --method.
void add_risk(exchange::TrackExport& track, const ExportArgs& args, const Mission& mission) {
  const RiskScene scene = scene_for(mission, args.common);
  const auto evaluator = make_evaluator(args.evaluator, mission, scene, args.common);
  CorridorEvaluation e;
  if (const auto* dla = dynamic_cast<const DlaCorridorEvaluator*>(evaluator.get())) {
    e = dla->evaluate_with_corridors(track.trajectory, scene);
  } else if (const auto* sif = dynamic_cast<const SifCorridorEvaluator*>(evaluator.get())) {
    e = sif->evaluate_with_corridors(track.trajectory, scene);
  } else {
    e.result = evaluator->evaluate(track.trajectory, scene);
  }
  if (e.result.primitives.size() != track.trajectory.size()) {
    throw InputError("--method " + args.evaluator.method +
                     ": the evaluator gives no per-primitive risk to export");
  }
  track.risk = std::move(e.result);
  track.corridors = std::move(e.pieces);
}

bool uses_geoid(exchange::ExportFormat f) {
  return f == exchange::ExportFormat::kml || f == exchange::ExportFormat::plan ||
         f == exchange::ExportFormat::waypoints;
}

// What the heights of a format are measured from, for the output.
std::string altitude_note(exchange::ExportFormat f, exchange::AltitudeFrame frame,
                          const exchange::TrackExport& track) {
  switch (f) {
    case exchange::ExportFormat::geojson:
    case exchange::ExportFormat::csv:
      return "heights above the WGS84 ellipsoid";
    case exchange::ExportFormat::kml:
      return "heights above mean sea level (EGM96), altitudeMode absolute";
    case exchange::ExportFormat::plan:
    case exchange::ExportFormat::waypoints:
      break;
  }
  switch (frame) {
    case exchange::AltitudeFrame::relative:
      return "heights relative to home (MAV_FRAME_GLOBAL_RELATIVE_ALT 3), home " +
             format_number(exchange::home_amsl_m(track), 6) + " m AMSL on the ground " +
             (track.take_off_ned_m ? "where the flight took off (the mission's flown_before; the "
                                     "route starts in the air, with a waypoint, not a takeoff)"
                                   : "at the start");
    case exchange::AltitudeFrame::amsl:
      return "heights above mean sea level, EGM96 (MAV_FRAME_GLOBAL 0)";
    case exchange::AltitudeFrame::terrain:
      return std::string(
                 "heights above the mission's terrain layer (MAV_FRAME_GLOBAL_TERRAIN_ALT "
                 "10)") +
             (track.terrain_height_m ? ""
                                     : "; the mission has no terrain layer: flat ground at "
                                       "the reference height");
  }
  return "";
}

nlohmann::json violation_json(const exchange::RouteViolation& v) {
  return {{"kind", v.kind},
          {"primitive", v.primitive},
          {"time_s", v.time_s},
          {"lat_deg", v.position.lat_deg},
          {"lon_deg", v.position.lon_deg},
          {"north_m", v.position_ne.x()},
          {"east_m", v.position_ne.y()},
          {"zone", v.zone}};
}

int run_export(ExportArgs& args) {
  args.common.stage("loading the mission");
  const Mission mission = load_mission(args.mission_file);
  OutputSet(inputs_of(mission, args.common)).require_not_input(args.file);
  const NamedTrajectory& named = find_named(mission, args.trajectory);
  const auto format = exchange::parse_export_format(args.format);
  exchange::TrackExport track = exchange::track_export_for(mission, named);
  track.geofence = exchange::parse_geofence_mode(args.geofence);
  track.sample_step_m = args.sample_step_m;
  track.tolerance_m = args.tolerance_m;
  if (uses_geoid(format))
    track.geoid = std::make_shared<const Geoid>(Geoid::load(args.geoid_file));
  exchange::QgcOptions qgc;
  qgc.firmware_type = args.firmware == "ardupilot" ? 3 : 12;
  qgc.altitude_frame = exchange::parse_altitude_frame(args.altitude_frame);
  args.common.stage("checking the route against the map's no-fly zones, obstacles and border");
  const auto violations =
      exchange::route_violations(track.trajectory, mission.layers, mission.frame);
  for (const auto& v : violations)
    std::cerr << (args.allow_violations ? "warning: " : "error: ") << "trajectory " << named.name
              << ": " << v.describe() << "\n";
  if (!violations.empty() && !args.allow_violations) {
    std::cerr << "error: not exported; the route breaks " << violations.size()
              << " constraint(s) (--allow-violations exports it anyway)\n";
    if (args.common.json) {
      nlohmann::json out = {{"mission", mission.name},
                            {"trajectory", named.name},
                            {"format", args.format},
                            {"exported", false},
                            {"violations", nlohmann::json::array()}};
      for (const auto& v : violations)
        out["violations"].push_back(violation_json(v));
      print_json(out);
    }
    return kOutsideLimits;
  }
  if (args.with_risk) {
    args.common.stage("evaluating trajectory " + named.name + " (" + args.evaluator.method + ")");
    add_risk(track, args, mission);
  }
  const exchange::ExportRoute route = exchange::route_of(track);
  const std::string altitudes = altitude_note(format, qgc.altitude_frame, track);
  args.common.stage("writing the export");
  OutputSet outputs(inputs_of(mission, args.common));
  const auto files = exchange::stage_export(track, format, args.file, outputs, qgc);
  outputs.commit();
  const std::size_t waypoints = route.points.size();
  const std::size_t fences =
      track.no_fly ? exchange::no_fly_outlines(*track.no_fly, track.geofence).polygons.size() : 0;
  if (args.common.json) {
    nlohmann::json out = {{"mission", mission.name},
                          {"trajectory", named.name},
                          {"format", args.format},
                          {"exported", true},
                          {"waypoints", waypoints},
                          {"tolerance_m", args.tolerance_m},
                          {"max_deviation_m", route.max_deviation_m},
                          {"max_deviation_primitive", route.max_deviation_primitive},
                          {"altitudes", altitudes},
                          {"geofence_polygons", fences},
                          {"violations", nlohmann::json::array()},
                          {"files", nlohmann::json::array()}};
    if (format == exchange::ExportFormat::plan || format == exchange::ExportFormat::waypoints) {
      out["altitude_frame"] = args.altitude_frame;
      out["mav_frame"] = exchange::mav_frame(qgc.altitude_frame);
      out["home_amsl_m"] = exchange::home_amsl_m(track);
    }
    for (const auto& v : violations)
      out["violations"].push_back(violation_json(v));
    for (const auto& f : files)
      out["files"].push_back(f.string());
    if (track.risk) {
      out["method"] = track.risk->method;
      out["fatalities_per_flight_hour"] = number_or_null(track.risk->fatalities_per_flight_hour);
      out["fatalities_per_mission"] = number_or_null(track.risk->fatalities_per_mission);
    }
    print_json(out);
  } else if (!args.common.quiet) {
    for (const auto& f : files)
      std::cout << "Wrote " << f.string() << "\n";
    std::cout << "Trajectory " << named.name << ": " << waypoints << " waypoints, "
              << track.trajectory.size() << " primitives" << (track.no_fly ? ", " : "")
              << (track.no_fly ? std::to_string(fences) + " no-fly polygons" : std::string())
              << (track.risk ? ", " + track.risk->method + " risk " +
                                   format_number(track.risk->fatalities_per_flight_hour) +
                                   " fatalities per flight hour"
                             : std::string())
              << "\n";
    std::cout << "Largest deviation from the scored path: " << format_number(route.max_deviation_m)
              << " m (tolerance " << format_number(args.tolerance_m) << " m, primitive "
              << route.max_deviation_primitive << ")\n";
    std::cout << "Altitudes: " << altitudes << "\n";
  }
  return kOk;
}

}  // namespace

void register_export_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<ExportArgs>();
  CLI::App* cmd = app.add_subcommand(
      "export",
      "Write one trajectory as GeoJSON, KML, CSV, a QGroundControl .plan or QGC WPL 110 "
      "waypoints (exit 0 ok, 1 route violates no-fly/obstacle/map border, 2 bad input)");
  cmd->add_option("mission", args->mission_file, "Mission file (riskplan-mission/1 YAML)")
      ->required();
  cmd->add_option("file", args->file, "Output file (csv also writes <stem>-samples.csv)")
      ->required();
  cmd->add_option("--trajectory", args->trajectory, "Name of the trajectory to export")->required();
  cmd->add_option("--to", args->format, "Format: geojson, kml, csv, plan or waypoints")
      ->required()
      ->check(CLI::IsMember({"geojson", "kml", "csv", "plan", "waypoints"}));
  cmd->add_option("--geofence", args->geofence,
                  ".plan/GeoJSON no-fly polygons: merged (one per region) or per_cell")
      ->check(CLI::IsMember({"merged", "per_cell"}))
      ->capture_default_str();
  cmd->add_option("--firmware", args->firmware, ".plan firmwareType: px4 or ardupilot")
      ->check(CLI::IsMember({"px4", "ardupilot"}))
      ->capture_default_str();
  cmd->add_option("--altitude-frame", args->altitude_frame,
                  ".plan/waypoints heights: relative (to home, MAV frame 3), amsl (EGM96, frame 0) "
                  "or terrain (above the terrain layer, frame 10)")
      ->check(CLI::IsMember({"relative", "amsl", "terrain"}))
      ->capture_default_str();
  add_number_option(*cmd, "--tolerance-m", args->tolerance_m,
                    "Largest cross-track distance of the exported legs from the scored path [m]",
                    Domain::positive)
      ->capture_default_str();
  cmd->add_flag("--allow-violations", args->allow_violations,
                "Export a route that crosses a no-fly cell, an obstacle or the map border "
                "(else exit 1)");
  cmd->add_option("--geoid", args->geoid_file,
                  "EGM96 geoid grid for AMSL heights (KML, .plan, waypoints)")
      ->capture_default_str();
  add_number_option(*cmd, "--sample-step-m", args->sample_step_m,
                    "Spacing of the sampled track (GeoJSON, KML, sample CSV) [m]", Domain::positive)
      ->check(in_range(ranges::cell_m))
      ->capture_default_str();
  add_evaluator_options(*cmd, args->evaluator);
  add_common_options(*cmd, args->common);
  cmd->footer(
      "Without --method the export carries no risk; with it, the per-primitive risk of that "
      "method.\nExample:\n  mission-planner export missions/examples/coastal_town.yaml "
      "--trajectory C --to plan c.plan\n  mission-planner export "
      "missions/examples/coastal_town.yaml --trajectory C --method dla --to geojson c.geojson\n  "
      "mission-planner export "
      "missions/examples/kolding_aalborg.yaml --trajectory original --to plan --altitude-frame "
      "amsl o.plan");
  cmd->callback([args, cmd, &exit_code] {
    args->with_risk = cmd->count("--method") > 0;
    exit_code = run_guarded(args->common, [&] { return run_export(*args); });
  });
}

}  // namespace riskplan::cli
