#pragma once
// NLopt backend: SLSQP (sequential quadratic programming with the problem's finite-difference
// gradients) by default, COBYLA (linear approximations, no derivatives) as the derivative-free
// option. NLopt writes constraints as c(x) <= 0, so the problem's margins are passed negated.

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
  /// See NlpSolver. Iterations are gradient evaluations for SLSQP (one per SQP step and line
  /// search trial), objective evaluations for COBYLA. Status is the nlopt_result name, e.g.
  /// "FTOL_REACHED", "MAXEVAL_REACHED", "ROUNDOFF_LIMITED".
  NlpSummary solve(const TrajectoryProblem& problem, std::vector<double>& x,
                   const NlpOptions& options) const override;

 private:
  NloptAlgorithm algorithm_;
};

}  // namespace riskplan
