#include "riskplan/optimizer/nlopt_solver.hpp"

#include <algorithm>
#include <chrono>
#include <functional>
#include <nlopt.hpp>
#include <stdexcept>

#include "nlp_cache.hpp"
#include "nlp_support.hpp"
#include "riskplan/core/error.hpp"

namespace riskplan {
namespace {

struct Context {
  detail::NlpCache cache;
  nlopt::opt* opt = nullptr;
  std::string error;  // first exception from an evaluation
  const std::function<bool()>* stop_requested = nullptr;
  bool stopped = false;  // stop_requested said so
};

// Whether the caller asked to stop: NLopt then ends the solve after this evaluation.
bool stop_asked(Context& c) {
  if (c.stopped || !*c.stop_requested || !(*c.stop_requested)())
    return c.stopped;
  c.stopped = true;
  c.opt->force_stop();
  return true;
}

void stop_with(Context& c, const std::exception& e) {
  if (c.error.empty())
    c.error = e.what();
  c.opt->force_stop();
}

double objective(unsigned n, const double* x, double* grad, void* data) {
  auto& c = *static_cast<Context*>(data);
  if (stop_asked(c))
    return HUGE_VAL;
  try {
    if (grad != nullptr) {
      const ProblemDerivatives& d = c.cache.derivatives(x);
      std::copy(d.objective_gradient.begin(), d.objective_gradient.begin() + n, grad);
      return d.values.objective;
    }
    return c.cache.values(x).objective;
  } catch (const std::exception& e) {
    stop_with(c, e);
    return HUGE_VAL;
  }
}

// NLopt wants c(x) <= 0; the problem's margins are g(x) >= 0.
void constraints(unsigned m, double* result, unsigned n, const double* x, double* grad,
                 void* data) {
  auto& c = *static_cast<Context*>(data);
  if (stop_asked(c)) {
    std::fill(result, result + m, HUGE_VAL);
    return;
  }
  try {
    if (grad != nullptr) {
      const ProblemDerivatives& d = c.cache.derivatives(x);
      for (unsigned i = 0; i < m; ++i)
        result[i] = -d.values.constraints[i];
      for (std::size_t i = 0; i < std::size_t{m} * n; ++i)
        grad[i] = -d.constraint_jacobian[i];
      return;
    }
    const ProblemValues& v = c.cache.values(x);
    for (unsigned i = 0; i < m; ++i)
      result[i] = -v.constraints[i];
  } catch (const std::exception& e) {
    stop_with(c, e);
    std::fill(result, result + m, HUGE_VAL);
  }
}

std::string result_name(nlopt::result r) {
  return nlopt_result_to_string(static_cast<nlopt_result>(r));
}

}  // namespace

std::string NloptSolver::name() const {
  return algorithm_ == NloptAlgorithm::slsqp ? "nlopt-slsqp" : "nlopt-cobyla";
}

NlpSummary NloptSolver::solve(const TrajectoryProblem& problem, std::vector<double>& x,
                              const NlpOptions& options) const {
  options.validate();
  detail::require_size(problem, x);
  const auto t0 = std::chrono::steady_clock::now();
  const auto n = static_cast<unsigned>(problem.variable_count());
  nlopt::opt opt(algorithm_ == NloptAlgorithm::slsqp ? nlopt::LD_SLSQP : nlopt::LN_COBYLA, n);
  Context context{detail::NlpCache(problem, options.constraint_tolerance, options.derivatives),
                  &opt,
                  {},
                  &options.stop_requested};
  NlpSummary summary;
  summary.solver = name();
  summary.variables = problem.variable_count();
  summary.constraints = problem.constraint_count();
  summary.start_objective = context.cache.values(x.data()).objective;
  opt.set_lower_bounds(problem.lower_bounds());
  opt.set_upper_bounds(problem.upper_bounds());
  opt.set_min_objective(objective, &context);
  opt.add_inequality_mconstraint(
      constraints, &context,
      std::vector<double>(problem.constraint_count(), options.constraint_tolerance));
  opt.set_ftol_rel(options.relative_tolerance);
  opt.set_xtol_rel(options.relative_tolerance);
  if (options.time_limit_s)
    opt.set_maxtime(*options.time_limit_s);
  if (algorithm_ == NloptAlgorithm::cobyla) {
    opt.set_maxeval(static_cast<int>(options.max_iterations * (n + 1)));
    // COBYLA's first simplex: a tenth of each variable's scale (variables are of order one).
    opt.set_initial_step(0.1);
  } else {
    // SLSQP evaluates f and g once per gradient; bound its gradient calls by the iterations.
    opt.set_maxeval(static_cast<int>(options.max_iterations));
  }
  std::vector<double> xs = x;
  double f = 0.0;
  try {
    const nlopt::result r = opt.optimize(xs, f);
    summary.status = r == nlopt::MAXTIME_REACHED ? "time_limit" : result_name(r);
    summary.converged = r == nlopt::SUCCESS || r == nlopt::FTOL_REACHED ||
                        r == nlopt::XTOL_REACHED || r == nlopt::STOPVAL_REACHED;
  } catch (const nlopt::roundoff_limited&) {
    summary.status = "ROUNDOFF_LIMITED";
    summary.message = "nlopt stopped: roundoff limited the progress";
  } catch (const nlopt::forced_stop&) {
    summary.status = context.stopped         ? "stopped"
                     : context.error.empty() ? "FORCED_STOP"
                                             : "EVALUATION_ERROR";
    summary.message = context.error;
  } catch (const std::exception& e) {
    summary.status = "FAILURE";
    summary.message = e.what();
  }
  if (summary.status == "EVALUATION_ERROR") {
    xs = x;  // the point that failed is of no use; keep the start
  }
  x = detail::pick_result(context.cache, xs, options.constraint_tolerance);
  summary.final_objective = context.cache.values(x.data()).objective;
  summary.evaluations = context.cache.evaluations();
  summary.iterations = algorithm_ == NloptAlgorithm::slsqp
                           ? context.cache.gradient_evaluations()
                           : static_cast<std::size_t>(opt.get_numevals());
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return summary;
}

}  // namespace riskplan
