#pragma once
// Ipopt backend through its TNLP interface: interior point with a limited-memory (L-BFGS)
// Hessian approximation, so only the problem's finite-difference gradient and dense constraint
// Jacobian are needed.

#include "riskplan/optimizer/nlp_solver.hpp"

namespace riskplan {

/// NlpSolver over Ipopt. Immutable; solve() builds its own IpoptApplication (no output printed).
class IpoptSolver final : public NlpSolver {
 public:
  std::string name() const override { return "ipopt"; }
  /// See NlpSolver. Status is Ipopt's ApplicationReturnStatus name, e.g. "Solve_Succeeded",
  /// "Maximum_Iterations_Exceeded"; iterations are Ipopt's. x is the last iterate Ipopt reports
  /// (which may be infeasible when it did not converge; refine_trajectory checks it).
  NlpSummary solve(const TrajectoryProblem& problem, std::vector<double>& x,
                   const NlpOptions& options) const override;
};

}  // namespace riskplan
