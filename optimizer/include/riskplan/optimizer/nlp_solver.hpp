#pragma once
// One interface for the NLP backends (NLopt, Ipopt) and the safe refinement built on it: the
// solver's answer replaces the start only when the exact checks pass and the exact evaluator's
// risk + lambda * time is no worse; otherwise the start stands and the summary says why
// (issue 6 part 3).

#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "riskplan/optimizer/trajectory_problem.hpp"
#include "riskplan/risk/evaluators/evaluator.hpp"

namespace riskplan {

/// How the backends get the NLP's derivatives.
enum class NlpDerivatives {
  exact,               ///< TrajectoryProblem::exact_derivatives: one evaluation per gradient
  central_differences  ///< TrajectoryProblem::derivatives: 2 n + 1 evaluations (the reference)
};

/// Stopping rules shared by the backends.
struct NlpOptions {
  /// >= 1. Ipopt: its iterations; SLSQP: gradient evaluations (SQP steps and line-search
  /// trials); COBYLA: max_iterations x (n + 1) evaluations, a simplex's worth per iteration.
  std::size_t max_iterations = 300;
  /// Wall-clock limit [s], > 0; absent (the default): none, so that the result depends only on
  /// the inputs (issue 11 part 4). A solve it stops reports status "time_limit".
  std::optional<double> time_limit_s;
  /// Asked before each evaluation (SLSQP, COBYLA) or after each iteration (Ipopt); once it
  /// returns true the solve ends with status "stopped" (its point chosen as for any other end).
  /// For a caller that no longer needs the answer (the budget search ends a try once a rival has
  /// met the budget); it is not a time limit, and a stopped solve's answer depends on when it
  /// stopped, so it must not reach a result. Called on the solving thread; empty: never stops.
  std::function<bool()> stop_requested;
  double relative_tolerance = 1e-6;  ///< on the objective (and x for NLopt), > 0
  /// On the scaled constraints, > 0 and <= 1e-4 (the problem keeps 1e-3 of every limit and 1% of
  /// every goal tolerance in reserve, so a point this close to feasible passes the exact checks).
  double constraint_tolerance = 1e-6;
  /// Derivatives the gradient-based backends (SLSQP, Ipopt) use; COBYLA uses none.
  NlpDerivatives derivatives = NlpDerivatives::exact;

