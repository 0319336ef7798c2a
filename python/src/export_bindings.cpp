// export_trajectory(mission, trajectory, format, file): a mission's trajectory written for ground
// stations and GIS tools (GeoJSON, KML, CSV, QGroundControl .plan, QGC WPL 110) as
// `mission-planner export` writes it, optionally with its risk by a method.

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "bindings.hpp"
#include "riskplan/core/error.hpp"
#include "riskplan/core/file_io.hpp"
#include "riskplan/exchange/export.hpp"
#include "riskplan/exchange/route_geometry.hpp"
#include "riskplan/risk/evaluators/dla_corridor.hpp"
#include "riskplan/risk/evaluators/sif_corridor.hpp"

namespace riskplan::python {
namespace {

namespace fs = std::filesystem;

// How messages name the mission: its file, as the CLI does, or its name when built in code.
std::string where(const Mission& m) {
  return m.file.empty() ? "mission '" + m.name + "'" : m.file.string();
}

const NamedTrajectory& find_named(const Mission& m, const std::string& name) {
  if (const NamedTrajectory* t = m.find_trajectory(name))
    return *t;
  std::string names;
  for (const NamedTrajectory& n : m.trajectories)
    names += (names.empty() ? "" : ", ") + n.name;
  throw InputError(where(m) + ": no trajectory named '" + name +
                   "' (the mission has: " + (names.empty() ? std::string("none") : names) + ")");
}

// The risk and corridors of the export (export_command.cpp add_risk).
void add_risk(exchange::TrackExport& track, const EvaluatorSettings& s, const Mission& mission) {
  const RiskScene scene = scene_for(mission, s);
  const auto evaluator = make_evaluator(s, mission, scene);
  CorridorEvaluation e;
  if (const auto* dla = dynamic_cast<const DlaCorridorEvaluator*>(evaluator.get()))
    e = dla->evaluate_with_corridors(track.trajectory, scene);
  else if (const auto* sif = dynamic_cast<const SifCorridorEvaluator*>(evaluator.get()))
    e = sif->evaluate_with_corridors(track.trajectory, scene);
  else
    e.result = evaluator->evaluate(track.trajectory, scene);
  if (e.result.primitives.size() != track.trajectory.size())
    throw InputError("--method " + s.method +
                     ": the evaluator gives no per-primitive risk to export");
  track.risk = std::move(e.result);
  track.corridors = std::move(e.pieces);
}

bool uses_geoid(exchange::ExportFormat f) {
  return f == exchange::ExportFormat::kml || f == exchange::ExportFormat::plan ||
         f == exchange::ExportFormat::waypoints;
}

}  // namespace

void bind_exports(py::module_& m) {
  m.def(
      "export_trajectory",
      [](const Mission& mission, const std::string& trajectory, const std::string& format_name,
         const fs::path& file, const std::optional<std::string>& method,
         const std::string& geofence, const std::string& firmware, double sample_step_m,
         const std::string& altitude_frame, double tolerance_m, bool allow_violations,
         const fs::path& geoid_file, std::optional<std::uint64_t> seed, unsigned threads,
         const py::kwargs& kwargs) {
        EvaluatorSettings s;
        s.method = method.value_or("dla");
        s.seed = seed;
        s.threads = threads;
        read_evaluator_kwargs(kwargs, s);
        if (firmware != "px4" && firmware != "ardupilot")
          throw InputError("--firmware " + firmware + ": px4 or ardupilot");
        py::gil_scoped_release release;
        OutputSet(mission.input_files()).require_not_input(file);
        const NamedTrajectory& named = find_named(mission, trajectory);
        const auto format = exchange::parse_export_format(format_name);
        exchange::TrackExport track = exchange::track_export_for(mission, named);
        track.geofence = exchange::parse_geofence_mode(geofence);
        track.sample_step_m = sample_step_m;
        track.tolerance_m = tolerance_m;
        if (uses_geoid(format))
          track.geoid = std::make_shared<const Geoid>(Geoid::load(geoid_file));
        exchange::QgcOptions qgc;
        qgc.firmware_type = firmware == "ardupilot" ? 3 : 12;
        qgc.altitude_frame = exchange::parse_altitude_frame(altitude_frame);
        const auto violations =
            exchange::route_violations(track.trajectory, mission.layers, mission.frame);
        std::vector<std::string> described;
        for (const auto& v : violations)
          described.push_back("trajectory " + named.name + ": " + v.describe());
        if (!violations.empty() && !allow_violations) {
          std::string all;
          for (const std::string& d : described)
            all += "\n  " + d;
          throw InputError("not exported; the route breaks " + std::to_string(violations.size()) +
                           " constraint(s) (allow_violations=True exports it anyway):" + all);
        }
        if (method)
          add_risk(track, s, mission);
        const exchange::ExportRoute route = exchange::route_of(track);
        OutputSet outputs(mission.input_files());
        const auto files = exchange::stage_export(track, format, file, outputs, qgc);
        outputs.commit();
        py::gil_scoped_acquire gil;
        py::dict d;
        std::vector<std::string> names;
        for (const fs::path& f : files)
          names.push_back(f.string());
        d["files"] = names;
        d["waypoints"] = route.points.size();
        d["max_deviation_m"] = route.max_deviation_m;
        d["violations"] = described;
        if (track.risk) {
          d["method"] = track.risk->method;
          d["fatalities_per_flight_hour"] = track.risk->fatalities_per_flight_hour;
          d["fatalities_per_mission"] = track.risk->fatalities_per_mission;
        }
        return d;
      },
      py::arg("mission"), py::arg("trajectory"), py::arg("format"), py::arg("file"), py::kw_only(),
      py::arg("method") = py::none(), py::arg("geofence") = "merged", py::arg("firmware") = "px4",
      py::arg("sample_step_m") = 10.0, py::arg("altitude_frame") = "relative",
      py::arg("tolerance_m") = 1.0, py::arg("allow_violations") = false,
      py::arg("geoid_file") = fs::path(kDefaultGeoidFile), py::arg("seed") = py::none(),
      py::arg("threads") = 0,
      "Writes a trajectory of the mission as mission-planner export does: format geojson | kml | "
      "csv | plan | waypoints; with method (dla, sif, pof, map) its per-primitive risk (and the "
      "corridors in GeoJSON) go into the file. geofence merged | per_cell, firmware px4 | "
      "ardupilot, sample_step_m [m] of the sampled track, altitude_frame relative | amsl | "
      "terrain (.plan, .waypoints), tolerance_m [m] of the waypoint route from the scored path. "
      "A route that breaks a no-fly zone, an obstacle or the border is refused with InputError "
      "listing the violations unless allow_violations. Atomic, never onto an input. Returns a "
      "dict: files, waypoints, max_deviation_m, violations and the risk when a method is given. "
      "Other keyword arguments: the evaluator options of evaluate().");
}

}  // namespace riskplan::python
