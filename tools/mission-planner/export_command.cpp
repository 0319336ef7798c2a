// `mission-planner export MISSION --trajectory NAME --to FORMAT FILE [--method M ...]`: one of
// the mission's trajectories as GeoJSON, KML, CSV, a QGroundControl .plan or a `QGC WPL 110`
// text mission (riskplan::exchange). With --method the per-primitive risk (and for the
// corridor methods the corridors, in GeoJSON) goes into the export.

#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "cli_common.hpp"
#include "commands.hpp"
#include "evaluator_setup.hpp"
#include "riskplan/core/error.hpp"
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

int run_export(ExportArgs& args) {
  const Mission mission = load_mission(args.mission_file);
  const NamedTrajectory& named = find_named(mission, args.trajectory);
  exchange::TrackExport track = exchange::track_export_for(mission, named);
  track.geofence = exchange::parse_geofence_mode(args.geofence);
  track.sample_step_m = args.sample_step_m;
  if (args.with_risk)
    add_risk(track, args, mission);
  exchange::QgcOptions qgc;
  qgc.firmware_type = args.firmware == "ardupilot" ? 3 : 12;
  const auto format = exchange::parse_export_format(args.format);
  const auto files = exchange::write_export(track, format, args.file, qgc);
  const std::size_t waypoints = exchange::route_points(track).size();
  const std::size_t fences =
      track.no_fly ? exchange::no_fly_outlines(*track.no_fly, track.geofence).polygons.size() : 0;
  if (args.common.json) {
    nlohmann::json out = {{"mission", mission.name},     {"trajectory", named.name},
                          {"format", args.format},       {"waypoints", waypoints},
                          {"geofence_polygons", fences}, {"files", nlohmann::json::array()}};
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
  }
  return kOk;
}

}  // namespace

void register_export_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<ExportArgs>();
  CLI::App* cmd = app.add_subcommand(
      "export",
      "Write one trajectory as GeoJSON, KML, CSV, a QGroundControl .plan or QGC WPL 110 "
      "waypoints (exit 0 ok, 2 bad input)");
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
  cmd->add_option("--sample-step-m", args->sample_step_m,
                  "Spacing of the sampled track (GeoJSON, KML, sample CSV) [m]")
      ->check(CLI::PositiveNumber)
      ->check(in_range(ranges::cell_m))
      ->capture_default_str();
  add_evaluator_options(*cmd, args->evaluator);
  add_common_options(*cmd, args->common);
  cmd->footer(
      "Without --method the export carries no risk; with it, the per-primitive risk of that "
      "method.\nExample:\n  mission-planner export missions/examples/coastal_town.yaml "
      "--trajectory C --to plan c.plan\n  mission-planner export "
      "missions/examples/coastal_town.yaml --trajectory C --method dla --to geojson c.geojson");
  cmd->callback([args, cmd, &exit_code] {
    args->with_risk = cmd->count("--method") > 0;
    exit_code = run_guarded(args->common, [&] { return run_export(*args); });
  });
}

}  // namespace riskplan::cli
