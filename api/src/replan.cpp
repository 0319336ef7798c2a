#include "riskplan/api/replan.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "riskplan/core/error.hpp"
#include "riskplan/core/format.hpp"

namespace riskplan::api {

Trajectory remainder_after(const Trajectory& trajectory, double time_s) {
  const double total = trajectory.duration_s();
  if (!std::isfinite(time_s) || time_s < 0.0 || time_s >= total) {
    throw InputError("re-plan time " + format_exact(time_s) +
                     " s is outside the trajectory (0 to " + format_exact(total) + " s)");
  }
  const State at = trajectory.state_at(time_s);
  std::vector<Primitive> rest;
  for (std::size_t k = at.primitive_index; k < trajectory.size(); ++k) {
    Primitive p = trajectory.primitives()[k];
    if (k == at.primitive_index)
      p.duration_s -= time_s - trajectory.primitive_start_time_s(k);
    if (p.duration_s > 0.0)
      rest.push_back(p);
  }
  return Trajectory(Pose{at.position_ned_m, at.heading_rad}, std::move(rest));
}

Mission replan_mission(const Mission& mission, const ReplanState& from) {
  if (!mission.goal) {
    throw InputError(mission.file.string() +
                     ": the mission has no goal to re-plan to (add a `goal:` pose)");
  }
  const NamedTrajectory* route = mission.find_trajectory(from.trajectory);
  if (route == nullptr) {
    throw InputError(mission.file.string() + ": no trajectory named '" + from.trajectory +
                     "' to re-plan from");
  }
  Trajectory rest;
  try {
    rest = remainder_after(route->trajectory, from.time_s);
  } catch (const InputError& e) {
    throw InputError(mission.file.string() + ": trajectory '" + from.trajectory + "': " + e.what());
  }
  Mission out = mission;
  out.start = rest.start();
  // The lattice starts on an altitude layer; a refined route flies between them, so the state's
  // altitude joins the layers the route was planned on. Without a list those were the start's
  // altitude alone, and they stay: the lattice and the NLP's field (calibrated on the lowest
  // layer, which sets how close to the map border a route may come) are then the plan's, so the
  // rest of the old route is judged by the rules it was planned under (coastal town at 20 s: a
  // field calibrated at the state's 68 m reaches 100 m, and the old route, legal at 50 m, was
  // refused and the re-plan came out 21% riskier than flying on).
  std::vector<double>& layers = out.planning.altitude_layers_m;
  if (layers.empty())
    layers.push_back(-mission.start.position_ned_m.z());
  const double altitude = -out.start.position_ned_m.z();
  constexpr double kSameLayer_m = 1e-6;
  if (std::none_of(layers.begin(), layers.end(),
                   [&](double l) { return std::abs(l - altitude) < kSameLayer_m; })) {
    layers.push_back(altitude);
    std::sort(layers.begin(), layers.end());
  }
  NamedTrajectory remainder;
  remainder.name =
      out.unused_trajectory_name(from.trajectory + " from " + format_exact(from.time_s) + " s");
  remainder.trajectory = std::move(rest);
  out.trajectories.insert(out.trajectories.begin(), std::move(remainder));
  return out;
}

PlanResult replan(const Mission& mission, const ReplanState& from, const PlanRequest& request) {
  const Mission posed = replan_mission(mission, from);
  PlanRequest warm = request;
  if (!warm.warm_start)
    warm.warm_start = posed.trajectories.front().trajectory;  // the rest of the old route
  return plan(posed, warm);
}

}  // namespace riskplan::api
