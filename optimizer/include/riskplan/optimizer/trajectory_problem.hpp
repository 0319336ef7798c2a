#pragma once
// The trajectory NLP (issue 6 part 3): refine the parameters (V, hdot, chidot, dt) of every
// primitive of a path, from a fixed start pose, to lower total risk + lambda * time while every
// primitive stays flyable (000 eqs 5-7 margins, feasibility.hpp), the altitude stays within
// limits, the path ends at the goal within its tolerances and keeps clear of no-fly cells and the
// map border.
//
// Form seen by the solvers: minimise f(x) subject to lower <= x <= upper and g(x) >= 0, where x
// are the primitives' parameters divided by fixed scales (so each is of order one) and every
// g_i is a margin divided by its limit or tolerance (also of order one). The objective is the
// surrogate risk (RiskField, Gauss-Legendre quadrature along each primitive with a fixed number
// of nodes) plus lambda * time, divided by its value at the start. The goal is constrained as the
// square inscribed in the position tolerance disc plus linear heading and altitude bands, all at
// 99% of the tolerances, and every flight margin must keep 0.1% of its limit: a point within a
// solver's constraint tolerance (<= 1e-4 scaled) then still passes the exact checks. The track
// samples' clearance constraints enter as one smooth minimum per primitive and kind (by default,
// TrajectoryProblemOptions::smooth_min_clearance), and for SLSQP each two-sided limit as one
// row (one_row_per_band). This single-shooting form, with a dense Jacobian, is what SLSQP
// solves; SparseTrajectoryProblem below is the multiple-shooting form (sparse Jacobian, exact
// Hessian) Ipopt solves.
//
// Derivatives (issue 14 part 1): exact_derivatives() differentiates every function exactly (to
// rounding) by forward-mode automatic differentiation: each primitive's constraints, risk and
// end state are evaluated once with a dual number seeded along its start state (north, east,
// down, heading), its own four variables and the previous primitive's four (roll-rate and
// acceleration limits), through the closed-form kinematics, the feasibility model
// (feasibility_model.hpp), the ISA density and the exact gradients of the bicubic field, the
// clearance and the flight-speed scaling; the chain rule through each primitive's end-state
// Jacobian gives the dense single-shooting derivatives. At a kink (a min or max, a bound clamp)
// it takes the derivative of the branch the value takes. derivatives() keeps the central finite
// differences, the reference they are tested against, with step h = cbrt(eps) max(1, |x|) ~ 6e-6
// in scaled units (one-sided at a bound): the truncation error h^2 f''' / 6 and the rounding
// error eps |f| / h balance there for an order-one function, so they are good to ~1e-10 relative
// where the surrogate is smooth (the C1 bicubic field has second-derivative jumps on cell lines,
// where their error is O(h) instead; the exact derivatives have no such error).

#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "riskplan/optimizer/flight_limits.hpp"
#include "riskplan/optimizer/risk_field.hpp"
#include "riskplan/primitives/feasibility.hpp"
#include "riskplan/primitives/trajectory.hpp"
#include "riskplan/risk/evaluators/evaluator.hpp"

namespace riskplan {

namespace detail {
struct ProblemKernel;
/// One entry of SparseTrajectoryProblem's Jacobian and where its value comes from (internal).
struct SparseEntry {
  std::size_t row = 0;
  std::size_t col = 0;
  std::size_t source = 0;  // row, budget, continuity or identity
  std::size_t index = 0;
  std::size_t dir = 0;
};
}  // namespace detail

/// Where the path must end.
struct TrajectoryGoal {
  Vec3 position_ned_m = Vec3::Zero();
  double position_tolerance_m = 25.0;           ///< horizontal distance [m], > 0
  std::optional<double> heading_tolerance_rad;  ///< absent: any heading; else in (0, pi)
  double heading_rad = 0.0;                     ///< used with heading_tolerance_rad
  double altitude_tolerance_m = 5.0;            ///< [m], > 0

