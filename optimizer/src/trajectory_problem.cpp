#include "riskplan/optimizer/trajectory_problem.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <map>

#include <optional>
#include <type_traits>
#include <utility>

#include "dual.hpp"
#include "riskplan/core/atmosphere.hpp"
#include "riskplan/core/error.hpp"
#include "riskplan/core/format.hpp"
#include "riskplan/primitives/feasibility_model.hpp"

namespace riskplan {
namespace {

constexpr double kSecondsPerHour = 3600.0;
// Share of each goal tolerance and altitude band the NLP may use, and the smallest share of each
// flight limit a margin must keep: with these, a point whose scaled constraints are within
// kNearlyFeasible of zero still passes the exact checks of violations().
constexpr double kGoalShare = 0.99;
constexpr double kLimitInset = 1e-3;
// Length of the smooth minimum over a primitive's clearance samples [cells]: it keeps at most
// log(64) x 0.05 = 0.21 cell more than the closest sample needs (when all 64 are equally close),
// and ~0.05 log(3) = 0.055 cell where a few samples are closest.
constexpr double kSmoothMinCells = 0.05;

double heading_error_rad(double a, double b) {
  return std::abs(wrap_pi(a - b));
}

// Each cell set to the highest (raise) or lowest of its 3 x 3 neighbourhood.
Grid<double> neighbourhood_extreme(const Grid<double>& in, bool raise) {
  const GridGeometry& g = in.geometry();
  Grid<double> out = in;
  for (std::size_t r = 0; r < g.rows; ++r) {
    for (std::size_t c = 0; c < g.cols; ++c) {
      double m = in(r, c);
      for (std::size_t rr = r > 0 ? r - 1 : 0; rr <= std::min(r + 1, g.rows - 1); ++rr)
        for (std::size_t cc = c > 0 ? c - 1 : 0; cc <= std::min(c + 1, g.cols - 1); ++cc)
          m = raise ? std::max(m, in(rr, cc)) : std::min(m, in(rr, cc));
      out(r, c) = m;
    }
  }
  return out;
}

// The floor the terrain rows keep terrain_clearance_m above: per cell the higher of terrain +
// obstacle and terrain + min_agl_m - terrain_clearance_m (so that the row asks for both), raised
// to the highest of its 3 x 3 neighbourhood, so that the C1 interpolation between centres stays
// at or above the true floor of the cell a point is in (the exact check of violations() backs
// it up); none without terrain or obstacles.
std::optional<Grid<double>> dilated_floor(const Layers& layers, double min_agl_above_clearance_m) {
  if (!layers.terrain_height_m && !layers.obstacle_height_m)
    return std::nullopt;
  Grid<double> top(layers.geometry(), 0.0);
  for (std::size_t i = 0; i < top.size(); ++i) {
    const double terrain = layers.terrain_height_m ? layers.terrain_height_m->values()[i] : 0.0;
    const double obstacle = layers.obstacle_height_m ? layers.obstacle_height_m->values()[i] : 0.0;
    top.values()[i] = std::max(terrain + obstacle, terrain + min_agl_above_clearance_m);
  }
  return neighbourhood_extreme(top, true);
}

// Terrain + max_agl_m per cell, lowered to the lowest of its 3 x 3 neighbourhood (the ceiling's
// counterpart of dilated_floor); none without a terrain layer or a finite max_agl_m.
std::optional<Grid<double>> eroded_ceiling(const Layers& layers, double max_agl_m) {
  if (!layers.terrain_height_m || !std::isfinite(max_agl_m))
    return std::nullopt;
  Grid<double> top = *layers.terrain_height_m;
  for (double& v : top.values())
    v += max_agl_m;
  return neighbourhood_extreme(top, false);
}

}  // namespace

namespace detail {

// The NLP's functions primitive by primitive (issue 14 parts 1-2). Each primitive's constraints,
// risk and end state depend only on its start state s_k = (north, east, down, heading), its own
// four scaled variables and, for the roll-rate and acceleration limits, the previous primitive's
// four. The pass runs on a number type S: double for values, or a dual number seeded along those
// 12 local directions for exact local derivatives; the single-shooting Jacobian then follows by
// the chain rule through ds_k/dx (ProblemKernel::derivatives), the sparse multiple-shooting form
// reads them directly (sparse_derivatives); second-order duals give its Hessian (sparse_hessian).
using LocalDual = Dual<12>;
// Scales of the multiple-shooting state variables (physical = scaled x scale): north and east
// [m], down [m], heading [rad], of the order one unit of a primitive's variables moves its end.
constexpr double kStateScale[4] = {20.0, 20.0, 2.0, 0.1};
constexpr std::size_t kStateDir = 0;  // s_k: north, east, down, heading
constexpr std::size_t kOwnDir = 4;    // x of primitive k
constexpr std::size_t kPrevDir = 8;   // x of primitive k - 1

// Which of the 12 local directions a row may depend on (its sparsity structure in the
// multiple-shooting form): bit i for direction i.
using Mask = std::uint16_t;
constexpr Mask bits(std::initializer_list<std::size_t> dirs) {
  Mask m = 0;
  for (std::size_t d : dirs)
    m = static_cast<Mask>(m | (1u << d));
  return m;
}
constexpr Mask kNorth = bits({0}), kEast = bits({1}), kDown = bits({2}), kHeading = bits({3});
constexpr Mask kV = bits({4}), kClimb = bits({5}), kTurn = bits({6}), kT = bits({7});
constexpr Mask kPrevV = bits({8}), kPrevTurn = bits({10}), kPrevT = bits({11});
// A position along the primitive: the start position and heading, and everything but the start
// altitude (the ground speed depends on the climb rate).
constexpr Mask kTrack = kNorth | kEast | kHeading | kV | kClimb | kTurn | kT;
constexpr Mask kLocal = kTrack | kDown;  // every own direction

// Second-order duals: x.d[i].d[j] is d2 / dx_i dx_j along the same 12 directions.
using HessianDual = Dual<12, LocalDual>;

// 0 for double, 1 for a first-order dual, 2 for a second-order one.
template <class S>
constexpr int order() {
  if constexpr (std::is_same_v<S, double>)
    return 0;
  else if constexpr (std::is_same_v<S, LocalDual>)
    return 1;
  else
    return 2;
}

template <class S>
S seeded(double value, std::size_t direction) {
  if constexpr (std::is_same_v<S, double>) {
    (void)direction;
    return value;
  } else {
    return S::variable(value, direction);
  }
}

template <class S>
S with_value(S x, double value) {
  if constexpr (std::is_same_v<S, double>) {
    return value;
  } else {
    x.v = with_value(x.v, value);
    return x;
  }
}

// f(a) from its value f, slope f1 and curvature f2 at a's value (f2 is used by second-order
// duals only).
template <class S>
S lift(double f, double f1, double f2, const S& a) {
  if constexpr (order<S>() == 0) {
    return f;
  } else if constexpr (order<S>() == 1) {
    return S::chain(f, f1, a);
  } else {
    return S::chain(LocalDual::chain(f, f1, a.v), LocalDual::chain(f1, f2, a.v), a);
  }
}

// f(a, b) from its value, gradient g and Hessian h at the values of (a, b).
template <class S>
S lift(double f, const Vec2& g, const Eigen::Matrix2d& h, const S& a, const S& b) {
  if constexpr (order<S>() == 0) {
    return f;
  } else if constexpr (order<S>() == 1) {
    return S::chain(f, g.x(), a, g.y(), b);
  } else {
    return S::chain(LocalDual::chain(f, g.x(), a.v, g.y(), b.v),
                    LocalDual::chain(g.x(), h(0, 0), a.v, h(0, 1), b.v), a,
                    LocalDual::chain(g.y(), h(1, 0), a.v, h(1, 1), b.v), b);
  }
}

// sin(x)/x as primitive_displacement computes it; its slope (x cos x - sin x) / x^2 from the
// series -x/3 + x^3/30 where the quotient would cancel (|x| < 1e-3: the next term x^5/840 is
// below 1e-18), and its curvature -sinc - 2 sinc' / x from -1/3 + x^2/10 - x^4/280 below 1e-2
// (next term x^6/15120 < 1e-16).
template <class S>
S sinc(const S& x) {
  const double v = value_of(x);
  const double f = v == 0.0 ? 1.0 : std::sin(v) / v;
  if constexpr (order<S>() == 0) {
    return f;
  } else {
    const double slope =
        std::abs(v) < 1e-3 ? v * (-1.0 / 3.0 + v * v / 30.0) : (std::cos(v) - f) / v;
    const double v2 = v * v;
    const double curvature =
        std::abs(v) < 1e-2 ? -1.0 / 3.0 + v2 / 10.0 - v2 * v2 / 280.0 : -f - 2.0 * slope / v;
    return lift(f, slope, curvature, x);
  }
}

template <class S>
S field_rate(const RiskField& field, const S& north, const S& east) {
  const Vec2 at(value_of(north), value_of(east));
  Vec2 g = Vec2::Zero();
  Eigen::Matrix2d h = Eigen::Matrix2d::Zero();
  double f = 0.0;
  if constexpr (order<S>() == 0)
    f = field.rate_per_h(at);
  else if constexpr (order<S>() == 1)
    f = field.rate_per_h(at, g);
  else
    f = field.rate_per_h(at, g, h);
  return lift(f, g, h, north, east);
}

template <class S>
S field_clearance(const RiskField& field, const S& north, const S& east) {
  const Vec2 at(value_of(north), value_of(east));
  Vec2 g = Vec2::Zero();
  Eigen::Matrix2d h = Eigen::Matrix2d::Zero();
  double f = 0.0;
  if constexpr (order<S>() == 0)
    f = field.clearance_m(at);
  else if constexpr (order<S>() == 1)
    f = field.clearance_m(at, g);
  else
    f = field.clearance_m(at, g, h);
  return lift(f, g, h, north, east);
}

template <class S>
S field_border(const RiskField& field, const S& north, const S& east) {
  const Vec2 at(value_of(north), value_of(east));
  Vec2 g = Vec2::Zero();
  const double f = order<S>() == 0 ? field.border_distance_m(at) : field.border_distance_m(at, g);
  return lift(f, g, Eigen::Matrix2d::Zero(), north, east);  // linear on each side
}

template <class S>
S grid_bicubic(const Grid<double>& grid, const S& north, const S& east) {
  const Vec2 at(value_of(north), value_of(east));
  Vec2 g = Vec2::Zero();
  Eigen::Matrix2d h = Eigen::Matrix2d::Zero();
  const double f =
      sample_bicubic(grid, at, order<S>() >= 1 ? &g : nullptr, order<S>() >= 2 ? &h : nullptr);
  return lift(f, g, h, north, east);
}

// (V / V_ref)^a (h / h_ref)^b: f_V = a f / V, so f_VV = (a - 1) f_V / V, f_Vh = f_V f_h / f and
// f_hh = (b - 1) f_h / h (all zero where a clamp holds V or h).
template <class S>
S flight_factor(const FlightScaling& scaling, const S& airspeed, const S& altitude) {
  if constexpr (order<S>() == 0) {
    return scaling.factor(airspeed, altitude);
  } else {
    double dv = 0.0;
    double dh = 0.0;
    const double v = value_of(airspeed);
    const double h = value_of(altitude);
    const double f = scaling.factor(v, h, dv, dh);
    Eigen::Matrix2d hess = Eigen::Matrix2d::Zero();
    if (order<S>() == 2 && f != 0.0) {
      hess(0, 0) = dv != 0.0 ? (scaling.airspeed_exponent - 1.0) * dv / v : 0.0;
      hess(1, 1) = dh != 0.0 ? (scaling.altitude_exponent - 1.0) * dh / h : 0.0;
      hess(0, 1) = hess(1, 0) = dv * dh / f;
    }
    return lift(f, Vec2(dv, dh), hess, airspeed, altitude);
  }
}

// ISA density at the altitude clamped into the model's range (a trial point far off in
// altitude still evaluates; the altitude constraints report it).
template <class S>
S density(const S& altitude_msl) {
  const double h = value_of(altitude_msl);
  const double clamped = std::clamp(h, -400.0, 10900.0);
  const double rho = isa_density_kgpm3(clamped);
  if constexpr (order<S>() == 0) {
    return rho;
  } else {
    const bool free = clamped == h;
    return lift(rho, free ? isa_density_slope_kgpm4(h) : 0.0,
                free && order<S>() == 2 ? isa_density_curvature_kgpm5(h) : 0.0, altitude_msl);
  }
}

// The first smallest, as std::min and std::min({...}) pick it.
template <class S>
const S& smaller(const S& a, const S& b) {
  return value_of(b) < value_of(a) ? b : a;
}

// Kreisselmeier-Steinhauser smooth minimum over a length l: m - l log sum exp(-(g_i - m) / l)
// with m = min g_i. It lies in [m - l log(n), m], so a point where it is >= 0 keeps every
// g_i >= 0, and it is smooth (C-infinity) where min is not.
template <class S>
S smooth_min(const std::vector<S>& g, double length) {
  using std::exp;
  using std::log;
  double m = value_of(g.front());
  for (const S& v : g)
    m = std::min(m, value_of(v));
  S sum(0.0);
  for (const S& v : g)
    sum += exp((v - m) * (-1.0 / length));
  return m - length * log(sum);
}

template <class S>
struct LocalState {
  S north{};
  S east{};
  S down{};
  S heading{};  // wrapped into [-pi, pi] at every primitive start, as Trajectory does
};

// A primitive's parameters from the scaled variables, with the clamps evaluate() applies.
template <class S>
struct LocalPrimitive {
  S raw_airspeed{};  // V and hdot as the solver set them (the V +- hdot >= 0 constraints)
  S raw_climb{};
  S airspeed{};
  S climb{};
  S turn{};
  S duration{};
};

template <class S>
LocalPrimitive<S> local_primitive(const double* x, const double* scale, std::size_t direction) {
  LocalPrimitive<S> p;
  p.raw_airspeed = seeded<S>(x[0], direction) * scale[0];
  p.raw_climb = seeded<S>(x[1], direction + 1) * scale[1];
  p.turn = seeded<S>(x[2], direction + 2) * scale[2];
  const S duration = seeded<S>(x[3], direction + 3) * scale[3];
  p.airspeed = value_of(p.raw_airspeed) < 0.0 ? S(0.0) : p.raw_airspeed;
  // std::clamp(hdot, -V, V)
  p.climb = value_of(p.raw_climb) < -value_of(p.airspeed)
                ? -p.airspeed
                : (value_of(p.airspeed) < value_of(p.raw_climb) ? p.airspeed : p.raw_climb);
  p.duration = value_of(duration) < 1e-9 ? S(1e-9) : duration;
  return p;
}

// The state tau into a primitive: primitive_displacement and Trajectory::state_in_primitive,
// operation for operation.
template <class S>
LocalState<S> state_at(const LocalState<S>& s0, const LocalPrimitive<S>& p, const S& tau) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const S ground_speed = sqrt((p.airspeed - p.climb) * (p.airspeed + p.climb));
  const S ground_m = ground_speed * tau;
  const S half_turn = 0.5 * p.turn * tau;
  const S chord_m = ground_m * sinc(half_turn);
  const S direction = s0.heading + half_turn;
  LocalState<S> s;
  s.north = s0.north + chord_m * cos(direction);
  s.east = s0.east + chord_m * sin(direction);
  s.down = s0.down + (-p.climb * tau);
  const S heading = s0.heading + p.turn * tau;
  s.heading = with_value(heading, wrap_pi(value_of(heading)));
  return s;
}

template <class S>
struct Pass {
  std::vector<S> flight;  // the per-primitive constraints of every primitive, in order
  std::vector<std::size_t> flight_primitive;
  std::vector<Mask> flight_mask;
  std::vector<S> goal;  // depend on the last primitive
  std::vector<Mask> goal_mask;
  std::vector<S> clearance;
  std::vector<std::size_t> clearance_primitive;
  std::vector<Mask> clearance_mask;
  std::vector<S> end_heading;  // unwrapped end heading per primitive (start heading + chidot dt)
  std::vector<S> risk;         // uncorrected surrogate risk per primitive [per mission]
  std::vector<S> duration;     // per primitive [s]
  std::vector<LocalState<S>> end;         // end state per primitive
  std::array<std::vector<S>, 4> scratch;  // one primitive's clearance samples per kind
};

struct ProblemKernel {
  // One pass over the primitives. Single shooting (states == nullptr): the start state of
  // primitive k is the value of the end of primitive k - 1 (heading wrapped, as Trajectory
  // does), seeded as the physical state. Multiple shooting: the start states of primitives
  // 1 .. N-1 are variables, `states` points at their scaled values (north, east, down, heading
  // each), seeded as those scaled variables.
  template <class S>
  static void run(const TrajectoryProblem& problem, const std::vector<double>& x, Pass<S>& out,
                  const double* states = nullptr) {
    const std::size_t n_primitives = problem.start_.size();
    for (std::size_t j = 0; j < x.size(); ++j)
      require_finite(x[j], "trajectory problem variable " + std::to_string(j));
    out.flight.reserve(problem.constraint_count());
    out.flight_primitive.reserve(problem.constraint_count());
    const Pose& pose = problem.start_.start();
    LocalState<double> start{pose.position_ned_m.x(), pose.position_ned_m.y(),
                             pose.position_ned_m.z(), wrap_pi(pose.heading_rad)};
    LocalPrimitive<S> previous;
    for (std::size_t k = 0; k < n_primitives; ++k) {
      LocalState<S> s0;
      if (states && k > 0) {
        const double* z = states + 4 * (k - 1);
        s0 = {seeded<S>(z[0], kStateDir) * kStateScale[0],
              seeded<S>(z[1], kStateDir + 1) * kStateScale[1],
              seeded<S>(z[2], kStateDir + 2) * kStateScale[2],
              seeded<S>(z[3], kStateDir + 3) * kStateScale[3]};
      } else {
        s0 = {seeded<S>(start.north, kStateDir), seeded<S>(start.east, kStateDir + 1),
              seeded<S>(start.down, kStateDir + 2), seeded<S>(start.heading, kStateDir + 3)};
      }
      const LocalPrimitive<S> p =
          local_primitive<S>(x.data() + 4 * k, problem.scale_.data() + 4 * k, kOwnDir);
      if (k > 0) {
        previous = local_primitive<S>(x.data() + 4 * (k - 1), problem.scale_.data() + 4 * (k - 1),
                                      kPrevDir);
      }
      primitive(problem, k, s0, p, k > 0 ? &previous : nullptr, out);
      const LocalState<S>& e = out.end.back();
      start = {value_of(e.north), value_of(e.east), value_of(e.down), value_of(e.heading)};
    }
    goal(problem, out.end.back(), out);
  }

