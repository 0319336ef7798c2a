#include "plan_baselines.hpp"

#include <cmath>
#include <iostream>

#include "cli_common.hpp"
#include "riskplan/core/error.hpp"
#include "route_json.hpp"

namespace riskplan::cli {
namespace {

Baseline checked(const Mission& m, std::string name, std::string kind, Trajectory trajectory,
                 const RiskEvaluator& evaluator, const RiskScene& scene) {
  Baseline b;
  b.name = std::move(name);
  b.kind = std::move(kind);
  b.trajectory = std::move(trajectory);
  b.start_to_goal = flies_start_to_goal(m, b.trajectory);
  // The goal is what start_to_goal says; the violations are the route's rules.
  RouteCheckOptions options;
  options.check_goal = false;
  b.violations = find_route_violations(
      m, NamedTrajectory{b.name, b.trajectory, "primitives", {}, {}}, options);
  try {
    b.risk = evaluator.evaluate(b.trajectory, scene);
  } catch (const InputError& e) {
    b.note = e.what();
  }
  return b;
}

std::string risk_text(const Baseline& b) {
  if (!b.risk)
    return "not scored (" + b.note + ")";
  return format_number(b.risk->fatalities_per_mission) + " fatalities per mission, " +
         format_number(b.risk->duration_s) + " s";
}

std::string why_left_out(const Baseline& b) {
  std::string out;
  if (!b.start_to_goal)
    out = "does not fly from the start to the goal within its tolerances";
  if (!b.violations.empty()) {
    out += std::string(out.empty() ? "" : "; ") + std::to_string(b.violations.size()) +
           " violation" + (b.violations.size() == 1 ? "" : "s") +
           ", first: " + b.violations.front().message;
  }
  if (!b.risk)
    out += std::string(out.empty() ? "" : "; ") + "not scored: " + b.note;
  return out;
}

}  // namespace

double mean_airspeed_mps(const Trajectory& t) {
  if (t.empty() || !(t.duration_s() > 0.0))
    throw InputError("mean airspeed of an empty trajectory");
  double sum = 0.0;
  for (const Primitive& p : t.primitives())
    sum += p.airspeed_mps * p.duration_s;
  return sum / t.duration_s();
}

Trajectory straight_line(const Mission& m, double airspeed_mps) {
  if (!m.goal)
    throw InputError("a straight-line baseline needs the mission's goal");
  if (!(airspeed_mps > 0.0) || !std::isfinite(airspeed_mps))
    throw InputError("straight-line baseline airspeed must be > 0, got " +
                     format_number(airspeed_mps));
  const Vec3 a = m.start.position_ned_m;
  const Vec3 b = m.goal->pose.position_ned_m;
  const Vec2 d = b.head<2>() - a.head<2>();
  const double climb_m = a.z() - b.z();
  const double t = std::hypot(d.norm(), climb_m) / airspeed_mps;
  return Trajectory(Pose{a, std::atan2(d.y(), d.x())},
                    {Primitive{airspeed_mps, climb_m / t, 0.0, t}});
}

BaselineSet make_baselines(const Mission& m, const Trajectory& planned,
                           const RiskEvaluator& evaluator, const RiskScene& scene,
                           const PlanPipeline& pipeline, const PlanOptions& options) {
  BaselineSet out;
  for (const NamedTrajectory& t : m.trajectories) {
    Baseline b = checked(m, t.name, "mission", t.trajectory, evaluator, scene);
    (b.start_to_goal ? out.baselines : out.other_routes).push_back(std::move(b));
  }
  out.baselines.push_back(checked(m, "straight line", "straight_line",
                                  straight_line(m, mean_airspeed_mps(planned)), evaluator, scene));
  for (Baseline& b : out.baselines) {
    if (b.legal())
      b.planner_refusals = pipeline.exact_check_failures(b.trajectory, options);
  }
  return out;
}

nlohmann::json baseline_json(const Baseline& b) {
  const auto risk = [&](double RiskResult::*field) {
    return b.risk ? number_or_null((*b.risk).*field) : nlohmann::json(nullptr);
  };
  return {{"name", b.name},
          {"kind", b.kind},
          {"start_to_goal", b.start_to_goal},
          {"legal", b.legal()},
          {"violations", violations_json(b.violations)},
          {"planner_refusals", b.planner_refusals},
          {"fatalities_per_mission", risk(&RiskResult::fatalities_per_mission)},
          {"fatalities_per_flight_hour", risk(&RiskResult::fatalities_per_flight_hour)},
          {"duration_s", b.trajectory.duration_s()},
          {"length_m", b.trajectory.length_m()},
          {"note", b.note}};
}

void print_baselines(const BaselineSet& set, double planned_fatalities_per_mission) {
  std::cout << "baselines (legal, from the start to the goal):\n";
  std::size_t legal = 0;
  for (const Baseline& b : set.baselines) {
    if (!b.legal())
      continue;
    ++legal;
    const double risk = b.risk->fatalities_per_mission;
    std::cout << "  " << b.name << ": " << risk_text(b);
    if (risk > 0.0)
      std::cout << "; planned / baseline = "
                << format_number(planned_fatalities_per_mission / risk);
    if (!b.planner_refusals.empty()) {
      const std::size_t more = b.planner_refusals.size() - 1;
      std::cout << "; breaks the planner's rules, so it cannot be the plan: "
                << b.planner_refusals.front()
                << (more == 0 ? "" : " (and " + std::to_string(more) + " more)");
    }
    std::cout << "\n";
  }
  if (legal == 0)
    std::cout << "  none\n";
  for (const Baseline& b : set.baselines) {
    if (!b.legal())
      std::cout << "  not compared: " << b.name << ": " << risk_text(b) << "; " << why_left_out(b)
                << "\n";
  }
  if (set.other_routes.empty())
    return;
  std::cout << "other routes (not from the planning start to the goal, not compared):\n";
  for (const Baseline& b : set.other_routes) {
    std::cout << "  " << b.name << ": " << risk_text(b)
              << (b.violations.empty() ? "" : "; " + why_left_out(b)) << "\n";
  }
}

}  // namespace riskplan::cli
