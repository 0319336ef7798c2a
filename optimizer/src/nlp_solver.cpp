#include "riskplan/optimizer/nlp_solver.hpp"

#include "riskplan/core/error.hpp"
#include "riskplan/core/format.hpp"
#include "riskplan/optimizer/ipopt_solver.hpp"
#include "riskplan/optimizer/nlopt_solver.hpp"

namespace riskplan {
namespace {

std::string join(const std::vector<std::string>& parts) {
  std::string out;
  for (const auto& p : parts)
    out += (out.empty() ? "" : "; ") + p;
  return out;
}

}  // namespace

void NlpOptions::validate() const {
  if (max_iterations == 0)
    throw InputError("NLP options: max_iterations must be >= 1, got 0");
  if (time_limit_s)
    require_positive(*time_limit_s, "NLP options time_limit_s");
  require_positive(relative_tolerance, "NLP options relative_tolerance");
  require_positive(constraint_tolerance, "NLP options constraint_tolerance");
  if (constraint_tolerance > 1e-4) {
    throw InputError("NLP options: constraint_tolerance must be <= 1e-4, got " +
                     format_exact(constraint_tolerance));
  }
}

double RefinementResult::improvement() const {
  if (!improved || start_objective <= 0.0)
    return 0.0;
  return (start_objective - final_objective) / start_objective;
}

RefinementResult refine_trajectory(const TrajectoryProblem& problem, const NlpSolver& solver,
                                   const RiskEvaluator& evaluator, const NlpOptions& options) {
  options.validate();
  const double lambda = problem.options().lambda_per_s;
  RefinementResult out;
  out.trajectory = problem.start();
  const RiskResult start_risk = evaluator.evaluate(problem.start(), problem.scene());
  out.start_fatalities_per_mission = start_risk.fatalities_per_mission;
  out.start_objective = start_risk.fatalities_per_mission + lambda * problem.start().duration_s();
  out.final_fatalities_per_mission = out.start_fatalities_per_mission;
  out.final_objective = out.start_objective;
  out.start_violations = problem.violations(problem.start());

  std::vector<double> x = problem.start_point();
  out.summary = solver.solve(problem, x, options);
  if (out.summary.status == "EVALUATION_ERROR") {
    out.reason = "the solver stopped on an evaluation error: " + out.summary.message;
    return out;
  }
  Trajectory candidate;
  try {
    candidate = problem.to_trajectory(x);
  } catch (const InputError& e) {
    out.reason = std::string("the solver's point is not a trajectory: ") + e.what();
    return out;
  }
  const auto broken = problem.violations(candidate);
  if (!broken.empty()) {
    out.broke_constraints = true;
    out.reason = "the solver's trajectory (status " + out.summary.status +
                 ") breaks constraints: " + join(broken);
    return out;
  }
  RiskResult risk;
  try {
    risk = evaluator.evaluate(candidate, problem.scene());
  } catch (const InputError& e) {
    out.reason = std::string("the evaluator cannot score the solver's trajectory: ") + e.what();
    return out;
  }
  const double objective = risk.fatalities_per_mission + lambda * candidate.duration_s();
  if (out.start_violations.empty() && objective > out.start_objective) {
    out.reason = "the solver's trajectory (status " + out.summary.status +
                 ") is worse: exact risk + lambda * time " + format_exact(objective) +
                 " against the start's " + format_exact(out.start_objective);
    return out;
  }
  out.trajectory = std::move(candidate);
  out.improved = true;
  out.final_fatalities_per_mission = risk.fatalities_per_mission;
  out.final_objective = objective;
  return out;
}

std::unique_ptr<NlpSolver> make_nlp_solver(const std::string& name) {
  if (name == "nlopt" || name == "nlopt-slsqp" || name == "slsqp")
    return std::make_unique<NloptSolver>(NloptAlgorithm::slsqp);
  if (name == "nlopt-cobyla" || name == "cobyla")
    return std::make_unique<NloptSolver>(NloptAlgorithm::cobyla);
  if (name == "ipopt")
    return std::make_unique<IpoptSolver>();
  if (name == "ipopt-dense")
    return std::make_unique<IpoptSolver>(IpoptForm::dense);
  if (name == "ipopt-exact")
    return std::make_unique<IpoptSolver>(IpoptForm::sparse, IpoptHessian::exact);
  throw InputError("unknown NLP solver '" + name +
                   "' (expected nlopt, nlopt-slsqp, nlopt-cobyla, ipopt, ipopt-exact or "
                   "ipopt-dense)");
}

}  // namespace riskplan
