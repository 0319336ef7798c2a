#pragma once
// Planning end to end (issue 6 parts 3-4): lattice search (A*, lattice_planner.hpp) for the
// route, optional NLP refinement of its primitives (nlp_solver.hpp), the constrained form
// "fastest route whose risk stays under a budget" by bisection on log lambda over lattice runs,
// and the risk-against-time Pareto sweep over a list of lambda values.

#include <cstddef>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "riskplan/optimizer/edge_cost.hpp"
#include "riskplan/optimizer/flight_limits.hpp"
#include "riskplan/optimizer/lattice.hpp"
#include "riskplan/optimizer/lattice_planner.hpp"
#include "riskplan/optimizer/nlp_solver.hpp"
#include "riskplan/optimizer/primitive_library.hpp"
#include "riskplan/optimizer/risk_field.hpp"
#include "riskplan/optimizer/trajectory_problem.hpp"
#include "riskplan/primitives/feasibility.hpp"
#include "riskplan/risk/evaluators/evaluator.hpp"

namespace riskplan {

/// What to plan: start, goal and the lattice and flight limits.
struct PlanningProblem {
  Pose start;  ///< must be a lattice pose: its altitude one of the library's layers
  TrajectoryGoal goal;
  PrimitiveLibraryOptions library;   ///< lattice_spacing_m must be a whole number of map cells
  double terrain_clearance_m = 0.0;  ///< above terrain + obstacles [m], >= 0
  /// Heights above the terrain the lattice keeps in every cell a track crosses and the NLP at
  /// every track sample (the mission's altitude_limits; default: none).
  AglLimits agl;
  double min_altitude_m = 0.0;    ///< above the reference point [m], for the NLP
  double max_altitude_m = 120.0;  ///< above the reference point [m], for the NLP
  FlightLimits limits;            ///< flyability and off-map limits (issue 11 part 5)
};

/// A route from the problem's start to its goal that the planned route must not be worse than
/// (PlanOptions::reference_routes), e.g. one of the mission's hand-made routes.
struct ReferenceRoute {
  std::string name;
  Trajectory trajectory;
};

/// How to plan one route.
struct PlanOptions {
  double lambda_per_s = 0.0;  ///< weight of flight time [fatalities per second], >= 0
  /// NLP backend for the refinement ("nlopt", "nlopt-cobyla", "ipopt"), or "none".
  std::string solver = "none";
  NlpOptions nlp;
  /// TrajectoryProblemOptions::smooth_min_clearance of the NLP (false: one clearance row per
  /// sample, the form before issue 14, for benchmarks).
  bool smooth_min_clearance = true;
  std::size_t max_expansions = 20'000'000;  ///< lattice states expanded before giving up
  /// Threads (core/parallel.hpp; 0: one per core) for the Pareto sweep's points, and for NLP
  /// solves whose results do not depend on each other: the lattice route's and the warm start's
  /// refinement in plan() (with repair_first: the lattice search and the warm start's
  /// refinement), and the constrained and unconstrained minimum-risk refinements of
  /// plan_within_budget() (the second is solved alongside the first only when threads allow, and
  /// used under the same condition as when solved after it). The result is the same for any count.
  unsigned threads = 1;
  /// A route from the problem's start to its goal to refine as well (plan() only; e.g. the rest
  /// of the route being flown, when re-planning): the NLP also solves from it, and its answer
  /// (the warm start itself when the NLP finds nothing better: flying on) replaces the lattice
  /// route's when it passes the exact checks and has the lower exact risk + lambda T, or when
  /// it passes them and the lattice found no route (PlanResult::lattice then holds the
  /// lattice's status). Unused by plan() with solver "none" (see reference_routes for routes
  /// judged without refining them); plan_within_budget takes it as flying on (see there).
  std::optional<Trajectory> warm_start;
  /// With a warm start and a solver: refine the warm start while the lattice searches, and
  /// return it when it passes the exact checks and its exact risk + lambda T is below that of the
  /// unrefined lattice route; only otherwise refine the lattice route as well and keep the
  /// better (as when false). A faster re-plan, but the answer can be worse than the refined
  /// lattice route's, which false (refine both, keep the better) never gives.
  bool repair_first = false;
  /// plan(), and plan_within_budget as known routes (see there): when one of these passes the
  /// exact checks unrefined (the NLP's no-fly,
  /// clearance, border, goal and limit checks, feasibility and the off-map tolerance) and has a
  /// lower exact risk + lambda T than the planned route (or the lattice found none), the one
  /// lowest so is refined from (without a solver: taken as it is) and returned, with
  /// PlanResult::reference_route naming it. The answer is then never worse than a legal
  /// reference route (a mission saved by a re-plan starts at the re-plan state, where the
  /// lattice alone found a route three times riskier than the saved one).
  std::vector<ReferenceRoute> reference_routes;
  /// Called often while planning (every LatticePlannerOptions::kCheckpointExpansions lattice
  /// expansions, before each NLP round); it may throw to stop planning, and the exception
  /// leaves the pipeline's calls as it is (empty: never called).
  std::function<void()> checkpoint;
  /// Throws InputError naming the field.
  void validate() const;
};

enum class PlanStatus {
  planned,        ///< a route reaches the goal
  start_blocked,  ///< the start is not a lattice pose or violates a hard constraint
  goal_blocked,   ///< every lattice state in the goal region violates a hard constraint
  no_path,        ///< no route within the limits
  /// Even the lowest exact risk found (among the budget search's refined routes) exceeds the
  /// risk budget; the result holds that route and its exact risk.
  over_budget,
};

/// "planned", "start_blocked", "goal_blocked", "no_path", "over_budget".
std::string_view to_string(PlanStatus status);

/// One planned route.
struct PlanResult {
  PlanStatus status = PlanStatus::no_path;
  std::string message;  ///< for anything but planned: which constraint blocks
  double lambda_per_s = 0.0;
  /// The lattice search (its status can differ from `status` when the route is the refined
  /// warm start: PlanOptions::warm_start).
  LatticePlan lattice;
  std::optional<RefinementResult> refinement;  ///< present when a solver was asked for
  Trajectory trajectory;                       ///< the route flown: refined, or the lattice path
  RiskResult risk;  ///< the exact evaluator's risk of `trajectory` (when planned)
  /// The surrogate the last optimisation step minimised, at `trajectory` [fatalities per
  /// mission]: the NLP's corrected field when the refinement moved the route, else the
  /// lattice's edge costs. Its error against `risk` is what `plan` reports.
  double surrogate_fatalities_per_mission = 0.0;
  std::vector<PrimitiveFeasibility> feasibility;  ///< per primitive of `trajectory`
  bool feasible = false;                          ///< every primitive feasible (when planned)
  /// The route is the refined PlanOptions::warm_start, not the refined lattice route.
  bool from_warm_start = false;
  /// The NLP refined the lattice route (false without a solver, for a lattice route that was not
  /// planned, and when PlanOptions::repair_first kept the warm start without it).
  bool lattice_route_refined = false;
  /// The name of the PlanOptions::reference_routes entry the route is (refined from); empty
  /// when it is not one.
  std::string reference_route;
};

/// Where the route came from: "reference_route" (PlanResult::reference_route), "warm_start"
/// (PlanResult::from_warm_start) or "lattice".
std::string_view started_from(const PlanResult& result);

/// Risk budget: exactly one of the two is set.
struct RiskBudget {
  std::optional<double> per_mission;  ///< fatalities per mission, > 0
  std::optional<double> per_h;        ///< fatalities per flight hour, > 0
  /// Throws InputError unless exactly one is set and positive.
  void validate() const;
  /// True when a route of this risk and duration meets the budget.
  bool met_by(double fatalities_per_mission, double duration_s) const;
};

/// Settings of the budget search.
struct BudgetSearchOptions {
  std::size_t bisections = 10;  ///< halvings of the log-lambda bracket, >= 1
  /// First lambda tried above 0 [fatalities per second], > 0; 0: the minimum-risk route's
  /// risk / duration (the lambda at which its time costs as much as its risk).
  double first_lambda_per_s = 0.0;
  std::size_t max_bracket_steps = 12;  ///< x10 steps to find a lambda that breaks the budget
  void validate() const;               ///< Throws InputError naming the field.
};

/// The budget search's answer.
struct BudgetResult {
  PlanResult plan;                        ///< the fastest route found that meets the budget
  std::size_t lattice_runs = 0;           ///< lattice searches made
  double lambda_lo_per_s = 0.0;           ///< largest lambda known to meet the budget
  std::optional<double> lambda_hi_per_s;  ///< smallest lambda known to break it (if any)
};

/// One point of the Pareto sweep.
struct ParetoPoint {
  double lambda_per_s = 0.0;
  PlanStatus status = PlanStatus::no_path;
  double fatalities_per_mission = 0.0;        ///< lattice (edge-model) risk of the route
  double exact_fatalities_per_mission = 0.0;  ///< the evaluator's risk of the same route
  double duration_s = 0.0;
  double length_m = 0.0;
};

/// Library, lattice, constraints, edge costs and smooth field built once for a scene; plans
/// routes on demand. Holds references to the evaluator and scene (and through it the layers and
/// vehicle), which must outlive it. Not copyable; const methods are thread-safe.
class PlanPipeline {
 public:
  /// Edge costs: a StencilCostModel of `evaluator` (linear in density), or, when `risk_map_per_h`
  /// is given (fatalities per flight hour per cell, < 0 blocked, the layers' geometry), a
  /// MapCostModel of it; the NLP's field is built from the same source. Throws InputError for an
  /// invalid problem, library, lattice spacing or map (the message names it).
  PlanPipeline(const RiskEvaluator& evaluator, const RiskScene& scene,
               const PlanningProblem& problem,
               const std::optional<Grid<double>>& risk_map_per_h = std::nullopt);
  ~PlanPipeline();
  PlanPipeline(const PlanPipeline&) = delete;
  PlanPipeline& operator=(const PlanPipeline&) = delete;

