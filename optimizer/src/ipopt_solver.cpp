#include "riskplan/optimizer/ipopt_solver.hpp"

#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>
#include <algorithm>
#include <chrono>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <utility>

#include "nlp_cache.hpp"
#include "nlp_support.hpp"
#include "riskplan/core/error.hpp"

namespace riskplan {
namespace {

using Ipopt::Index;
using Ipopt::Number;

// When a solve ends early: the wall-clock limit (this Ipopt has only a CPU-time one) or the
// caller's NlpOptions::stop_requested, asked after each iteration.
struct StopRule {
  using Clock = std::chrono::steady_clock;
  std::optional<Clock::time_point> deadline;
  const std::function<bool()>* requested = nullptr;
  bool timed_out = false;
  bool stopped = false;

  // Whether to stop now; remembers why.
  bool now() {
    timed_out = timed_out || (deadline && Clock::now() > *deadline);
    stopped = stopped || (requested && *requested && (*requested)());
    return timed_out || stopped;
  }
};

// The single-shooting problem as an Ipopt TNLP: dense Jacobian, no Hessian (limited-memory
// approximation).
class TrajectoryTnlp final : public Ipopt::TNLP {
 public:
  TrajectoryTnlp(const TrajectoryProblem& problem, const std::vector<double>& start,
                 double constraint_tolerance, NlpDerivatives derivatives, StopRule stop)
      : problem_(problem),
        start_(start),
        cache_(problem, constraint_tolerance, derivatives),
        stop_(stop) {}

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = static_cast<Index>(problem_.variable_count());
    m = static_cast<Index>(problem_.constraint_count());
    nnz_jac_g = n * m;
    nnz_h_lag = 0;
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l,
                       Number* g_u) override {
    std::copy_n(problem_.lower_bounds().begin(), n, x_l);
    std::copy_n(problem_.upper_bounds().begin(), n, x_u);
    std::fill_n(g_l, m, 0.0);
    std::fill_n(g_u, m, 2e19);  // above nlp_upper_bound_inf (1e19): no upper bound
    return true;
  }

  bool get_starting_point(Index n, bool init_x, Number* x, bool /*init_z*/, Number* /*z_L*/,
                          Number* /*z_U*/, Index /*m*/, bool /*init_lambda*/,
                          Number* /*lambda*/) override {
    if (init_x)
      std::copy_n(start_.begin(), n, x);
    return true;
  }

  bool eval_f(Index /*n*/, const Number* x, bool /*new_x*/, Number& obj_value) override {
    return guard([&] { obj_value = cache_.values(x).objective; });
  }

  bool eval_grad_f(Index n, const Number* x, bool /*new_x*/, Number* grad_f) override {
    return guard([&] {
      const ProblemDerivatives& d = cache_.derivatives(x);
      std::copy_n(d.objective_gradient.begin(), n, grad_f);
    });
  }

  bool eval_g(Index /*n*/, const Number* x, bool /*new_x*/, Index m, Number* g) override {
    return guard([&] { std::copy_n(cache_.values(x).constraints.begin(), m, g); });
  }

  bool eval_jac_g(Index n, const Number* x, bool /*new_x*/, Index m, Index /*nele_jac*/,
                  Index* iRow, Index* jCol, Number* values) override {
    if (values == nullptr) {
      for (Index i = 0; i < m; ++i) {
        for (Index j = 0; j < n; ++j) {
          iRow[i * n + j] = i;
          jCol[i * n + j] = j;
        }
      }
      return true;
    }
    return guard([&] {
      const ProblemDerivatives& d = cache_.derivatives(x);
      std::copy_n(d.constraint_jacobian.begin(), static_cast<std::size_t>(n) * m, values);
    });
  }

  void finalize_solution(Ipopt::SolverReturn /*status*/, Index n, const Number* x,
                         const Number* /*z_L*/, const Number* /*z_U*/, Index /*m*/,
                         const Number* /*g*/, const Number* /*lambda*/, Number /*obj_value*/,
                         const Ipopt::IpoptData* /*ip_data*/,
                         Ipopt::IpoptCalculatedQuantities* /*ip_cq*/) override {
    final_x_.assign(x, x + n);
  }

