#include "riskplan/api/plan.hpp"

#include <algorithm>
#include <cmath>

#include "riskplan/api/replan.hpp"
#include "riskplan/core/error.hpp"
#include "riskplan/core/format.hpp"
#include "riskplan/core/types.hpp"

namespace riskplan::api {
namespace {

double terrain_extreme(const Layers& layers, bool highest) {
  if (!layers.terrain_height_m)
    return 0.0;
  const auto& v = layers.terrain_height_m->values();
  return highest ? *std::max_element(v.begin(), v.end()) : *std::min_element(v.begin(), v.end());
}

double lattice_spacing_m(const Mission& m) {
  if (m.planning.lattice_spacing_m > 0.0)
    return m.planning.lattice_spacing_m;
  const double cell = m.layers.geometry().cell_m;
  return cell * std::max(1.0, std::round(25.0 / cell));
}

}  // namespace

std::optional<Grid<double>> planner_map(const RiskEvaluator& evaluator) {
  const auto* map = dynamic_cast<const RiskMapEvaluator*>(&evaluator);
  if (!map)
    return std::nullopt;
  Grid<double> out = map->risk_per_h();
  for (std::size_t i = 0; i < out.size(); ++i) {
    if (map->blocked().values()[i] > 0.5)
      out.values()[i] = -1.0;
  }
  return out;
}

PlanningProblem planning_problem(const Mission& m) {
  if (!m.goal)
    throw InputError((m.file.empty() ? "mission '" + m.name + "'" : m.file.string()) +
                     ": the mission has no goal to plan to (add a `goal:`)");
  PlanningProblem p;
  p.start = m.start;
  p.goal.position_ned_m = m.goal->pose.position_ned_m;
  p.goal.heading_rad = m.goal->pose.heading_rad;
  p.goal.heading_tolerance_rad = m.goal->heading_tolerance_rad;
  p.goal.position_tolerance_m = m.goal->position_tolerance_m;
  p.goal.altitude_tolerance_m = m.goal->altitude_tolerance_m;
  p.library.airspeeds_mps = m.planning.airspeeds_mps;
  p.library.airspeed_count = m.planning.airspeed_count;
  p.limits.min_airspeed_mps = m.planning.min_airspeed_mps;
  p.limits.max_airspeed_mps = m.planning.max_airspeed_mps;
  p.limits.power_reserve_fraction = m.planning.power_reserve_fraction;
  p.limits.max_bank_deg = m.planning.max_bank_deg;
  p.limits.max_roll_rate_deg_s = m.planning.max_roll_rate_deg_s;
  p.limits.max_accel_mps2 = m.planning.max_accel_mps2;
  p.limits.min_primitive_s = m.planning.min_primitive_s;
  p.limits.max_lost_mass_fraction = m.planning.max_lost_mass_fraction;
  p.library.limits = p.limits;
  p.library.altitude_layers_m = m.planning.altitude_layers_m;
  if (p.library.altitude_layers_m.empty())
    p.library.altitude_layers_m = {-m.start.position_ned_m.z()};
  p.library.headings = m.planning.headings;
  p.library.lattice_spacing_m = lattice_spacing_m(m);
  p.library.reference_alt_msl_m = m.reference.alt_m;
  p.terrain_clearance_m = m.planning.terrain_clearance_m;
  p.agl = {m.altitude_limits.min_agl_m, m.altitude_limits.max_agl_m};
  // The NLP keeps the limits above the terrain under every track sample (p.agl). Its altitude
  // band is the one that keeps them over the whole map (the limits above the highest and the
  // lowest terrain), which a solver meets more easily than rows that follow the terrain; where
  // the terrain's relief leaves that band empty, the loosest band over the map, which holds
  // every altitude some cell allows, and the rows alone keep the limits.
  p.min_altitude_m = m.altitude_limits.min_agl_m + terrain_extreme(m.layers, true);
  p.max_altitude_m = m.altitude_limits.max_agl_m + terrain_extreme(m.layers, false);
  if (!(p.max_altitude_m > p.min_altitude_m)) {
    p.min_altitude_m = m.altitude_limits.min_agl_m + terrain_extreme(m.layers, false);
    p.max_altitude_m = m.altitude_limits.max_agl_m + terrain_extreme(m.layers, true);
  }
  return p;
}

PlanResult plan(const Mission& mission, const PlanRequest& request) {
  const auto evaluator = make_evaluator(mission, request.evaluation);
  const RiskScene scene = scene_of(mission, request.evaluation.seed);
  const PlanPipeline pipeline(*evaluator, scene, planning_problem(mission),
                              planner_map(*evaluator));
  return plan(pipeline, mission, request);
}

void rename_earlier_planned(Mission& m) {
  for (NamedTrajectory& t : m.trajectories) {
    if (t.name == kPlannedRouteName) {
      t.name = m.unused_trajectory_name(std::string(kPlannedRouteName) + " (earlier)");
      return;
    }
  }
}

bool starts_at(const Trajectory& t, const Pose& pose) {
  return t.starts_at(pose);
}

PlanOptions plan_options(const Mission& mission, const PlanRequest& request) {
  PlanOptions options;
  options.solver = request.solver;
  options.lambda_per_s = request.lambda_per_s.value_or(mission.planning.lambda_per_s);
  options.nlp.max_iterations = request.nlp_iterations;
  options.nlp.time_limit_s = request.time_limit_s;
  options.warm_start = request.warm_start;
  options.repair_first = request.repair_first;
  options.checkpoint = request.checkpoint;
  options.threads = request.threads;
  if (request.compare_with_mission_routes) {
    for (const NamedTrajectory& t : mission.trajectories) {
      if (starts_at(t.trajectory, mission.start))
        options.reference_routes.push_back({t.name, t.trajectory});
    }
  }
  return options;
}

std::optional<RiskBudget> plan_budget(const Mission& mission, const PlanRequest& request) {
  if (request.budget || request.lambda_per_s ||
      !(mission.planning.risk_budget_per_h || mission.planning.risk_budget_per_mission))
    return request.budget;
  return RiskBudget{mission.planning.risk_budget_per_mission, mission.planning.risk_budget_per_h};
}

PlanResult plan(const PlanPipeline& pipeline, const Mission& mission, const PlanRequest& request) {
  const PlanOptions options = plan_options(mission, request);
  std::optional<RiskBudget> budget = plan_budget(mission, request);
  if (const std::optional<double> given = request.flown_fatalities_per_mission;
      given && !(std::isfinite(*given) && *given >= 0.0)) {
    throw InputError("plan request flown_fatalities_per_mission must be finite and >= 0, got " +
                     format_exact(*given));
  }
  if (budget && budget->per_mission && mission.flown_before) {
    // The budget is the whole flight's: the route gets what the part flown before it left.
    const double flown = request.flown_fatalities_per_mission
                             ? *request.flown_fatalities_per_mission
                             : pipeline.evaluator()
                                   .evaluate(*mission.flown_before, pipeline.scene())
                                   .fatalities_per_mission;
    budget = remaining_budget(budget, flown);
  }
  if (request.repair_first && (!request.warm_start || request.solver == "none" || budget)) {
    throw InputError(
        "plan request repair_first needs a warm start (a re-plan) and an NLP solver, and does not "
        "apply to a risk budget search (which refines new lattice routes only)");
  }
  if (budget)
    return pipeline.plan_within_budget(*budget, options).plan;
  return pipeline.plan(options);
}

}  // namespace riskplan::api