  /// One route for the options' lambda, refined when a solver is named. Never throws for a
  /// blocked or unreachable goal (the status says so); throws InputError for invalid options.
  PlanResult plan(const PlanOptions& options) const;
  /// The fastest route whose EXACT risk meets the budget: lambda = 0 first; when that lattice
  /// route breaks the budget, the NLP (if a solver is named) refines the lattice route at the
  /// budget's worth of a second with the budget as a constraint and a weight of time three times
  /// that worth; failing that, it refines that lattice route at that worth without the budget
  /// and, when the result meets it, trades the slack for time under it; failing both, it tries
  /// plan(options) (when options.lambda_per_s > 0), so that a budget `plan`'s own route meets is
  /// never reported unmet, and trades its slack; failing that too, it minimises the risk of the
  /// lambda = 0 route under the budget and then trades the slack for time; if the exact risk of
  /// the result still breaks it:
  /// over_budget, with the lowest exact risk among every refined route it tried. Otherwise x10
  /// steps to bracket and bisection on log lambda over lattice routes judged by their exact risk,
  /// keeping the fastest that meets it; the refinement of that route carries the budget as an NLP
  /// constraint and is kept only when the exact evaluator confirms the budget and the objective
  /// improves. With a solver, the quick route above is solved beside the bracket (in parallel
  /// when threads allow) and returned instead when it meets the budget and flies faster. With
  /// options.warm_start (a re-plan: the rest of the route being flown) that route, when it
  /// passes the exact checks and meets the budget, trades its slack for time and is returned
  /// when the search found no route within the budget or a slower one (never worse than flying
  /// on; PlanResult::from_warm_start says so). options.reference_routes are judged the same way
  /// (PlanResult::reference_route names the one returned): a budget search is never slower than
  /// a legal mission route within the budget (a mission saved by a re-plan starts at its state,
  /// where the lattice may find no route at all).
  BudgetResult plan_within_budget(const RiskBudget& budget, const PlanOptions& options,
                                  const BudgetSearchOptions& search = {}) const;
  /// Lattice routes (no refinement) for each lambda, in the order given.
  std::vector<ParetoPoint> pareto(const std::vector<double>& lambdas_per_s,
                                  const PlanOptions& options) const;