  bool intermediate_callback(Ipopt::AlgorithmMode /*mode*/, Index iter, Number /*obj_value*/,
                             Number /*inf_pr*/, Number /*inf_du*/, Number /*mu*/, Number /*d_norm*/,
                             Number /*regularization_size*/, Number /*alpha_du*/,
                             Number /*alpha_pr*/, Index /*ls_trials*/,
                             const Ipopt::IpoptData* /*ip_data*/,
                             Ipopt::IpoptCalculatedQuantities* /*ip_cq*/) override {
    iterations_ = static_cast<std::size_t>(std::max<Index>(iter, 0));
    return !stop_.now();
  }

  detail::NlpCache& cache() { return cache_; }
  const std::vector<double>& final_x() const { return final_x_; }
  std::size_t iterations() const { return iterations_; }
  const std::string& error() const { return error_; }
  const StopRule& stop() const { return stop_; }

 private:
  // Ipopt must not see an exception: a failed evaluation returns false and is remembered.
  template <typename F>
  bool guard(F&& f) {
    try {
      f();
      return true;
    } catch (const std::exception& e) {
      if (error_.empty())
        error_ = e.what();
      return false;
    }
  }

  const TrajectoryProblem& problem_;
  std::vector<double> start_;
  detail::NlpCache cache_;
  std::vector<double> final_x_;
  std::size_t iterations_ = 0;
  std::string error_;
  StopRule stop_;
};

// The multiple-shooting form (SparseTrajectoryProblem) as an Ipopt TNLP: exact sparse Jacobian,
// limited-memory Hessian. Remembers the best point whose rows all hold within the tolerance
// (continuity included), as NlpCache does for the dense form.
class SparseTnlp final : public Ipopt::TNLP {
 public:
  SparseTnlp(const SparseTrajectoryProblem& problem, double constraint_tolerance, StopRule stop)
      : problem_(problem), tolerance_(constraint_tolerance), stop_(stop) {}

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = static_cast<Index>(problem_.variable_count());
    m = static_cast<Index>(problem_.constraint_count());
    nnz_jac_g = static_cast<Index>(problem_.jacobian_rows().size());
    nnz_h_lag = static_cast<Index>(problem_.hessian_rows().size());
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l,
                       Number* g_u) override {
    // Infinite state bounds become Ipopt's "no bound" (beyond nlp_*_bound_inf = +-1e19).
    for (Index j = 0; j < n; ++j) {
      x_l[j] = std::max(problem_.lower_bounds()[static_cast<std::size_t>(j)], -2e19);
      x_u[j] = std::min(problem_.upper_bounds()[static_cast<std::size_t>(j)], 2e19);
    }
    const auto inequalities =
        static_cast<Index>(problem_.constraint_count() - problem_.equality_count());
    for (Index i = 0; i < m; ++i) {
      g_l[i] = 0.0;
      g_u[i] = i < inequalities ? 2e19 : 0.0;
    }
    return true;
  }

  bool get_starting_point(Index n, bool init_x, Number* x, bool /*init_z*/, Number* /*z_L*/,
                          Number* /*z_U*/, Index /*m*/, bool /*init_lambda*/,
                          Number* /*lambda*/) override {
    if (init_x)
      std::copy_n(start_.begin(), n, x);
    return true;
  }

  bool eval_f(Index /*n*/, const Number* x, bool /*new_x*/, Number& obj_value) override {
    return guard([&] { obj_value = values(x).objective; });
  }

  bool eval_grad_f(Index n, const Number* x, bool /*new_x*/, Number* grad_f) override {
    return guard([&] { std::copy_n(derivatives(x).objective_gradient.begin(), n, grad_f); });
  }

  bool eval_g(Index /*n*/, const Number* x, bool /*new_x*/, Index m, Number* g) override {
    return guard([&] { std::copy_n(values(x).constraints.begin(), m, g); });
  }

  bool eval_jac_g(Index /*n*/, const Number* x, bool /*new_x*/, Index /*m*/, Index nele_jac,
                  Index* iRow, Index* jCol, Number* values_out) override {
    if (values_out == nullptr) {
      for (Index e = 0; e < nele_jac; ++e) {
        iRow[e] = static_cast<Index>(problem_.jacobian_rows()[static_cast<std::size_t>(e)]);
        jCol[e] = static_cast<Index>(problem_.jacobian_cols()[static_cast<std::size_t>(e)]);
      }
      return true;
    }
    return guard(
        [&] { std::copy_n(derivatives(x).jacobian_values.begin(), nele_jac, values_out); });
  }