  /// Throws InputError naming the field.
  void validate() const;
};

/// Settings of the NLP.
struct TrajectoryProblemOptions {
  /// Weight of flight time [fatalities per second of flight], >= 0 (0: minimum risk).
  double lambda_per_s = 0.0;
  double min_altitude_m = 0.0;    ///< lowest altitude above the reference point [m]
  double max_altitude_m = 120.0;  ///< highest altitude above the reference point [m]
  /// Smallest distance from every clearance sample to a blocked cell and to the map border [m],
  /// >= 0; 0 takes one cell. Samples are spaced at most 2 x clearance along a primitive of up to
  /// twice its start length, so the track between them cannot enter a blocked cell.
  double clearance_m = 0.0;
  /// Smallest distance from every track sample to the map border [m], >= 0, when above the
  /// footprint's reach (RiskField::scaling); either is relaxed to the start's or the goal's own
  /// distance from the border where that is closer. The sequential correction raises it when
  /// the exact evaluator finds a refined route's footprint off the map (plan_pipeline.cpp).
  double min_border_distance_m = 0.0;
  /// Smallest height above terrain plus obstacles of every track sample [m], >= 0: an NLP
  /// constraint at the clearance samples against the terrain + obstacle heights dilated by one
  /// cell and interpolated C1 (when the scene has either layer), and an exact check of the
  /// result (violations()).
  double terrain_clearance_m = 0.0;
  /// Heights above the terrain every track sample keeps (the mission's altitude_limits) [m],
  /// 0 <= min_agl_m < max_agl_m: NLP rows at the clearance samples against the terrain +
  /// min_agl_m (raised to the highest of each cell's 3 x 3 neighbourhood, with the obstacles'
  /// floor) and the terrain + max_agl_m (lowered to the lowest of the neighbourhood),
  /// interpolated C1, when the scene has a terrain layer and the altitude band above does not
  /// already keep the limit over the whole map; and an exact check of every track sample
  /// (violations(); heights above the reference point without terrain). The defaults hold no
  /// limit.
  double min_agl_m = 0.0;
  double max_agl_m = std::numeric_limits<double>::infinity();
  /// Clearance constraints (blocked cells, the footprint inside the map, terrain) as one row per
  /// primitive and kind, a smooth minimum of its samples that never exceeds the smallest (so
  /// every sample still keeps its clearance; it asks for up to 0.21 cell more than the closest
  /// sample needs): 3 rows per primitive instead of 3 per sample, which makes the dense SLSQP
  /// subproblem many times cheaper (issue 14). false: one row per sample (the form before).
  bool smooth_min_clearance = true;
  /// Each two-sided limit (airspeed above climb and sink rate, the altitude band, bank, roll
  /// rate, acceleration and deceleration) as one row, the smaller of its two margins, instead of
  /// one row per side: the same feasible set with 5 rows fewer per fixed-wing primitive (3 for a
  /// rotorcraft), and where a side binds, that side's slope. The row has a kink where both
  /// sides are slack. For the dense SLSQP subproblem, whose cost grows with its rows (issue 14,
  /// city crossing dla: plan 2.63 s -> 2.22 s, the same route); an interior-point solver's
  /// barrier sees the kink (Ipopt there: exact risk 3.52e-5 against 2.74e-5), so false for it.
  bool one_row_per_band = false;
  /// Trust region, in (0, 1]: each primitive's airspeed, climb rate, turn rate and duration
  /// stay within this share of their bound range of the start's values (1: the bounds alone).
  /// The sequential correction shrinks it when the corrected surrogate misled a solve.
  double trust_fraction = 1.0;
  /// Gauss-Legendre nodes per primitive; 0: one per cell of the start primitive's ground length,
  /// within [4, 24]. Fixed for the whole solve so the objective stays smooth.
  std::size_t quadrature_points = 0;
  /// Flyability limits, all hard (bounds or constraints, never bypassed; issue 11 part 5): the
  /// airspeed band (0: 0.25 x cruise (fixed wing) or 0 (rotorcraft), and 2 x cruise or the
  /// rotorcraft's top speed), min_primitive_s as the lower bound of every duration, the power
  /// reserve, and for a fixed wing the bank limit and the roll-rate limit between consecutive
  /// primitives (bank = atan(V chidot / g); the first primitive rolls from wings level), and the
  /// acceleration limit between consecutive primitives (see FlightLimits for the transition
  /// times). The footprint's reach (RiskField::scaling) must stay inside the map.
  FlightLimits limits;
  double max_turn_rate_radps = 1.0;  ///< bound on |chidot| [rad/s], > 0
  double max_climb_rate_mps = 0.0;   ///< bound on |hdot| [m/s], >= 0; 0: a quarter of cruise
  /// Longest primitive as a multiple of its start duration, > 1.
  double max_duration_factor = 4.0;
  double gravity_mps2 = 9.80665;
  /// Exact-minus-surrogate risk of each primitive at the point the surrogate was last corrected
  /// [fatalities per mission], added to the surrogate (empty: none; else one per primitive). With
  /// it the surrogate equals the exact evaluator at that point and keeps the field's gradients.
  std::vector<double> risk_correction_per_mission;
  /// Factor on each primitive's field risk, applied before risk_correction_per_mission (empty:
  /// 1; else one per primitive, each finite and > 0). The sequential correction scales the field
  /// to the exact risk where the two are of one order, so the surrogate follows the exact risk
  /// in proportion as the route moves (the field's error is mostly one of scale: its kernel and
  /// calibration flight), and adds the difference where they are not.
  std::vector<double> risk_factor_per_primitive;
  /// Risk budget as an NLP constraint on the corrected surrogate risk: per mission, or per
  /// flight hour of the trajectory's duration (at most one set; each > 0).
  std::optional<double> risk_budget_per_mission;
  std::optional<double> risk_budget_per_h;

