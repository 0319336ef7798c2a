#pragma once
// Internal to the NLP backends: argument checks and the choice of the point a solve returns.

#include <Eigen/Dense>
#include <algorithm>
#include <string>
#include <vector>

#include "nlp_cache.hpp"
#include "riskplan/core/error.hpp"
#include "riskplan/optimizer/trajectory_problem.hpp"

namespace riskplan::detail {

inline void require_size(const TrajectoryProblem& problem, const std::vector<double>& x) {
  if (x.size() != problem.variable_count()) {
    throw InputError("NLP solve: " + std::to_string(x.size()) +
                     " variables given, the problem has " +
                     std::to_string(problem.variable_count()));
  }
}

/// Moves a point that breaks some rows by a little back onto the feasible set: a solver stopped
/// by its iteration limit often ends just outside it (SLSQP's iterates on the city crossing miss
/// the goal rows by up to 1% of their scale: the end position is very nonlinear in the single
/// shooting variables), so the best point it saw within the tolerance is far behind its last.
/// Gauss-Newton steps with the exact Jacobian, each the minimum-norm change that lifts every
/// row below 2 x tolerance to 2 x tolerance and keeps the rows below kNearlyActive where they
/// are (to first order), then clamps into the bounds; at most kSteps steps, stopping once every
/// row is within the tolerance. The point is returned as it ends (the caller judges it).
inline std::vector<double> restore_feasibility(NlpCache& cache, std::vector<double> x,
                                               double tolerance) {
  constexpr int kSteps = 8;
  constexpr double kNearlyActive = 1e-3;  // scaled rows that a step must not push down
  const TrajectoryProblem& problem = cache.problem();
  const std::size_t n = problem.variable_count();
  for (int step = 0; step < kSteps; ++step) {
    const ProblemDerivatives& d = cache.derivatives(x.data());
    const std::vector<double>& g = d.values.constraints;
    if (std::all_of(g.begin(), g.end(), [&](double v) { return v >= -tolerance; }))
      break;
    std::vector<std::size_t> rows;
    for (std::size_t i = 0; i < g.size(); ++i) {
      if (g[i] < kNearlyActive)
        rows.push_back(i);
    }
    Eigen::MatrixXd jac(static_cast<Eigen::Index>(rows.size()), static_cast<Eigen::Index>(n));
    Eigen::VectorXd lift(static_cast<Eigen::Index>(rows.size()));
    for (std::size_t r = 0; r < rows.size(); ++r) {
      const auto er = static_cast<Eigen::Index>(r);
      for (std::size_t j = 0; j < n; ++j)
        jac(er, static_cast<Eigen::Index>(j)) = d.constraint_jacobian[rows[r] * n + j];
      lift(er) = std::max(2.0 * tolerance - g[rows[r]], 0.0);
    }
    const Eigen::VectorXd dx = jac.completeOrthogonalDecomposition().solve(lift);
    if (!dx.allFinite())
      break;
    for (std::size_t j = 0; j < n; ++j)
      x[j] = std::clamp(x[j] + dx(static_cast<Eigen::Index>(j)), problem.lower_bounds()[j],
                        problem.upper_bounds()[j]);
  }
  return x;
}

/// The solver's final point, unless it is not nearly feasible or a better nearly feasible point
/// was seen on the way (then that one): a solver stopped by an iteration limit may end on a
/// trial point. With exact derivatives, a final point that is not nearly feasible is first
/// moved back by restore_feasibility(), and so is the lowest point seen within
/// NlpCache::kLoose of feasible when it is lower than the best nearly feasible one (the restored
/// point then competes as any other).
inline std::vector<double> pick_result(NlpCache& cache, std::vector<double> final_x,
                                       double tolerance) {
  // Ipopt relaxes the bounds by ~1e-8 relative: a point that far outside its box is put back on
  // it (the bounds are hard limits, e.g. the airspeed band).
  for (std::size_t j = 0; j < final_x.size(); ++j)
    final_x[j] = std::clamp(final_x[j], cache.problem().lower_bounds()[j],
                            cache.problem().upper_bounds()[j]);
  if (cache.exact()) {
    try {
      if (cache.loose_best() && cache.loose_best_objective() < cache.best_objective()) {
        const std::vector<double> restored =
            restore_feasibility(cache, *cache.loose_best(), tolerance);
        (void)cache.values(restored.data());  // noted as the best if it is
      }
      const ProblemValues& v = cache.values(final_x.data());
      if (!std::all_of(v.constraints.begin(), v.constraints.end(),
                       [&](double g) { return g >= -tolerance; }))
        final_x = restore_feasibility(cache, final_x, tolerance);
    } catch (const Error&) {
      // an evaluation failed: the final point is judged (and refused) below
    }
  }
  bool final_ok = false;
  double final_f = 0.0;
  try {
    const ProblemValues& v = cache.values(final_x.data());
    final_ok = std::all_of(v.constraints.begin(), v.constraints.end(),
                           [&](double g) { return g >= -tolerance; });
    final_f = v.objective;
  } catch (const Error&) {
    final_ok = false;
  }
  std::vector<double> out =
      cache.best() && (!final_ok || cache.best_objective() < final_f) ? *cache.best() : final_x;
  for (std::size_t j = 0; j < out.size(); ++j)
    out[j] =
        std::clamp(out[j], cache.problem().lower_bounds()[j], cache.problem().upper_bounds()[j]);
  return out;
}

}  // namespace riskplan::detail
