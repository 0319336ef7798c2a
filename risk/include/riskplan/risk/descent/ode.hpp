#pragma once
// An adaptive Dormand-Prince 5(4) integrator with location of level crossings, and the drag
// descent m v' = m g - c |v| v (003 eq 1) solved with it. The drag solution is the reference the
// closed forms are checked against and the source of the ballistic table (ballistic.hpp).

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>

#include "riskplan/core/error.hpp"

namespace riskplan {

/// Error control of the adaptive integrator. The local error of each step is kept below
/// abs_tol + rel_tol * |y| in every component (max norm).
struct OdeOptions {
  double rel_tol = 1e-10;     ///< relative tolerance per step, in (0, 0.1)
  double abs_tol = 1e-12;     ///< absolute tolerance per step, > 0
  double initial_step = 0.0;  ///< first step size; 0 chooses one from the tolerances
  double max_step = std::numeric_limits<double>::infinity();  ///< upper bound on the step, > 0
  std::size_t max_steps = 1'000'000;  ///< accepted + rejected steps before giving up, >= 1

  /// Throws InputError naming the field for a value outside its documented range.
  void validate() const;
};

template <std::size_t N>
using OdeVector = std::array<double, N>;

/// The state where a component first reached a level.
template <std::size_t N>
struct OdeCrossing {
  double t = 0.0;    ///< time of the crossing
  OdeVector<N> y{};  ///< state at that time
};

/// Result of one Dormand-Prince step from (t, y) with step h: the 5th-order solution, the
/// difference to the embedded 4th-order one, and f at the new point (first stage of the next
/// step, "first same as last").
template <std::size_t N>
struct DormandPrinceStep {
  OdeVector<N> y{};
  OdeVector<N> error{};
  OdeVector<N> f_end{};
};

/// One Dormand-Prince 5(4) step (Dormand & Prince 1980 tableau) of y' = f(t, y), given f0 = f(t,
/// y). f is called as f(t, y) -> OdeVector<N>.
template <std::size_t N, class F>
DormandPrinceStep<N> dormand_prince_step(F&& f, double t, const OdeVector<N>& y,
                                         const OdeVector<N>& f0, double h) {
  constexpr double c2 = 1.0 / 5, c3 = 3.0 / 10, c4 = 4.0 / 5, c5 = 8.0 / 9;
  constexpr double a21 = 1.0 / 5;
  constexpr double a31 = 3.0 / 40, a32 = 9.0 / 40;
  constexpr double a41 = 44.0 / 45, a42 = -56.0 / 15, a43 = 32.0 / 9;
  constexpr double a51 = 19372.0 / 6561, a52 = -25360.0 / 2187, a53 = 64448.0 / 6561,
                   a54 = -212.0 / 729;
  constexpr double a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247, a64 = 49.0 / 176,
                   a65 = -5103.0 / 18656;
  constexpr double b1 = 35.0 / 384, b3 = 500.0 / 1113, b4 = 125.0 / 192, b5 = -2187.0 / 6784,
                   b6 = 11.0 / 84;
  // Error weights: 5th-order minus embedded 4th-order coefficients.
  constexpr double e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920, e5 = -17253.0 / 339200,
                   e6 = 22.0 / 525, e7 = -1.0 / 40;
  OdeVector<N> tmp{};
  const OdeVector<N>& k1 = f0;
  for (std::size_t i = 0; i < N; ++i)
    tmp[i] = y[i] + h * a21 * k1[i];
  const OdeVector<N> k2 = f(t + c2 * h, tmp);
  for (std::size_t i = 0; i < N; ++i)
    tmp[i] = y[i] + h * (a31 * k1[i] + a32 * k2[i]);
  const OdeVector<N> k3 = f(t + c3 * h, tmp);
  for (std::size_t i = 0; i < N; ++i) {
    tmp[i] = y[i] + h * (a41 * k1[i] + a42 * k2[i] + a43 * k3[i]);
  }
  const OdeVector<N> k4 = f(t + c4 * h, tmp);
  for (std::size_t i = 0; i < N; ++i) {
    tmp[i] = y[i] + h * (a51 * k1[i] + a52 * k2[i] + a53 * k3[i] + a54 * k4[i]);
  }
  const OdeVector<N> k5 = f(t + c5 * h, tmp);
  for (std::size_t i = 0; i < N; ++i) {
    tmp[i] = y[i] + h * (a61 * k1[i] + a62 * k2[i] + a63 * k3[i] + a64 * k4[i] + a65 * k5[i]);
  }
  const OdeVector<N> k6 = f(t + h, tmp);
  DormandPrinceStep<N> out;
  for (std::size_t i = 0; i < N; ++i) {
    out.y[i] = y[i] + h * (b1 * k1[i] + b3 * k3[i] + b4 * k4[i] + b5 * k5[i] + b6 * k6[i]);
  }
  out.f_end = f(t + h, out.y);
  for (std::size_t i = 0; i < N; ++i) {
    out.error[i] =
        h * (e1 * k1[i] + e3 * k3[i] + e4 * k4[i] + e5 * k5[i] + e6 * k6[i] + e7 * out.f_end[i]);
  }
  return out;
}

namespace detail {

/// Max-norm of the step error relative to the tolerance (accept when <= 1).
template <std::size_t N>
double scaled_error(const OdeVector<N>& y0, const DormandPrinceStep<N>& step,
                    const OdeOptions& options) {
  double worst = 0.0;
  for (std::size_t i = 0; i < N; ++i) {
    const double scale =
        options.abs_tol + options.rel_tol * std::max(std::abs(y0[i]), std::abs(step.y[i]));
    worst = std::max(worst, std::abs(step.error[i]) / scale);
  }
  return worst;
}

/// First step from the size of the state and of its derivative (Hairer, Norsett & Wanner's
/// heuristic without the second-derivative refinement).
template <std::size_t N>
double initial_step(const OdeVector<N>& y, const OdeVector<N>& f0, const OdeOptions& options) {
  double d0 = 0.0, d1 = 0.0;
  for (std::size_t i = 0; i < N; ++i) {
    const double scale = options.abs_tol + options.rel_tol * std::abs(y[i]);
    d0 = std::max(d0, std::abs(y[i]) / scale);
    d1 = std::max(d1, std::abs(f0[i]) / scale);
  }
  return (d0 < 1e-5 || d1 < 1e-5) ? 1e-6 : 0.01 * d0 / d1;
}

/// Finds h' in (0, h] with y(t + h')[c] = level by safeguarded Newton iteration on full
/// Dormand-Prince steps from the start of the step, so the crossing has the integrator's order.
template <std::size_t N, class F>
OdeCrossing<N> locate_crossing(F& f, double t, const OdeVector<N>& y, const OdeVector<N>& f0,
                               double h, std::size_t component, double level) {
  double lo = 0.0, hi = h;
  double guess = h * (level - y[component]) /
                 (dormand_prince_step<N>(f, t, y, f0, h).y[component] - y[component]);
  if (!(guess > lo && guess < hi))
    guess = 0.5 * (lo + hi);
  OdeCrossing<N> best{t + hi, dormand_prince_step<N>(f, t, y, f0, hi).y};
  for (int iter = 0; iter < 60; ++iter) {
    const auto step = dormand_prince_step<N>(f, t, y, f0, guess);
    const double g = step.y[component] - level;
    best = {t + guess, step.y};
    if (std::abs(g) <= 1e-14 * std::max(1.0, std::abs(level)))
      break;
    if (g > 0) {
      hi = guess;
    } else {
      lo = guess;
    }
    const double slope = step.f_end[component];
    double next = slope > 0 ? guess - g / slope : 0.5 * (lo + hi);
    if (!(next > lo && next < hi))
      next = 0.5 * (lo + hi);
    if (hi - lo <= 1e-15 * std::max(1.0, std::abs(t + hi)))
      break;
    guess = next;
  }
  return best;
}

}  // namespace detail

/// Integrates y' = f(t, y) from (t0, y0) until component `component` reaches each of `levels`
/// (sorted ascending, all above y0[component]) while increasing, calling on_crossing(index,
/// OdeCrossing) for each in order. Each crossing is located to the integrator's order. Throws
/// InputError for invalid options or unsorted levels, and riskplan::Error when max_steps is
/// exhausted or the state stops being finite before the last level is reached.
template <std::size_t N, class F, class Levels, class OnCrossing>
void integrate_through_levels(F&& f, double t0, OdeVector<N> y, std::size_t component,
                              const Levels& levels, OnCrossing&& on_crossing,
                              const OdeOptions& options = {}) {
  options.validate();
  if (component >= N)
    throw InputError("ODE crossing component out of range");
  std::size_t next = 0;
  const std::size_t count = std::size(levels);
  for (std::size_t i = 1; i < count; ++i) {
    if (!(levels[i] >= levels[i - 1]))
      throw InputError("ODE crossing levels must be sorted");
  }
  while (next < count && levels[next] <= y[component]) {
    on_crossing(next, OdeCrossing<N>{t0, y});
    ++next;
  }
  if (next == count)
    return;
  double t = t0;
  OdeVector<N> f0 = f(t, y);
  double h =
      options.initial_step > 0.0 ? options.initial_step : detail::initial_step<N>(y, f0, options);
  h = std::min(h, options.max_step);
  for (std::size_t steps = 0; steps < options.max_steps; ++steps) {
    const auto step = dormand_prince_step<N>(f, t, y, f0, h);
    const double err = detail::scaled_error<N>(y, step, options);
    if (!std::isfinite(err)) {
      h *= 0.25;
      continue;
    }
    if (err <= 1.0) {
      while (next < count && step.y[component] >= levels[next]) {
        on_crossing(next, detail::locate_crossing<N>(f, t, y, f0, h, component, levels[next]));
        ++next;
      }
      if (next == count)
        return;
      t += h;
      y = step.y;
      f0 = step.f_end;
    }
    // Standard controller for a 5th-order method with safety factor 0.9, growth limited to 5x.
    const double factor = err > 0 ? 0.9 * std::pow(err, -0.2) : 5.0;
    h = std::min(options.max_step, h * std::clamp(factor, 0.2, 5.0));
  }
  throw Error("ODE integration did not reach level " + std::to_string(levels[next]) + " within " +
              std::to_string(options.max_steps) + " steps");
}

/// Convenience form of integrate_through_levels for one level: the state where component first
/// reaches `level`.
template <std::size_t N, class F>
OdeCrossing<N> integrate_until(F&& f, double t0, const OdeVector<N>& y0, std::size_t component,
                               double level, const OdeOptions& options = {}) {
  OdeCrossing<N> out;
  const std::array<double, 1> levels{level};
  integrate_through_levels<N>(
      f, t0, y0, component, levels, [&](std::size_t, const OdeCrossing<N>& c) { out = c; },
      options);
  return out;
}

/// Right-hand side of the drag descent in units of the terminal speed Gamma = sqrt(m g / c),
/// time Gamma / g and length m / c: u' = e_down - |u| u. State (x, y_down, u_x, u_y).
struct UnitDragRhs {
  OdeVector<4> operator()(double /*t*/, const OdeVector<4>& s) const {
    const double speed = std::sqrt(s[2] * s[2] + s[3] * s[3]);
    return {s[2], s[3], -speed * s[2], 1.0 - speed * s[3]};
  }
};

/// A 2D drag descent (003 eq 1) in the vertical plane: x along the flight direction, y down.
struct DragDescentProblem {
  double mass_kg = 1.0;           ///< m, > 0
  double drag_factor_kgpm = 0.0;  ///< c = 0.5 rho C_D A [kg/m], >= 0
  double gravity_mps2 = 9.80665;  ///< g, > 0
  double altitude_m = 0.0;        ///< height above ground, >= 0
  double vx_mps = 0.0;            ///< initial horizontal airspeed, >= 0
  double vy_mps = 0.0;            ///< initial vertical speed, down positive, finite