  template <class S>
  static void primitive(const TrajectoryProblem& problem, std::size_t k, const LocalState<S>& s0,
                        const LocalPrimitive<S>& p, const LocalPrimitive<S>* before, Pass<S>& out) {
    using std::atan;
    using std::cos;
    using std::sin;
    const TrajectoryProblemOptions& o = problem.options_;
    const Vehicle& v = problem.scene_.vehicle;
    const bool fixed = v.type == VehicleType::fixed_wing;
    const double hscale = o.max_altitude_m - o.min_altitude_m;
    const LocalState<S> s1 = state_at(s0, p, p.duration);
    auto push = [&](const S& value, Mask mask) {
      out.flight.push_back(value);
      out.flight_primitive.push_back(k);
      out.flight_mask.push_back(mask);
    };
    // The two sides of a band (TrajectoryProblemOptions::one_row_per_band).
    auto push_band = [&](const S& one_side, const S& other_side, Mask mask) {
      if (o.one_row_per_band) {
        push(smaller(one_side, other_side), mask);
      } else {
        push(one_side, mask);
        push(other_side, mask);
      }
    };
    // Feasibility (000 eqs 5-7) at the density of the primitive's highest point, as
    // check_feasibility(trajectory) takes it.
    const S top = problem.scene_.reference_alt_msl_m + smaller(s0.down, s1.down) * -1.0;
    const S rho = density(top);
    auto margin = [&](const S& value, double limit, const char* what) {
      if (!std::isfinite(value_of(value))) {
        throw InputError("trajectory problem: primitive " + std::to_string(k) + " " + what +
                         " margin is " + format_exact(value_of(value)));
      }
      // The performance depends on V, hdot, chidot and the density at the highest altitude,
      // max(h, h + hdot dt).
      push(value / limit - kLimitInset, kDown | kV | kClimb | kTurn | kT);
    };
    const double reserve_w = o.limits.power_reserve_fraction * v.max_power_w;
    if (fixed) {
      if (value_of(p.airspeed) == 0.0) {
        throw InputError("trajectory problem: primitive " + std::to_string(k) +
                         " power margin is " +
                         format_exact(-std::numeric_limits<double>::infinity()));
      }
      const FixedWingPerformance<S> f =
          fixed_wing_performance(p.airspeed, p.climb, p.turn, rho, v, o.gravity_mps2);
      margin(v.fixed_wing.load_factor_max - f.load_factor, v.fixed_wing.load_factor_max,
             "load factor");
      margin(v.fixed_wing.cl_max - f.lift_coefficient, v.fixed_wing.cl_max, "lift coefficient");
      margin((v.max_power_w - f.power_required_w) - reserve_w, v.max_power_w, "power");
    } else {
      const RotorcraftPerformance<S> f =
          rotorcraft_performance(p.airspeed, p.climb, p.turn, rho, v, o.gravity_mps2);
      margin((v.max_power_w - f.power_required_w) - reserve_w, v.max_power_w, "power");
      if (!std::isfinite(value_of(p.airspeed)))
        throw InputError("trajectory problem: primitive " + std::to_string(k) +
                         " airspeed margin is " + format_exact(value_of(p.airspeed)));
      push((v.rotorcraft.max_speed_mps - p.airspeed) / v.rotorcraft.max_speed_mps - kLimitInset,
           kV);
    }
    push_band((p.raw_airspeed - p.raw_climb) / v.cruise_speed_mps,
              (p.raw_airspeed + p.raw_climb) / v.cruise_speed_mps, kV | kClimb);
    const S h = s1.down * -1.0;
    push_band((h - o.min_altitude_m) / hscale - kLimitInset,
              (o.max_altitude_m - h) / hscale - kLimitInset, kDown | kClimb | kT);
    const FlightLimits& lim = o.limits;
    if (fixed) {
      const double g = o.gravity_mps2;
      const double tan_max = std::tan(lim.max_bank_deg * kPi / 180.0);
      const S lateral = p.airspeed * p.turn / g;
      push_band((tan_max - lateral) / tan_max - kLimitInset,
                (tan_max + lateral) / tan_max - kLimitInset, kV | kTurn);
      // Roll from the previous primitive's bank (wings level before the first) within the
      // transition time (FlightLimits::max_roll_rate_deg_s, roll_transition_s).
      const S bank_before = before ? atan(before->airspeed * before->turn / g) : S(0.0);
      const S window = before ? smaller(smaller(before->duration, p.duration), S(1.0))
                              : smaller(smaller(p.duration, p.duration), S(1.0));
      const S allowed = lim.max_roll_rate_deg_s * kPi / 180.0 * window;
      const S step = atan(p.airspeed * p.turn / g) - bank_before;
      const double roll_scale = lim.max_roll_rate_deg_s * kPi / 180.0;
      const Mask roll = kV | kTurn | kT | kPrevV | kPrevTurn | kPrevT;
      push_band((allowed - step) / roll_scale - kLimitInset,
                (allowed + step) / roll_scale - kLimitInset, roll);
    }
    if (before) {
      const S allowed = lim.max_accel_mps2 * smaller(before->duration, p.duration);
      const S step = p.airspeed - before->airspeed;
      const Mask accel = kV | kT | kPrevV | kPrevT;
      push_band((allowed - step) / lim.max_accel_mps2 - kLimitInset,
                (allowed + step) / lim.max_accel_mps2 - kLimitInset, accel);
    }

    // Surrogate risk: the field at the footprint's centre (offset ahead along the heading),
    // scaled for the airspeed and altitude, by Gauss-Legendre quadrature over the primitive.
    const FlightScaling& sc = problem.field_.scaling();
    const std::vector<double>& nodes = problem.nodes_[k];
    const std::vector<double>& weights = problem.weights_[k];
    S sum(0.0);
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      const S tau = 0.5 * p.duration * (1.0 + nodes[i]);
      const LocalState<S> st = state_at(s0, p, smaller(tau, p.duration));
      const S north = st.north + sc.offset_ahead_m * cos(st.heading);
      const S east = st.east + sc.offset_ahead_m * sin(st.heading);
      sum += weights[i] * field_rate(problem.field_, north, east) *
             flight_factor(sc, p.airspeed, st.down * -1.0);
    }
    const auto& factors = problem.options_.risk_factor_per_primitive;
    out.risk.push_back((factors.empty() ? 1.0 : factors[k]) * 0.5 * p.duration * sum /
                       kSecondsPerHour);
    out.duration.push_back(p.duration);