  /// The rules a route must pass for plan() to return it, each broken one as a message (empty:
  /// it passes): what refine_rounds asks of a refined route and of a reference route, beyond the
  /// route checker's (missions/route_check.hpp): feasibility, the flight limits and power
  /// reserve, the altitude band, the goal, no-fly cells, the terrain clearance, the footprint's
  /// reach from the map border (the NLP's proxy for the map's edge), the NLP's variable bounds
  /// (e.g. a primitive shorter than min_primitive_s) and at most max_lost_mass_fraction of any
  /// primitive's impact mass off the map by the exact evaluator. Does not throw for a route it
  /// cannot judge (one off the map says so). For `plan`'s baselines: a route the route checker
  /// calls legal can still break these, and the planner will not fly it.
  std::vector<std::string> exact_check_failures(const Trajectory& route,
                                                const PlanOptions& options) const;

  const PrimitiveLibrary& library() const { return *library_; }
  const Lattice& lattice() const { return *lattice_; }
  const RiskField& field() const { return *field_; }
  const PlanningProblem& problem() const { return problem_; }
  /// The exact evaluator and scene every route is scored with (e.g. a re-plan's flown part).
  const RiskEvaluator& evaluator() const { return evaluator_; }
  const RiskScene& scene() const { return scene_; }
  /// Wall time of building the relaxed lattice heuristic, shared by every lattice search of
  /// the pipeline [s] (0 when the cost model has none); builds it if no search has yet.
  double heuristic_setup_seconds() const;

