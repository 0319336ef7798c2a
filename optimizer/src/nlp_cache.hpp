#pragma once
// Internal to the NLP backends: the solvers ask for f, g and their derivatives in separate
// callbacks at the same point, so one solve keeps the last evaluation and derivatives, counts
// evaluations, and remembers the best nearly feasible point it saw (the last iterate of a solver
// that stops early is not always its best).

#include <algorithm>
#include <cstddef>
#include <limits>
#include <optional>
#include <vector>

#include "riskplan/optimizer/nlp_solver.hpp"
#include "riskplan/optimizer/trajectory_problem.hpp"

namespace riskplan::detail {

class NlpCache {
 public:
  NlpCache(const TrajectoryProblem& problem, double constraint_tolerance,
           NlpDerivatives derivatives = NlpDerivatives::exact)
      : problem_(problem),
        tolerance_(constraint_tolerance),
        exact_(derivatives == NlpDerivatives::exact) {}

  const ProblemValues& values(const double* x) {
    if (!values_ || !same(x, values_x_)) {
      values_x_.assign(x, x + problem_.variable_count());
      values_ = problem_.evaluate(values_x_);
      ++evaluations_;
      note(values_x_, *values_);
    }
    return *values_;
  }

  const ProblemDerivatives& derivatives(const double* x) {
    if (!derivatives_ || !same(x, derivatives_x_)) {
      derivatives_x_.assign(x, x + problem_.variable_count());
      derivatives_ = exact_ ? problem_.exact_derivatives(derivatives_x_)
                            : problem_.derivatives(derivatives_x_);
      evaluations_ += derivatives_->evaluations;
      ++gradient_evaluations_;
      note(derivatives_x_, derivatives_->values);
    }
    return *derivatives_;
  }

  std::size_t evaluations() const { return evaluations_; }
  /// Whether derivatives() are exact (not central differences).
  bool exact() const { return exact_; }
  const TrajectoryProblem& problem() const { return problem_; }
  std::size_t gradient_evaluations() const { return gradient_evaluations_; }
  /// The nearly feasible point with the lowest objective seen, if any.
  const std::optional<std::vector<double>>& best() const { return best_x_; }
  double best_objective() const { return best_objective_; }
  /// The point with the lowest objective seen among those that break no row by more than
  /// kLoose (scaled), if any: a candidate for restore_feasibility().
  static constexpr double kLoose = 1e-2;
  const std::optional<std::vector<double>>& loose_best() const { return loose_x_; }
  double loose_best_objective() const { return loose_objective_; }

 private:
  bool same(const double* x, const std::vector<double>& y) const {
    return !y.empty() && std::equal(y.begin(), y.end(), x);
  }
  void note(const std::vector<double>& x, const ProblemValues& v) {
    const double worst =
        v.constraints.empty() ? 0.0 : *std::min_element(v.constraints.begin(), v.constraints.end());
    if (worst >= -tolerance_ && v.objective < best_objective_) {
      best_objective_ = v.objective;
      best_x_ = x;
    }
    if (worst >= -kLoose && v.objective < loose_objective_) {
      loose_objective_ = v.objective;
      loose_x_ = x;
    }
  }

  const TrajectoryProblem& problem_;
  double tolerance_;
  bool exact_;
  std::vector<double> values_x_;
  std::optional<ProblemValues> values_;
  std::vector<double> derivatives_x_;
  std::optional<ProblemDerivatives> derivatives_;
  std::size_t evaluations_ = 0;
  std::size_t gradient_evaluations_ = 0;
  std::optional<std::vector<double>> best_x_;
  double best_objective_ = std::numeric_limits<double>::infinity();
  std::optional<std::vector<double>> loose_x_;
  double loose_objective_ = std::numeric_limits<double>::infinity();
};

}  // namespace riskplan::detail