    // Clearance samples: blocked cells, the footprint's reach from the border, the terrain.
    const double cell = problem.field_.geometry().cell_m;
    // 5% of a cell above the reach: the track may bow out between two samples, the exact check
    // of violations() looks every quarter cell.
    const double reach = std::max(o.clearance_m, problem.footprint_reach_m_ + 0.05 * cell);
    const std::size_t samples = problem.clearance_samples_[k];
    const bool smooth = o.smooth_min_clearance;
    std::vector<S>& blocked = out.scratch[0];
    std::vector<S>& border = out.scratch[1];
    std::vector<S>& terrain = out.scratch[2];
    std::vector<S>& ceiling = out.scratch[3];
    for (std::vector<S>& v : out.scratch)
      v.clear();
    for (std::size_t i = 1; i <= samples; ++i) {
      const S tau = p.duration * static_cast<double>(i) / static_cast<double>(samples);
      const LocalState<S> st = state_at(s0, p, smaller(tau, p.duration));
      blocked.push_back((field_clearance(problem.field_, st.north, st.east) - o.clearance_m) /
                        cell);
      // Off the map is not safe: the footprint's reach stays inside it (issue 11 part 3).
      border.push_back((field_border(problem.field_, st.north, st.east) - reach) / cell);
      if (problem.floor_m_) {
        const S above = st.down * -1.0 - grid_bicubic(*problem.floor_m_, st.north, st.east);
        terrain.push_back((above - o.terrain_clearance_m) / hscale - kLimitInset);
      }
      if (problem.ceiling_m_) {
        const S below = grid_bicubic(*problem.ceiling_m_, st.north, st.east) - st.down * -1.0;
        ceiling.push_back(below / hscale - kLimitInset);
      }
      if (!smooth) {  // one row per sample and kind
        for (std::vector<S>* v : {&blocked, &border, &terrain, &ceiling}) {
          if (!v->empty()) {
            out.clearance.push_back(v->back());
            out.clearance_primitive.push_back(k);
            out.clearance_mask.push_back(v == &terrain || v == &ceiling ? kLocal : kTrack);
            v->clear();
          }
        }
      }
    }
    if (smooth) {
      // One row per kind: a smooth minimum of the samples, never above the smallest, over a
      // length of kSmoothMinCells cells (in each kind's scaled units).
      const double height = kSmoothMinCells * cell / hscale;
      const double lengths[4] = {kSmoothMinCells, kSmoothMinCells, height, height};
      for (std::size_t kind = 0; kind < 4; ++kind) {
        if (out.scratch[kind].empty())
          continue;
        out.clearance.push_back(smooth_min(out.scratch[kind], lengths[kind]));
        out.clearance_primitive.push_back(k);
        out.clearance_mask.push_back(kind >= 2 ? kLocal : kTrack);
      }
    }
    out.end.push_back(s1);
    out.end_heading.push_back(s0.heading + p.turn * p.duration);
  }

  // Goal: the inscribed square of the position disc and linear heading/altitude bands, all at
  // kGoalShare of the tolerance, so that gradients are informative at the goal itself (a
  // squared-distance form is flat there) and a point within the solver's constraint tolerance
  // still meets the exact tolerance.
  template <class S>
  static void goal(const TrajectoryProblem& problem, const LocalState<S>& end, Pass<S>& out) {
    const TrajectoryGoal& goal = problem.goal_;
    const double tol = kGoalShare * goal.position_tolerance_m;
    const double half_side = tol / std::sqrt(2.0);
    const S miss_n = end.north - goal.position_ned_m.x();
    const S miss_e = end.east - goal.position_ned_m.y();
    for (const S* miss : {&miss_n, &miss_e}) {
      out.goal.push_back((half_side - *miss) / tol);
      out.goal.push_back((half_side + *miss) / tol);
      const Mask m = (miss == &miss_n ? kNorth : kEast) | kHeading | kV | kClimb | kTurn | kT;
      out.goal_mask.insert(out.goal_mask.end(), 2, m);
    }
    if (goal.heading_tolerance_rad) {
      const double htol = kGoalShare * *goal.heading_tolerance_rad;
      const S raw = end.heading - goal.heading_rad;
      const S miss = with_value(raw, wrap_pi(value_of(raw)));
      out.goal.push_back((htol - miss) / htol);
      out.goal.push_back((htol + miss) / htol);
      out.goal_mask.insert(out.goal_mask.end(), 2, kHeading | kTurn | kT);
    }
    const double atol = kGoalShare * goal.altitude_tolerance_m;
    const S dh = end.down * -1.0 - (-goal.position_ned_m.z());
    out.goal.push_back((atol - dh) / atol);
    out.goal.push_back((atol + dh) / atol);
    out.goal_mask.insert(out.goal_mask.end(), 2, kDown | kClimb | kT);
  }

  // The risk (with the corrections) and the duration as evaluate() sums them.
  template <class S>
  static std::pair<S, S> totals(const TrajectoryProblem& problem, const Pass<S>& pass) {
    S risk(0.0);
    S duration(0.0);
    const auto& corrections = problem.options_.risk_correction_per_mission;
    for (std::size_t k = 0; k < pass.risk.size(); ++k) {
      risk += pass.risk[k];
      if (!corrections.empty())
        risk += S(corrections[k]);
      duration += pass.duration[k];
    }
    return {risk, duration};
  }