  // The exact Hessian of the Lagrangian (lower triangle).
  bool eval_h(Index /*n*/, const Number* x, bool /*new_x*/, Number obj_factor, Index m,
              const Number* lambda, bool /*new_lambda*/, Index nele_hess, Index* iRow, Index* jCol,
              Number* values_out) override {
    if (values_out == nullptr) {
      for (Index e = 0; e < nele_hess; ++e) {
        iRow[e] = static_cast<Index>(problem_.hessian_rows()[static_cast<std::size_t>(e)]);
        jCol[e] = static_cast<Index>(problem_.hessian_cols()[static_cast<std::size_t>(e)]);
      }
      return true;
    }
    return guard([&] {
      const std::vector<double> at(x, x + problem_.variable_count());
      const std::vector<double> h =
          problem_.hessian(at, obj_factor, std::vector<double>(lambda, lambda + m));
      std::copy_n(h.begin(), nele_hess, values_out);
      ++hessians_;
    });
  }

  void finalize_solution(Ipopt::SolverReturn /*status*/, Index n, const Number* x,
                         const Number* /*z_L*/, const Number* /*z_U*/, Index /*m*/,
                         const Number* /*g*/, const Number* /*lambda*/, Number /*obj_value*/,
                         const Ipopt::IpoptData* /*ip_data*/,
                         Ipopt::IpoptCalculatedQuantities* /*ip_cq*/) override {
    final_x_.assign(x, x + n);
  }

  bool intermediate_callback(Ipopt::AlgorithmMode /*mode*/, Index iter, Number /*obj_value*/,
                             Number /*inf_pr*/, Number /*inf_du*/, Number /*mu*/, Number /*d_norm*/,
                             Number /*regularization_size*/, Number /*alpha_du*/,
                             Number /*alpha_pr*/, Index /*ls_trials*/,
                             const Ipopt::IpoptData* /*ip_data*/,
                             Ipopt::IpoptCalculatedQuantities* /*ip_cq*/) override {
    iterations_ = static_cast<std::size_t>(std::max<Index>(iter, 0));
    return !stop_.now();
  }

  std::size_t hessians() const { return hessians_; }
  void set_start(std::vector<double> x) { start_ = std::move(x); }
  const std::vector<double>& final_x() const { return final_x_; }
  const std::optional<std::vector<double>>& best() const { return best_x_; }
  std::size_t iterations() const { return iterations_; }
  std::size_t evaluations() const { return evaluations_; }
  const std::string& error() const { return error_; }
  const StopRule& stop() const { return stop_; }

 private:
  template <typename F>
  bool guard(F&& f) {
    try {
      f();
      return true;
    } catch (const std::exception& e) {
      if (error_.empty())
        error_ = e.what();
      return false;
    }
  }
  bool same(const Number* x, const std::vector<double>& y) const {
    return !y.empty() && std::equal(y.begin(), y.end(), x);
  }
  const ProblemValues& values(const Number* x) {
    if (derivatives_ && same(x, derivatives_x_))
      return derivatives_->values;
    if (!values_ || !same(x, values_x_)) {
      values_x_.assign(x, x + problem_.variable_count());
      values_ = problem_.evaluate(values_x_);
      ++evaluations_;
      note(values_x_, *values_);
    }
    return *values_;
  }
  const SparseDerivatives& derivatives(const Number* x) {
    if (!derivatives_ || !same(x, derivatives_x_)) {
      derivatives_x_.assign(x, x + problem_.variable_count());
      derivatives_ = problem_.derivatives(derivatives_x_);
      ++evaluations_;
      note(derivatives_x_, derivatives_->values);
    }
    return *derivatives_;
  }
  void note(const std::vector<double>& x, const ProblemValues& v) {
    const std::size_t inequalities = problem_.constraint_count() - problem_.equality_count();
    for (std::size_t i = 0; i < v.constraints.size(); ++i) {
      const double g = v.constraints[i];
      if (i < inequalities ? g < -tolerance_ : std::abs(g) > tolerance_)
        return;
    }
    if (v.objective < best_objective_) {
      best_objective_ = v.objective;
      best_x_ = x;
    }
  }

