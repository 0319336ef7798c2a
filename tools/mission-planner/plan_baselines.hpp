#pragma once
// The routes `plan` compares its result with (issue 11 item 6): the mission's trajectories that
// fly from the planning start to the goal (within its tolerances) and a straight line from the
// start to the goal at the planned route's mean airspeed. Each is checked by the route checker
// (missions/route_check.hpp); only legal start-to-goal baselines enter the comparison. A legal
// baseline is also judged by the planner's own rules (PlanPipeline::exact_check_failures: the
// flight limits, the footprint's reach from the border, the off-map tolerance), which are
// stricter: one that breaks them is still compared, with the rule named, since the planner
// cannot have returned it. The mission's other trajectories are "other routes": scored, listed,
// never compared.

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "riskplan/missions/mission.hpp"
#include "riskplan/missions/route_check.hpp"
#include "riskplan/optimizer/plan_pipeline.hpp"
#include "riskplan/risk/evaluators/evaluator.hpp"

namespace riskplan::cli {

/// One route scored next to the plan.
struct Baseline {
  std::string name;
  std::string kind;  ///< "mission" (a trajectory of the file) or "straight_line"
  Trajectory trajectory;
  bool start_to_goal = false;              ///< starts at the planning start and ends at the goal
  std::vector<RouteViolation> violations;  ///< no-fly, obstacle, terrain, off-map, feasibility
  std::optional<RiskResult> risk;          ///< absent when the evaluator refused it (see note)
  /// For a legal baseline: the planner's rules it breaks (PlanPipeline::exact_check_failures),
  /// so that the planner would not return it even where it is less risky than the plan.
  std::vector<std::string> planner_refusals;
  std::string note;
  /// Enters the comparison: start to goal, no violation, scored.
  bool legal() const { return start_to_goal && violations.empty() && risk.has_value(); }
};

/// The baselines and the other routes of a plan.
struct BaselineSet {
  std::vector<Baseline> baselines;     ///< start-to-goal mission trajectories, then the line
  std::vector<Baseline> other_routes;  ///< mission trajectories that do not fly start to goal
};

/// Airspeed averaged over flight time, sum V_k dt_k / sum dt_k [m/s]; throws InputError for an
/// empty trajectory.
double mean_airspeed_mps(const Trajectory& trajectory);

/// The straight line from the mission's start to its goal at `airspeed_mps`, climbing evenly
/// (one primitive). Throws InputError for a mission without a goal, a non-positive airspeed, or
/// a climb steeper than the airspeed.
Trajectory straight_line(const Mission& mission, double airspeed_mps);

/// Builds, checks and scores the baselines of `planned` (see the file comment); the legal ones
/// are judged by `pipeline`'s rules under `options` (the plan's).
BaselineSet make_baselines(const Mission& mission, const Trajectory& planned,
                           const RiskEvaluator& evaluator, const RiskScene& scene,
                           const PlanPipeline& pipeline, const PlanOptions& options);

/// {"baselines": [...], "other_routes": [...]} entries: name, kind, start_to_goal, legal,
/// violations, planner_refusals (the planner's rules a legal baseline breaks, else []),
/// fatalities_per_mission, fatalities_per_flight_hour, duration_s, length_m, note.
nlohmann::json baseline_json(const Baseline& baseline);

/// The text block: legal baselines against the planned risk, baselines left out and why, and
/// the other routes.
void print_baselines(const BaselineSet& set, double planned_fatalities_per_mission);

}  // namespace riskplan::cli