  // The risk-budget margin (budget - risk) / scale, present when a budget is set.
  template <class S>
  static std::optional<S> budget_margin(const TrajectoryProblem& problem, const S& risk,
                                        const S& duration) {
    const TrajectoryProblemOptions& o = problem.options_;
    if (!o.risk_budget_per_mission && !o.risk_budget_per_h)
      return std::nullopt;
    const S budget = o.risk_budget_per_mission ? S(*o.risk_budget_per_mission)
                                               : *o.risk_budget_per_h * duration / kSecondsPerHour;
    const double scale = o.risk_budget_per_mission
                             ? *o.risk_budget_per_mission
                             : *o.risk_budget_per_h * problem.start_.duration_s() / kSecondsPerHour;
    return (budget - risk) / scale;
  }

  static ProblemValues values(const TrajectoryProblem& problem, const std::vector<double>& x) {
    Pass<double> pass;
    run(problem, x, pass);
    ProblemValues out;
    out.constraints = std::move(pass.flight);
    out.constraints.insert(out.constraints.end(), pass.goal.begin(), pass.goal.end());
    out.constraints.insert(out.constraints.end(), pass.clearance.begin(), pass.clearance.end());
    const auto [risk, duration] = totals(problem, pass);
    if (const auto b = budget_margin(problem, risk, duration))
      out.constraints.push_back(*b);
    out.objective = (risk + problem.options_.lambda_per_s * duration) / problem.objective_scale_;
    return out;
  }

  // Values and the dense single-shooting derivatives: ds_k/dx by forward propagation of the
  // primitives' local end-state Jacobians, then each local row through it.
  static ProblemDerivatives derivatives(const TrajectoryProblem& problem,
                                        const std::vector<double>& x) {
    Pass<LocalDual> pass;
    run(problem, x, pass);
    const std::size_t n = problem.variable_count();
    const std::size_t n_primitives = problem.start_.size();
    // sensitivity[k] = ds_k/dx, 4 x n row-major; only the columns of primitives < k are nonzero.
    std::vector<std::vector<double>> sensitivity(n_primitives, std::vector<double>(4 * n, 0.0));
    for (std::size_t k = 0; k + 1 < n_primitives; ++k) {
      const LocalState<LocalDual>& e = pass.end[k];
      const LocalDual* rows[4] = {&e.north, &e.east, &e.down, &e.heading};
      std::vector<double>& next = sensitivity[k + 1];
      const std::vector<double>& here = sensitivity[k];
      for (std::size_t r = 0; r < 4; ++r) {
        for (std::size_t i = 0; i < 4; ++i) {
          const double a = rows[r]->d[kStateDir + i];
          if (a == 0.0)
            continue;
          for (std::size_t j = 0; j < 4 * k; ++j)
            next[r * n + j] += a * here[i * n + j];
        }
        for (std::size_t c = 0; c < 4; ++c)
          next[r * n + 4 * k + c] += rows[r]->d[kOwnDir + c];
      }
    }
    // Adds the local derivatives of a function of primitive k to a dense gradient row.
    auto spread = [&](const LocalDual& f, std::size_t k, double* row) {
      const std::vector<double>& sk = sensitivity[k];
      for (std::size_t i = 0; i < 4; ++i) {
        const double a = f.d[kStateDir + i];
        if (a == 0.0)
          continue;
        for (std::size_t j = 0; j < 4 * k; ++j)
          row[j] += a * sk[i * n + j];
      }
      for (std::size_t c = 0; c < 4; ++c) {
        row[4 * k + c] += f.d[kOwnDir + c];
        if (k > 0)
          row[4 * (k - 1) + c] += f.d[kPrevDir + c];
      }
    };
    ProblemDerivatives out;
    out.evaluations = 1;
    const std::size_t m = problem.constraint_count();
    out.values.constraints.reserve(m);
    out.constraint_jacobian.assign(m * n, 0.0);
    std::size_t i = 0;
    for (std::size_t r = 0; r < pass.flight.size(); ++r, ++i) {
      out.values.constraints.push_back(pass.flight[r].v);
      spread(pass.flight[r], pass.flight_primitive[r], &out.constraint_jacobian[i * n]);
    }
    for (const LocalDual& g : pass.goal) {
      out.values.constraints.push_back(g.v);
      spread(g, n_primitives - 1, &out.constraint_jacobian[i * n]);
      ++i;
    }
    for (std::size_t r = 0; r < pass.clearance.size(); ++r, ++i) {
      out.values.constraints.push_back(pass.clearance[r].v);
      spread(pass.clearance[r], pass.clearance_primitive[r], &out.constraint_jacobian[i * n]);
    }
    // The totals are sums of per-primitive parts: their derivatives are the sums of the parts'
    // (each part seeded in its own primitive's local directions).
    const auto [risk, duration] = totals(problem, pass);
    out.values.objective =
        (risk.v + problem.options_.lambda_per_s * duration.v) / problem.objective_scale_;
    out.objective_gradient.assign(n, 0.0);
    const double lambda = problem.options_.lambda_per_s;
    const auto budget = budget_margin(problem, risk, duration);
    double* budget_row = budget ? &out.constraint_jacobian[i * n] : nullptr;
    for (std::size_t k = 0; k < n_primitives; ++k) {
      spread((pass.risk[k] + lambda * pass.duration[k]) / problem.objective_scale_, k,
             out.objective_gradient.data());
      if (budget_row) {
        const LocalDual part = budget_margin(problem, pass.risk[k], pass.duration[k]).value();
        // The budget margin is affine in (risk, duration): its parts' derivatives add up, the
        // constant per-mission budget cancels in the derivative.
        spread(part, k, budget_row);
      }
    }
    if (budget)
      out.values.constraints.push_back(budget->v);
    return out;
  }

  // ---- Multiple shooting (SparseTrajectoryProblem) ----
  // Variables: the 4 N scaled primitive variables, then the scaled start states of primitives
  // 1 .. N-1 (4 each). Rows: those of the single-shooting form in its order, then for
  // k = 0 .. N-2 the continuity rows z_(k+1),i - end_k,i / scale_i = 0 (north, east, down,
  // unwrapped heading).

  // Column of local direction `dir` of primitive k, or none (the fixed start state, or the
  // previous primitive of the first).
  static std::optional<std::size_t> column(std::size_t n_primitives, std::size_t k,
                                           std::size_t dir) {
    if (dir < kOwnDir)
      return k == 0 ? std::nullopt
                    : std::optional<std::size_t>(4 * n_primitives + 4 * (k - 1) + dir);
    if (dir < kPrevDir)
      return 4 * k + (dir - kOwnDir);
    return k == 0 ? std::nullopt : std::optional<std::size_t>(4 * (k - 1) + (dir - kPrevDir));
  }

  // Where each Jacobian entry's value comes from (SparseEntry::source); index: row: the row;
  // budget: the primitive; continuity and identity: 4 k + component.
  struct Source {
    static constexpr std::size_t row = 0, budget = 1, continuity = 2, identity = 3;
  };
  using Entry = SparseEntry;

  static constexpr Mask kContinuityMask[4] = {kNorth | kHeading | kV | kClimb | kTurn | kT,
                                              kEast | kHeading | kV | kClimb | kTurn | kT,
                                              kDown | kClimb | kT, kHeading | kTurn | kT};

  static std::vector<Entry> sparse_structure(const TrajectoryProblem& problem) {
    const std::size_t n_primitives = problem.start_.size();
    Pass<double> pass;
    run(problem, problem.start_point(), pass);       // the rows and their masks (values unused)
    std::vector<std::pair<std::size_t, Mask>> rows;  // (primitive, mask) per row
    for (std::size_t r = 0; r < pass.flight.size(); ++r)
      rows.emplace_back(pass.flight_primitive[r], pass.flight_mask[r]);
    for (Mask m : pass.goal_mask)
      rows.emplace_back(n_primitives - 1, m);
    for (std::size_t r = 0; r < pass.clearance.size(); ++r)
      rows.emplace_back(pass.clearance_primitive[r], pass.clearance_mask[r]);
    std::vector<Entry> out;
    for (std::size_t r = 0; r < rows.size(); ++r) {
      for (std::size_t dir = 0; dir < 12; ++dir) {
        if (!(rows[r].second & (1u << dir)))
          continue;
        if (const auto c = column(n_primitives, rows[r].first, dir))
          out.push_back({r, *c, Source::row, r, dir});
      }
    }
    std::size_t row = rows.size();
    if (problem.options_.risk_budget_per_mission || problem.options_.risk_budget_per_h) {
      for (std::size_t k = 0; k < n_primitives; ++k) {
        for (std::size_t dir = 0; dir < kPrevDir; ++dir) {
          if (const auto c = column(n_primitives, k, dir))
            out.push_back({row, *c, Source::budget, k, dir});
        }
      }
      ++row;
    }
    for (std::size_t k = 0; k + 1 < n_primitives; ++k) {
      for (std::size_t i = 0; i < 4; ++i, ++row) {
        out.push_back({row, 4 * n_primitives + 4 * k + i, Source::identity, 4 * k + i, 0});
        for (std::size_t dir = 0; dir < kPrevDir; ++dir) {
          if (!(kContinuityMask[i] & (1u << dir)))
            continue;
          if (const auto c = column(n_primitives, k, dir))
            out.push_back({row, *c, Source::continuity, 4 * k + i, dir});
        }
      }
    }
    return out;
  }

  template <class S>
  static S end_component(const Pass<S>& pass, std::size_t k, std::size_t i) {
    const LocalState<S>& e = pass.end[k];
    return i == 0 ? e.north : i == 1 ? e.east : i == 2 ? e.down : pass.end_heading[k];
  }

