#pragma once
// Internal to the NLP backends: argument checks and the choice of the point a solve returns.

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

/// The solver's final point, unless it is not nearly feasible or a better nearly feasible point
/// was seen on the way (then that one): a solver stopped by an iteration limit may end on a
/// trial point.
inline std::vector<double> pick_result(NlpCache& cache, std::vector<double> final_x,
                                       double tolerance) {
  // Ipopt relaxes the bounds by ~1e-8 relative: a point that far outside its box is put back on
  // it (the bounds are hard limits, e.g. the airspeed band).
  for (std::size_t j = 0; j < final_x.size(); ++j)
    final_x[j] = std::clamp(final_x[j], cache.problem().lower_bounds()[j],
                            cache.problem().upper_bounds()[j]);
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