  const SparseTrajectoryProblem& problem_;
  double tolerance_;
  StopRule stop_;
  std::vector<double> start_;
  std::vector<double> values_x_;
  std::optional<ProblemValues> values_;
  std::vector<double> derivatives_x_;
  std::optional<SparseDerivatives> derivatives_;
  std::size_t evaluations_ = 0;
  std::size_t hessians_ = 0;
  std::optional<std::vector<double>> best_x_;
  double best_objective_ = std::numeric_limits<double>::infinity();
  std::vector<double> final_x_;
  std::size_t iterations_ = 0;
  std::string error_;
};

std::string status_name(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded:
      return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level:
      return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected:
      return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small:
      return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates:
      return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop:
      return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found:
      return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded:
      return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed:
      return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation:
      return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded:
      return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom:
      return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition:
      return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option:
      return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected:
      return "Invalid_Number_Detected";
    case Ipopt::Unrecoverable_Exception:
      return "Unrecoverable_Exception";
    case Ipopt::NonIpopt_Exception_Thrown:
      return "NonIpopt_Exception_Thrown";
    case Ipopt::Insufficient_Memory:
      return "Insufficient_Memory";
    case Ipopt::Internal_Error:
      return "Internal_Error";
  }
  return "Unknown_Status";
}

}  // namespace

namespace {

// The options both forms share.
void set_options(Ipopt::IpoptApplication& app, const NlpOptions& options) {
  app.Options()->SetIntegerValue("print_level", 0);
  app.Options()->SetStringValue("sb", "yes");  // no banner
  app.Options()->SetStringValue("hessian_approximation", "limited-memory");
  app.Options()->SetIntegerValue("max_iter", static_cast<Index>(options.max_iterations));
  // Ipopt's CPU-time limit (1e6 s by default) would make the result depend on machine load.
  app.Options()->SetNumericValue("max_cpu_time", 1e20);
  app.Options()->SetNumericValue("tol", options.relative_tolerance);
  // The surrogate is only C1 (the bicubic field's second derivative jumps on cell lines), so
  // the dual infeasibility need not reach 1e-6: accept a point once the objective stops moving
  // by more than the tolerance for 5 iterations.
  app.Options()->SetNumericValue("acceptable_tol", 1e3 * options.relative_tolerance);
  app.Options()->SetNumericValue("acceptable_obj_change_tol", options.relative_tolerance * 10);
  app.Options()->SetIntegerValue("acceptable_iter", 5);
  app.Options()->SetNumericValue("constr_viol_tol", options.constraint_tolerance);
  // The start is a feasible lattice path: keep Ipopt's first iterate close to it.
  app.Options()->SetNumericValue("bound_push", 1e-6);
  app.Options()->SetNumericValue("bound_frac", 1e-6);
  app.Options()->SetStringValue("mu_strategy", "adaptive");
}

// The sparse form: an acceptable point must be as feasible as a converged one (Ipopt's default
// acceptable violation is 1e-2, far above what the exact checks allow, so such a point would be
// thrown away). With the L-BFGS Hessian the continuity rows' curvature (the kinematics) has to be
// learnt from gradients: 8 pairs, against Ipopt's 6. Each pair costs two more back-solves of the
// KKT system per iteration, which is where Ipopt spends its time. Measured on the examples
// (`plan --solver ipopt`, dla, sif and map; and pof on the coastal town; 2026-12-23):
// - 8 pairs against 30 ran 1.3-4x faster (city crossing dla 6.1 s against 13.6 s);
// - the objective (exact risk + lambda T) was 2.3% lower to 1.7% higher (city crossing dla and sif)
//   and otherwise within 0.4%;
// - 12 pairs was in between.
// With the exact Hessian Ipopt takes Newton steps.
void set_sparse_options(Ipopt::IpoptApplication& app, const NlpOptions& options,
                        IpoptHessian hessian) {
  app.Options()->SetNumericValue("acceptable_constr_viol_tol", options.constraint_tolerance);
  // MUMPS orders the KKT system by approximate minimum degree (AMD) rather than by the order
  // its automatic choice takes here (AMF). Measured with `plan --solver ipopt` on the three
  // examples (dla, sif, map; pof on the coastal town; 2026-12-24): the exact risk was lower or
  // equal on all ten, and nine ran faster (city crossing dla 2.68 s -> 2.17 s, 2.744e-5 ->
  // 2.719e-5; the tenth took a third round, 2.77 s -> 3.08 s, to a lower risk). SCOTCH (3) was as
  // fast but gave different routes from run to run, so it would break determinism.
  app.Options()->SetIntegerValue("mumps_pivot_order", 0);
  if (hessian == IpoptHessian::exact) {
    app.Options()->SetStringValue("hessian_approximation", "exact");
  } else {
    app.Options()->SetIntegerValue("limited_memory_max_history", 8);
  }
}

template <class Tnlp>
Ipopt::ApplicationReturnStatus run_ipopt(const Ipopt::SmartPtr<Tnlp>& tnlp,
                                         const NlpOptions& options,
                                         std::optional<IpoptHessian> sparse) {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  set_options(*app, options);
  if (sparse)
    set_sparse_options(*app, options, *sparse);
  // No options file: Ipopt would otherwise read ./ipopt.opt, so a file lying in the working
  // directory would change the route without being named anywhere.
  Ipopt::ApplicationReturnStatus status = app->Initialize(std::string());
  if (status == Ipopt::Solve_Succeeded)
    status = app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(GetRawPtr(tnlp)));
  return status;
}

}  // namespace