  // Values of the multiple-shooting form at x (primitive variables, then states).
  template <class S>
  static void sparse_pass(const TrajectoryProblem& problem, const std::vector<double>& x,
                          Pass<S>& pass, ProblemValues& values) {
    const std::size_t n_primitives = problem.start_.size();
    const std::size_t n = 4 * n_primitives;
    if (x.size() != n + 4 * (n_primitives - 1)) {
      throw InputError("sparse trajectory problem: " + std::to_string(x.size()) +
                       " variables given, " + std::to_string(n + 4 * (n_primitives - 1)) +
                       " expected");
    }
    for (std::size_t j = n; j < x.size(); ++j)
      require_finite(x[j], "sparse trajectory problem state variable " + std::to_string(j));
    const std::vector<double> primitives(x.begin(), x.begin() + static_cast<std::ptrdiff_t>(n));
    run(problem, primitives, pass, x.data() + n);
    values.constraints.clear();
    for (const auto* rows : {&pass.flight, &pass.goal, &pass.clearance}) {
      for (const S& g : *rows)
        values.constraints.push_back(value_of(g));
    }
    const auto [risk, duration] = totals(problem, pass);
    if (const auto b = budget_margin(problem, risk, duration))
      values.constraints.push_back(value_of(*b));
    for (std::size_t k = 0; k + 1 < n_primitives; ++k) {
      for (std::size_t i = 0; i < 4; ++i)
        values.constraints.push_back(x[n + 4 * k + i] -
                                     value_of(end_component(pass, k, i)) / kStateScale[i]);
    }
    values.objective = (value_of(risk) + problem.options_.lambda_per_s * value_of(duration)) /
                       problem.objective_scale_;
  }

  static SparseDerivatives sparse_derivatives(const TrajectoryProblem& problem,
                                              const std::vector<Entry>& structure,
                                              const std::vector<double>& x) {
    Pass<LocalDual> pass;
    SparseDerivatives out;
    sparse_pass(problem, x, pass, out.values);
    out.evaluations = 1;
    const std::size_t n_primitives = problem.start_.size();
    std::vector<const LocalDual*> rows;
    for (const auto* list : {&pass.flight, &pass.goal, &pass.clearance}) {
      for (const LocalDual& g : *list)
        rows.push_back(&g);
    }
    std::vector<LocalDual> budget_parts;
    if (problem.options_.risk_budget_per_mission || problem.options_.risk_budget_per_h) {
      for (std::size_t k = 0; k < n_primitives; ++k)
        budget_parts.push_back(budget_margin(problem, pass.risk[k], pass.duration[k]).value());
    }
    out.jacobian_values.reserve(structure.size());
    for (const Entry& e : structure) {
      if (e.source == Source::row)
        out.jacobian_values.push_back(rows[e.index]->d[e.dir]);
      else if (e.source == Source::budget)
        out.jacobian_values.push_back(budget_parts[e.index].d[e.dir]);
      else if (e.source == Source::identity)
        out.jacobian_values.push_back(1.0);
      else
        out.jacobian_values.push_back(-end_component(pass, e.index / 4, e.index % 4).d[e.dir] /
                                      kStateScale[e.index % 4]);
    }
    out.objective_gradient.assign(x.size(), 0.0);
    const double lambda = problem.options_.lambda_per_s;
    for (std::size_t k = 0; k < n_primitives; ++k) {
      const LocalDual part = (pass.risk[k] + lambda * pass.duration[k]) / problem.objective_scale_;
      for (std::size_t dir = 0; dir < kPrevDir; ++dir) {
        if (const auto c = column(n_primitives, k, dir))
          out.objective_gradient[*c] += part.d[dir];
      }
    }
    return out;
  }

  // The Hessian of the Lagrangian, lower triangle: every pair of columns that one primitive's
  // local directions reach. table[144 k + 12 i + j] is the entry of directions (i, j) of
  // primitive k (kNone where a direction has no column).
  static constexpr std::size_t kNone = static_cast<std::size_t>(-1);
  static void hessian_structure(const TrajectoryProblem& problem, std::vector<std::size_t>& rows,
                                std::vector<std::size_t>& cols, std::vector<std::size_t>& table) {
    const std::size_t n_primitives = problem.start_.size();
    std::map<std::pair<std::size_t, std::size_t>, std::size_t> index;
    table.assign(144 * n_primitives, kNone);
    for (std::size_t k = 0; k < n_primitives; ++k) {
      for (std::size_t i = 0; i < 12; ++i) {
        const auto ci = column(n_primitives, k, i);
        if (!ci)
          continue;
        for (std::size_t j = 0; j < 12; ++j) {
          const auto cj = column(n_primitives, k, j);
          if (!cj)
            continue;
          const std::pair<std::size_t, std::size_t> at{std::max(*ci, *cj), std::min(*ci, *cj)};
          auto [it, added] = index.try_emplace(at, rows.size());
          if (added) {
            rows.push_back(at.first);
            cols.push_back(at.second);
          }
          table[144 * k + 12 * i + j] = it->second;
        }
      }
    }
  }

  static std::vector<double> sparse_hessian(const TrajectoryProblem& problem,
                                            const std::vector<std::size_t>& table,
                                            std::size_t entries, const std::vector<double>& x,
                                            double objective_factor,
                                            const std::vector<double>& multipliers) {
    Pass<HessianDual> pass;
    ProblemValues values;
    sparse_pass(problem, x, pass, values);
    if (multipliers.size() != values.constraints.size()) {
      throw InputError("sparse trajectory problem: " + std::to_string(multipliers.size()) +
                       " multipliers given, " + std::to_string(values.constraints.size()) +
                       " expected");
    }
    std::vector<double> out(entries, 0.0);
    // Adds weight x the second derivatives of f, a function of primitive k's directions in mask.
    auto add = [&](const HessianDual& f, std::size_t k, Mask mask, double weight) {
      if (weight == 0.0)
        return;
      const std::size_t* t = &table[144 * k];
      for (std::size_t i = 0; i < 12; ++i) {
        if (!(mask & (1u << i)))
          continue;
        for (std::size_t j = 0; j <= i; ++j) {
          if ((mask & (1u << j)) && t[12 * i + j] != kNone)
            out[t[12 * i + j]] += weight * f.d[i].d[j];
        }
      }
    };
    const std::size_t n_primitives = problem.start_.size();
    std::size_t r = 0;
    for (std::size_t i = 0; i < pass.flight.size(); ++i, ++r)
      add(pass.flight[i], pass.flight_primitive[i], pass.flight_mask[i], multipliers[r]);
    for (std::size_t i = 0; i < pass.goal.size(); ++i, ++r)
      add(pass.goal[i], n_primitives - 1, pass.goal_mask[i], multipliers[r]);
    for (std::size_t i = 0; i < pass.clearance.size(); ++i, ++r)
      add(pass.clearance[i], pass.clearance_primitive[i], pass.clearance_mask[i], multipliers[r]);
    const double lambda = problem.options_.lambda_per_s;
    const bool budget =
        problem.options_.risk_budget_per_mission || problem.options_.risk_budget_per_h;
    for (std::size_t k = 0; k < n_primitives; ++k) {
      add((pass.risk[k] + lambda * pass.duration[k]) / problem.objective_scale_, k, kLocal,
          objective_factor);
      if (budget)
        add(budget_margin(problem, pass.risk[k], pass.duration[k]).value(), k, kLocal,
            multipliers[r]);
    }
    if (budget)
      ++r;
    for (std::size_t k = 0; k + 1 < n_primitives; ++k) {
      for (std::size_t i = 0; i < 4; ++i, ++r)
        add(end_component(pass, k, i), k, kContinuityMask[i], -multipliers[r] / kStateScale[i]);
    }
    return out;
  }

  // The states the primitive variables x fly through (start of primitives 1 .. N-1), scaled,
  // the heading unwrapped.
  static std::vector<double> states_of(const TrajectoryProblem& problem,
                                       const std::vector<double>& x) {
    Pass<double> pass;
    run(problem, x, pass);
    std::vector<double> out;
    double heading = wrap_pi(problem.start_.start().heading_rad);
    for (std::size_t k = 0; k + 1 < pass.end.size(); ++k) {
      // The single-shooting pass wraps each start heading; the turn of primitive k is its end
      // heading less its start heading.
      const double start_heading = k == 0 ? heading : pass.end[k - 1].heading;
      heading += pass.end_heading[k] - start_heading;
      const LocalState<double>& e = pass.end[k];
      out.insert(out.end(), {e.north / kStateScale[0], e.east / kStateScale[1],
                             e.down / kStateScale[2], heading / kStateScale[3]});
    }
    return out;
  }
};

}  // namespace detail

std::vector<std::string> flight_limit_violations(const Trajectory& trajectory,
                                                 const FlightLimits& limits, bool fixed_wing,
                                                 double vmin_mps, double vmax_mps,
                                                 double gravity_mps2) {
  constexpr double kRel = kLimitRoundingRelative;
  constexpr double kDeg = 180.0 / kPi;
  std::vector<std::string> out;
  const auto& ps = trajectory.primitives();
  for (std::size_t k = 0; k < ps.size(); ++k) {
    const Primitive& p = ps[k];
    const std::string at = "primitive " + std::to_string(k) + " ";
    if (p.duration_s < limits.min_primitive_s * (1.0 - kRel))
      out.push_back(at + "lasts " + format_exact(p.duration_s) + " s, below min_primitive_s " +
                    format_exact(limits.min_primitive_s) + " s");
    if (p.airspeed_mps < vmin_mps * (1.0 - kRel) || p.airspeed_mps > vmax_mps * (1.0 + kRel))
      out.push_back(at + "airspeed " + format_exact(p.airspeed_mps) + " m/s is outside [" +
                    format_exact(vmin_mps) + ", " + format_exact(vmax_mps) + "] m/s");
    if (k > 0) {
      const double dv = std::abs(p.airspeed_mps - ps[k - 1].airspeed_mps);
      const double allowed = limits.max_accel_mps2 * std::min(p.duration_s, ps[k - 1].duration_s);
      if (dv > allowed * (1.0 + kRel) + 1e-12)
        out.push_back(at + "changes airspeed by " + format_exact(dv) + " m/s, above " +
                      format_exact(allowed) + " m/s (max_accel_mps2)");
    }
    if (!fixed_wing)
      continue;
    const double bank = bank_angle_rad(p, gravity_mps2) * kDeg;
    if (std::abs(bank) > limits.max_bank_deg * (1.0 + kRel))
      out.push_back(at + "banks " + format_exact(bank) + " deg, beyond max_bank_deg " +
                    format_exact(limits.max_bank_deg));
    const double before = k > 0 ? bank_angle_rad(ps[k - 1], gravity_mps2) * kDeg : 0.0;
    const double window = k > 0 ? roll_transition_s(ps[k - 1].duration_s, p.duration_s)
                                : roll_transition_s(p.duration_s, p.duration_s);
    const double allowed = limits.max_roll_rate_deg_s * window;
    if (std::abs(bank - before) > allowed * (1.0 + kRel) + 1e-9)
      out.push_back(at + "rolls " + format_exact(std::abs(bank - before)) + " deg in " +
                    format_exact(window) + " s, above max_roll_rate_deg_s " +
                    format_exact(limits.max_roll_rate_deg_s));
  }
  return out;
}

