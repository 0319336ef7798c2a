// Each NLP backend must reach the optimum of a problem solved by hand (issue 11 part 6): the
// wrapper's "never worse" guarantee would let a backend that does nothing pass every other test.
//
// The problem: a uniform risk rate r0 [fatalities per flight hour] everywhere, lambda > 0, one
// straight primitive from (-1600, 200) heading east to a goal at (-1600, 1800) (tolerance 20 m,
// constrained as the square of half side 0.99 x 20 / sqrt(2) = 14.0007 m), airspeed band
// [14, 22] m/s. The cost (r0 / 3600 + lambda) T grows with the flight time T only, so the
// optimum flies straight and level (any turn or climb lengthens the path or slows the ground
// speed) at the top of the band, V* = 22 m/s, and stops at the near face of the goal square:
// T* = (1600 - 14.0007) / 22 = 72.0909 s. The start flies 18 m/s to the goal's centre (88.9 s).

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "nlp_test_scene.hpp"
#include "riskplan/optimizer/ipopt_solver.hpp"
#include "riskplan/optimizer/nlopt_solver.hpp"
#include "riskplan/optimizer/nlp_solver.hpp"
#include "riskplan_test/flyability.hpp"

namespace riskplan {
namespace {

constexpr double kNorth_m = -1600.0;
constexpr double kRate_per_h = 1e-4;

class KnownOptimumTest : public ::testing::TestWithParam<std::string> {
 protected:
  test::BlobScene blob;  // for the map, vehicle (a Talon) and the exact track checks
  RiskField field{Grid<double>(blob.layers().geometry(), kRate_per_h), std::nullopt};

  static Trajectory start() {
    return Trajectory(Pose{Vec3(kNorth_m, 200.0, -test::BlobScene::kAltitude_m), kPi / 2},
                      {Primitive{18.0, 0.0, 0.0, 1600.0 / 18.0}});
  }
  static TrajectoryGoal goal() {
    TrajectoryGoal g;
    g.position_ned_m = Vec3(kNorth_m, 1800.0, -test::BlobScene::kAltitude_m);
    g.position_tolerance_m = 20.0;
    g.altitude_tolerance_m = 5.0;
    return g;
  }
  static TrajectoryProblemOptions options() {
    TrajectoryProblemOptions o = test::BlobScene::options(1e-7);
    o.limits.min_airspeed_mps = 14.0;
    o.limits.max_airspeed_mps = 22.0;
    return o;
  }
};

TEST_P(KnownOptimumTest, ReachesTheHandDerivedOptimum) {
  const TrajectoryProblem problem(field, blob.scene(), start(), goal(), options());
  const auto solver = make_nlp_solver(GetParam());
  std::vector<double> x = problem.start_point();
  NlpOptions o;
  o.max_iterations = 300;
  o.relative_tolerance = 1e-10;
  const NlpSummary s = solver->solve(problem, x, o);
  const Trajectory t = problem.to_trajectory(x);
  ASSERT_EQ(t.size(), 1u);
  const Primitive& p = t.primitives()[0];
  const double half_side = 0.99 * 20.0 / std::sqrt(2.0);
  const double t_star = (1600.0 - half_side) / 22.0;
  // V* and T* to 1e-4 relative: the solvers stop within 1e-6 (scaled) of the active bound and
  // constraint, and COBYLA's last simplex step is of that order too; a backend that does not
  // move stays at 18 m/s and 88.9 s, 20% away.
  EXPECT_NEAR(p.airspeed_mps, 22.0, 22.0 * 1e-4) << s.status;
  EXPECT_NEAR(p.duration_s, t_star, t_star * 1e-4) << s.status;
  EXPECT_NEAR(p.turn_rate_radps, 0.0, 1e-4) << s.status;  // straight, to the same precision
  // Climbing only costs second-order ground speed (V cos gamma), so the objective pins the climb
  // rate loosely; the goal's altitude band (0.99 x 5 m over T*) bounds it.
  EXPECT_LE(std::abs(p.climb_rate_mps), 0.99 * 5.0 / t_star) << s.status;
  const double f_star = (kRate_per_h / 3600.0 + 1e-7) * t_star;
  const double f_start = (kRate_per_h / 3600.0 + 1e-7) * 1600.0 / 18.0;
  EXPECT_NEAR(s.final_objective * f_start, f_star, f_star * 1e-4);
  for (const std::string& v : problem.violations(t))
    ADD_FAILURE() << v;
  // The independent checker (tests/support), with the problem's band and default limits.
  test::FlyabilityLimits limits;
  limits.min_airspeed_mps = 14.0;
  limits.max_airspeed_mps = 22.0;
  for (const std::string& v : test::check_flyability(t, blob.scene().vehicle, limits, 0.0))
    ADD_FAILURE() << v;
}

INSTANTIATE_TEST_SUITE_P(Backends, KnownOptimumTest,
                         ::testing::Values("nlopt-slsqp", "nlopt-cobyla", "ipopt", "ipopt-exact"));

TEST(FlightLimitViolations, NameEachBrokenLimit) {
  const FlightLimits lim;
  // 1 s primitive, a 45 deg bank (V chidot = g), an 8 m/s jump between 2 s primitives.
  const double g = 9.80665;
  const Trajectory t(Pose{Vec3(0, 0, -100), 0.0},
                     {Primitive{20.0, 0.0, 0.0, 1.0}, Primitive{20.0, 0.0, g / 20.0, 2.0},
                      Primitive{12.0, 0.0, 0.0, 2.0}});
  const auto v = flight_limit_violations(t, lim, true, 10.0, 30.0, g);
  auto has = [&](const std::string& what) {
    for (const auto& s : v)
      if (s.find(what) != std::string::npos)
        return true;
    return false;
  };
  EXPECT_TRUE(has("primitive 0 lasts 1 s"));
  EXPECT_TRUE(has("primitive 1 banks 45"));
  EXPECT_TRUE(has("primitive 1 rolls 45"));
  EXPECT_TRUE(has("primitive 2 changes airspeed by 8"));
  // The independent checker finds the same three breaches (and nothing else: the band holds
  // both airspeeds and the Talon has the power for them).
  test::FlyabilityLimits band;
  band.min_airspeed_mps = 10.0;
  band.max_airspeed_mps = 30.0;
  const auto problems = test::check_flyability(t, test::talon(), band, 0.0, g);
  auto found = [&](const std::string& what) {
    for (const auto& s : problems)
      if (s.find(what) != std::string::npos)
        return true;
    return false;
  };
  EXPECT_TRUE(found("primitive 0: duration 1")) << problems.size();
  EXPECT_TRUE(found("primitive 1: bank 45")) << problems.size();
  EXPECT_TRUE(found("primitive 1: bank step 45")) << problems.size();
  EXPECT_TRUE(found("primitive 2: airspeed step 8")) << problems.size();
  // Primitive 2 rolls back from 45 deg to wings level in the same 1 s window: a fifth line.
  EXPECT_TRUE(found("primitive 2: bank step -45")) << problems.size();
  EXPECT_EQ(problems.size(), 5u);
}

}  // namespace
}  // namespace riskplan