NlpSummary IpoptSolver::solve(const TrajectoryProblem& problem, std::vector<double>& x,
                              const NlpOptions& options) const {
  options.validate();
  detail::require_size(problem, x);
  const auto t0 = std::chrono::steady_clock::now();
  StopRule stop_rule;
  stop_rule.requested = &options.stop_requested;
  if (options.time_limit_s) {
    stop_rule.deadline = t0 + std::chrono::duration_cast<StopRule::Clock::duration>(
                                  std::chrono::duration<double>(*options.time_limit_s));
  }
  NlpSummary summary;
  summary.solver = name();
  Ipopt::ApplicationReturnStatus status = Ipopt::Internal_Error;
  std::string error;
  StopRule ended;  // why the solve ended early, if it did
  // The sparse form has exact derivatives only: central differences run the dense form.
  if (form_ == IpoptForm::sparse && options.derivatives == NlpDerivatives::exact) {
    const SparseTrajectoryProblem form(problem);
    summary.variables = form.variable_count();
    summary.constraints = form.constraint_count();
    detail::NlpCache cache(problem, options.constraint_tolerance, options.derivatives);
    summary.start_objective = cache.values(x.data()).objective;
    Ipopt::SmartPtr<SparseTnlp> tnlp =
        new SparseTnlp(form, options.constraint_tolerance, stop_rule);
    // Warm start: the given point and the states it flies through (continuity holds).
    tnlp->set_start(form.point_of(x));
    status = run_ipopt(tnlp, options, hessian_);
    std::vector<double> final_x = x;
    if (tnlp->final_x().size() == form.variable_count())
      final_x = form.primitive_variables(tnlp->final_x());
    // The best point whose rows all held, judged in the single-shooting form like the rest.
    if (tnlp->best())
      (void)cache.values(form.primitive_variables(*tnlp->best()).data());
    x = detail::pick_result(cache, final_x, options.constraint_tolerance);
    summary.final_objective = cache.values(x.data()).objective;
    summary.evaluations = tnlp->evaluations() + cache.evaluations();
    summary.iterations = tnlp->iterations();
    error = tnlp->error();
    ended = tnlp->stop();
  } else {
    summary.variables = problem.variable_count();
    summary.constraints = problem.constraint_count();
    Ipopt::SmartPtr<TrajectoryTnlp> tnlp = new TrajectoryTnlp(
        problem, x, options.constraint_tolerance, options.derivatives, stop_rule);
    summary.start_objective = tnlp->cache().values(x.data()).objective;
    status = run_ipopt(tnlp, options, std::nullopt);
    const std::vector<double> final_x = tnlp->final_x().size() == x.size() ? tnlp->final_x() : x;
    x = detail::pick_result(tnlp->cache(), final_x, options.constraint_tolerance);
    summary.final_objective = tnlp->cache().values(x.data()).objective;
    summary.evaluations = tnlp->cache().evaluations();
    summary.iterations = tnlp->iterations();
    error = tnlp->error();
    ended = tnlp->stop();
  }
  summary.status = ended.timed_out ? "time_limit" : ended.stopped ? "stopped" : status_name(status);
  summary.converged =
      status == Ipopt::Solve_Succeeded || status == Ipopt::Solved_To_Acceptable_Level;
  // Ipopt backtracks from a point whose evaluation failed, so an error need not end the solve.
  if (!error.empty())
    summary.message = "an evaluation failed: " + error;
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return summary;
}

}  // namespace riskplan