void gauss_legendre(std::size_t n, std::vector<double>& nodes, std::vector<double>& weights) {
  if (n == 0)
    throw InputError("gauss_legendre: need at least one node, got 0");
  nodes.assign(n, 0.0);
  weights.assign(n, 0.0);
  const auto nd = static_cast<double>(n);
  for (std::size_t i = 0; i < (n + 1) / 2; ++i) {
    // Tricomi's estimate of the i-th root, then Newton on P_n (converges in a few steps).
    double x = std::cos(kPi * (static_cast<double>(i) + 0.75) / (nd + 0.5));
    double dp = 1.0;
    for (int iteration = 0; iteration < 100; ++iteration) {
      double p0 = 1.0;
      double p1 = x;
      for (std::size_t k = 2; k <= n; ++k) {
        const auto kd = static_cast<double>(k);
        const double p2 = ((2.0 * kd - 1.0) * x * p1 - (kd - 1.0) * p0) / kd;
        p0 = p1;
        p1 = p2;
      }
      dp = nd * (x * p1 - p0) / (x * x - 1.0);  // P_n' from P_n = p1, P_(n-1) = p0
      const double step = p1 / dp;
      x -= step;
      if (std::abs(step) < 1e-15)
        break;
    }
    nodes[i] = -x;
    nodes[n - 1 - i] = x;
    const double w = 2.0 / ((1.0 - x * x) * dp * dp);
    weights[i] = w;
    weights[n - 1 - i] = w;
  }
}

void TrajectoryGoal::validate() const {
  if (!position_ned_m.allFinite())
    throw InputError("trajectory goal: position_ned_m must be finite");
  require_positive(position_tolerance_m, "trajectory goal position_tolerance_m");
  require_positive(altitude_tolerance_m, "trajectory goal altitude_tolerance_m");
  require_finite(heading_rad, "trajectory goal heading_rad");
  if (heading_tolerance_rad && !(*heading_tolerance_rad > 0.0 && *heading_tolerance_rad < kPi)) {
    throw InputError("trajectory goal heading_tolerance_rad must be in (0, pi), got " +
                     format_exact(*heading_tolerance_rad));
  }
}

void TrajectoryProblemOptions::validate() const {
  require_non_negative(lambda_per_s, "trajectory problem lambda_per_s");
  require_finite(min_altitude_m, "trajectory problem min_altitude_m");
  require_finite(max_altitude_m, "trajectory problem max_altitude_m");
  if (!(max_altitude_m > min_altitude_m)) {
    throw InputError("trajectory problem max_altitude_m (" + format_exact(max_altitude_m) +
                     ") must exceed min_altitude_m (" + format_exact(min_altitude_m) + ")");
  }
  require_non_negative(clearance_m, "trajectory problem clearance_m");
  require_non_negative(min_border_distance_m, "trajectory problem min_border_distance_m");
  require_non_negative(terrain_clearance_m, "trajectory problem terrain_clearance_m");
  require_non_negative(min_agl_m, "trajectory problem min_agl_m");
  if (!(max_agl_m > min_agl_m)) {
    throw InputError("trajectory problem max_agl_m (" + format_exact(max_agl_m) +
                     ") must exceed min_agl_m (" + format_exact(min_agl_m) + ")");
  }
  limits.validate();
  require_positive(max_turn_rate_radps, "trajectory problem max_turn_rate_radps");
  require_non_negative(max_climb_rate_mps, "trajectory problem max_climb_rate_mps");
  if (risk_budget_per_mission && risk_budget_per_h)
    throw InputError(
        "trajectory problem: give at most one of risk_budget_per_mission and "
        "risk_budget_per_h");
  if (risk_budget_per_mission)
    require_positive(*risk_budget_per_mission, "trajectory problem risk_budget_per_mission");
  if (risk_budget_per_h)
    require_positive(*risk_budget_per_h, "trajectory problem risk_budget_per_h");
  for (std::size_t k = 0; k < risk_correction_per_mission.size(); ++k)
    require_finite(risk_correction_per_mission[k],
                   "trajectory problem risk_correction_per_mission[" + std::to_string(k) + "]");
  for (std::size_t k = 0; k < risk_factor_per_primitive.size(); ++k)
    require_positive(risk_factor_per_primitive[k],
                     "trajectory problem risk_factor_per_primitive[" + std::to_string(k) + "]");
  if (!(trust_fraction > 0.0 && trust_fraction <= 1.0)) {
    throw InputError("trajectory problem trust_fraction must be in (0, 1], got " +
                     format_exact(trust_fraction));
  }
  require_finite(max_duration_factor, "trajectory problem max_duration_factor");
  if (!(max_duration_factor > 1.0)) {
    throw InputError("trajectory problem max_duration_factor must be > 1, got " +
                     format_exact(max_duration_factor));
  }
  require_positive(gravity_mps2, "trajectory problem gravity_mps2");
  if (quadrature_points > 64) {
    throw InputError("trajectory problem quadrature_points must be at most 64, got " +
                     std::to_string(quadrature_points));
  }
}

TrajectoryProblem::TrajectoryProblem(const RiskField& field, const RiskScene& scene,
                                     Trajectory start, const TrajectoryGoal& goal,
                                     const TrajectoryProblemOptions& options)
    : field_(field), scene_(scene), start_(std::move(start)), goal_(goal), options_(options) {
  goal_.validate();
  options_.validate();
  scene_.vehicle.validate();
  if (start_.empty())
    throw InputError("trajectory problem: the start trajectory has no primitives");
  const Vehicle& v = scene_.vehicle;
  const bool fixed = v.type == VehicleType::fixed_wing;
  if (!options_.risk_correction_per_mission.empty() &&
      options_.risk_correction_per_mission.size() != start_.size())
    throw InputError(
        "trajectory problem: " + std::to_string(options_.risk_correction_per_mission.size()) +
        " risk corrections for " + std::to_string(start_.size()) + " primitives");
  if (!options_.risk_factor_per_primitive.empty() &&
      options_.risk_factor_per_primitive.size() != start_.size())
    throw InputError(
        "trajectory problem: " + std::to_string(options_.risk_factor_per_primitive.size()) +
        " risk factors for " + std::to_string(start_.size()) + " primitives");
  const FlightLimits& lim = options_.limits;
  const double vmin =
      lim.min_airspeed_mps > 0.0 ? lim.min_airspeed_mps : (fixed ? 0.25 * v.cruise_speed_mps : 0.0);
  const double vmax = lim.max_airspeed_mps > 0.0
                          ? lim.max_airspeed_mps
                          : (fixed ? 2.0 * v.cruise_speed_mps : v.rotorcraft.max_speed_mps);
  if (!(vmax > vmin))
    throw InputError("trajectory problem: the airspeed band [" + format_exact(vmin) + ", " +
                     format_exact(vmax) + "] m/s is empty (planning min/max_airspeed_mps)");
  vmin_ = vmin;
  vmax_ = vmax;
  if (options_.clearance_m == 0.0)
    options_.clearance_m = field_.geometry().cell_m;
  // Scales: one unit of each variable moves the primitive's end by a similar few tens of
  // metres (10% of the speed or duration, 0.1 rad of heading change, 2 m of height), so the
  // solvers' quasi-Newton models start well conditioned.
  const double sv = 0.1 * v.cruise_speed_mps;
  std::vector<double> nodes;
  std::vector<double> weights;
  for (std::size_t k = 0; k < start_.size(); ++k) {
    const Primitive& p = start_.primitives()[k];
    const double dt = p.duration_s;
    const std::string where = "trajectory problem: start primitive " + std::to_string(k) + " ";
    // A start within rounding of the band (1e-9 relative: the time-averaged airspeed of blended
    // lattice primitives flown at the band's ends) is put onto it by start_point().
    constexpr double kRounding = 1e-9;
    if (p.airspeed_mps < vmin * (1.0 - kRounding) || p.airspeed_mps > vmax * (1.0 + kRounding)) {
      throw InputError(where + "airspeed " + format_exact(p.airspeed_mps) +
                       " m/s is outside the bounds [" + format_exact(vmin) + ", " +
                       format_exact(vmax) + "] m/s");
    }
    if (std::abs(p.turn_rate_radps) > options_.max_turn_rate_radps) {
      throw InputError(where + "turn rate " + format_exact(p.turn_rate_radps) +
                       " rad/s exceeds max_turn_rate_radps " +
                       format_exact(options_.max_turn_rate_radps));
    }
    const double climb = climb_rate_bound_mps(options_.max_climb_rate_mps, v.cruise_speed_mps);
    if (std::abs(p.climb_rate_mps) > climb) {
      throw InputError(where + "climb rate " + format_exact(p.climb_rate_mps) +
                       " m/s exceeds the bound " + format_exact(climb) + " m/s");
    }
    // min_primitive_s is a hard bound (a shorter start primitive is clamped by start_point()).
    const double lo[4] = {vmin, -climb, -options_.max_turn_rate_radps, lim.min_primitive_s};
    const double hi[4] = {vmax, climb, options_.max_turn_rate_radps,
                          std::max(options_.max_duration_factor * dt, 2.0 * lim.min_primitive_s)};
    const double sc4[4] = {sv, 2.0 / dt, 0.1 / dt, 0.1 * dt};
    const double at[4] = {p.airspeed_mps, p.climb_rate_mps, p.turn_rate_radps, p.duration_s};
    for (int i = 0; i < 4; ++i) {
      const double reach = options_.trust_fraction * (hi[i] - lo[i]);
      const double x0 = std::clamp(at[i], lo[i], hi[i]);
      scale_.push_back(sc4[i]);
      lower_.push_back(std::max(lo[i], x0 - reach) / sc4[i]);
      upper_.push_back(std::min(hi[i], x0 + reach) / sc4[i]);
    }
    std::size_t n = options_.quadrature_points;
    if (n == 0) {
      const auto cells = std::ceil(p.ground_length_m() / field_.geometry().cell_m);
      n = static_cast<std::size_t>(std::clamp(cells, 4.0, 24.0));
    }
    nodes_per_primitive_.push_back(n);
    // Clearance samples: spaced at most 2 x clearance along a primitive up to twice its start
    // length, so the 1-Lipschitz distance cannot dip below zero between two samples that keep
    // the clearance (longer primitives rely on the exact check of violations()).
    const double spacing = 2.0 * options_.clearance_m;
    clearance_samples_.push_back(static_cast<std::size_t>(
        std::clamp(std::ceil(2.0 * p.ground_length_m() / spacing), 2.0, 64.0)));
    gauss_legendre(n, nodes, weights);
    nodes_.push_back(nodes);
    weights_.push_back(weights);
  }
  // Rows for the limits above the terrain only where the altitude band does not already keep
  // them over the whole map (then the problem is the one without them, row for row).
  const auto& terrain = scene_.layers.terrain_height_m;
  const double highest =
      terrain ? *std::max_element(terrain->values().begin(), terrain->values().end()) : 0.0;
  const double lowest =
      terrain ? *std::min_element(terrain->values().begin(), terrain->values().end()) : 0.0;
  const bool band_keeps_min = highest + options_.min_agl_m <= options_.min_altitude_m;
  const bool band_keeps_max = lowest + options_.max_agl_m >= options_.max_altitude_m;
  floor_m_ = dilated_floor(scene_.layers, band_keeps_min
                                              ? -std::numeric_limits<double>::infinity()
                                              : options_.min_agl_m - options_.terrain_clearance_m);
  if (!band_keeps_max)
    ceiling_m_ = eroded_ceiling(scene_.layers, options_.max_agl_m);
  // The start pose and the goal are given: where either lies closer to the border than the
  // footprint's reach, the route may come as close as the closer of them (no nearer).
  footprint_reach_m_ =
      std::min({std::max(field_.scaling().footprint_reach_m, options_.min_border_distance_m),
                field_.border_distance_m(start_.start().position_ned_m.head<2>()),
                field_.border_distance_m(goal_.position_ned_m.head<2>())});
  footprint_reach_m_ = std::max(footprint_reach_m_, 0.0);
  add_constraint_names();
  const double start_value =
      surrogate_risk_per_mission(start_) + options_.lambda_per_s * start_.duration_s();
  objective_scale_ = start_value > 0.0 ? start_value : 1.0;
}

