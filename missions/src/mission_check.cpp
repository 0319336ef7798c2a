#include "riskplan/missions/mission_check.hpp"

#include <algorithm>
#include <limits>
#include <sstream>

#include "riskplan/core/error.hpp"

namespace riskplan {
namespace {

std::string fixed(double value, int decimals) {
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(decimals);
  out << value;
  return out.str();
}

void check_altitudes(const Mission& mission, const NamedTrajectory& named, TrajectoryCheck& out) {
  const double step_m = 0.25 * mission.layers.geometry().cell_m;
  out.min_agl_m = std::numeric_limits<double>::infinity();
  out.max_agl_m = -std::numeric_limits<double>::infinity();
  for (const State& s : named.trajectory.sample_by_distance(step_m)) {
    const auto terrain = mission.layers.terrain_at(s.position_ne());
    if (!terrain) {
      throw InputError("trajectory '" + named.name + "' leaves the map at t = " +
                       fixed(s.time_s, 1) + " s (north " + fixed(s.position_ne().x(), 1) +
                       " m, east " + fixed(s.position_ne().y(), 1) + " m)");
    }
    const double agl = s.altitude_m() - *terrain;
    out.min_agl_m = std::min(out.min_agl_m, agl);
    out.max_agl_m = std::max(out.max_agl_m, agl);
  }
  const auto& limits = mission.altitude_limits;
  // Heights come from summing closed-form primitive climbs; on a 180 km route a waypoint written
  // at 0 m comes out at -7e-15 m. A micrometre is far below rounding's 1e-11 m and far below
  // anything a limit means, so it is the tolerance, in both directions.
  constexpr double kRoundingTolerance_m = 1e-6;
  if (out.min_agl_m < limits.min_agl_m - kRoundingTolerance_m) {
    out.reasons.push_back("height above ground " + fixed(out.min_agl_m, 1) +
                          " m is below altitude_limits.min_agl_m " + fixed(limits.min_agl_m, 1));
  }
  if (out.max_agl_m > limits.max_agl_m + kRoundingTolerance_m) {
    out.reasons.push_back("height above ground " + fixed(out.max_agl_m, 1) +
                          " m is above altitude_limits.max_agl_m " + fixed(limits.max_agl_m, 1));
  }
}

}  // namespace

TrajectoryCheck check_trajectory(const Mission& mission, const NamedTrajectory& named) {
  TrajectoryCheck out;
  out.name = named.name;
  out.duration_s = named.trajectory.duration_s();
  out.length_m = named.trajectory.length_m();
  out.primitives = check_feasibility(named.trajectory, mission.vehicle, mission.reference.alt_m);
  for (std::size_t k = 0; k < out.primitives.size(); ++k) {
    if (!out.primitives[k].feasible) {
      out.reasons.push_back("primitive " + std::to_string(k) + ": " + out.primitives[k].reason);
    }
  }
  check_altitudes(mission, named, out);
  out.feasible = out.reasons.empty();
  return out;
}

std::vector<TrajectoryCheck> check_mission(const Mission& mission) {
  std::vector<TrajectoryCheck> checks;
  checks.reserve(mission.trajectories.size());
  for (const auto& t : mission.trajectories)
    checks.push_back(check_trajectory(mission, t));
  return checks;
}

}  // namespace riskplan