  /// Throws InputError naming the field for a value outside its documented range.
  void validate() const;
};

/// State at ground contact of a DragDescentProblem.
struct DragDescentSolution {
  double time_s = 0.0;      ///< time from the event to ground contact
  double distance_m = 0.0;  ///< horizontal distance travelled
  double vx_mps = 0.0;      ///< horizontal velocity at contact
  double vy_mps = 0.0;      ///< vertical velocity at contact, down positive
};

/// Solves m v' = m g - c |v| v (003 eq 1) from the initial state to ground contact with the
/// Dormand-Prince integrator (tolerances from options). Throws InputError for an invalid problem.
DragDescentSolution solve_drag_descent(const DragDescentProblem& problem,
                                       const OdeOptions& options = {});

/// State of a drag descent after a fixed time (the parachute deployment delay): position
/// (distance_m, fallen_m down positive) and velocity at t = duration_s, or the ground-contact
/// state with reached_ground = true when the ground comes first.
struct DragStateAtTime {
  bool reached_ground = false;  ///< true when the ground was hit before duration_s
  double time_s = 0.0;          ///< duration_s, or the contact time when reached_ground
  double distance_m = 0.0;      ///< horizontal distance travelled
  double fallen_m = 0.0;        ///< height lost (negative after a climb)
  double vx_mps = 0.0;          ///< horizontal velocity
  double vy_mps = 0.0;          ///< vertical velocity, down positive
};

/// Integrates the drag descent for `duration_s` (>= 0) seconds or until ground contact, whichever
/// comes first. Throws InputError for an invalid problem or a negative/non-finite duration.
DragStateAtTime drag_state_after(const DragDescentProblem& problem, double duration_s,
                                 const OdeOptions& options = {});

}  // namespace riskplan