  /// Throws InputError naming the field.
  void validate() const;
};

/// What a solve did.
struct NlpSummary {
  std::string solver;  ///< "nlopt-slsqp", "nlopt-cobyla", "ipopt", "ipopt-exact", "ipopt-dense"
  /// The backend's status name, e.g. "FTOL_REACHED", "Solve_Succeeded"; "time_limit" when the
  /// wall-clock limit stopped it, "stopped" when NlpOptions::stop_requested did.
  std::string status;
  bool converged = false;       ///< the backend reports success
  std::size_t iterations = 0;   ///< solver iterations
  std::size_t evaluations = 0;  ///< evaluations of (f, g), finite differences included
  std::size_t variables = 0;    ///< size of the NLP the backend solved
  std::size_t constraints = 0;
  double seconds = 0.0;
  double start_objective = 0.0;  ///< scaled surrogate objective at the start
  double final_objective = 0.0;  ///< scaled surrogate objective at the returned point
  std::string message;           ///< the backend's message, if any
};

/// A backend. Implementations are immutable; solve() is const and thread-safe.
class NlpSolver {
 public:
  virtual ~NlpSolver() = default;
  /// "nlopt-slsqp", "nlopt-cobyla", "ipopt".
  virtual std::string name() const = 0;
  /// Whether this backend should get its problem with TrajectoryProblemOptions::one_row_per_band
  /// (fewer rows, a kink where a band is slack): true for a dense active-set method.
  virtual bool wants_one_row_per_band() const { return false; }
  /// Minimises the problem from `x` (scaled variables) in place and reports. Backends do not
  /// throw for a failed solve (the status says so); an exception from the problem's evaluation
  /// ends the solve with status "EVALUATION_ERROR" and the message, x unchanged. Throws InputError
  /// for invalid options or an x of the wrong size.
  virtual NlpSummary solve(const TrajectoryProblem& problem, std::vector<double>& x,
                           const NlpOptions& options) const = 0;
};

/// One round of PlanPipeline's sequential correction: what its solve did and whether its answer
/// replaced the route.
struct RefinementRound {
  std::size_t iterations = 0;
  std::string status;     ///< the backend's status name
  bool accepted = false;  ///< the answer passed the exact checks, was no worse and met the budget
  /// Exact objective (risk per mission + lambda * duration) at the round's start and answer
  /// (the answer's only when accepted, else the start's).
  double start_objective = 0.0;
  double final_objective = 0.0;
  /// Exact checks (problem.violations()) the round's start broke; such a start may be left for a
  /// worse objective.
  std::size_t start_violations = 0;
  double trust_fraction = 1.0;  ///< TrajectoryProblemOptions::trust_fraction of the round
  double clearance_m = 0.0;     ///< TrajectoryProblemOptions::clearance_m of the round [m]
};

/// Result of a safe refinement.
struct RefinementResult {
  Trajectory trajectory;  ///< the refined trajectory, or the start when it was kept
  bool improved = false;  ///< true when the solver's trajectory replaced the start
  NlpSummary summary;
  /// Exact evaluator risk [fatalities per mission] and objective (risk + lambda * time) of the
  /// start and of the returned trajectory.
  double start_fatalities_per_mission = 0.0;
  double final_fatalities_per_mission = 0.0;
  double start_objective = 0.0;
  double final_objective = 0.0;
  std::vector<std::string> start_violations;  ///< exact checks broken by the start
  /// Why the start was kept (empty when improved): e.g. "the solver's trajectory breaks
  /// constraints: ..." or "the solver's trajectory is worse: ...".
  std::string reason;
  /// The solver's trajectory was kept out because it breaks an exact check of
  /// problem.violations() (a no-fly cell, the clearance, the goal, a flight limit).
  bool broke_constraints = false;
  /// The surrogate the NLP minimised, at the returned trajectory [fatalities per mission]: the
  /// corrected field (TrajectoryProblemOptions::risk_correction_per_mission) of the last round
  /// that moved the route; and the uncorrected field alone.
  double surrogate_fatalities_per_mission = 0.0;
  double field_fatalities_per_mission = 0.0;
  /// Solves made: each re-corrects the surrogate with the exact per-primitive risks of the
  /// current route and solves again from it (PlanPipeline::refine_rounds, which says when the
  /// rounds stop).
  std::size_t rounds = 0;
  /// The rounds in order (rounds entries; empty for a single refine_trajectory call).
  std::vector<RefinementRound> round_log;
  /// Relative improvement of the exact objective, (start - final) / start (0 when kept).
  double improvement() const;
};

/// Solves the problem from its start and keeps the answer only when it passes
/// problem.violations() and its exact objective (evaluator risk per mission + lambda * duration)
/// is no larger than the start's (or the start itself breaks a rule). Throws InputError when the
/// evaluator cannot score the start (e.g. it leaves the map) or for invalid options.
RefinementResult refine_trajectory(const TrajectoryProblem& problem, const NlpSolver& solver,
                                   const RiskEvaluator& evaluator, const NlpOptions& options = {});

/// Backend by name: "nlopt", "nlopt-slsqp" or "slsqp" (SLSQP), "nlopt-cobyla" or "cobyla", "ipopt"
/// (the sparse form), "ipopt-exact" (the sparse form with IpoptHessian::exact), "ipopt-dense"
/// (IpoptForm::dense).
/// Throws InputError naming the value otherwise.
std::unique_ptr<NlpSolver> make_nlp_solver(const std::string& name);

}  // namespace riskplan
