#include "riskplan/api/replan.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "riskplan/api/api.hpp"
#include "riskplan/core/error.hpp"
#include "riskplan/core/format.hpp"
#include "riskplan/optimizer/flight_limits.hpp"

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

Trajectory flown_before(const Trajectory& trajectory, double time_s) {
  const double total = trajectory.duration_s();
  if (!std::isfinite(time_s) || time_s < 0.0 || time_s > total) {
    throw InputError("flown time " + format_exact(time_s) + " s is outside the trajectory (0 to " +
                     format_exact(total) + " s)");
  }
  std::vector<Primitive> flown;
  for (std::size_t k = 0; k < trajectory.size(); ++k) {
    const double begin = trajectory.primitive_start_time_s(k);
    if (begin >= time_s)
      break;
    Primitive p = trajectory.primitives()[k];
    p.duration_s = std::min(p.duration_s, time_s - begin);
    flown.push_back(p);
  }
  return Trajectory(trajectory.start(), std::move(flown));
}

std::optional<RiskBudget> remaining_budget(const std::optional<RiskBudget>& budget,
                                           double flown_fatalities_per_mission) {
  if (!budget || !budget->per_mission)
    return budget;
  const double left = *budget->per_mission - flown_fatalities_per_mission;
  if (!(left > 0.0)) {
    throw InputError("the part of the route already flown carries " +
                     format_exact(flown_fatalities_per_mission) +
                     " fatalities per mission, the whole risk budget of " +
                     format_exact(*budget->per_mission) +
                     " per mission: no re-planned route keeps the flight within it");
  }
  RiskBudget out = *budget;
  out.per_mission = left;
  return out;
}

namespace {

const Trajectory& route_named(const Mission& mission, const std::string& name) {
  const NamedTrajectory* route = mission.find_trajectory(name);
  if (route == nullptr) {
    throw InputError(mission.file.string() + ": no trajectory named '" + name +
                     "' to re-plan from");
  }
  return route->trajectory;
}

// The whole flight before the re-plan's state: the mission's flown_before (which ends at its
// start) and the route's first from.time_s, which must then start there to continue it.
std::optional<Trajectory> flight_flown_before(const Mission& mission, const ReplanState& from) {
  const Trajectory& route = route_named(mission, from.trajectory);
  const Trajectory now = flown_before(route, from.time_s);
  if (!mission.flown_before || now.empty())
    return now.empty() ? mission.flown_before : std::optional<Trajectory>(now);
  if (!starts_at(route, mission.start)) {
    throw InputError(mission.file.string() + ": trajectory '" + from.trajectory +
                     "' does not start at the mission's start, where flown_before ends: a "
                     "re-plan along it cannot continue the flight flown so far");
  }
  std::vector<Primitive> all = mission.flown_before->primitives();
  all.insert(all.end(), now.primitives().begin(), now.primitives().end());
  return Trajectory(mission.flown_before->start(), std::move(all));
}

}  // namespace

ReplanState committed_state(const Mission& mission, const ReplanState& requested) {
  const Trajectory& route = route_named(mission, requested.trajectory);
  const double total = route.duration_s();
  if (requested.time_s == total) {
    throw InputError(mission.file.string() + ": trajectory '" + requested.trajectory +
                     "' ends at the re-plan time " + format_exact(total) +
                     " s: nothing left to re-plan");
  }
  if (!std::isfinite(requested.time_s) || requested.time_s < 0.0 || requested.time_s > total) {
    throw InputError(mission.file.string() + ": trajectory '" + requested.trajectory +
                     "': re-plan time " + format_exact(requested.time_s) +
                     " s is outside the trajectory (0 to " + format_exact(total) + " s)");
  }
  const double min_s = mission.planning.min_primitive_s * (1.0 - kLimitRoundingRelative);
  // Past every primitive too short to start from (a hand-made route may hold several in a
  // row), so that the state it returns is its own committed state.
  double time_s = requested.time_s;
  for (std::size_t k = route.state_at(time_s).primitive_index; k < route.size(); ++k) {
    const double end = route.primitive_start_time_s(k) + route.primitives()[k].duration_s;
    if (end - time_s >= min_s)
      return ReplanState{requested.trajectory, time_s};
    time_s = end;
  }
  throw InputError(mission.file.string() + ": trajectory '" + requested.trajectory + "' ends " +
                   format_exact(total - requested.time_s) + " s after " +
                   format_exact(requested.time_s) +
                   " s, within planning.min_primitive_s: nothing left to re-plan");
}

Mission replan_mission(const Mission& mission, const ReplanState& requested) {
  if (!mission.goal) {
    throw InputError(mission.file.string() +
                     ": the mission has no goal to re-plan to (add a `goal:` pose)");
  }
  const ReplanState from = committed_state(mission, requested);
  const NamedTrajectory* route = mission.find_trajectory(from.trajectory);
  Trajectory rest;
  try {
    rest = remainder_after(route->trajectory, from.time_s);
  } catch (const InputError& e) {
    throw InputError(mission.file.string() + ": trajectory '" + from.trajectory + "': " + e.what());
  }
  Mission out = mission;
  out.start = rest.start();
  out.flown_before = flight_flown_before(mission, from);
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
  remainder.name = out.unused_trajectory_name(from.trajectory + " from " +
                                              format_rounded(from.time_s, 1) + " s");
  remainder.trajectory = std::move(rest);
  out.trajectories.insert(out.trajectories.begin(), std::move(remainder));
  return out;
}

PlanResult replan(const Mission& mission, const ReplanState& from, const PlanRequest& request) {
  const ReplanState at = committed_state(mission, from);
  const Mission posed = replan_mission(mission, at);
  PlanRequest warm = request;
  if (!warm.warm_start)
    warm.warm_start = posed.trajectories.front().trajectory;  // the rest of the old route
  const auto evaluator = make_evaluator(posed, request.evaluation);
  const RiskScene scene = scene_of(posed, request.evaluation.seed);
  // plan() gives the route what posed.flown_before (the flight up to the state) left of a
  // per-mission budget.
  const PlanPipeline pipeline(*evaluator, scene, planning_problem(posed), planner_map(*evaluator));
  return plan(pipeline, posed, warm);
}

}  // namespace riskplan::api