void TrajectoryProblem::add_constraint_names() {
  const bool fixed = scene_.vehicle.type == VehicleType::fixed_wing;
  for (std::size_t k = 0; k < start_.size(); ++k) {
    const std::string p = "primitive " + std::to_string(k) + " ";
    if (fixed) {
      constraint_names_.push_back(p + "load factor margin");
      constraint_names_.push_back(p + "lift coefficient margin");
    }
    constraint_names_.push_back(p + "power margin");
    if (!fixed)
      constraint_names_.push_back(p + "airspeed margin");
    const auto band = [&](const char* one_side, const char* other_side, const char* both) {
      if (options_.one_row_per_band) {
        constraint_names_.push_back(p + both);
      } else {
        constraint_names_.push_back(p + one_side);
        constraint_names_.push_back(p + other_side);
      }
    };
    band("airspeed above climb rate", "airspeed above sink rate",
         "airspeed above climb and sink rate");
    band("end above min altitude", "end below max altitude", "end within the altitude band");
    if (fixed) {
      band("bank (right)", "bank (left)", "bank (right and left)");
      band("roll rate (right)", "roll rate (left)", "roll rate (right and left)");
    }
    if (k > 0)
      band("acceleration", "deceleration", "acceleration and deceleration");
  }

  for (const char* name :
       {"goal north (short)", "goal north (beyond)", "goal east (short)", "goal east (beyond)"})
    constraint_names_.push_back(name);
  if (goal_.heading_tolerance_rad) {
    constraint_names_.push_back("goal heading (left)");
    constraint_names_.push_back("goal heading (right)");
  }
  constraint_names_.push_back("goal altitude (below)");
  constraint_names_.push_back("goal altitude (above)");
  for (std::size_t k = 0; k < start_.size(); ++k) {
    const std::string p = "primitive " + std::to_string(k) + " ";
    const std::string n = std::to_string(clearance_samples_[k]);
    if (options_.smooth_min_clearance) {
      const std::string of = " (smooth minimum of " + n + " samples)";
      constraint_names_.push_back(p + "clearance" + of);
      constraint_names_.push_back(p + "footprint inside the map" + of);
      if (floor_m_)
        constraint_names_.push_back(p + "terrain clearance" + of);
      if (ceiling_m_)
        constraint_names_.push_back(p + "below max_agl_m" + of);
      continue;
    }
    for (std::size_t i = 1; i <= clearance_samples_[k]; ++i) {
      const std::string at = " at " + std::to_string(i) + "/" + n;
      constraint_names_.push_back(p + "clearance" + at);
      constraint_names_.push_back(p + "footprint inside the map" + at);
      if (floor_m_)
        constraint_names_.push_back(p + "terrain clearance" + at);
      if (ceiling_m_)
        constraint_names_.push_back(p + "below max_agl_m" + at);
    }
  }
  if (options_.risk_budget_per_mission || options_.risk_budget_per_h)
    constraint_names_.push_back("risk budget");
}

std::vector<double> TrajectoryProblem::to_variables(const Trajectory& trajectory) const {
  if (trajectory.size() != start_.size()) {
    throw InputError("trajectory problem: trajectory has " + std::to_string(trajectory.size()) +
                     " primitives, the problem " + std::to_string(start_.size()));
  }
  std::vector<double> x(variable_count());
  for (std::size_t k = 0; k < trajectory.size(); ++k) {
    const Primitive& p = trajectory.primitives()[k];
    const double phys[4] = {p.airspeed_mps, p.climb_rate_mps, p.turn_rate_radps, p.duration_s};
    for (std::size_t i = 0; i < 4; ++i)
      x[4 * k + i] = phys[i] / scale_[4 * k + i];
  }
  return x;
}

Primitive TrajectoryProblem::primitive_of(const std::vector<double>& x, std::size_t k) const {
  Primitive p;
  p.airspeed_mps = x[4 * k] * scale_[4 * k];
  p.climb_rate_mps = x[4 * k + 1] * scale_[4 * k + 1];
  p.turn_rate_radps = x[4 * k + 2] * scale_[4 * k + 2];
  p.duration_s = x[4 * k + 3] * scale_[4 * k + 3];
  return p;
}

Trajectory TrajectoryProblem::to_trajectory(const std::vector<double>& x) const {
  if (x.size() != variable_count()) {
    throw InputError("trajectory problem: " + std::to_string(x.size()) + " variables given, " +
                     std::to_string(variable_count()) + " expected");
  }
  std::vector<Primitive> primitives;
  for (std::size_t k = 0; k < start_.size(); ++k) {
    for (std::size_t i = 0; i < 4; ++i)
      require_finite(x[4 * k + i], "trajectory problem variable " + std::to_string(4 * k + i));
    Primitive p = primitive_of(x, k);
    // A solver may end within its constraint tolerance of |hdot| = V; that sliver is clipped.
    const double excess = std::abs(p.climb_rate_mps) - p.airspeed_mps;
    if (excess > 0.0 && excess <= 1e-5 * scene_.vehicle.cruise_speed_mps)
      p.climb_rate_mps = std::copysign(p.airspeed_mps, p.climb_rate_mps);
    primitives.push_back(p);
  }
  return Trajectory(start_.start(), std::move(primitives));
}

std::vector<double> TrajectoryProblem::start_point() const {
  std::vector<double> x = to_variables(start_);
  for (std::size_t j = 0; j < x.size(); ++j)
    x[j] = std::clamp(x[j], lower_[j], upper_[j]);
  return x;
}

// The field at the footprint's centre (offset ahead along the heading), scaled for the
// primitive's airspeed and altitude, integrated over the primitive (Gauss-Legendre).
double TrajectoryProblem::primitive_risk(const Trajectory& trajectory, std::size_t k) const {
  const std::vector<double>& nodes = nodes_[k];
  const std::vector<double>& weights = weights_[k];
  const Primitive& p = trajectory.primitives()[k];
  const FlightScaling& s = field_.scaling();
  const double dt = p.duration_s;
  double sum = 0.0;
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const State st = trajectory.state_in_primitive(k, 0.5 * dt * (1.0 + nodes[i]));
    const Vec2 at = st.position_ne() +
                    s.offset_ahead_m * Vec2(std::cos(st.heading_rad), std::sin(st.heading_rad));
    sum += weights[i] * field_.rate_per_h(at) * s.factor(p.airspeed_mps, st.altitude_m());
  }
  const auto& factors = options_.risk_factor_per_primitive;
  return (factors.empty() ? 1.0 : factors[k]) * 0.5 * dt * sum / kSecondsPerHour;
}

std::vector<double> TrajectoryProblem::surrogate_primitive_risks(
    const Trajectory& trajectory) const {
  if (trajectory.size() != start_.size()) {
    throw InputError("trajectory problem: trajectory has " + std::to_string(trajectory.size()) +
                     " primitives, the problem " + std::to_string(start_.size()));
  }
  std::vector<double> out;
  for (std::size_t k = 0; k < trajectory.size(); ++k)
    out.push_back(primitive_risk(trajectory, k));
  return out;
}