 private:
  PlanResult lattice_route(double lambda_per_s, const PlanOptions& options) const;
  /// The NLP's settings for the problem at this weight of time (no budget).
  TrajectoryProblemOptions problem_options(double lambda_per_s, const PlanOptions& options) const;
  /// Whether a finished route passes the checks a refined route must pass (refine_rounds).
  bool passes_exact_checks(const PlanResult& route, const PlanOptions& options) const;
  /// Replaces `result` by the best reference route that beats it (PlanOptions::reference_routes).
  void keep_reference_route_if_better(PlanResult& result, const PlanOptions& options) const;
  /// plan_within_budget without the warm start.
  BudgetResult search_within_budget(const RiskBudget& budget, const PlanOptions& options,
                                    const BudgetSearchOptions& search) const;
  /// plan_within_budget's warm start and reference routes: replace out.plan (see there).
  void keep_known_routes_within_budget(const RiskBudget& budget, const PlanOptions& options,
                                       BudgetResult& out) const;
  /// plan() with options.warm_start and a solver: the refined lattice route or the refined warm
  /// start, whichever has the lower exact risk + lambda T (PlanOptions::repair_first).
  PlanResult plan_from_warm_start(const PlanOptions& options) const;
  /// Solves at most `max_rounds` rounds of the sequential correction (refine_rounds).
  void refine(PlanResult& result, const PlanOptions& options,
              const std::optional<RiskBudget>& budget = std::nullopt,
              std::size_t max_rounds = kMaxRefineRounds) const;
  /// Whether the exact risk of `route` (a lattice route, not yet finished) meets the budget.
  bool exact_risk_meets(const RiskBudget& budget, const PlanResult& route) const;
  RefinementResult refine_rounds(const Trajectory& start, TrajectoryProblemOptions po,
                                 const PlanOptions& options,
                                 const std::optional<RiskBudget>& budget,
                                 std::size_t max_rounds) const;
  /// The largest share of a primitive's impact mass that the exact evaluator finds off the map
  /// (under off_map_tolerance_rates, as the lattice's edges are judged).
  double off_map_share(const Trajectory& route) const;
  /// The largest share and the primitive that loses it (0 and primitive 0 when none is lost).
  struct OffMapShare {
    double share = 0.0;
    std::size_t primitive = 0;
  };
  OffMapShare worst_off_map_share(const Trajectory& route) const;
  /// The largest share of a primitive's impact mass a route may lose off the map:
  /// max_lost_mass_fraction plus kOffMapRounding.
  double off_map_limit() const;
  /// What a refinement of `start` may lose off the map per primitive: the lattice's
  /// max_lost_mass_fraction; empty (no exact check, the NLP's border distance alone) when the
  /// start already loses more: a footprint wider than the map, which the lattice costs on the
  /// map part (the POF glide on the coastal town's 1 km map loses 59%).
  std::optional<double> off_map_share_allowed(const Trajectory& start) const;
  /// Lost mass the evaluators leave by rounding where nothing is lost (1 - inside / total).
  static constexpr double kOffMapRounding = 1e-12;
  static constexpr std::size_t kMaxRefineRounds = 6;
  static constexpr std::size_t kBesideBracketRounds = 2;
  void finish(PlanResult& result) const;
  /// When the minimum-risk lattice route (`slowest`) breaks the budget: the lattice route at the
  /// budget's worth of a second, refined under the budget at kBudgetTimeWeight times that worth
  /// (plan_pipeline.cpp), else refined at that worth without it and then under it; empty when
  /// neither meets it (each refined route that broke the budget goes through keep_lowest into
  /// `lowest`). `beside_bracket`: an alternative to the bracket's route (the minimum-risk lattice
  /// route meets the budget), so the first try only, in at most kBesideBracketRounds rounds.
  std::optional<PlanResult> route_at_budget_time_value(
      const RiskBudget& budget, const PlanResult& slowest, const PlanOptions& options,
      BudgetResult& out, std::optional<PlanResult>& lowest, bool beside_bracket) const;
  /// The budget search's bracket (plan_within_budget) from the minimum-risk lattice route
  /// `best`, which meets the budget; sets out.plan and the lambdas, and counts its lattice runs.
  void bracketed_route(const RiskBudget& budget, PlanResult best, const PlanOptions& options,
                       const BudgetSearchOptions& search, BudgetResult& out) const;
  /// When both quick tries broke the budget and options.lambda_per_s > 0: plan(options), with its
  /// slack traded for time when it meets the budget, else empty (a planned route that breaks the
  /// budget goes through keep_lowest into `lowest`).
  std::optional<PlanResult> route_as_plan(const RiskBudget& budget, const PlanOptions& options,
                                          BudgetResult& out,
                                          std::optional<PlanResult>& lowest) const;
  /// A finished `route` within the budget, with its slack traded for time; else empty, and the
  /// route (when planned) goes through keep_lowest into `lowest`.
  std::optional<PlanResult> traded_if_within(const RiskBudget& budget, PlanResult route,
                                             const PlanOptions& options,
                                             std::optional<PlanResult>& lowest) const;
  /// The lowest exact risk the NLP finds from `start`, with and without the budget.
  PlanResult min_risk_under_budget(const RiskBudget& budget, const PlanResult& start,
                                   const PlanOptions& options) const;
  /// Trades the budget's slack of `best` (within it) for time, in one more solve.
  void spend_slack_on_time(const RiskBudget& budget, PlanResult& best,
                           const PlanOptions& options) const;

  const RiskEvaluator& evaluator_;
  const RiskScene& scene_;
  PlanningProblem problem_;
  std::unique_ptr<PrimitiveLibrary> library_;
  std::unique_ptr<Lattice> lattice_;
  std::unique_ptr<TrackConstraints> constraints_;
  std::unique_ptr<EdgeCostModel> cost_;
  std::unique_ptr<RiskField> field_;
  /// The relaxed heuristic of every lattice search, built on the first call (thread-safe);
  /// null when the cost model has no linear form or the table would be too large.
  std::shared_ptr<const LatticeHeuristic> heuristic() const;
  mutable std::once_flag heuristic_once_;
  mutable std::shared_ptr<const LatticeHeuristic> heuristic_;  // lambda-independent
  mutable double heuristic_setup_s_ = 0.0;
};

}  // namespace riskplan
