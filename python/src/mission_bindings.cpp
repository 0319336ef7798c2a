// Missions and vehicles: load_mission / save_mission, build_mission (a mission in code), the
// vehicle catalogue, and the Mission and Vehicle classes with their layers as numpy arrays.

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <filesystem>

#include "bindings.hpp"
#include "riskplan/api/api.hpp"
#include "riskplan/core/error.hpp"
#include "riskplan/core/file_io.hpp"
#include "riskplan/core/format.hpp"
#include "riskplan/missions/vehicle_catalogue.hpp"

namespace riskplan::python {
namespace {

namespace fs = std::filesystem;
using Primitives = py::array_t<double, py::array::c_style | py::array::forcecast>;

py::dict distribution_dict(const Distribution& d) {
  py::dict out;
  switch (d.kind) {
    case Distribution::Kind::fixed:
      out["kind"] = "fixed";
      out["value"] = d.a;
      break;
    case Distribution::Kind::normal:
      out["kind"] = "normal";
      out["mean"] = d.a;
      out["std"] = d.b;
      break;
    case Distribution::Kind::uniform:
      out["kind"] = "uniform";
      out["low"] = d.a;
      out["high"] = d.b;
      break;
  }
  return out;
}

py::dict vehicle_dict(const Vehicle& v) {
  py::dict d;
  d["name"] = v.name;
  d["type"] = to_string(v.type);
  d["mass_kg"] = v.mass_kg;
  d["max_power_w"] = v.max_power_w;
  d["cruise_speed_mps"] = v.cruise_speed_mps;
  d["endurance_s"] = v.endurance_s;
  if (v.type == VehicleType::fixed_wing) {
    const FixedWingParams& f = v.fixed_wing;
    d["wing_area_m2"] = f.wing_area_m2;
    d["wing_span_m"] = f.wing_span_m;
    d["cd0"] = f.cd0;
    d["induced_drag_k"] = f.induced_drag_k;
    d["cl_max"] = f.cl_max;
    d["load_factor_max"] = f.load_factor_max;
  } else {
    const RotorcraftParams& r = v.rotorcraft;
    d["rotor_radius_m"] = r.rotor_radius_m;
    d["rotor_count"] = r.rotor_count;
    d["induced_power_factor"] = r.induced_power_factor;
    d["parasite_drag_area_m2"] = r.parasite_drag_area_m2;
    d["max_speed_mps"] = r.max_speed_mps;
  }
  const DescentParams& p = v.descent;
  d["frontal_area_m2"] = p.frontal_area_m2;
  d["ballistic_drag_coef"] = distribution_dict(p.ballistic_drag_coef);
  d["initial_speed_mps"] = distribution_dict(p.initial_speed_mps);
  d["initial_vertical_speed_mps"] = distribution_dict(p.initial_vertical_speed_mps);
  d["glide_speed_mps"] = p.glide_speed_mps;
  d["glide_ratio"] = distribution_dict(p.glide_ratio);
  d["parachute_area_m2"] = p.parachute_area_m2;
  d["parachute_drag_coef"] = distribution_dict(p.parachute_drag_coef);
  d["parachute_deploy_delay_s"] = p.parachute_deploy_delay_s;
  d["impact_area_ballistic_m2"] = p.impact_area_ballistic_m2;
  d["impact_area_glide_m2"] = p.impact_area_glide_m2;
  d["characteristic_radius_m"] = p.characteristic_radius_m;
  d["notes"] = v.notes;
  return d;
}

Pose pose_from(const std::vector<double>& v, const std::string& what) {
  if (v.size() != 4)
    throw InputError(what + ": give (north_m, east_m, down_m, heading_rad), got " +
                     std::to_string(v.size()) + " values");
  for (double x : v)
    require_finite(x, what);
  Pose p;
  p.position_ned_m = Vec3(v[0], v[1], v[2]);
  p.heading_rad = v[3];
  return p;
}

std::vector<Primitive> primitives_from(const Primitives& a, const std::string& what) {
  if (a.ndim() != 2 || a.shape(1) != 4)
    throw InputError(what +
                     ": primitives must be an n x 4 array (airspeed_mps, climb_rate_mps, "
                     "turn_rate_radps, duration_s)");
  std::vector<Primitive> out;
  const auto r = a.unchecked<2>();
  for (py::ssize_t k = 0; k < a.shape(0); ++k) {
    Primitive p{r(k, 0), r(k, 1), r(k, 2), r(k, 3)};
    p.validate(what + " primitive " + std::to_string(k));
    out.push_back(p);
  }
  return out;
}

std::optional<py::array_t<double>> layer(const std::optional<Grid<double>>& g) {
  if (!g)
    return std::nullopt;
  return grid_to_numpy(*g);
}

std::string mission_repr(const Mission& m) {
  std::string names;
  for (const NamedTrajectory& t : m.trajectories)
    names += (names.empty() ? "" : ", ") + t.name;
  return "<riskplan.Mission '" + m.name + "': " + m.vehicle.name + ", " +
         m.layers.geometry().describe() + ", trajectories [" + names + "]" +
         (m.goal ? ", with a goal" : "") + (m.file.empty() ? "" : ", from " + m.file.string()) +
         ">";
}

const NamedTrajectory& trajectory_named(const Mission& m, const std::string& name) {
  if (const NamedTrajectory* t = m.find_trajectory(name))
    return *t;
  std::string names;
  for (const NamedTrajectory& n : m.trajectories)
    names += (names.empty() ? "" : ", ") + n.name;
  throw InputError("mission '" + m.name + "': no trajectory named '" + name +
                   "' (it has: " + (names.empty() ? std::string("none") : names) + ")");
}

}  // namespace

void bind_missions(py::module_& m) {
  py::class_<Vehicle>(m, "Vehicle",
                      "A vehicle (core/vehicle.hpp): mass, performance and descent parameters. "
                      "From the catalogue with riskplan.vehicle(name); every field in to_dict().")
      .def_readonly("name", &Vehicle::name)
      .def_property_readonly(
          "type", [](const Vehicle& v) { return to_string(v.type); },
          "\"fixed_wing\" or \"rotorcraft\"")
      .def_readonly("mass_kg", &Vehicle::mass_kg, "take-off mass [kg]")
      .def_readonly("max_power_w", &Vehicle::max_power_w, "power available for flight [W]")
      .def_readonly("cruise_speed_mps", &Vehicle::cruise_speed_mps, "nominal airspeed [m/s]")
      .def_readonly("endurance_s", &Vehicle::endurance_s, "flight time [s] (0: unknown)")
      .def_property_readonly(
          "frontal_area_m2", [](const Vehicle& v) { return v.descent.frontal_area_m2; },
          "area for drag in a ballistic descent [m^2]")
      .def_property_readonly(
          "drag_coef", [](const Vehicle& v) { return v.descent.ballistic_drag_coef.mean(); },
          "mean ballistic drag coefficient C_D (003 Table I)")
      .def("to_dict", &vehicle_dict, "Every field, distributions as dicts (kind, parameters).")
      .def("__eq__", [](const Vehicle& a, const Vehicle& b) { return a == b; })
      .def("__repr__", [](const Vehicle& v) {
        return "<riskplan.Vehicle '" + v.name + "': " + to_string(v.type) + ", " +
               short_number(v.mass_kg) + " kg, cruise " + short_number(v.cruise_speed_mps) +
               " m/s>";
      });

  m.def("vehicle_names", &catalogue_vehicle_names,
        "Names of the catalogue vehicles (missions/data/vehicles.yaml), in file order.");
  m.def("vehicle", &catalogue_vehicle, py::arg("name"),
        "A catalogue vehicle by name (case-sensitive). Raises InputError listing the names for "
        "an unknown one.");

  py::class_<Mission>(m, "Mission",
                      "A loaded, validated mission (missions/README.md). Layers are numpy arrays "
                      "(rows x cols, row 0 at the north edge) in the mission frame, whose CRS is "
                      "`crs` (WKT) and whose GDAL geotransform is `geotransform`. Do not change a "
                      "mission while another thread evaluates it.")
      .def_readonly("name", &Mission::name)
      .def_property_readonly(
          "file", [](const Mission& s) { return s.file.empty() ? std::string() : s.file.string(); },
          "the file it was loaded from (empty when built in code)")
      .def_readonly("vehicle", &Mission::vehicle)
      .def_readonly("seed", &Mission::seed, "seed of every random draw of its evaluations")
      .def_readonly("warnings", &Mission::warnings)
      .def_property_readonly(
          "reference",
          [](const Mission& s) {
            return py::make_tuple(s.reference.lat_deg, s.reference.lon_deg, s.reference.alt_m);
          },
          "origin of the NED frame (lat_deg, lon_deg, alt_m above WGS84)")
      .def_property_readonly(
          "start", [](const Mission& s) { return pose_tuple(s.start); },
          "start pose (north_m, east_m, down_m, heading_rad clockwise from "
          "north)")
      .def_property_readonly(
          "goal",
          [](const Mission& s) -> py::object {
            if (!s.goal)
              return py::none();
            return pose_tuple(s.goal->pose);
          },
          "goal pose like start, or None")
      .def_property_readonly(
          "wind",
          [](const Mission& s) {
            py::dict d;
            d["from_rad"] = s.wind.from_rad;
            d["from_std_rad"] = s.wind.from_std_rad;
            d["speed_mps"] = s.wind.speed_mps;
            d["speed_std_mps"] = s.wind.speed_std_mps;
            return d;
          },
          "wind: the direction it blows from [rad, clockwise from north] and "
          "its speed [m/s], with standard deviations")
      .def_property_readonly(
          "failure_rates",
          [](const Mission& s) {
            py::dict d;
            d["ballistic_per_h"] = s.failure_rates.ballistic_per_h;
            d["glide_per_h"] = s.failure_rates.glide_per_h;
            d["parachute_per_h"] = s.failure_rates.parachute_per_h;
            d["flyaway_per_h"] = s.failure_rates.flyaway_per_h;
            return d;
          },
          "events per flight hour")
      .def_property_readonly(
          "flown_before",
          [](const Mission& s) -> py::object {
            if (!s.flown_before)
              return py::none();
            py::dict d;
            d["start"] = pose_tuple(s.flown_before->start());
            d["primitives"] = primitives_array(*s.flown_before);
            d["duration_s"] = s.flown_before->duration_s();
            return d;
          },
          "the flight flown before the start (a re-plan's mission: replan(...).mission), as a "
          "dict like trajectory(): start, primitives, duration_s; None when the flight begins at "
          "the start. A per-mission risk budget covers it and the planned route together.")
      .def_property_readonly(
          "trajectory_names",
          [](const Mission& s) {
            std::vector<std::string> out;
            for (const NamedTrajectory& t : s.trajectories)
              out.push_back(t.name);
            return out;
          },
          "names of its trajectories, in file order")
      .def(
          "trajectory",
          [](const Mission& s, const std::string& name) {
            const NamedTrajectory& t = trajectory_named(s, name);
            py::dict d;
            d["name"] = t.name;
            d["start"] = pose_tuple(t.trajectory.start());
            d["primitives"] = primitives_array(t.trajectory);
            d["duration_s"] = t.trajectory.duration_s();
            d["length_m"] = t.trajectory.length_m();
            return d;
          },
          py::arg("name"),
          "A trajectory as a dict: start pose, primitives (n x 4: airspeed_mps, climb_rate_mps, "
          "turn_rate_radps, duration_s), duration_s, length_m. InputError for an unknown name.")
      .def(
          "add_trajectory",
          [](Mission& s, const std::string& name, const Primitives& primitives,
             const std::optional<std::vector<double>>& start) {
            const Pose p = start ? pose_from(*start, "trajectory '" + name + "' start") : s.start;
            api::add_trajectory(s, name, Trajectory(p, primitives_from(primitives, name)));
          },
          py::arg("name"), py::arg("primitives"), py::arg("start") = py::none(),
          "Adds a trajectory of primitives (n x 4: airspeed_mps, climb_rate_mps, turn_rate_radps, "
          "duration_s) from `start` (north_m, east_m, down_m, heading_rad; default the mission "
          "start). InputError for a taken name or a track that leaves the map.")
      .def(
          "add_waypoint_route",
          [](Mission& s, const std::string& name, const Primitives& waypoints, double airspeed_mps,
             double turn_rate_radps) {
            if (waypoints.ndim() != 2 || waypoints.shape(1) != 3)
              throw InputError("trajectory '" + name +
                               "': waypoints must be an n x 3 array (north_m, east_m, down_m)");
            std::vector<Vec3> w;
            const auto r = waypoints.unchecked<2>();
            for (py::ssize_t k = 0; k < waypoints.shape(0); ++k)
              w.emplace_back(r(k, 0), r(k, 1), r(k, 2));
            api::add_waypoint_route(s, name, w, WaypointOptions{airspeed_mps, turn_rate_radps});
          },
          py::arg("name"), py::arg("waypoints"), py::arg("airspeed_mps") = 20.0,
          py::arg("turn_rate_radps") = 0.2,
          "Adds a fly-by route through waypoints (n x 3: north_m, east_m, down_m) at airspeed_mps "
          "[m/s] with arcs of turn_rate_radps [rad/s].")
      .def(
          "with_vehicle",
          [](const Mission& s, const py::object& vehicle) {
            Mission out = s;
            if (py::isinstance<py::str>(vehicle)) {
              out.vehicle = catalogue_vehicle(vehicle.cast<std::string>());
              out.vehicle_source = vehicle.cast<std::string>();
            } else {
              out.vehicle = vehicle.cast<Vehicle>();
              out.vehicle_source.clear();
            }
            return out;
          },
          py::arg("vehicle"),
          "A copy flown by another vehicle (a catalogue name or a Vehicle), as study --vehicle.")
      .def(
          "copy", [](const Mission& s) { return Mission(s); }, "An independent copy.")
      .def_property_readonly(
          "population_ppm2",
          [](const Mission& s) { return grid_to_numpy(s.layers.population_ppm2); },
          "population density [people/m^2], rows x cols")
      .def_property_readonly(
          "sheltering", [](const Mission& s) { return layer(s.layers.sheltering); },
          "sheltering factor S in [0, 10] (001 eq 8), or None")
      .def_property_readonly(
          "obstacle_height_m", [](const Mission& s) { return layer(s.layers.obstacle_height_m); },
          "obstacle height above terrain [m], or None")
      .def_property_readonly(
          "terrain_height_m", [](const Mission& s) { return layer(s.layers.terrain_height_m); },
          "terrain height above the reference [m], or None")
      .def_property_readonly(
          "no_fly", [](const Mission& s) { return layer(s.layers.no_fly); },
          "1 in no-fly cells, else 0, or None")
      .def_property_readonly(
          "geotransform", [](const Mission& s) { return geotransform(s.layers.geometry()); },
          "GDAL geotransform of the layers in the mission frame (metres east, north of the "
          "reference): (west_m, cell_m, 0, north_m, 0, -cell_m)")
      .def_property_readonly(
          "crs", [](const Mission& s) { return s.frame.crs_wkt(); },
          "WKT of the mission frame (azimuthal equidistant on the reference)")
      .def_property_readonly(
          "proj", [](const Mission& s) { return s.frame.proj_definition(); },
          "PROJ string of the mission frame")
      .def("__repr__", &mission_repr);

  m.def(
      "ground_track",
      [](const std::vector<double>& start, const Primitives& primitives, double step_m) {
        const Trajectory t(pose_from(start, "ground_track: start"),
                           primitives_from(primitives, "ground_track"));
        const std::vector<Vec2> track = t.ground_track(step_m);
        py::array_t<double> out({static_cast<py::ssize_t>(track.size()), py::ssize_t{2}});
        auto a = out.mutable_unchecked<2>();
        for (std::size_t k = 0; k < track.size(); ++k) {
          a(k, 0) = track[k].x();
          a(k, 1) = track[k].y();
        }
        return out;
      },
      py::arg("start"), py::arg("primitives"), py::arg("step_m") = 5.0,
      "Ground track (n x 2: north_m, east_m) of primitives (n x 4: airspeed_mps, climb_rate_mps, "
      "turn_rate_radps, duration_s) flown from start (north_m, east_m, down_m, heading_rad): "
      "points every step_m [m] and at every primitive end (the exact closed-form kinematics).");
  m.def(
      "sample_trajectory",
      [](const std::vector<double>& start, const Primitives& primitives, double step_s) {
        const Trajectory t(pose_from(start, "sample_trajectory: start"),
                           primitives_from(primitives, "sample_trajectory"));
        const std::vector<State> states = t.sample_by_time(step_s);
        std::vector<double> time, north, east, down, heading, primitive;
        for (const State& x : states) {
          time.push_back(x.time_s);
          north.push_back(x.position_ned_m.x());
          east.push_back(x.position_ned_m.y());
          down.push_back(x.position_ned_m.z());
          heading.push_back(x.heading_rad);
          primitive.push_back(static_cast<double>(x.primitive_index));
        }
        py::dict d;
        d["time_s"] = to_numpy(std::move(time));
        d["north_m"] = to_numpy(std::move(north));
        d["east_m"] = to_numpy(std::move(east));
        d["down_m"] = to_numpy(std::move(down));
        d["heading_rad"] = to_numpy(std::move(heading));
        d["primitive"] = to_numpy(std::move(primitive));
        return d;
      },
      py::arg("start"), py::arg("primitives"), py::arg("step_s") = 1.0,
      "States every step_s [s] (and at the end) of primitives flown from start: a dict of numpy "
      "arrays time_s, north_m, east_m, down_m, heading_rad (clockwise from north) and primitive "
      "(the index flown).");
  m.def(
      "load_mission",
      [](const fs::path& file) {
        py::gil_scoped_release release;
        return api::load(file);
      },
      py::arg("file"),
      "Loads and validates a mission file (riskplan-mission/1 YAML). Raises FileError / "
      "InputError naming the file, line and key, as mission-planner check does.");
  m.def(
      "save_mission",
      [](const Mission& mission, const fs::path& file) {
        OutputSet outputs(mission.input_files());
        const fs::path absolute = fs::absolute(file).lexically_normal();
        outputs.stage_text(absolute, mission_to_yaml(mission, absolute.parent_path()));
        outputs.commit();
      },
      py::arg("mission"), py::arg("file"),
      "Writes the mission as riskplan-mission/1 YAML (atomically; layer paths relative to the "
      "file's folder). InputError when `file` is one of the mission's inputs or its layers have "
      "no files (a mission built in code).");
  m.def(
      "build_mission",
      [](const std::string& name, const std::vector<double>& reference, const py::object& vehicle,
         const Primitives& population_ppm2, double cell_m, double north_m, double west_m,
         const std::vector<double>& start, const std::optional<Primitives>& sheltering,
         const std::optional<Primitives>& no_fly,
         const std::optional<Primitives>& obstacle_height_m, double wind_from_deg,
         double wind_speed_mps, double ballistic_per_h, double glide_per_h, double parachute_per_h,
         double flyaway_per_h, std::uint64_t seed) {
        api::MissionSpec spec;
        spec.name = name;
        if (reference.size() != 3)
          throw InputError("build_mission: reference is (lat_deg, lon_deg, alt_m)");
        spec.reference = GeoPoint{reference[0], reference[1], reference[2]};
        if (py::isinstance<py::str>(vehicle))
          spec.vehicle_name = vehicle.cast<std::string>();
        else
          spec.vehicle = vehicle.cast<Vehicle>();
        if (population_ppm2.ndim() != 2)
          throw InputError("build_mission: population_ppm2 must be a 2-D array (rows x cols)");
        GridGeometry g;
        g.north_m = north_m;
        g.west_m = west_m;
        g.cell_m = cell_m;
        g.rows = static_cast<std::size_t>(population_ppm2.shape(0));
        g.cols = static_cast<std::size_t>(population_ppm2.shape(1));
        g.validate();
        spec.layers.population_ppm2 = grid_from_numpy(population_ppm2, g, "population_ppm2");
        if (sheltering)
          spec.layers.sheltering = grid_from_numpy(*sheltering, g, "sheltering");
        if (no_fly)
          spec.layers.no_fly = grid_from_numpy(*no_fly, g, "no_fly");
        if (obstacle_height_m)
          spec.layers.obstacle_height_m =
              grid_from_numpy(*obstacle_height_m, g, "obstacle_height_m");
        spec.wind.from_rad = wind_from_deg * kPi / 180.0;
        spec.wind.speed_mps = wind_speed_mps;
        spec.failure_rates = {ballistic_per_h, glide_per_h, parachute_per_h, flyaway_per_h};
        spec.start = pose_from(start, "build_mission: start");
        spec.seed = seed;
        return api::build_mission(spec);
      },
      py::arg("name"), py::arg("reference"), py::arg("vehicle"), py::arg("population_ppm2"),
      py::arg("cell_m"), py::arg("north_m"), py::arg("west_m"), py::arg("start"),
      py::arg("sheltering") = py::none(), py::arg("no_fly") = py::none(),
      py::arg("obstacle_height_m") = py::none(), py::arg("wind_from_deg") = 0.0,
      py::arg("wind_speed_mps") = 0.0, py::arg("ballistic_per_h") = 1e-4,
      py::arg("glide_per_h") = 0.0, py::arg("parachute_per_h") = 0.0,
      py::arg("flyaway_per_h") = 0.0, py::arg("seed") = 1,
      "A mission built in code (api::build_mission): reference (lat_deg, lon_deg, alt_m), a "
      "catalogue vehicle name or a Vehicle, population density [people/m^2] as a rows x cols "
      "array whose row 0 has its north edge at north_m and column 0 its west edge at west_m "
      "[m, mission frame], cells of cell_m [m]; start (north_m, east_m, down_m, heading_rad); "
      "optional sheltering (S in [0, 10]), no_fly (0/1) and obstacle_height_m [m] layers of the "
      "same shape; wind from wind_from_deg [deg clockwise from north] at wind_speed_mps; failure "
      "rates per flight hour. Add trajectories with add_trajectory / add_waypoint_route.");
}

}  // namespace riskplan::python
