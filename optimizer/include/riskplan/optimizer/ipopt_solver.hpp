#pragma once
// Ipopt backend through its TNLP interface: interior point with a limited-memory (L-BFGS)
// Hessian approximation (or the exact Hessian of the sparse form, IpoptHessian). By default it
// solves the sparse multiple-shooting form (SparseTrajectoryProblem) with its exact sparse
// Jacobian, warm-started from the given point and the states it flies through (issue 14 part 2):
// the single-shooting Jacobian is dense (a change to one primitive moves every later position),
// which makes Ipopt's sparse linear algebra (MUMPS on the KKT system) factor dense blocks at every
// iteration. The dense form remains, and runs when the derivatives are central differences.

#include "riskplan/optimizer/nlp_solver.hpp"

namespace riskplan {

/// Which form of the NLP Ipopt solves.
enum class IpoptForm {
  sparse,  ///< SparseTrajectoryProblem: multiple shooting, exact sparse Jacobian
  dense,   ///< TrajectoryProblem: single shooting, dense Jacobian (the form before issue 14)
};

/// The Hessian of the Lagrangian Ipopt uses in the sparse form (the dense form has L-BFGS only).
enum class IpoptHessian {
  /// Ipopt's L-BFGS approximation (8 pairs), the default: it reaches a lower risk. On the city
  /// crossing: exact risk 2.74e-5 against the lattice's 3.88e-5.
  limited_memory,
  /// SparseTrajectoryProblem::hessian (exact second derivatives; make_nlp_solver "ipopt-exact").
  /// Measured with plan_bench (dla, 100 iterations per round, 2026-12-25): the coastal town
  /// converges (Solve_Succeeded) in 0.09 s against L-BFGS's 0.17 s to the same risk, but on the
  /// city crossing and city centre the risk landscape is far from convex, the Newton steps are
  /// regularised at nearly every iteration, and it ends higher (2.755e-5 against 2.719e-5, and
  /// 2.947e-5 against 2.747e-5) in more time. Before 2026-12-25 the field's curvature was
  /// missing from this Hessian (sample_bicubic did not return it).
  exact,
};

/// NlpSolver over Ipopt. Immutable; solve() builds its own IpoptApplication (no output printed).
class IpoptSolver final : public NlpSolver {
 public:
  explicit IpoptSolver(IpoptForm form = IpoptForm::sparse,
                       IpoptHessian hessian = IpoptHessian::limited_memory)
      : form_(form), hessian_(hessian) {}
  std::string name() const override {
    if (form_ == IpoptForm::dense)
      return "ipopt-dense";
    return hessian_ == IpoptHessian::exact ? "ipopt-exact" : "ipopt";
  }
  /// See NlpSolver. Status is Ipopt's ApplicationReturnStatus name, e.g. "Solve_Succeeded",
  /// "Maximum_Iterations_Exceeded"; iterations are Ipopt's. x is the last iterate Ipopt reports
  /// (which may be infeasible when it did not converge; refine_trajectory checks it).
  /// The summary's variables and constraints are those of the form solved; its evaluations
  /// count both forms'.
  NlpSummary solve(const TrajectoryProblem& problem, std::vector<double>& x,
                   const NlpOptions& options) const override;

 private:
  IpoptForm form_;
  IpoptHessian hessian_;
};

}  // namespace riskplan
