#pragma once
// The routes `plan` compares its result with (issue 11 item 6): the mission's trajectories that
// fly from the planning start to the goal (within its tolerances) and a straight line from the
// start to the goal at the planned route's mean airspeed. Each is checked by the route checker
// (missions/route_check.hpp); only legal start-to-goal baselines enter the comparison. The
// mission's other trajectories are "other routes": scored, listed, never compared.

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "riskplan/missions/mission.hpp"
#include "riskplan/missions/route_check.hpp"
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

/// Builds, checks and scores the baselines of `planned` (see the file comment).
BaselineSet make_baselines(const Mission& mission, const Trajectory& planned,
                           const RiskEvaluator& evaluator, const RiskScene& scene);

/// {"baselines": [...], "other_routes": [...]} entries: name, kind, start_to_goal, legal,
/// violations, fatalities_per_mission, fatalities_per_flight_hour, duration_s, length_m, note.
nlohmann::json baseline_json(const Baseline& baseline);

/// The text block: legal baselines against the planned risk, baselines left out and why, and
/// the other routes.
void print_baselines(const BaselineSet& set, double planned_fatalities_per_mission);

}  // namespace riskplan::cli