  /// Throws InputError naming the field.
  void validate() const;
};

/// Objective and constraints at one point.
struct ProblemValues {
  double objective = 0.0;           ///< scaled f
  std::vector<double> constraints;  ///< scaled g, feasible when all >= 0
};

/// Values with derivatives (exact, or central differences).
struct ProblemDerivatives {
  ProblemValues values;
  std::vector<double> objective_gradient;   ///< df/dx, n entries
  std::vector<double> constraint_jacobian;  ///< dg_i/dx_j at [i * n + j], row-major
  std::size_t evaluations = 0;              ///< evaluations of (f, g) it took
};

/// The NLP over a start trajectory. Holds references to the field and scene, which must outlive
/// it. Immutable; const methods are thread-safe.
class TrajectoryProblem {
 public:
  /// Throws InputError for an empty start trajectory, invalid goal or options, a vehicle that
  /// fails validation, or a start primitive outside the variable bounds (the message names it;
  /// an airspeed within 1e-9 relative of the band counts as on it, start_point() clamps it).
  TrajectoryProblem(const RiskField& field, const RiskScene& scene, Trajectory start,
                    const TrajectoryGoal& goal, const TrajectoryProblemOptions& options = {});

  std::size_t variable_count() const { return 4 * start_.size(); }
  std::size_t constraint_count() const { return constraint_names_.size(); }
  /// What constraint i measures, e.g. "primitive 3 power margin", "goal position".
  const std::string& constraint_name(std::size_t i) const { return constraint_names_.at(i); }

  const Trajectory& start() const { return start_; }
  const TrajectoryGoal& goal() const { return goal_; }
  const TrajectoryProblemOptions& options() const { return options_; }
  /// Distance every track sample keeps from the map border [m] (see
  /// TrajectoryProblemOptions::min_border_distance_m).
  double border_distance_kept_m() const { return footprint_reach_m_; }
  const RiskScene& scene() const { return scene_; }

  /// Scaled variables of the start trajectory, clamped into the bounds (a start primitive
  /// shorter than min_primitive_s or outside the airspeed band is moved onto the bound; the
  /// start then breaks constraints the solver must restore).
  std::vector<double> start_point() const;
  /// Scaled bounds (same order as the variables).
  const std::vector<double>& lower_bounds() const { return lower_; }
  const std::vector<double>& upper_bounds() const { return upper_; }

  /// Scaled variables of a trajectory with as many primitives as the start. Throws InputError
  /// for another count.
  std::vector<double> to_variables(const Trajectory& trajectory) const;
  /// The trajectory of scaled variables x (from the start pose). |hdot| above V by at most 1e-5
  /// of the cruise speed (a solver's constraint tolerance) is clipped to V. Throws InputError for
  /// a wrong size, a non-finite value, or primitives that are otherwise invalid.
  Trajectory to_trajectory(const std::vector<double>& x) const;

