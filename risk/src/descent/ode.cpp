#include "riskplan/risk/descent/ode.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include "riskplan/core/format.hpp"

namespace riskplan {

void OdeOptions::validate() const {
  if (!(rel_tol > 0.0 && rel_tol < 0.1)) {
    throw InputError("ODE rel_tol must be in (0, 0.1), got " + format_exact(rel_tol));
  }
  require_positive(abs_tol, "ODE abs_tol");
  if (!(initial_step >= 0.0) || std::isinf(initial_step)) {
    throw InputError("ODE initial_step must be finite and >= 0, got " + format_exact(initial_step));
  }
  if (!(max_step > 0.0)) {
    throw InputError("ODE max_step must be > 0, got " + format_exact(max_step));
  }
  if (max_steps < 1)
    throw InputError("ODE max_steps must be >= 1");
}

void DragDescentProblem::validate() const {
  require_positive(mass_kg, "drag descent mass_kg");
  require_non_negative(drag_factor_kgpm, "drag descent drag_factor_kgpm");
  require_positive(gravity_mps2, "drag descent gravity_mps2");
  require_non_negative(altitude_m, "drag descent altitude_m");
  require_non_negative(vx_mps, "drag descent vx_mps");
  require_finite(vy_mps, "drag descent vy_mps");
}

namespace {

/// Drag-free fall (c = 0): the parabola of 000, in its cancellation-free form.
DragDescentSolution drag_free(const DragDescentProblem& p) {
  const double root = std::sqrt(p.vy_mps * p.vy_mps + 2.0 * p.gravity_mps2 * p.altitude_m);
  const double t =
      p.vy_mps >= 0.0 ? 2.0 * p.altitude_m / (p.vy_mps + root) : (root - p.vy_mps) / p.gravity_mps2;
  return {t, p.vx_mps * t, p.vx_mps, p.vy_mps + p.gravity_mps2 * t};
}

/// The scales that make the drag descent parameter-free (UnitDragRhs).
struct DragScales {
  double speed;   // Gamma = sqrt(m g / c)
  double time;    // Gamma / g
  double length;  // m / c
};

DragScales scales_of(const DragDescentProblem& p) {
  const double gamma = std::sqrt(p.mass_kg * p.gravity_mps2 / p.drag_factor_kgpm);
  return {gamma, gamma / p.gravity_mps2, p.mass_kg / p.drag_factor_kgpm};
}

/// The absolute tolerance is meant for states of size 1; nearly drag-free falls have unit
/// heights c h / m far below 1, so it is scaled down with them to keep the relative accuracy.
OdeOptions scaled_options(OdeOptions options, double unit_height) {
  options.abs_tol *= std::min(1.0, unit_height);
  return options;
}

}  // namespace

DragDescentSolution solve_drag_descent(const DragDescentProblem& problem,
                                       const OdeOptions& options) {
  problem.validate();
  options.validate();
  if (problem.altitude_m == 0.0)
    return {0.0, 0.0, problem.vx_mps, problem.vy_mps};
  if (problem.drag_factor_kgpm == 0.0)
    return drag_free(problem);
  const DragScales s = scales_of(problem);
  const OdeVector<4> start{0.0, 0.0, problem.vx_mps / s.speed, problem.vy_mps / s.speed};
  const double height = problem.altitude_m / s.length;
  const auto hit =
      integrate_until<4>(UnitDragRhs{}, 0.0, start, 1, height, scaled_options(options, height));
  return {hit.t * s.time, hit.y[0] * s.length, hit.y[2] * s.speed, hit.y[3] * s.speed};
}

DragStateAtTime drag_state_after(const DragDescentProblem& problem, double duration_s,
                                 const OdeOptions& options) {
  problem.validate();
  options.validate();
  require_non_negative(duration_s, "drag descent duration_s");
  const auto on_ground = [&] {
    const DragDescentSolution g = solve_drag_descent(problem, options);
    return DragStateAtTime{true, g.time_s, g.distance_m, problem.altitude_m, g.vx_mps, g.vy_mps};
  };
  if (problem.altitude_m == 0.0)
    return on_ground();
  if (duration_s == 0.0)
    return {false, 0.0, 0.0, 0.0, problem.vx_mps, problem.vy_mps};
  if (problem.drag_factor_kgpm == 0.0) {
    const double t = duration_s;
    const double g = problem.gravity_mps2;
    const double fallen = problem.vy_mps * t + 0.5 * g * t * t;
    if (fallen >= problem.altitude_m)
      return on_ground();
    return {false, t, problem.vx_mps * t, fallen, problem.vx_mps, problem.vy_mps + g * t};
  }
  const DragScales s = scales_of(problem);
  // The unit drag state with time appended as a fifth, steadily increasing component. The
  // integration may run past the ground (the ODE does not know about it); then the ground
  // contact is what the caller gets.
  const auto rhs = [](double t, const OdeVector<5>& y) {
    const auto d = UnitDragRhs{}(t, {y[0], y[1], y[2], y[3]});
    return OdeVector<5>{d[0], d[1], d[2], d[3], 1.0};
  };
  const OdeVector<5> start{0.0, 0.0, problem.vx_mps / s.speed, problem.vy_mps / s.speed, 0.0};
  const auto at = integrate_until<5>(rhs, 0.0, start, 4, duration_s / s.time,
                                     scaled_options(options, problem.altitude_m / s.length));
  const double fallen = at.y[1] * s.length;
  if (fallen >= problem.altitude_m)
    return on_ground();
  return {false, duration_s, at.y[0] * s.length, fallen, at.y[2] * s.speed, at.y[3] * s.speed};
}

}  // namespace riskplan
