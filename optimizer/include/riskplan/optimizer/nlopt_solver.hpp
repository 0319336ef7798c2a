#pragma once
// NLopt backend: SLSQP (sequential quadratic programming with the problem's exact derivatives,
// or central differences when NlpOptions::derivatives asks) by default, COBYLA (linear
// approximations, no derivatives) as the derivative-free option. NLopt writes constraints as
// c(x) <= 0, so the problem's margins are passed negated.
//
// SLSQP keeps the dense single-shooting form (TrajectoryProblem), not the sparse one Ipopt
// solves: its subproblem is a dense least-squares QP whose cost grows as (rows + 2 n) n^2, and
// its BFGS Hessian is dense, so the sparse form's extra 4 (N - 1) state variables and continuity
// rows only add work. Measured on nlp_bench's 30 primitives (issue 14): dense, 120 variables,
// 17 ms per iteration, risk 1.12e-6 -> 2.40e-7 in 300 iterations; sparse, 236 variables, 90 ms
// per iteration, stalled at 5.45e-7 after 300.

#include "riskplan/optimizer/nlp_solver.hpp"

namespace riskplan {

/// NLopt algorithm choice.
enum class NloptAlgorithm {
  slsqp,   ///< NLOPT_LD_SLSQP, gradient-based
  cobyla,  ///< NLOPT_LN_COBYLA, derivative-free
};

/// NlpSolver over NLopt. Immutable; solve() is thread-safe (each call owns its nlopt::opt).
class NloptSolver final : public NlpSolver {
 public:
  explicit NloptSolver(NloptAlgorithm algorithm = NloptAlgorithm::slsqp) : algorithm_(algorithm) {}
  std::string name() const override;
  /// SLSQP: its dense subproblem's cost grows with the rows, and it solves the same route with
  /// fewer (city crossing dla: 2.63 s -> 2.22 s). Not COBYLA (not measured).
  bool wants_one_row_per_band() const override { return algorithm_ == NloptAlgorithm::slsqp; }
  /// See NlpSolver. Iterations are gradient evaluations for SLSQP (one per SQP step and line
  /// search trial), objective evaluations for COBYLA. Status is the nlopt_result name, e.g.
  /// "FTOL_REACHED", "MAXEVAL_REACHED", "ROUNDOFF_LIMITED".
  NlpSummary solve(const TrajectoryProblem& problem, std::vector<double>& x,
                   const NlpOptions& options) const override;

 private:
  NloptAlgorithm algorithm_;
};

}  // namespace riskplan
