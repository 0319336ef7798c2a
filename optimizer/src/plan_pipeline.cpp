#include "riskplan/optimizer/plan_pipeline.hpp"

#include <algorithm>
#include <cmath>

#include "riskplan/core/error.hpp"
#include "riskplan/core/format.hpp"

namespace riskplan {
namespace {

// Consecutive primitives with the same (V, hdot, chidot) fly one arc: merging them gives the
// NLP the same track with fewer variables (a lattice path is mostly runs of equal moves).
Trajectory merge_equal_primitives(const Trajectory& t) {
  std::vector<Primitive> out;
  for (const Primitive& p : t.primitives()) {
    if (!out.empty() && out.back().airspeed_mps == p.airspeed_mps &&
        out.back().climb_rate_mps == p.climb_rate_mps &&
        out.back().turn_rate_radps == p.turn_rate_radps) {
      out.back().duration_s += p.duration_s;
    } else {
      out.push_back(p);
    }
  }
  return Trajectory(t.start(), out);
}

PlanStatus status_of(LatticeStatus s) {
  switch (s) {
    case LatticeStatus::found:
      return PlanStatus::planned;
    case LatticeStatus::no_path:
      return PlanStatus::no_path;
    case LatticeStatus::start_blocked:
      return PlanStatus::start_blocked;
    case LatticeStatus::goal_blocked:
      return PlanStatus::goal_blocked;
  }
  return PlanStatus::no_path;
}

}  // namespace

std::string_view to_string(PlanStatus status) {
  switch (status) {
    case PlanStatus::planned:
      return "planned";
    case PlanStatus::start_blocked:
      return "start_blocked";
    case PlanStatus::goal_blocked:
      return "goal_blocked";
    case PlanStatus::no_path:
      return "no_path";
    case PlanStatus::over_budget:
      return "over_budget";
  }
  return "no_path";
}

void PlanOptions::validate() const {
  require_non_negative(lambda_per_s, "plan lambda_per_s");
  if (solver != "none")
    (void)make_nlp_solver(solver);  // throws for an unknown name
  nlp.validate();
  if (max_expansions == 0)
    throw InputError("plan max_expansions must be >= 1, got 0");
}

void RiskBudget::validate() const {
  if (per_mission.has_value() == per_h.has_value())
    throw InputError("risk budget: give exactly one of per_mission and per_h");
  require_positive(per_mission ? *per_mission : *per_h,
                   per_mission ? "risk budget per_mission" : "risk budget per_h");
}

bool RiskBudget::met_by(double fatalities_per_mission, double duration_s) const {
  if (per_mission)
    return fatalities_per_mission <= *per_mission;
  return duration_s > 0.0 && fatalities_per_mission / (duration_s / 3600.0) <= *per_h;
}

void BudgetSearchOptions::validate() const {
  if (bisections == 0)
    throw InputError("budget search bisections must be >= 1, got 0");
  require_non_negative(first_lambda_per_s, "budget search first_lambda_per_s");
  if (max_bracket_steps == 0)
    throw InputError("budget search max_bracket_steps must be >= 1, got 0");
}

PlanPipeline::PlanPipeline(const RiskEvaluator& evaluator, const RiskScene& scene,
                           const PlanningProblem& problem,
                           const std::optional<Grid<double>>& risk_map_per_h)
    : evaluator_(evaluator), scene_(scene), problem_(problem) {
  problem_.goal.validate();
  require_non_negative(problem_.terrain_clearance_m, "planning terrain_clearance_m");
  scene_.layers.validate();
  // The flight limits of the problem are the library's (one source: PlanningProblem::limits).
  PrimitiveLibraryOptions library_options = problem_.library;
  library_options.limits = problem_.limits;
  library_ = std::make_unique<PrimitiveLibrary>(scene_.vehicle, library_options);
  lattice_ = std::make_unique<Lattice>(*library_, scene_.layers.geometry(),
                                       problem_.start.position_ned_m.head<2>());
  constraints_ =
      std::make_unique<TrackConstraints>(*lattice_, scene_.layers, problem_.terrain_clearance_m);
  if (risk_map_per_h) {
    cost_ = std::make_unique<MapCostModel>(*lattice_, *risk_map_per_h);
    field_ = std::make_unique<RiskField>(*risk_map_per_h, scene_.layers.no_fly);
  } else {
    StencilCostOptions cost_options;
    cost_options.max_lost_mass_fraction = problem_.limits.max_lost_mass_fraction;
    cost_ = std::make_unique<StencilCostModel>(*lattice_, evaluator_, scene_, cost_options);
    const double altitude = std::max(library_->layer_altitude_m(0), 1.0);
    field_ = std::make_unique<RiskField>(RiskField::for_linear_evaluator(
        evaluator_, scene_, {altitude, library_->airspeeds_mps().front()}));
  }
}

PlanPipeline::~PlanPipeline() = default;

PlanResult PlanPipeline::lattice_route(double lambda_per_s, const PlanOptions& options) const {
  LatticePlannerOptions lo;
  lo.lambda_per_s = lambda_per_s;
  lo.max_expansions = options.max_expansions;
  const LatticePlanner planner(*lattice_, *constraints_, *cost_, lo);
  LatticeGoal goal;
  goal.pose = Pose{problem_.goal.position_ned_m, problem_.goal.heading_rad};
  goal.position_tolerance_m = problem_.goal.position_tolerance_m;
  goal.altitude_tolerance_m = problem_.goal.altitude_tolerance_m;
  goal.heading_tolerance_rad = problem_.goal.heading_tolerance_rad;
  PlanResult out;
  out.lambda_per_s = lambda_per_s;
  out.lattice = planner.plan(problem_.start, goal);
  out.status = status_of(out.lattice.status);
  out.message = out.lattice.message;
  out.trajectory = merge_equal_primitives(out.lattice.trajectory);
  return out;
}

void PlanPipeline::refine(PlanResult& result, const PlanOptions& options) const {
  if (options.solver == "none" || result.status != PlanStatus::planned)
    return;
  RefinementResult r;
  r.trajectory = result.trajectory;
  TrajectoryProblemOptions po;
  po.lambda_per_s = result.lambda_per_s;
  po.min_altitude_m = problem_.min_altitude_m;
  po.max_altitude_m = problem_.max_altitude_m;
  po.terrain_clearance_m = problem_.terrain_clearance_m;
  po.gravity_mps2 = problem_.library.gravity_mps2;
  // A lattice track may pass a cell from a no-fly cell: ask for half a cell of clearance.
  po.clearance_m = 0.5 * scene_.layers.geometry().cell_m;
  try {
    const TrajectoryProblem problem(*field_, scene_, merge_equal_primitives(result.trajectory),
                                    problem_.goal, po);
    r = refine_trajectory(problem, *make_nlp_solver(options.solver), evaluator_, options.nlp);
  } catch (const InputError& e) {
    r.summary.solver = options.solver;
    r.summary.status = "NOT_RUN";
    r.reason = std::string("the NLP could not be set up: ") + e.what();
  }
  if (r.improved)
    result.trajectory = r.trajectory;
  result.refinement = std::move(r);
}

void PlanPipeline::finish(PlanResult& result) const {
  if (result.status != PlanStatus::planned)
    return;
  result.feasibility = check_feasibility(result.trajectory, scene_.vehicle,
                                         scene_.reference_alt_msl_m, problem_.library.gravity_mps2);
  result.feasible = std::all_of(result.feasibility.begin(), result.feasibility.end(),
                                [](const PrimitiveFeasibility& f) { return f.feasible; });
  result.risk = evaluator_.evaluate(result.trajectory, scene_);
}

PlanResult PlanPipeline::plan(const PlanOptions& options) const {
  options.validate();
  PlanResult result = lattice_route(options.lambda_per_s, options);
  refine(result, options);
  finish(result);
  return result;
}

BudgetResult PlanPipeline::plan_within_budget(const RiskBudget& budget, const PlanOptions& options,
                                              const BudgetSearchOptions& search) const {
  budget.validate();
  options.validate();
  search.validate();
  BudgetResult out;
  auto meets = [&](const PlanResult& p) {
    return budget.met_by(p.lattice.risk_per_mission, p.lattice.duration_s);
  };
  PlanResult best = lattice_route(0.0, options);
  ++out.lattice_runs;
  if (best.status == PlanStatus::planned && !meets(best)) {
    best.status = PlanStatus::over_budget;
    best.message = "even the minimum-risk route (" + format_exact(best.lattice.risk_per_mission) +
                   " fatalities per mission over " + format_exact(best.lattice.duration_s) +
                   " s) exceeds the risk budget";
  }
  if (best.status != PlanStatus::planned) {
    finish(best);
    out.plan = std::move(best);
    return out;
  }
  // Bracket: raise lambda x10 until the route breaks the budget (or stops changing).
  double lo = 0.0;
  double hi = search.first_lambda_per_s > 0.0 ? search.first_lambda_per_s
                                              : std::max(best.lattice.risk_per_mission, 1e-300) /
                                                    std::max(best.lattice.duration_s, 1e-9);
  std::optional<double> breaking;
  for (std::size_t i = 0; i < search.max_bracket_steps; ++i, hi *= 10.0) {
    PlanResult p = lattice_route(hi, options);
    ++out.lattice_runs;
    if (p.status != PlanStatus::planned)
      break;
    if (!meets(p)) {
      breaking = hi;
      break;
    }
    lo = hi;
    best = std::move(p);
  }
  if (breaking) {
    double upper = *breaking;
    for (std::size_t i = 0; i < search.bisections; ++i) {
      const double mid = lo > 0.0 ? std::sqrt(lo * upper) : upper / 10.0;
      PlanResult p = lattice_route(mid, options);
      ++out.lattice_runs;
      if (p.status == PlanStatus::planned && meets(p)) {
        lo = mid;
        if (p.lattice.duration_s <= best.lattice.duration_s)
          best = std::move(p);
      } else {
        upper = mid;
      }
    }
    out.lambda_hi_per_s = upper;
  }
  out.lambda_lo_per_s = lo;
  const Trajectory lattice_path = best.trajectory;
  refine(best, options);
  if (best.refinement && best.refinement->improved &&
      !budget.met_by(best.refinement->final_fatalities_per_mission, best.trajectory.duration_s())) {
    best.trajectory = lattice_path;  // the refined route trades risk past the budget
    RefinementResult& r = *best.refinement;
    r.improved = false;
    r.final_fatalities_per_mission = r.start_fatalities_per_mission;
    r.final_objective = r.start_objective;
    r.reason = "the refined route exceeds the risk budget";
  }
  finish(best);
  out.plan = std::move(best);
  return out;
}

std::vector<ParetoPoint> PlanPipeline::pareto(const std::vector<double>& lambdas_per_s,
                                              const PlanOptions& options) const {
  options.validate();
  std::vector<ParetoPoint> out;
  for (double lambda : lambdas_per_s) {
    require_non_negative(lambda, "Pareto lambda");
    PlanResult p = lattice_route(lambda, options);
    ParetoPoint point;
    point.lambda_per_s = lambda;
    point.status = p.status;
    if (p.status == PlanStatus::planned) {
      point.fatalities_per_mission = p.lattice.risk_per_mission;
      point.exact_fatalities_per_mission =
          evaluator_.evaluate(p.trajectory, scene_).fatalities_per_mission;
      point.duration_s = p.lattice.duration_s;
      point.length_m = p.lattice.length_m;
    }
    out.push_back(point);
  }
  return out;
}

}  // namespace riskplan
