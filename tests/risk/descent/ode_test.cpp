#include "riskplan/risk/descent/ode.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace riskplan {
namespace {

constexpr double kG = 9.81;

TEST(OdeTest, ExponentialGrowthReachesLevelAtExactTime) {
  // y' = y from 1 reaches e^2 at t = 2; rel_tol 1e-10 per step over ~ tens of steps keeps the
  // crossing time within 1e-8.
  const auto f = [](double, const OdeVector<1>& y) { return OdeVector<1>{y[0]}; };
  const auto hit = integrate_until<1>(f, 0.0, OdeVector<1>{1.0}, 0, std::exp(2.0));
  EXPECT_NEAR(hit.t, 2.0, 1e-8);
  EXPECT_NEAR(hit.y[0], std::exp(2.0), 1e-12 * std::exp(2.0));
}

TEST(OdeTest, LevelsAreReportedInOrderAtTheirCrossingTimes) {
  // y = t^2 passes 1, 4, 9 at t = 1, 2, 3; y'' constant, so the 5th-order step is exact and
  // only the root finder's 1e-14 stopping rule remains.
  const auto f = [](double t, const OdeVector<1>&) { return OdeVector<1>{2.0 * t}; };
  const std::vector<double> levels{1.0, 4.0, 9.0};
  std::vector<double> times;
  integrate_through_levels<1>(f, 0.0, OdeVector<1>{0.0}, 0, levels,
                              [&](std::size_t i, const OdeCrossing<1>& c) {
                                EXPECT_EQ(i, times.size());
                                times.push_back(c.t);
                              });
  ASSERT_EQ(times.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i)
    EXPECT_NEAR(times[i], static_cast<double>(i + 1), 1e-10);
}

TEST(OdeTest, LevelAtTheStartIsReportedImmediately) {
  const auto f = [](double, const OdeVector<1>&) { return OdeVector<1>{1.0}; };
  const auto hit = integrate_until<1>(f, 3.0, OdeVector<1>{5.0}, 0, 5.0);
  EXPECT_EQ(hit.t, 3.0);
}

TEST(OdeTest, UnsortedLevelsAndBadOptionsAreRefused) {
  const auto f = [](double, const OdeVector<1>&) { return OdeVector<1>{1.0}; };
  const std::vector<double> levels{2.0, 1.0};
  EXPECT_THROW(integrate_through_levels<1>(f, 0.0, OdeVector<1>{0.0}, 0, levels,
                                           [](std::size_t, const OdeCrossing<1>&) {}),
               InputError);
  OdeOptions bad;
  bad.rel_tol = 0.0;
  EXPECT_THROW(bad.validate(), InputError);
  bad = {};
  bad.abs_tol = std::nan("");
  EXPECT_THROW(bad.validate(), InputError);
  EXPECT_THROW(integrate_until<1>(f, 0.0, OdeVector<1>{0.0}, 3, 1.0), InputError);
}

TEST(OdeTest, ExhaustedStepBudgetThrows) {
  const auto f = [](double, const OdeVector<1>&) { return OdeVector<1>{1e-6}; };
  OdeOptions options;
  options.max_steps = 5;
  options.max_step = 1e-3;
  EXPECT_THROW(integrate_until<1>(f, 0.0, OdeVector<1>{0.0}, 0, 1.0, options), Error);
}

TEST(OdeTest, VerticalDropFromRestMatchesClosedForm) {
  // From rest the fall is 1D: y = (m/c) ln cosh(g t / Gamma), v = Gamma tanh(g t / Gamma).
  const double m = 3.75, c = 0.5 * 1.3 * 0.9 * 0.1, h = 80.0;
  const double gamma = std::sqrt(m * kG / c);
  const double t_exact = gamma / kG * std::acosh(std::exp(c * h / m));
  const auto s = solve_drag_descent({m, c, kG, h, 0.0, 0.0});
  EXPECT_NEAR(s.time_s, t_exact, 1e-8 * t_exact);  // integrator tolerance 1e-10 per step
  EXPECT_NEAR(s.vy_mps, gamma * std::tanh(kG * t_exact / gamma), 1e-8 * gamma);
  EXPECT_EQ(s.distance_m, 0.0);
  EXPECT_EQ(s.vx_mps, 0.0);
}

TEST(OdeTest, FallFromAboveTerminalSpeedSlowsDownAsClosedForm) {
  // v0 = 2 Gamma downwards: v = Gamma coth(g t/Gamma + K), coth K = 2, and
  // y = (m/c) ln(sinh(g t/Gamma + K) / sinh K).
  const double m = 1.4, c = 0.5 * 1.225 * 0.7 * 0.02, h = 150.0;
  const double gamma = std::sqrt(m * kG / c);
  const double k = std::atanh(0.5);  // acoth(2)
  const double arg = std::asinh(std::exp(c * h / m) * std::sinh(k));
  const double t_exact = (arg - k) * gamma / kG;
  const auto s = solve_drag_descent({m, c, kG, h, 0.0, 2.0 * gamma});
  EXPECT_NEAR(s.time_s, t_exact, 1e-8 * t_exact);
  EXPECT_NEAR(s.vy_mps, gamma / std::tanh(arg), 1e-8 * gamma);
}

TEST(OdeTest, NegligibleDragGivesTheParabola) {
  // c = 1e-9 kg/m over a 2 s fall changes the trajectory by ~1e-9 relative; the exact c = 0
  // branch is the parabola.
  const DragDescentProblem p{2.0, 1e-9, kG, 20.0, 10.0, -3.0};
  const auto s = solve_drag_descent(p);
  DragDescentProblem free = p;
  free.drag_factor_kgpm = 0.0;
  const auto f = solve_drag_descent(free);
  const double t = (3.0 + std::sqrt(9.0 + 2.0 * kG * 20.0)) / kG;
  EXPECT_NEAR(f.time_s, t, 1e-12 * t);
  EXPECT_NEAR(f.distance_m, 10.0 * t, 1e-12 * 10.0 * t);
  EXPECT_NEAR(s.time_s, f.time_s, 1e-7 * t);
  EXPECT_NEAR(s.distance_m, f.distance_m, 1e-7 * f.distance_m);
}

/// Classical RK4 with a fixed tiny step, written here as an independent reference.
DragDescentSolution rk4_reference(const DragDescentProblem& p, double dt) {
  double x = 0, y = 0, u = p.vx_mps, v = p.vy_mps, t = 0;
  const double k = p.drag_factor_kgpm / p.mass_kg, g = p.gravity_mps2;
  const auto acc = [&](double uu, double vv, double& au, double& av) {
    const double s = std::sqrt(uu * uu + vv * vv);
    au = -k * s * uu;
    av = g - k * s * vv;
  };
  while (true) {
    double a1u, a1v, a2u, a2v, a3u, a3v, a4u, a4v;
    acc(u, v, a1u, a1v);
    acc(u + 0.5 * dt * a1u, v + 0.5 * dt * a1v, a2u, a2v);
    acc(u + 0.5 * dt * a2u, v + 0.5 * dt * a2v, a3u, a3v);
    acc(u + dt * a3u, v + dt * a3v, a4u, a4v);
    const double nx = x + dt * (u + dt / 6 * (a1u + a2u + a3u));
    const double ny = y + dt * (v + dt / 6 * (a1v + a2v + a3v));
    const double nu = u + dt / 6 * (a1u + 2 * a2u + 2 * a3u + a4u);
    const double nv = v + dt / 6 * (a1v + 2 * a2v + 2 * a3v + a4v);
    if (ny >= p.altitude_m) {
      const double w = (p.altitude_m - y) / (ny - y);  // linear in the last tiny step
      return {t + w * dt, x + w * (nx - x), u + w * (nu - u), v + w * (nv - v)};
    }
    x = nx, y = ny, u = nu, v = nv, t += dt;
  }
}

TEST(OdeTest, CoupledDescentAgreesWithFixedStepRk4) {
  // RK4 at dt = 2e-4 s has global error ~1e-10; linear interpolation inside the last step adds
  // ~ g dt^2 / 8 ~ 5e-8 m. 1e-6 relative covers both with margin.
  const std::vector<DragDescentProblem> cases{
      {5.0, 0.052, kG, 60.0, 12.0, -15.0},  // the Fig. 1 example of 003
      {0.5, 0.147, kG, 100.0, 30.0, 5.0},   // light and draggy, fast
      {25.0, 0.006, kG, 10.0, 0.0, -5.0},   // heavy, hover with a climb
  };
  for (const auto& p : cases) {
    const auto ref = rk4_reference(p, 2e-4);
    const auto s = solve_drag_descent(p);
    EXPECT_NEAR(s.time_s, ref.time_s, 1e-6 * ref.time_s);
    EXPECT_NEAR(s.distance_m, ref.distance_m, 1e-6 * std::max(1.0, ref.distance_m));
    EXPECT_NEAR(s.vx_mps, ref.vx_mps, 1e-6 * std::max(1.0, std::abs(ref.vx_mps)));
    EXPECT_NEAR(s.vy_mps, ref.vy_mps, 1e-6 * std::abs(ref.vy_mps));
  }
}

TEST(OdeTest, StateAfterDelayFollowsTheVerticalClosedForm) {
  const double m = 16.0, c = 0.5 * 1.225 * 0.9 * 0.1;
  const double gamma = std::sqrt(m * kG / c);
  const auto s = drag_state_after({m, c, kG, 100.0, 0.0, 0.0}, 2.0);
  ASSERT_FALSE(s.reached_ground);
  EXPECT_EQ(s.time_s, 2.0);
  EXPECT_NEAR(s.fallen_m, m / c * std::log(std::cosh(kG * 2.0 / gamma)), 1e-8);
  EXPECT_NEAR(s.vy_mps, gamma * std::tanh(kG * 2.0 / gamma), 1e-8);
  const auto ground = drag_state_after({m, c, kG, 5.0, 10.0, 0.0}, 10.0);
  EXPECT_TRUE(ground.reached_ground);
  EXPECT_LT(ground.time_s, 10.0);
  EXPECT_EQ(ground.fallen_m, 5.0);
}

TEST(OdeTest, InvalidDragProblemsAreRefused) {
  EXPECT_THROW(solve_drag_descent({0.0, 0.1, kG, 10.0, 1.0, 0.0}), InputError);
  EXPECT_THROW(solve_drag_descent({1.0, -0.1, kG, 10.0, 1.0, 0.0}), InputError);
  EXPECT_THROW(solve_drag_descent({1.0, 0.1, kG, -1.0, 1.0, 0.0}), InputError);
  EXPECT_THROW(solve_drag_descent({1.0, 0.1, kG, 10.0, -1.0, 0.0}), InputError);
  EXPECT_THROW(solve_drag_descent({1.0, 0.1, kG, 10.0, 1.0, std::nan("")}), InputError);
  EXPECT_THROW(drag_state_after({1.0, 0.1, kG, 10.0, 1.0, 0.0}, -1.0), InputError);
}

}  // namespace
}  // namespace riskplan
