#include <cmath>

#include "riskplan/api/api.hpp"
#include "riskplan/core/error.hpp"
#include "riskplan/core/format.hpp"
#include "riskplan/missions/vehicle_catalogue.hpp"

namespace riskplan::api {
namespace {

void check_on_map(const Mission& m, const std::string& name, const Trajectory& t) {
  const GridGeometry& g = m.layers.geometry();
  for (const Vec2& p : t.ground_track(0.25 * g.cell_m)) {
    if (!g.contains(p)) {
      throw InputError("trajectory '" + name + "': the ground track leaves the map at north " +
                       format_exact(p.x()) + " m, east " + format_exact(p.y()) +
                       " m (map: " + g.describe() + ")");
    }
  }
}

}  // namespace

Mission load(const std::filesystem::path& file) {
  return load_mission(file);
}

Mission build_mission(const MissionSpec& spec) {
  Mission m;
  m.name = spec.name;
  m.reference = spec.reference;
  m.frame = GeoFrame(spec.reference);
  m.vehicle_source = spec.vehicle_name;
  m.vehicle = spec.vehicle_name.empty() ? spec.vehicle : catalogue_vehicle(spec.vehicle_name);
  m.vehicle.validate();
  spec.layers.validate();
  m.layers = spec.layers;
  spec.wind.validate();
  m.wind = spec.wind;
  m.failure_rates = spec.failure_rates;
  for (double r : {spec.failure_rates.ballistic_per_h, spec.failure_rates.glide_per_h,
                   spec.failure_rates.parachute_per_h, spec.failure_rates.flyaway_per_h})
    require_non_negative(r, "mission failure rate [per h]");
  if (!m.layers.geometry().contains(spec.start.position_ned_m.head<2>())) {
    throw InputError("mission '" + spec.name + "': the start (north " +
                     format_exact(spec.start.position_ned_m.x()) + " m, east " +
                     format_exact(spec.start.position_ned_m.y()) + " m) is off the map (" +
                     m.layers.geometry().describe() + ")");
  }
  m.start = spec.start;
  m.altitude_limits = spec.altitude_limits;
  m.seed = spec.seed;
  return m;
}

void add_trajectory(Mission& mission, const std::string& name, const Trajectory& trajectory) {
  if (name.empty())
    throw InputError("add_trajectory: the trajectory name is empty");
  if (mission.find_trajectory(name))
    throw InputError("trajectory '" + name + "': the mission already has one of that name");
  if (trajectory.empty())
    throw InputError("trajectory '" + name + "': no primitives");
  check_on_map(mission, name, trajectory);
  NamedTrajectory t;
  t.name = name;
  t.trajectory = trajectory;
  mission.trajectories.push_back(std::move(t));
}

void add_waypoint_route(Mission& mission, const std::string& name,
                        const std::vector<Vec3>& waypoints_ned_m, const WaypointOptions& options) {
  Trajectory t;
  try {
    t = trajectory_from_waypoints(waypoints_ned_m, options);
  } catch (const InputError& e) {
    throw InputError("trajectory '" + name + "': " + e.what());
  }
  add_trajectory(mission, name, t);
  NamedTrajectory& added = mission.trajectories.back();
  added.source = "waypoints";
  added.waypoints_ned_m = waypoints_ned_m;
  added.waypoint_options = options;
}

}  // namespace riskplan::api