  /// f and g at x. Where x breaks |hdot| <= V (allowed between the solver's iterates), hdot is
  /// clipped to +-V for the kinematics and the V +- hdot >= 0 constraints report the breach.
  /// Throws InputError for a wrong size or non-finite x.
  ProblemValues evaluate(const std::vector<double>& x) const;
  /// f, g and their central-difference derivatives (see the file comment for the step): the
  /// reference the exact derivatives are tested against, and the backends' derivatives when
  /// NlpOptions::derivatives asks for central differences. Costs 2 n + 1 evaluations.
  ProblemDerivatives derivatives(const std::vector<double>& x) const;
  /// f, g and their exact derivatives (one evaluation; see the file comment): forward-mode
  /// automatic differentiation of each primitive's functions in its start state and variables,
  /// chained through the closed-form kinematics. Same values as evaluate(x), bit for bit.
  /// Throws like evaluate().
  ProblemDerivatives exact_derivatives(const std::vector<double>& x) const;
  /// Surrogate total risk of a trajectory [fatalities per mission]: the field (at the footprint's
  /// centre, scaled for each primitive's airspeed and altitude) integrated along it with this
  /// problem's quadrature, plus the risk corrections. Throws InputError when its primitive count
  /// differs from the start's.
  double surrogate_risk_per_mission(const Trajectory& trajectory) const;
  /// The uncorrected surrogate risk of each primitive [fatalities per mission].
  std::vector<double> surrogate_primitive_risks(const Trajectory& trajectory) const;

  /// Exact checks of a trajectory, each broken rule as one message: every primitive feasible
  /// (check_feasibility) and within the flight limits (flight_limit_violations), altitude within
  /// limits, the end within the goal's tolerances, and every track sample (every quarter cell)
  /// inside the map with the footprint's reach, outside no-fly cells and at least
  /// terrain_clearance_m above terrain plus obstacles. Empty when all hold.
  std::vector<std::string> violations(const Trajectory& trajectory) const;

 private:
  friend struct detail::ProblemKernel;
  Primitive primitive_of(const std::vector<double>& x, std::size_t k) const;
  void add_constraint_names();
  double primitive_risk(const Trajectory& trajectory, std::size_t k) const;
  double vmin_ = 0.0;
  double vmax_ = 0.0;
  std::optional<Grid<double>> floor_m_;    // terrain + obstacles, dilated by one cell
  std::optional<Grid<double>> ceiling_m_;  // terrain + max_agl_m, eroded by one cell
  double footprint_reach_m_ = 0.0;         // distance the track keeps from the map border

  const RiskField& field_;
  const RiskScene& scene_;
  Trajectory start_;
  TrajectoryGoal goal_;
  TrajectoryProblemOptions options_;
  std::vector<double> scale_;  // physical = scaled x scale, per variable
  std::vector<double> lower_;
  std::vector<double> upper_;
  std::vector<std::size_t> nodes_per_primitive_;
  std::vector<std::size_t> clearance_samples_;  // clearance constraints per primitive
  std::vector<std::vector<double>> nodes_;      // Gauss-Legendre nodes on [-1, 1] per primitive
  std::vector<std::vector<double>> weights_;
  double objective_scale_ = 1.0;
  std::vector<std::string> constraint_names_;
};

/// Values with the sparse derivatives of SparseTrajectoryProblem.
struct SparseDerivatives {
  ProblemValues values;
  std::vector<double> objective_gradient;  ///< df/dx, one entry per variable
  /// dg/dx at the entries (jacobian_rows()[e], jacobian_cols()[e]), in that order.
  std::vector<double> jacobian_values;
  std::size_t evaluations = 0;  ///< evaluations of (f, g) it took (1)
};

/// The trajectory NLP in multiple-shooting form (issue 14 part 2), for a sparse solver (Ipopt).
/// In the single-shooting form a change to one primitive moves every later position, so its
/// Jacobian is dense; here the start state of every primitive but the first is a variable too
/// (north, east, down [m] over 20, 20, 2 and the unwrapped heading [rad] over 0.1), so every
/// row of the problem depends only on one primitive's start state and variables (and the
/// previous primitive's for the roll-rate and acceleration limits), and continuity rows
/// state_(k+1) - end_k = 0 (scaled like the states) tie the primitives together.
///
/// Variables: the 4 N scaled primitive variables of TrajectoryProblem (same order and bounds),
/// then 4 (N - 1) state variables (unbounded). Rows: the TrajectoryProblem's rows in its order
/// (>= 0), then the 4 (N - 1) continuity rows (= 0). Where the continuity rows hold, every
/// value equals the TrajectoryProblem's at the primitive variables. Holds a reference to the
/// problem, which must outlive it. Immutable; const methods are thread-safe.
class SparseTrajectoryProblem {
 public:
  explicit SparseTrajectoryProblem(const TrajectoryProblem& problem);

