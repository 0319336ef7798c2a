#include "riskplan/optimizer/trajectory_problem.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "nlp_test_scene.hpp"
#include "riskplan/core/error.hpp"
#include "riskplan/risk/dla_corridor.hpp"

namespace riskplan {
namespace {

class TrajectoryProblemTest : public ::testing::Test {
 protected:
  test::BlobScene blob;
  DlaCorridorEvaluator dla;
  RiskField field = RiskField::for_linear_evaluator(dla, blob.scene(), {100.0, 18.0});
};

TEST(GaussLegendre, IntegratesPolynomialsOfDegreeTwoNMinusOneExactly) {
  std::vector<double> x;
  std::vector<double> w;
  for (std::size_t n : {1u, 2u, 5u, 12u}) {
    gauss_legendre(n, x, w);
    for (std::size_t degree = 0; degree < 2 * n; ++degree) {
      double sum = 0.0;
      for (std::size_t i = 0; i < n; ++i)
        sum += w[i] * std::pow(x[i], static_cast<double>(degree));
      const double exact = degree % 2 == 1 ? 0.0 : 2.0 / static_cast<double>(degree + 1);
      EXPECT_NEAR(sum, exact, 1e-13) << n << " nodes, degree " << degree;  // rounding only
    }
  }
  EXPECT_THROW(gauss_legendre(0, x, w), InputError);
}

TEST_F(TrajectoryProblemTest, StartPointMapsBackToTheStartTrajectory) {
  const Trajectory start = test::BlobScene::detour(300.0, 2);
  const TrajectoryProblem p(field, blob.scene(), start, test::BlobScene::goal(),
                            test::BlobScene::options(1e-9));
  EXPECT_EQ(p.variable_count(), 4 * start.size());
  const Trajectory back = p.to_trajectory(p.start_point());
  for (std::size_t k = 0; k < start.size(); ++k) {
    EXPECT_NEAR(back.primitives()[k].airspeed_mps, start.primitives()[k].airspeed_mps, 1e-12);
    EXPECT_NEAR(back.primitives()[k].duration_s, start.primitives()[k].duration_s, 1e-12);
  }
  const auto x = p.start_point();
  for (std::size_t j = 0; j < x.size(); ++j) {
    EXPECT_LE(p.lower_bounds()[j], x[j]);
    EXPECT_GE(p.upper_bounds()[j], x[j]);
  }
}

TEST_F(TrajectoryProblemTest, AFeasibleStartSatisfiesEveryConstraintAndEveryExactCheck) {
  const TrajectoryProblem p(field, blob.scene(), test::BlobScene::detour(300.0, 2),
                            test::BlobScene::goal(), test::BlobScene::options(1e-9));
  const ProblemValues v = p.evaluate(p.start_point());
  ASSERT_EQ(v.constraints.size(), p.constraint_count());
  for (std::size_t i = 0; i < v.constraints.size(); ++i)
    EXPECT_GE(v.constraints[i], 0.0) << p.constraint_name(i);
  EXPECT_NEAR(v.objective, 1.0, 1e-12);  // scaled by its own start value
  EXPECT_TRUE(p.violations(p.start()).empty());
}

TEST_F(TrajectoryProblemTest, ViolationsNameTheGoalMissAndTheNoFlyCell) {
  TrajectoryGoal far = test::BlobScene::goal();
  far.position_ned_m.y() = 1700.0;  // 100 m short of where the detour ends
  const TrajectoryProblem p(field, blob.scene(), test::BlobScene::detour(300.0), far,
                            test::BlobScene::options(0.0));
  const auto v = p.violations(p.start());
  ASSERT_EQ(v.size(), 1u);
  EXPECT_NE(v[0].find("from the goal"), std::string::npos) << v[0];
  // A detour through the no-fly box (550 m north of the blob) is caught by the track check.
  const TrajectoryProblem q(field, blob.scene(), test::BlobScene::detour(550.0),
                            test::BlobScene::goal(), test::BlobScene::options(0.0));
  const auto w = q.violations(q.start());
  ASSERT_FALSE(w.empty());
  EXPECT_NE(w.back().find("no-fly"), std::string::npos) << w.back();
  // ... and the smooth clearance constraint is negative there too.
  const ProblemValues values = q.evaluate(q.start_point());
  EXPECT_LT(*std::min_element(values.constraints.begin(), values.constraints.end()), 0.0);
}

TEST_F(TrajectoryProblemTest, FiniteDifferenceDerivativesAgreeWithARichardsonReference) {
  const TrajectoryProblem p(field, blob.scene(), test::BlobScene::detour(300.0, 2),
                            test::BlobScene::goal(), test::BlobScene::options(1e-9));
  const auto x = p.start_point();
  const ProblemDerivatives d = p.derivatives(x);
  const std::size_t n = p.variable_count();
  const std::size_t m = p.constraint_count();
  // Reference: Richardson extrapolation of central differences at h and h/2, (4 D(h/2) - D(h))
  // / 3, error O(h^4) where the surrogate is smooth; h = 1e-3 is 170 times the solver's step.
  auto central = [&](std::size_t j, double h) {
    auto xp = x;
    auto xm = x;
    xp[j] += h;
    xm[j] -= h;
    const ProblemValues a = p.evaluate(xp);
    const ProblemValues b = p.evaluate(xm);
    std::vector<double> out(m + 1);
    out[0] = (a.objective - b.objective) / (2 * h);
    for (std::size_t i = 0; i < m; ++i)
      out[i + 1] = (a.constraints[i] - b.constraints[i]) / (2 * h);
    return out;
  };
  double worst = 0.0;
  double largest = 0.0;
  for (std::size_t j = 0; j < n; ++j) {
    const auto d1 = central(j, 1e-3);
    const auto d2 = central(j, 5e-4);
    for (std::size_t i = 0; i <= m; ++i) {
      const double ref = (4.0 * d2[i] - d1[i]) / 3.0;
      const double fd = i == 0 ? d.objective_gradient[j] : d.constraint_jacobian[(i - 1) * n + j];
      worst = std::max(worst, std::abs(fd - ref));
      largest = std::max(largest, std::abs(ref));
    }
  }
  EXPECT_GT(largest, 0.1);  // the derivatives are of order one after scaling
  // The bicubic field's second derivative jumps on cell lines, so a difference across one is
  // only O(h) accurate: with h = 1e-3 and jumps of order one, 1e-3 of the largest entry bounds
  // the disagreement; away from cell lines the two agree to ~1e-8.
  EXPECT_LT(worst, 1e-3 * largest);
  EXPECT_EQ(d.evaluations, 2 * n + 1);  // no variable sits on a bound at this start
}

TEST_F(TrajectoryProblemTest, SurrogateRiskIsCloseToTheExactDlaRisk) {
  const TrajectoryProblem p(field, blob.scene(), test::BlobScene::detour(300.0, 2),
                            test::BlobScene::goal(), test::BlobScene::options(0.0));
  for (const Trajectory& t :
       {test::BlobScene::detour(300.0, 2), test::BlobScene::detour(100.0, 2)}) {
    const double exact = dla.evaluate(t, blob.scene()).fatalities_per_mission;
    const double surrogate = p.surrogate_risk_per_mission(t);
    // The surrogate ignores the footprint's ~80 m offset ahead of the vehicle and smooths by
    // 40 m; over a blob of sigma 250 m that moves the total by a few per cent, not tens.
    EXPECT_NEAR(surrogate, exact, 0.1 * exact);
  }
}

TEST_F(TrajectoryProblemTest, RefusesAnEmptyStartAndAStartOutsideTheBounds) {
  EXPECT_THROW(TrajectoryProblem(field, blob.scene(), Trajectory{}, test::BlobScene::goal()),
               InputError);
  TrajectoryProblemOptions o = test::BlobScene::options(0.0);
  o.limits.max_airspeed_mps = 15.0;  // the detour flies at 18 m/s
  try {
    TrajectoryProblem(field, blob.scene(), test::BlobScene::detour(), test::BlobScene::goal(), o);
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("start primitive 0 airspeed 18"), std::string::npos)
        << e.what();
  }
  o = test::BlobScene::options(-1.0);
  EXPECT_THROW(
      TrajectoryProblem(field, blob.scene(), test::BlobScene::detour(), test::BlobScene::goal(), o),
      InputError);
}

}  // namespace
}  // namespace riskplan
