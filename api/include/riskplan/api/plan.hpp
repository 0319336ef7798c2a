#pragma once
// Planning through the high-level API: a minimum-risk route from the mission's start to its goal
// on the primitive lattice, optionally refined by an NLP (optimizer/plan_pipeline.hpp), driven by
// any evaluation method of api.hpp. Safe to call from several threads on different missions.

#include <cstddef>
#include <functional>
#include <optional>
#include <string>

#include "riskplan/api/api.hpp"
#include "riskplan/optimizer/plan_pipeline.hpp"

namespace riskplan::api {

/// How to plan.
struct PlanRequest {
  EvaluationOptions evaluation;  ///< the evaluator the planner minimises (and scores with)
  std::string solver = "none";   ///< NLP refinement: "nlopt", "nlopt-cobyla", "ipopt" or "none"
  /// Weight of flight time [fatalities per second of flight]; absent: the mission's
  /// planning.lambda_per_s (or, when the mission sets a risk budget, the budget search).
  std::optional<double> lambda_per_s;
  /// Fastest route under this budget; absent: the mission's planning budget, if any, unless
  /// lambda_per_s is given.
  std::optional<RiskBudget> budget;
  std::size_t nlp_iterations = 300;  ///< iteration limit of the refinement
  /// NlpOptions::time_limit_s: wall-clock limit of each NLP solve [s]; absent: none, so that
  /// the route depends only on the inputs.
  std::optional<double> time_limit_s;
  /// A route from the mission's start to its goal that the NLP also refines (PlanOptions::
  /// warm_start); api::replan sets it to the rest of the route being flown.
  std::optional<Trajectory> warm_start;
  /// PlanOptions::repair_first: keep the refined warm start without refining the new lattice
  /// route when it beats that route unrefined (a faster re-plan; false: refine both). Needs a
  /// warm start and a solver, and no risk budget (plan() throws InputError otherwise).
  bool repair_first = false;
  /// The mission's trajectories that start at its planning start (its pose, to 1e-6 m and
  /// rad) become PlanOptions::reference_routes: the planned route is never worse than one of
  /// them that passes the planner's exact checks (PlanResult::reference_route names it when it
  /// is the route). false: the planner's own route alone (for benchmarks of the planner).
  bool compare_with_mission_routes = true;
  /// PlanOptions::checkpoint: called often while planning; may throw (e.g. api::Cancelled) to
  /// stop it.
  std::function<void()> checkpoint;
  /// PlanOptions::threads (0: one per core): independent NLP solves side by side; the route is
  /// the same for any count.
  unsigned threads = 1;
  /// The risk of the mission's flown_before by the evaluator plan() plans with [fatalities per
  /// mission], when the caller has scored it already (`plan --from-state` reports it); plan()
  /// then does not score that flight again for a per-mission budget. Absent: plan() scores it
  /// when it needs it. Finite and >= 0, else plan() throws InputError.
  std::optional<double> flown_fatalities_per_mission;
};

/// The planning problem of a mission: start, goal with its tolerances, the lattice of its
/// `planning:` settings and flight limits (altitude layers default to the start altitude; the
/// lattice step to the whole number of map cells closest to 25 m), and its altitude limits above
/// the terrain (PlanningProblem::agl; the NLP's altitude band is the loosest over the map's
/// terrain). Throws InputError when the mission has no goal.
PlanningProblem planning_problem(const Mission& mission);

/// The risk map the lattice plans on for the "map" method: the evaluator's unmasked map with the
/// cells 001 eq 12 forbids (no-fly, obstacles above the flight altitude) set to -1; nothing for
/// the other methods, which the planner costs with stencils.
std::optional<Grid<double>> planner_map(const RiskEvaluator& evaluator);

/// Plans a route. The result's status says whether a route was found (PlanStatus); for a
/// planned route, `risk` is the evaluator's exact risk of `trajectory` and `feasible` whether
/// every primitive can be flown. Throws InputError for a mission without a goal or invalid
/// options (naming them).
PlanResult plan(const Mission& mission, const PlanRequest& request = {});

/// The planner's options for a request on a mission: the request's solver, limits, warm start,
/// repair_first, checkpoint and threads, its lambda_per_s or else the mission's, and the
/// mission's routes from its start as reference routes (PlanRequest::compare_with_mission_routes).
PlanOptions plan_options(const Mission& mission, const PlanRequest& request);

/// The risk budget of the whole flight: the request's, else the mission's `planning:` budget
/// unless the request gives lambda_per_s; empty: plan() minimises risk + lambda T. plan() gives
/// the route what the mission's flown_before left of a per-mission budget (remaining_budget).
std::optional<RiskBudget> plan_budget(const Mission& mission, const PlanRequest& request);

/// plan() on a pipeline the caller built (and keeps, e.g. for a Pareto sweep on it) from the
/// mission's planning problem and an evaluator of its own; `request.evaluation` is not used. The
/// one place that turns a request and the mission's `planning:` defaults into the planner's
/// options: lambda_per_s, else the mission's budget (unless lambda_per_s is given), else the
/// mission's lambda_per_s. Throws InputError for invalid options (naming them).
PlanResult plan(const PlanPipeline& pipeline, const Mission& mission, const PlanRequest& request);

/// The name a planned route is saved under in a mission (`plan --out`'s plan_mission.yaml,
/// Python's PlanResult.mission).
inline constexpr const char* kPlannedRouteName = "planned";

/// Renames the mission's trajectory named kPlannedRouteName (a mission saved by an earlier plan
/// holds one) to "planned (earlier)", or the first free "planned (earlier) (N)", so that the new
/// route can be added under that name: a mission refuses duplicate names, and re-plans chain.
/// Call it before planning, so that the renamed route is the reference route the plan names.
/// A mission without one is unchanged.
void rename_earlier_planned(Mission& mission);

/// Whether `trajectory` starts at `pose` (Trajectory::starts_at): its position to 1e-6 m and
/// heading to 1e-6 rad, far below any tolerance a mission sets and far above the rounding of a
/// saved route's start.
bool starts_at(const Trajectory& trajectory, const Pose& pose);

}  // namespace riskplan::api