  const TrajectoryProblem& problem() const { return problem_; }
  std::size_t variable_count() const { return lower_.size(); }
  std::size_t constraint_count() const;
  /// Rows [constraint_count() - equality_count(), constraint_count()) are equalities (= 0), the
  /// others inequalities (>= 0).
  std::size_t equality_count() const { return 4 * (problem_.start().size() - 1); }
  /// The problem's start point and the states it flies through (a consistent start: every
  /// continuity row is zero to rounding).
  std::vector<double> start_point() const;
  /// The point of primitive variables x (of the TrajectoryProblem) and the states they fly
  /// through. Throws InputError for a wrong size or non-finite x.
  std::vector<double> point_of(const std::vector<double>& primitive_variables) const;
  /// Bounds (states: -infinity and +infinity).
  const std::vector<double>& lower_bounds() const { return lower_; }
  const std::vector<double>& upper_bounds() const { return upper_; }
  /// The structure of the Jacobian: row and column of each possibly nonzero entry. An entry is
  /// listed when its row's formula depends on the variable at all, whatever its value at a
  /// point.
  const std::vector<std::size_t>& jacobian_rows() const { return rows_; }
  const std::vector<std::size_t>& jacobian_cols() const { return cols_; }
  /// f and g at x. Throws InputError for a wrong size or non-finite x (or as
  /// TrajectoryProblem::evaluate).
  ProblemValues evaluate(const std::vector<double>& x) const;
  /// f, g and their exact derivatives (forward-mode automatic differentiation, as
  /// TrajectoryProblem::exact_derivatives). Throws like evaluate().
  SparseDerivatives derivatives(const std::vector<double>& x) const;
  /// The structure of the Hessian of the Lagrangian, lower triangle (row >= column): every pair
  /// of variables one primitive's functions depend on (its start state, its own and the
  /// previous primitive's variables).
  const std::vector<std::size_t>& hessian_rows() const { return hessian_rows_; }
  const std::vector<std::size_t>& hessian_cols() const { return hessian_cols_; }
  /// objective_factor x (Hessian of f) + sum_i multipliers[i] x (Hessian of g_i) at x, at the
  /// entries of hessian_rows()/hessian_cols(): exact second derivatives by forward-over-forward
  /// automatic differentiation (at a kink or a cell line of the field, those of the branch the
  /// value takes). Throws InputError like evaluate(), for a wrong number of multipliers or
  /// non-finite factors.
  std::vector<double> hessian(const std::vector<double>& x, double objective_factor,
                              const std::vector<double>& multipliers) const;
  /// The primitive variables of x (its first 4 N entries), for TrajectoryProblem::to_trajectory.
  std::vector<double> primitive_variables(const std::vector<double>& x) const;

 private:
  const TrajectoryProblem& problem_;
  std::vector<double> lower_;
  std::vector<double> upper_;
  std::vector<std::size_t> rows_;
  std::vector<std::size_t> cols_;
  std::vector<detail::SparseEntry> structure_;
  std::vector<std::size_t> hessian_rows_;
  std::vector<std::size_t> hessian_cols_;
  std::vector<std::size_t> hessian_table_;  // entry of (primitive, direction, direction)
};

/// The flight limits a fixed wing (bank, roll rate) or any vehicle (min duration, airspeed
/// band [vmin, vmax], acceleration) breaks, one message each (power is checked with the
/// vehicle model by the caller). Empty when all hold. Slack 1e-9 relative for rounding.
std::vector<std::string> flight_limit_violations(const Trajectory& trajectory,
                                                 const FlightLimits& limits, bool fixed_wing,
                                                 double vmin_mps, double vmax_mps,
                                                 double gravity_mps2);

/// Gauss-Legendre nodes on [-1, 1] and their weights (n >= 1), by Newton iteration on P_n to
/// machine precision. Throws InputError for n = 0.
void gauss_legendre(std::size_t n, std::vector<double>& nodes, std::vector<double>& weights);

}  // namespace riskplan