double TrajectoryProblem::surrogate_risk_per_mission(const Trajectory& trajectory) const {
  double risk = 0.0;
  for (double r : surrogate_primitive_risks(trajectory))
    risk += r;
  for (double c : options_.risk_correction_per_mission)
    risk += c;
  return risk;
}

ProblemValues TrajectoryProblem::evaluate(const std::vector<double>& x) const {
  if (x.size() != variable_count()) {
    throw InputError("trajectory problem: " + std::to_string(x.size()) + " variables given, " +
                     std::to_string(variable_count()) + " expected");
  }
  return detail::ProblemKernel::values(*this, x);
}

SparseTrajectoryProblem::SparseTrajectoryProblem(const TrajectoryProblem& problem)
    : problem_(problem),
      lower_(problem.lower_bounds()),
      upper_(problem.upper_bounds()),
      structure_(detail::ProblemKernel::sparse_structure(problem)) {
  const std::size_t states = equality_count();
  lower_.resize(lower_.size() + states, -std::numeric_limits<double>::infinity());
  upper_.resize(upper_.size() + states, std::numeric_limits<double>::infinity());
  for (const detail::SparseEntry& e : structure_) {
    rows_.push_back(e.row);
    cols_.push_back(e.col);
  }
  detail::ProblemKernel::hessian_structure(problem, hessian_rows_, hessian_cols_, hessian_table_);
}

std::size_t SparseTrajectoryProblem::constraint_count() const {
  return problem_.constraint_count() + equality_count();
}

std::vector<double> SparseTrajectoryProblem::start_point() const {
  return point_of(problem_.start_point());
}

std::vector<double> SparseTrajectoryProblem::point_of(const std::vector<double>& x) const {
  if (x.size() != problem_.variable_count()) {
    throw InputError("sparse trajectory problem: " + std::to_string(x.size()) +
                     " primitive variables given, " + std::to_string(problem_.variable_count()) +
                     " expected");
  }
  std::vector<double> out = x;
  const std::vector<double> states = detail::ProblemKernel::states_of(problem_, x);
  out.insert(out.end(), states.begin(), states.end());
  return out;
}

ProblemValues SparseTrajectoryProblem::evaluate(const std::vector<double>& x) const {
  detail::Pass<double> pass;
  ProblemValues out;
  detail::ProblemKernel::sparse_pass(problem_, x, pass, out);
  return out;
}

SparseDerivatives SparseTrajectoryProblem::derivatives(const std::vector<double>& x) const {
  return detail::ProblemKernel::sparse_derivatives(problem_, structure_, x);
}

std::vector<double> SparseTrajectoryProblem::hessian(const std::vector<double>& x,
                                                     double objective_factor,
                                                     const std::vector<double>& multipliers) const {
  require_finite(objective_factor, "sparse trajectory problem objective factor");
  for (std::size_t i = 0; i < multipliers.size(); ++i)
    require_finite(multipliers[i], "sparse trajectory problem multiplier " + std::to_string(i));
  return detail::ProblemKernel::sparse_hessian(problem_, hessian_table_, hessian_rows_.size(), x,
                                               objective_factor, multipliers);
}

std::vector<double> SparseTrajectoryProblem::primitive_variables(
    const std::vector<double>& x) const {
  if (x.size() != variable_count()) {
    throw InputError("sparse trajectory problem: " + std::to_string(x.size()) +
                     " variables given, " + std::to_string(variable_count()) + " expected");
  }
  return std::vector<double>(x.begin(),
                             x.begin() + static_cast<std::ptrdiff_t>(problem_.variable_count()));
}

ProblemDerivatives TrajectoryProblem::exact_derivatives(const std::vector<double>& x) const {
  if (x.size() != variable_count()) {
    throw InputError("trajectory problem: " + std::to_string(x.size()) + " variables given, " +
                     std::to_string(variable_count()) + " expected");
  }
  return detail::ProblemKernel::derivatives(*this, x);
}

ProblemDerivatives TrajectoryProblem::derivatives(const std::vector<double>& x) const {
  ProblemDerivatives d;
  d.values = evaluate(x);
  d.evaluations = 1;
  const std::size_t n = variable_count();
  const std::size_t m = constraint_count();
  d.objective_gradient.assign(n, 0.0);
  d.constraint_jacobian.assign(m * n, 0.0);
  const double base_step = std::cbrt(std::numeric_limits<double>::epsilon());
  std::vector<double> probe = x;
  for (std::size_t j = 0; j < n; ++j) {
    const double h = base_step * std::max(1.0, std::abs(x[j]));
    double hi = x[j] + h;
    double lo = x[j] - h;
    if (hi > upper_[j])
      hi = x[j];
    if (lo < lower_[j])
      lo = x[j];
    if (hi == lo)
      continue;  // a bound interval narrower than the step: the derivative is not used
    auto at = [&](double value) {
      if (value == x[j])
        return d.values;
      probe[j] = value;
      ++d.evaluations;
      return evaluate(probe);
    };
    const ProblemValues up = at(hi);
    const ProblemValues down = at(lo);
    probe[j] = x[j];
    const double span = hi - lo;
    d.objective_gradient[j] = (up.objective - down.objective) / span;
    for (std::size_t i = 0; i < m; ++i)
      d.constraint_jacobian[i * n + j] = (up.constraints[i] - down.constraints[i]) / span;
  }
  return d;
}

std::vector<std::string> TrajectoryProblem::violations(const Trajectory& trajectory) const {
  std::vector<std::string> out;
  const auto feas = check_feasibility(trajectory, scene_.vehicle, scene_.reference_alt_msl_m,
                                      options_.gravity_mps2);
  for (std::size_t k = 0; k < feas.size(); ++k) {
    if (!feas[k].feasible)
      out.push_back("primitive " + std::to_string(k) + " infeasible: " + feas[k].reason);
  }
  const bool fixed = scene_.vehicle.type == VehicleType::fixed_wing;
  for (std::string& s : flight_limit_violations(trajectory, options_.limits, fixed, vmin_, vmax_,
                                                options_.gravity_mps2))
    out.push_back(std::move(s));
  for (std::size_t k = 0; k < feas.size(); ++k) {
    const double reserve = options_.limits.power_reserve_fraction * scene_.vehicle.max_power_w;
    if (feas[k].feasible && feas[k].power_margin_w < reserve) {
      out.push_back("primitive " + std::to_string(k) + " needs " +
                    format_exact(feas[k].power_required_w) + " W, above " +
                    format_exact(scene_.vehicle.max_power_w - reserve) +
                    " W (max power less the power_reserve_fraction)");
    }
  }
  // Altitude is linear in time within a primitive, so its ends bound it.
  constexpr double kSlack_m = 1e-6;  // rounding of the closed-form end states
  for (std::size_t k = 0; k <= trajectory.size(); ++k) {
    const double h = trajectory.primitive_start(k).altitude_m();
    if (h < options_.min_altitude_m - kSlack_m || h > options_.max_altitude_m + kSlack_m) {
      out.push_back("altitude " + format_exact(h) + " m at the start of primitive " +
                    std::to_string(k) + " is outside [" + format_exact(options_.min_altitude_m) +
                    ", " + format_exact(options_.max_altitude_m) + "] m");
    }
  }
  const State end = trajectory.end();
  const double miss = (end.position_ne() - goal_.position_ned_m.head<2>()).norm();
  if (miss > goal_.position_tolerance_m + kSlack_m) {
    out.push_back("end is " + format_exact(miss) + " m from the goal (tolerance " +
                  format_exact(goal_.position_tolerance_m) + " m)");
  }
  if (goal_.heading_tolerance_rad) {
    const double err = heading_error_rad(end.heading_rad, goal_.heading_rad);
    if (err > *goal_.heading_tolerance_rad + 1e-9) {
      out.push_back("end heading is " + format_exact(err) + " rad off the goal's (tolerance " +
                    format_exact(*goal_.heading_tolerance_rad) + " rad)");
    }
  }
  const double dh = std::abs(end.altitude_m() + goal_.position_ned_m.z());
  if (dh > goal_.altitude_tolerance_m + kSlack_m) {
    out.push_back("end altitude is " + format_exact(dh) + " m off the goal's (tolerance " +
                  format_exact(goal_.altitude_tolerance_m) + " m)");
  }
  const Layers& layers = scene_.layers;
  for (const State& s : trajectory.sample_by_distance(0.25 * layers.geometry().cell_m)) {
    const Vec2 p = s.position_ne();
    const std::string at = "track sample at (" + format_exact(p.x()) + ", " + format_exact(p.y()) +
                           ") m, t = " + format_exact(s.time_s) + " s";
    const auto cell = layers.geometry().cell_of(p);
    if (!cell) {
      out.push_back(at + " is outside the map");
      break;
    }
    const double reach = footprint_reach_m_;
    if (field_.border_distance_m(p) < reach - kSlack_m) {
      out.push_back(at + " is " + format_exact(field_.border_distance_m(p)) +
                    " m from the map border, within the footprint's reach of " +
                    format_exact(reach) + " m");
      break;
    }
    if (layers.is_no_fly(p)) {
      out.push_back(at + " is in a no-fly cell");
      break;
    }
    double ground = layers.terrain_at(p).value_or(0.0);
    if (layers.obstacle_height_m)
      ground += (*layers.obstacle_height_m)[*cell];
    if (s.altitude_m() - ground < options_.terrain_clearance_m - kSlack_m) {
      out.push_back(at + " is " + format_exact(s.altitude_m() - ground) +
                    " m above terrain and obstacles (clearance " +
                    format_exact(options_.terrain_clearance_m) + " m)");
      break;
    }
    const double agl = s.altitude_m() - layers.terrain_at(p).value_or(0.0);
    if (agl < options_.min_agl_m - kSlack_m || agl > options_.max_agl_m + kSlack_m) {
      out.push_back(at + " is " + format_exact(agl) + " m above the terrain, outside [" +
                    format_exact(options_.min_agl_m) + ", " + format_exact(options_.max_agl_m) +
                    "] m (altitude_limits)");
      break;
    }
  }
  return out;
}

}  // namespace riskplan
