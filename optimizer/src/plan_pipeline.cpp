#include "riskplan/optimizer/plan_pipeline.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>
#include <stdexcept>

#include "riskplan/core/error.hpp"
#include "riskplan/core/format.hpp"
#include "riskplan/core/parallel.hpp"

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

// The NLP's start must respect min_primitive_s (a hard bound): a primitive shorter than that is
// blended with the ones after it into one primitive of their total duration and time-averaged
// airspeed, climb and turn rate. Heading and altitude change and duration are kept exactly, the
// end position nearly (the blend spreads a turn over its neighbours, which also lowers its bank).
// A time average lies between the values averaged, but its rounding need not: the average of
// equal airspeeds at the top of the band can come out 4e-15 m/s above it, which the NLP refuses
// as a start outside its bounds. Each average is therefore kept within the range of its inputs.
Trajectory blend_short_primitives(const Trajectory& t, double min_s) {
  struct Mean {  // time-weighted mean of one primitive parameter, within the inputs' range
    double sum = 0.0;
    double lo = std::numeric_limits<double>::infinity();
    double hi = -std::numeric_limits<double>::infinity();
    void add(double value, double dt) {
      sum += value * dt;
      lo = std::min(lo, value);
      hi = std::max(hi, value);
    }
    void add(const Mean& other) {
      sum += other.sum;
      lo = std::min(lo, other.lo);
      hi = std::max(hi, other.hi);
    }
    double over(double duration_s) const { return std::clamp(sum / duration_s, lo, hi); }
  };
  struct Blend {
    Mean v, climb, turn;
    double duration_s = 0.0;
    void add(const Primitive& p) {
      v.add(p.airspeed_mps, p.duration_s);
      climb.add(p.climb_rate_mps, p.duration_s);
      turn.add(p.turn_rate_radps, p.duration_s);
      duration_s += p.duration_s;
    }
    void add(const Blend& other) {
      v.add(other.v);
      climb.add(other.climb);
      turn.add(other.turn);
      duration_s += other.duration_s;
    }
    Primitive primitive() const {
      return Primitive{v.over(duration_s), climb.over(duration_s), turn.over(duration_s),
                       duration_s};
    }
  };
  std::vector<Primitive> out;
  std::vector<Blend> blends;  // the blend behind each primitive of `out`
  // A primitive the NLP left on its bound can come out 2e-16 s short of it: it keeps the limit
  // (kLimitRoundingRelative), and blending it would move a legal route (city centre re-planned
  // twice: the blended rest of the old route broke a rule and was refined into a route riskier
  // than flying on).
  Blend acc;
  for (const Primitive& p : t.primitives()) {
    acc.add(p);
    if (acc.duration_s >= min_s * (1.0 - kLimitRoundingRelative)) {
      out.push_back(acc.primitive());
      blends.push_back(acc);
      acc = Blend{};
    }
  }
  if (acc.duration_s > 0.0) {
    if (out.empty()) {
      out.push_back(acc.primitive());
    } else {  // a short tail joins the last primitive
      Blend& last = blends.back();
      last.add(acc);
      out.back() = last.primitive();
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
  problem_.limits.validate();
  require_non_negative(problem_.terrain_clearance_m, "planning terrain_clearance_m");
  scene_.layers.validate();
  // The flight limits of the problem are the library's (one source: PlanningProblem::limits).
  PrimitiveLibraryOptions library_options = problem_.library;
  library_options.limits = problem_.limits;
  library_ = std::make_unique<PrimitiveLibrary>(scene_.vehicle, library_options);
  lattice_ = std::make_unique<Lattice>(*library_, scene_.layers.geometry(),
                                       problem_.start.position_ned_m.head<2>());
  constraints_ = std::make_unique<TrackConstraints>(*lattice_, scene_.layers,
                                                    problem_.terrain_clearance_m, problem_.agl);
  if (risk_map_per_h) {
    cost_ = std::make_unique<MapCostModel>(*lattice_, *risk_map_per_h);
    field_ = std::make_unique<RiskField>(*risk_map_per_h, scene_.layers.no_fly);
  } else {
    StencilCostOptions cost_options;
    cost_options.max_lost_mass_fraction = problem_.limits.max_lost_mass_fraction;
    cost_ = std::make_unique<StencilCostModel>(*lattice_, evaluator_, scene_, cost_options);
    const double altitude = std::max(library_->layer_altitude_m(0), 1.0);
    RiskFieldOptions fo;
    fo.lost_mass_fraction = std::max(problem_.limits.max_lost_mass_fraction, 1e-12);
    field_ = std::make_unique<RiskField>(RiskField::for_linear_evaluator(
        evaluator_, scene_, {altitude, library_->airspeeds_mps().front()}, fo));
  }
}

PlanPipeline::~PlanPipeline() = default;

// The relaxed heuristic's table does not depend on lambda: one for all the searches. It is built
// by the first search, not the constructor, so that a re-plan's repair (PlanOptions::
// repair_first), which needs no lattice, starts without waiting for it (city crossing: 0.085 s
// of the 0.13 s set-up).
std::shared_ptr<const LatticeHeuristic> PlanPipeline::heuristic() const {
  std::call_once(heuristic_once_, [this] {
    if (!cost_->linear_form() ||
        LatticeHeuristic::table_entries(*lattice_) > LatticeHeuristic::kDefaultMaxEntries)
      return;
    const auto t0 = std::chrono::steady_clock::now();
    heuristic_ = std::make_shared<const LatticeHeuristic>(*lattice_, *constraints_, *cost_);
    heuristic_setup_s_ =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  });
  return heuristic_;
}

double PlanPipeline::heuristic_setup_seconds() const {
  (void)heuristic();
  return heuristic_setup_s_;
}

PlanResult PlanPipeline::lattice_route(double lambda_per_s, const PlanOptions& options) const {
  LatticePlannerOptions lo;
  lo.lambda_per_s = lambda_per_s;
  lo.max_expansions = options.max_expansions;
  lo.checkpoint = options.checkpoint;
  const LatticePlanner planner(*lattice_, *constraints_, *cost_, lo, heuristic());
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
  out.surrogate_fatalities_per_mission = out.lattice.risk_per_mission;
  return out;
}

// Budgets bound the exact risk (issue 11 part 2), never the lattice's edge-cost estimate.
bool PlanPipeline::exact_risk_meets(const RiskBudget& budget, const PlanResult& route) const {
  return budget.met_by(evaluator_.evaluate(route.trajectory, scene_).fatalities_per_mission,
                       route.trajectory.duration_s());
}

TrajectoryProblemOptions PlanPipeline::problem_options(double lambda_per_s,
                                                       const PlanOptions& options) const {
  TrajectoryProblemOptions po;
  po.limits = problem_.limits;
  // One airspeed band for the lattice and the NLP: the library resolved the band's open ends
  // ("from the vehicle", 0) with the bank and power reserve in mind; the NLP keeps that band.
  po.limits.min_airspeed_mps = library_->min_airspeed_mps();
  po.limits.max_airspeed_mps = library_->max_airspeed_mps();
  po.max_climb_rate_mps = problem_.library.max_climb_rate_mps;  // the lattice's bound
  po.lambda_per_s = lambda_per_s;
  po.smooth_min_clearance = options.smooth_min_clearance;
  po.min_altitude_m = problem_.min_altitude_m;
  po.max_altitude_m = problem_.max_altitude_m;
  po.terrain_clearance_m = problem_.terrain_clearance_m;
  po.min_agl_m = problem_.agl.min_agl_m;
  po.max_agl_m = problem_.agl.max_agl_m;
  po.gravity_mps2 = problem_.library.gravity_mps2;
  // A lattice track may pass a cell from a no-fly cell: ask for half a cell of clearance.
  po.clearance_m = 0.5 * scene_.layers.geometry().cell_m;
  return po;
}

void PlanPipeline::refine(PlanResult& result, const PlanOptions& options,
                          const std::optional<RiskBudget>& budget, std::size_t max_rounds) const {
  result.surrogate_fatalities_per_mission = result.lattice.risk_per_mission;
  if (options.solver == "none" ||
      (result.status != PlanStatus::planned && result.status != PlanStatus::over_budget))
    return;
  RefinementResult r;
  r.trajectory = result.trajectory;
  TrajectoryProblemOptions po = problem_options(result.lambda_per_s, options);
  if (budget) {
    po.risk_budget_per_mission = budget->per_mission;
    po.risk_budget_per_h = budget->per_h;
  }
  try {
    // The blended start when the exact evaluator can score it (the blend shifts the track by
    // a few metres, which can cross the border of a map the route hugs), else the merged lattice
    // path, whose short primitives start on the bound and must be made flyable by the NLP.
    const Trajectory merged = merge_equal_primitives(result.trajectory);
    Trajectory start = blend_short_primitives(merged, problem_.limits.min_primitive_s);
    try {
      (void)evaluator_.evaluate(start, scene_);
    } catch (const InputError&) {
      start = merged;
    }
    r = refine_rounds(start, po, options, budget, max_rounds);
  } catch (const InputError& e) {
    r.summary.solver = options.solver;
    r.summary.status = "NOT_RUN";
    r.reason = std::string("the NLP could not be set up: ") + e.what();
  }
  if (r.improved) {
    result.trajectory = r.trajectory;
    result.surrogate_fatalities_per_mission = r.surrogate_fatalities_per_mission;
  }
  result.refinement = std::move(r);
  result.lattice_route_refined =
      result.lattice_route_refined || (!result.from_warm_start && result.reference_route.empty());
}

namespace {

// What plan() compares routes by: the exact risk + lambda T of a finished route.
double exact_objective(const PlanResult& r, const PlanOptions& options) {
  return r.risk.fatalities_per_mission + options.lambda_per_s * r.trajectory.duration_s();
}

// A route given to the planner (the warm start, or a reference route named `reference_route`)
// as an unrefined, planned result at the options' weight of time, to be finished and judged.
PlanResult given_route(const Trajectory& route, const PlanOptions& options, bool warm_start,
                       const std::string& reference_route) {
  PlanResult r;
  r.status = PlanStatus::planned;
  r.lambda_per_s = options.lambda_per_s;
  r.trajectory = route;
  r.from_warm_start = warm_start;
  r.reference_route = reference_route;
  return r;
}

// `winner` (a warm start or reference route) becomes the answer in place of `searched`, keeping
// the lattice search's figures; left unrefined, its surrogate is its exact risk.
void take_place_of(PlanResult& searched, PlanResult&& winner) {
  if (!(winner.refinement && winner.refinement->improved))  // no surrogate was minimised
    winner.surrogate_fatalities_per_mission = winner.risk.fatalities_per_mission;
  winner.lattice = std::move(searched.lattice);
  winner.lattice_route_refined = searched.lattice_route_refined;
  searched = std::move(winner);
}

// The corrections that make the field equal the exact risk of each primitive at the current
// route: a factor exact / field where the two are within kMaxRatio of each other (the field's
// error is mostly one of scale, so the factor keeps the surrogate right in proportion as the
// primitive moves: on the examples it took the POF surrogate's error at the refined route from
// 7% to under 1%),
// else the difference (a field near zero where the exact risk is not, or the reverse).
void correct_field(const std::vector<double>& field_risks, const RiskResult& exact,
                   TrajectoryProblemOptions& po) {
  constexpr double kMaxRatio = 4.0;
  for (std::size_t k = 0; k < field_risks.size(); ++k) {
    const double e = exact.primitives.at(k).fatalities_per_mission;
    const double f = field_risks[k];
    const bool scale = f > 0.0 && e > 0.0 && e / f <= kMaxRatio && f / e <= kMaxRatio;
    po.risk_factor_per_primitive.push_back(scale ? e / f : 1.0);
    po.risk_correction_per_mission.push_back(scale ? 0.0 : e - f);
  }
}

}  // namespace

// Sequential correction (issue 11 part 1): each round corrects the field to the exact risk of
// every primitive of the current route (correct_field), so that the surrogate equals the exact
// risk there and keeps the field's gradients, and solves from that route; a round's answer is
// kept only when refine_trajectory accepts it (exact risk + lambda T no worse, exact checks pass)
// and the exact risk meets the budget (a breach tightens the NLP's budget by the overshoot and
// tries again). An answer that breaks an exact check (the NLP samples its clearance more
// sparsely than the check looks, so it can clip a no-fly corner) is retried with the clearance
// doubled, at most kMaxWidenings times, and one whose footprint the exact evaluator finds off
// the map beyond the lattice's tolerance (the field's reach is calibrated at the slowest
// airspeed: city centre, a turn 54 m from the border at 29 m/s lost 11.5% of a primitive's
// exposure, risk the evaluator does not count) with the border distance doubled instead; one
// that the exact risk finds worse (the surrogate,
// corrected at the round's start, misled the solver far from it) is retried with the trust
// region halved, down to kMinTrust. Stops when the corrected surrogate is within 1% of the
// exact risk at a round's answer, when a round is rejected otherwise, or after max_rounds; and
// (issue 14) when an accepted round lowered the exact objective by less than kWorthAnotherRound,
// or a round is rejected after one was accepted: on the city crossing every round after those
// was rejected, at the full iteration limit each, through the three trust-region halvings (a
// budget run at 3e-5 spent 300 of its 677 iterations so, a re-plan 400 of 600). The trust
// region is halved only to find a first improvement on a route the surrogate misleads.
RefinementResult PlanPipeline::refine_rounds(const Trajectory& start, TrajectoryProblemOptions po,
                                             const PlanOptions& options,
                                             const std::optional<RiskBudget>& budget,
                                             std::size_t max_rounds) const {
  constexpr std::size_t kMaxWidenings = 2;
  constexpr double kMinTrust = 0.125;
  constexpr double kCloseEnough = 0.01;
  // Twice the surrogate's error that kCloseEnough accepts: a round gaining less has reached
  // what the corrected surrogate can tell apart.
  constexpr double kWorthAnotherRound = 0.02;
  std::size_t widenings = 0;
  const std::optional<double> off_map_allowed = off_map_share_allowed(start);
  const auto solver = make_nlp_solver(options.solver);
  po.one_row_per_band = solver->wants_one_row_per_band();
  RefinementResult out;
  Trajectory current = start;
  double tighten = 1.0;
  for (std::size_t round = 0; round < max_rounds; ++round) {
    if (options.checkpoint)
      options.checkpoint();
    po.risk_correction_per_mission.clear();
    po.risk_factor_per_primitive.clear();
    const TrajectoryProblem plain(*field_, scene_, current, problem_.goal, po);
    const RiskResult exact = evaluator_.evaluate(current, scene_);
    correct_field(plain.surrogate_primitive_risks(current), exact, po);
    if (budget && budget->per_mission)
      po.risk_budget_per_mission = *budget->per_mission * tighten;
    if (budget && budget->per_h)
      po.risk_budget_per_h = *budget->per_h * tighten;
    const TrajectoryProblem problem(*field_, scene_, current, problem_.goal, po);
    RefinementResult r = refine_trajectory(problem, *solver, evaluator_, options.nlp);
    // A time limit or the caller's stop: no retry, no further round.
    const bool ended_early = r.summary.status == "time_limit" || r.summary.status == "stopped";
    if (r.improved && off_map_allowed && off_map_share(r.trajectory) > *off_map_allowed) {
      r.improved = false;
      r.broke_constraints = true;
      r.reason = "the exact evaluator finds more than " + format_exact(*off_map_allowed) +
                 " of a refined primitive's impact mass off the map";
      po.min_border_distance_m = 2.0 * problem.border_distance_kept_m();
    }
    const bool within_budget =
        !budget || budget->met_by(r.final_fatalities_per_mission, r.trajectory.duration_s());
    RefinementRound logged;
    logged.iterations = r.summary.iterations;
    logged.status = r.summary.status;
    logged.accepted = r.improved && within_budget;
    logged.start_objective = r.start_objective;
    logged.final_objective = logged.accepted ? r.final_objective : r.start_objective;
    logged.start_violations = r.start_violations.size();
    logged.trust_fraction = po.trust_fraction;
    logged.clearance_m = po.clearance_m;
    if (round == 0) {
      out = r;
      out.improved = false;
      out.trajectory = current;
      out.surrogate_fatalities_per_mission = exact.fatalities_per_mission;
      out.field_fatalities_per_mission = plain.surrogate_risk_per_mission(current);
    } else {
      out.summary.iterations += r.summary.iterations;
      out.summary.evaluations += r.summary.evaluations;
      out.summary.seconds += r.summary.seconds;
      out.summary.status = r.summary.status;
      out.summary.converged = r.summary.converged;
    }
    out.rounds = round + 1;
    out.round_log.push_back(logged);
    if (ended_early)
      out.summary.status = r.summary.status;
    if (r.improved && !within_budget) {
      const double limit = budget->per_mission
                               ? *budget->per_mission
                               : *budget->per_h * r.trajectory.duration_s() / 3600.0;
      tighten *= 0.99 * limit / r.final_fatalities_per_mission;
      out.reason = "a refined route broke the risk budget by the exact evaluator (" +
                   format_exact(r.final_fatalities_per_mission) +
                   "); retried with the NLP's budget " + "tightened";
      if (ended_early)
        break;
      continue;
    }
    if (!r.improved && r.broke_constraints && widenings < kMaxWidenings && !ended_early) {
      ++widenings;
      const bool off_map = po.min_border_distance_m > problem.options().min_border_distance_m;
      if (!off_map)
        po.clearance_m *= 2.0;
      if (!out.improved) {
        out.reason = r.reason + " (retried " +
                     (off_map ? format_exact(po.min_border_distance_m) + " m from the map border"
                              : "with " + format_exact(po.clearance_m) + " m clearance") +
                     ")";
      }
      continue;
    }
    if (!r.improved && !out.improved && !r.broke_constraints && po.trust_fraction > kMinTrust &&
        !ended_early && r.summary.status != "EVALUATION_ERROR") {
      po.trust_fraction *= 0.5;
      out.reason =
          r.reason + " (retried with trust region " + format_exact(po.trust_fraction) + ")";
      continue;
    }
    if (!r.improved) {
      if (!out.improved)
        out.reason = r.reason;
      break;
    }
    out.improved = true;
    out.reason.clear();
    out.trajectory = r.trajectory;
    out.final_fatalities_per_mission = r.final_fatalities_per_mission;
    out.final_objective = r.final_objective;
    out.surrogate_fatalities_per_mission = problem.surrogate_risk_per_mission(r.trajectory);
    po.risk_correction_per_mission.clear();
    po.risk_factor_per_primitive.clear();
    out.field_fatalities_per_mission =
        TrajectoryProblem(*field_, scene_, r.trajectory, problem_.goal, po)
            .surrogate_risk_per_mission(r.trajectory);
    current = r.trajectory;
    if (r.start_violations.empty() &&
        r.final_objective > (1.0 - kWorthAnotherRound) * r.start_objective)
      break;
    const double error =
        std::abs(out.surrogate_fatalities_per_mission - out.final_fatalities_per_mission) /
        std::max(out.final_fatalities_per_mission, 1e-300);
    if (error < kCloseEnough || ended_early)
      break;
  }
  return out;
}

PlanPipeline::OffMapShare PlanPipeline::worst_off_map_share(const Trajectory& route) const {
  const RiskScene judged{scene_.layers,
                         scene_.vehicle,
                         scene_.wind,
                         off_map_tolerance_rates(evaluator_, scene_.failure_rates),
                         scene_.reference_alt_msl_m,
                         scene_.seed};
  OffMapShare worst;
  const RiskResult r = evaluator_.evaluate(route, judged);
  for (std::size_t k = 0; k < r.primitives.size(); ++k) {
    if (r.primitives[k].lost_mass > worst.share) {
      worst.share = r.primitives[k].lost_mass;
      worst.primitive = k;
    }
  }
  return worst;
}

double PlanPipeline::off_map_share(const Trajectory& route) const {
  return worst_off_map_share(route).share;
}

double PlanPipeline::off_map_limit() const {
  return problem_.limits.max_lost_mass_fraction + kOffMapRounding;
}

std::optional<double> PlanPipeline::off_map_share_allowed(const Trajectory& start) const {
  const double limit = off_map_limit();
  if (off_map_share(start) > limit)
    return std::nullopt;
  return limit;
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

std::string_view started_from(const PlanResult& result) {
  if (!result.reference_route.empty())
    return "reference_route";
  return result.from_warm_start ? "warm_start" : "lattice";
}

PlanResult PlanPipeline::plan(const PlanOptions& options) const {
  options.validate();
  PlanResult result;
  if (options.warm_start && options.solver != "none") {
    result = plan_from_warm_start(options);
  } else {
    result = lattice_route(options.lambda_per_s, options);
    refine(result, options);
    finish(result);
  }
  keep_reference_route_if_better(result, options);
  return result;
}

std::vector<std::string> PlanPipeline::exact_check_failures(const Trajectory& route,
                                                            const PlanOptions& options) const {
  if (route.empty())
    return {"the route has no primitive"};
  std::vector<std::string> out;
  try {
    const TrajectoryProblem problem(*field_, scene_, route, problem_.goal,
                                    problem_options(options.lambda_per_s, options));
    out = problem.violations(route);
  } catch (const InputError& e) {
    // Outside the NLP's bounds: a primitive shorter or faster than the limits.
    out.push_back(std::string("outside the planner's variable bounds: ") + e.what());
  }
  try {
    const OffMapShare lost = worst_off_map_share(route);
    if (lost.share > off_map_limit()) {
      out.push_back("primitive " + std::to_string(lost.primitive) + " loses " +
                    format_exact(100.0 * lost.share) +
                    "% of its impact probability off the map, above max_lost_mass_fraction " +
                    format_exact(problem_.limits.max_lost_mass_fraction) +
                    " (risk off the map is not counted)");
    }
  } catch (const InputError& e) {
    out.push_back(std::string("the exact evaluator cannot score it: ") + e.what());
  }
  return out;
}

bool PlanPipeline::passes_exact_checks(const PlanResult& route, const PlanOptions& options) const {
  return route.feasible && exact_check_failures(route.trajectory, options).empty();
}

// A reference route costs one exact evaluation (and the checks when it would win); the NLP runs
// only for the one that wins, from a start that passes every check, so its answer is no worse.
void PlanPipeline::keep_reference_route_if_better(PlanResult& result,
                                                  const PlanOptions& options) const {
  const auto objective = [&](const PlanResult& r) { return exact_objective(r, options); };
  std::optional<PlanResult> best;
  for (const ReferenceRoute& route : options.reference_routes) {
    PlanResult candidate = given_route(route.trajectory, options, false, route.name);
    try {
      finish(candidate);
    } catch (const InputError&) {
      continue;  // the evaluator cannot score it (off the map)
    }
    const bool beats =
        best ? objective(candidate) < objective(*best)
             : result.status != PlanStatus::planned || objective(candidate) < objective(result);
    if (beats && passes_exact_checks(candidate, options))
      best = std::move(candidate);
  }
  if (!best)
    return;
  refine(*best, options);
  finish(*best);
  take_place_of(result, std::move(*best));
}

// Each solve writes only its own result, so the side-by-side runs give the answer of one thread;
// which answer is kept depends only on their exact objectives.
PlanResult PlanPipeline::plan_from_warm_start(const PlanOptions& options) const {
  PlanResult result;  // the lattice route
  PlanResult warm = given_route(*options.warm_start, options, true, "");
  const auto refine_lattice_route = [&] {
    refine(result, options);
    finish(result);
  };
  bool unrefined_legal = false;
  const auto repair = [&] {
    refine(warm, options);
    finish(warm);
    // A refinement that found nothing better leaves the warm start itself (flying on), still
    // the answer when it passes the checks a refined route must; refining it again as a
    // reference route would repeat the same solve.
    unrefined_legal =
        !(warm.refinement && warm.refinement->improved) && passes_exact_checks(warm, options);
  };
  const auto objective = [&](const PlanResult& r) { return exact_objective(r, options); };
  // Only a refined warm start passed the exact checks (no-fly, clearance, goal, limits).
  const auto warm_legal = [&] {
    return (warm.refinement && warm.refinement->improved && warm.feasible) || unrefined_legal;
  };
  const auto warm_wins = [&] { return warm_legal() && objective(warm) < objective(result); };
  if (options.repair_first) {
    parallel_for(2, options.threads, [&](std::size_t i) {
      if (i == 1) {
        repair();
        return;
      }
      result = lattice_route(options.lambda_per_s, options);
      finish(result);
    });
    if (result.status == PlanStatus::planned && !warm_wins())
      refine_lattice_route();
  } else {
    // The repair needs no lattice: it starts beside the search, not after it (city crossing
    // re-plan: the search is 0.2 s of the 0.74 s wall on 2 threads).
    parallel_for(2, options.threads, [&](std::size_t i) {
      if (i == 1) {
        repair();
        return;
      }
      result = lattice_route(options.lambda_per_s, options);
      if (result.status == PlanStatus::planned)
        refine_lattice_route();
    });
  }
  // The lattice can miss where the old route, bent by the NLP, still gets through (its way
  // closed by a new no-fly zone, or its expansion limit): a legal repair is then the route.
  if (result.status == PlanStatus::planned ? warm_wins() : warm_legal())
    take_place_of(result, std::move(warm));
  return result;
}

namespace {

// Whether a finished route's exact risk (finish() set it) meets the budget.
bool meets_budget(const RiskBudget& budget, const PlanResult& route) {
  return budget.met_by(route.risk.fatalities_per_mission, route.trajectory.duration_s());
}

// Keeps in `lowest` the finished, planned route of lowest exact risk seen (for the over-budget
// report).
void keep_lowest(std::optional<PlanResult>& lowest, const PlanResult& route) {
  if (route.status == PlanStatus::planned &&
      (!lowest || route.risk.fatalities_per_mission < lowest->risk.fatalities_per_mission))
    lowest = route;
}

// The budget per mission for a route of `duration_s` [fatalities per mission].
double budget_per_mission(const RiskBudget& budget, double duration_s) {
  return budget.per_mission ? *budget.per_mission : *budget.per_h * duration_s / 3600.0;
}

// The weight of time the budget's NLP solves take, as a multiple of the budget's share of one
// second of the route: at 1 the time term only equals the risk, so the refined route stayed up to
// 10% under the budget with time left to gain (city crossing, 3e-5); at 3 time dominates until
// the budget constraint holds the NLP. Measured on the examples (2026-12-24; the budgets of
// issue 14's closing note): every route that met its budget got as fast or faster.
constexpr double kBudgetTimeWeight = 3.0;

}  // namespace

// A second of flight is worth the budget's share of one second of the minimum-risk route: the
// lattice route at that weight flies faster (fewer primitives, so a faster NLP) than the
// minimum-risk one, and the NLP's risk reduction (a third on the city crossing) often brings it
// under the budget. The NLP first trades time at kBudgetTimeWeight times that weight with the
// budget as a constraint. The lattice route breaks the budget, so that solve starts infeasible,
// and SLSQP can wander off the goal before it finds the budget (city crossing, 2.8e-5: four
// rounds, none accepted). The second try refines the route at that weight without the budget,
// as `plan` would, and when its exact risk meets the budget spends the slack on time from there
// (feasible start). Before it, the city crossing at 2.8e-5 fell back on the minimum-risk route:
// 225 s of flight and 27 s of planning, against 176 s and 8 s. Kept only when the exact risk
// meets the budget.
std::optional<PlanResult> PlanPipeline::route_at_budget_time_value(
    const RiskBudget& budget, const PlanResult& slowest, const PlanOptions& options,
    BudgetResult& out, std::optional<PlanResult>& lowest, bool beside_bracket) const {
  const double duration = std::max(slowest.trajectory.duration_s(), 1e-9);
  const double lambda = budget_per_mission(budget, duration) / duration;
  PlanResult route = lattice_route(lambda, options);
  ++out.lattice_runs;
  if (route.status != PlanStatus::planned)
    return std::nullopt;
  const auto meets = [&](const PlanResult& r) {
    return r.status == PlanStatus::planned && meets_budget(budget, r);
  };
  // The first try trades time against the budget as a constraint; the second (`plan` at the
  // budget's weight, no budget) runs only when the first misses. With threads to spare the
  // second starts beside the first and is stopped (NlpOptions::stop_requested) once the first
  // meets the budget: its answer is then never used, and when the first misses it has run to
  // its end untouched, so the result is the same for any thread count.
  PlanOptions first_options = options;
  first_options.lambda_per_s = kBudgetTimeWeight * lambda;
  PlanResult first = route;
  first.lambda_per_s = first_options.lambda_per_s;
  const auto first_try = [&] {
    refine(first, first_options, budget, beside_bracket ? kBesideBracketRounds : kMaxRefineRounds);
    finish(first);
  };
  PlanOptions second_options = options;
  second_options.lambda_per_s = lambda;
  PlanResult second = route;
  const auto second_try = [&] {
    refine(second, second_options);
    finish(second);
  };
  if (beside_bracket || resolve_threads(options.threads) < 2) {
    first_try();
    if (!meets(first) && !beside_bracket)
      second_try();
  } else {
    std::atomic<bool> second_unneeded{false};  // the first met the budget, or threw
    second_options.nlp.stop_requested = [&second_unneeded] { return second_unneeded.load(); };
    parallel_for(2, options.threads, [&](std::size_t i) {
      if (i == 1) {
        second_try();
        return;
      }
      try {
        first_try();
      } catch (...) {
        second_unneeded = true;
        throw;
      }
      second_unneeded = meets(first);
    });
  }
  if (meets(first))
    return first;
  keep_lowest(lowest, first);
  if (beside_bracket)
    return std::nullopt;
  return traded_if_within(budget, std::move(second), options, lowest);
}

// Before the minimum-risk refinements of the slow minimum-risk lattice route (65 primitives on
// the city crossing, 12 s): `plan` with the same options, so that a budget search never reports
// over budget where `plan` finds a route within it (city crossing at 2.7e-5: `plan` gives 2.693e-5
// over 178 s; the search reported over budget with 2.745e-5 after 15 s). At lambda 0 that is
// min_risk_under_budget's unconstrained refinement, left to it. The route trades its slack for
// time; one that breaks the budget goes to `lowest`.
std::optional<PlanResult> PlanPipeline::route_as_plan(const RiskBudget& budget,
                                                      const PlanOptions& options, BudgetResult& out,
                                                      std::optional<PlanResult>& lowest) const {
  if (!(options.lambda_per_s > 0.0))
    return std::nullopt;
  ++out.lattice_runs;
  return traded_if_within(budget, plan(options), options, lowest);
}

std::optional<PlanResult> PlanPipeline::traded_if_within(const RiskBudget& budget, PlanResult route,
                                                         const PlanOptions& options,
                                                         std::optional<PlanResult>& lowest) const {
  if (route.status != PlanStatus::planned || !meets_budget(budget, route)) {
    keep_lowest(lowest, route);
    return std::nullopt;
  }
  spend_slack_on_time(budget, route, options);
  return route;
}

// The minimum risk the NLP finds from `start` (the minimum-risk lattice route), with the budget
// as a constraint; when that finds nothing within the budget, the unconstrained minimum-risk
// refinement may still (it starts without the budget's pull), and otherwise gives the lowest
// exact risk to report. With threads to spare the second is solved alongside the first.
PlanResult PlanPipeline::min_risk_under_budget(const RiskBudget& budget, const PlanResult& start,
                                               const PlanOptions& options) const {
  PlanOptions min_risk = options;
  min_risk.lambda_per_s = 0.0;
  PlanResult best = start;
  std::optional<PlanResult> unconstrained;
  const bool alongside = options.solver != "none" && resolve_threads(options.threads) > 1;
  if (alongside)
    unconstrained = start;
  parallel_for(alongside ? 2 : 1, options.threads, [&](std::size_t i) {
    PlanResult& r = i == 0 ? best : *unconstrained;
    refine(r, min_risk, i == 0 ? std::optional<RiskBudget>(budget) : std::nullopt);
    finish(r);
  });
  if (meets_budget(budget, best) || options.solver == "none")
    return best;
  if (!unconstrained) {
    unconstrained = start;
    refine(*unconstrained, min_risk);
    finish(*unconstrained);
  }
  return unconstrained->risk.fatalities_per_mission < best.risk.fatalities_per_mission
             ? std::move(*unconstrained)
             : best;
}

// Within the budget with risk to spare: trade it for time (the budget asks for the fastest route
// under it). The time weight makes a second of flight cost the budget's share of one second of
// this route, so time dominates until the budget constraint holds the NLP. One solve (the route
// is already refined); kept only when the exact risk stays within the budget and it is faster.
void PlanPipeline::spend_slack_on_time(const RiskBudget& budget, PlanResult& best,
                                       const PlanOptions& options) const {
  const double duration = std::max(best.trajectory.duration_s(), 1e-9);
  PlanOptions fast = options;
  fast.lambda_per_s = kBudgetTimeWeight * budget_per_mission(budget, duration) / duration;
  PlanResult faster = best;
  faster.lambda_per_s = fast.lambda_per_s;
  refine(faster, fast, budget, 1);
  finish(faster);
  if (faster.status == PlanStatus::planned && meets_budget(budget, faster) &&
      faster.trajectory.duration_s() < best.trajectory.duration_s())
    best = std::move(faster);
}

BudgetResult PlanPipeline::plan_within_budget(const RiskBudget& budget, const PlanOptions& options,
                                              const BudgetSearchOptions& search) const {
  budget.validate();
  options.validate();
  search.validate();
  BudgetResult out = search_within_budget(budget, options, search);
  keep_known_routes_within_budget(budget, options, out);
  return out;
}

// A re-plan under a budget is never worse than flying on: the budget search plans from new
// lattice routes only, and on the coastal town re-planned at 5, 15 and 25 s it found none
// (start_blocked, no_path) or none within the budget, though the rest of the old route met it.
// The same holds for the mission's routes from its start (a mission saved by a re-plan starts at
// its state, where the lattice found no route; `plan` of it under the budget failed). Each such
// route that passes the exact checks and meets the budget trades its slack for time
// (spend_slack_on_time); the fastest is the answer when the search found no route within the
// budget or a slower one (the budget asks for the fastest route under it).
void PlanPipeline::keep_known_routes_within_budget(const RiskBudget& budget,
                                                   const PlanOptions& options,
                                                   BudgetResult& out) const {
  std::vector<PlanResult> known;
  if (options.warm_start)
    known.push_back(given_route(*options.warm_start, options, true, ""));
  // A re-plan's mission holds the rest of the old route, the warm start, as a route from its
  // start too: one slack-trading solve of it is enough.
  const auto is_warm_start = [&](const Trajectory& t) {
    return options.warm_start && t.start() == options.warm_start->start() &&
           t.primitives() == options.warm_start->primitives();
  };
  for (const ReferenceRoute& route : options.reference_routes) {
    if (!is_warm_start(route.trajectory))
      known.push_back(given_route(route.trajectory, options, false, route.name));
  }
  for (PlanResult& route : known) {
    try {
      finish(route);
    } catch (const InputError&) {
      continue;  // the evaluator cannot score it (off the map)
    }
    if (!meets_budget(budget, route) || !passes_exact_checks(route, options))
      continue;
    if (options.solver != "none")
      spend_slack_on_time(budget, route, options);
    const bool found = out.plan.status == PlanStatus::planned && meets_budget(budget, out.plan);
    if (found && route.trajectory.duration_s() >= out.plan.trajectory.duration_s())
      continue;
    take_place_of(out.plan, std::move(route));
  }
}

BudgetResult PlanPipeline::search_within_budget(const RiskBudget& budget,
                                                const PlanOptions& options,
                                                const BudgetSearchOptions& search) const {
  BudgetResult out;
  PlanResult best = lattice_route(0.0, options);
  ++out.lattice_runs;
  if (best.status == PlanStatus::planned && !exact_risk_meets(budget, best)) {
    // The minimum-risk lattice route breaks the budget: only the NLP can lower the risk enough.
    std::optional<PlanResult> quick;
    std::optional<PlanResult> lowest;  // of the routes that broke the budget
    if (options.solver != "none") {
      quick = route_at_budget_time_value(budget, best, options, out, lowest, false);
      if (!quick)
        quick = route_as_plan(budget, options, out, lowest);
    }
    if (quick) {  // it has traded its slack for time
      best = std::move(*quick);
    } else {
      best = min_risk_under_budget(budget, best, options);
      if (meets_budget(budget, best) && options.solver != "none")
        spend_slack_on_time(budget, best, options);
    }
    if (!meets_budget(budget, best)) {
      // The quick tries can find a lower risk than the minimum-risk refinements (city crossing,
      // 2e-5: 2.733e-5 over 180 s against 2.745e-5 over 240 s): report the lowest of all.
      keep_lowest(lowest, best);
      if (lowest)
        best = std::move(*lowest);
      best.status = PlanStatus::over_budget;
      best.message = "the lowest exact risk found (" +
                     format_exact(best.risk.fatalities_per_mission) + " fatalities per mission, " +
                     format_exact(best.risk.fatalities_per_flight_hour) +
                     " per flight hour, over " + format_exact(best.trajectory.duration_s()) +
                     " s) exceeds the risk budget";
    }
    out.plan = std::move(best);
    return out;
  }
  if (best.status != PlanStatus::planned) {
    finish(best);
    out.plan = std::move(best);
    return out;
  }
  // The bracket's route and, with a solver, the quick route beside it (threads allowing): the
  // bracket's NLP starts from the lattice route its bisection picked and can stop at a local
  // optimum that a tighter budget's search passes (city crossing, per flight hour: 6e-4 gave a
  // 226 s route, 5.6e-4 a 190 s one; the quick route flies 173 s at 6e-4). Both are always
  // solved, so the result does not depend on the thread count.
  const bool with_quick = options.solver != "none";
  BudgetResult quick_runs;
  std::optional<PlanResult> quick;
  std::optional<PlanResult> unused;  // the lowest-risk route matters only over the budget
  parallel_for(with_quick ? 2 : 1, options.threads, [&](std::size_t i) {
    if (i == 0)
      bracketed_route(budget, best, options, search, out);
    else
      quick = route_at_budget_time_value(budget, best, options, quick_runs, unused, true);
  });
  out.lattice_runs += quick_runs.lattice_runs;
  if (quick && quick->trajectory.duration_s() < out.plan.trajectory.duration_s())
    out.plan = std::move(*quick);
  return out;
}

// Bracket: raise lambda x10 until the route breaks the budget (or stops changing), then bisect
// log lambda over lattice routes judged by their exact risk; the NLP refines the fastest that
// met the budget. `best` is the minimum-risk lattice route, within the budget.
void PlanPipeline::bracketed_route(const RiskBudget& budget, PlanResult best,
                                   const PlanOptions& options, const BudgetSearchOptions& search,
                                   BudgetResult& out) const {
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
    if (!exact_risk_meets(budget, p)) {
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
      if (p.status == PlanStatus::planned && exact_risk_meets(budget, p)) {
        lo = mid;
        if (p.trajectory.duration_s() <= best.trajectory.duration_s())
          best = std::move(p);
      } else {
        upper = mid;
      }
    }
    out.lambda_hi_per_s = upper;
  }
  out.lambda_lo_per_s = lo;
  // The NLP then trades the risk left under the budget for time: its weight of time is the
  // smallest lambda whose lattice route broke the budget (when one did), so it flies faster than
  // the lattice's lambda would until the budget constraint holds it; refine_rounds keeps only
  // answers the exact risk confirms within the budget.
  PlanOptions at_lambda = options;
  at_lambda.lambda_per_s = out.lambda_hi_per_s.value_or(best.lambda_per_s);
  best.lambda_per_s = at_lambda.lambda_per_s;
  refine(best, at_lambda, budget);
  finish(best);
  if (!meets_budget(budget, best))
    throw std::logic_error("plan_within_budget: a route above the budget survived");
  out.plan = std::move(best);
}

std::vector<ParetoPoint> PlanPipeline::pareto(const std::vector<double>& lambdas_per_s,
                                              const PlanOptions& options) const {
  options.validate();
  for (double lambda : lambdas_per_s)
    require_non_negative(lambda, "Pareto lambda");
  std::vector<ParetoPoint> out(lambdas_per_s.size());
  // One lattice search per point, each into its own slot: the same front for any thread count.
  parallel_for(lambdas_per_s.size(), options.threads, [&](std::size_t i) {
    const PlanResult p = lattice_route(lambdas_per_s[i], options);
    ParetoPoint& point = out[i];
    point.lambda_per_s = lambdas_per_s[i];
    point.status = p.status;
    if (p.status == PlanStatus::planned) {
      point.fatalities_per_mission = p.lattice.risk_per_mission;
      point.exact_fatalities_per_mission =
          evaluator_.evaluate(p.trajectory, scene_).fatalities_per_mission;
      point.duration_s = p.lattice.duration_s;
      point.length_m = p.lattice.length_m;
    }
  });
  return out;
}

}  // namespace riskplan
