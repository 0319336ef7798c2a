#include "riskplan/optimizer/nlopt_solver.hpp"

#include <gtest/gtest.h>

#include "nlp_test_scene.hpp"
#include "riskplan/primitives/feasibility.hpp"
#include "riskplan/risk/dla_corridor.hpp"

namespace riskplan {
namespace {

class NloptSolverTest : public ::testing::Test {
 protected:
  test::BlobScene blob;  // with the no-fly box north of the blob
  DlaCorridorEvaluator dla;
  RiskField field = RiskField::for_linear_evaluator(dla, blob.scene(), {100.0, 18.0});
};

TEST_F(NloptSolverTest, SlsqpLowersTheRiskOfADetourAndKeepsEveryRule) {
  const TrajectoryProblem p(field, blob.scene(), test::BlobScene::detour(250.0, 2),
                            test::BlobScene::goal(), test::BlobScene::options(3e-8));
  const RefinementResult r = refine_trajectory(p, NloptSolver{}, dla);
  ASSERT_TRUE(r.improved) << r.reason;
  EXPECT_EQ(r.summary.solver, "nlopt-slsqp");
  EXPECT_GT(r.summary.iterations, 0u);
  EXPECT_GT(r.summary.evaluations, r.summary.iterations);
  // The detour skirts the blob 250 m from its centre: moving out (or flying faster past it)
  // must lower the exact risk, not only the surrogate's.
  EXPECT_LT(r.final_fatalities_per_mission, 0.8 * r.start_fatalities_per_mission);
  EXPECT_LT(r.final_objective, r.start_objective);
  // The rules, checked here directly rather than through violations().
  for (const auto& f : check_feasibility(r.trajectory, blob.scene().vehicle, 0.0))
    EXPECT_TRUE(f.feasible) << f.reason;
  const TrajectoryGoal goal = test::BlobScene::goal();
  const State end = r.trajectory.end();
  EXPECT_LE((end.position_ne() - goal.position_ned_m.head<2>()).norm(), goal.position_tolerance_m);
  EXPECT_LE(std::abs(end.altitude_m() + goal.position_ned_m.z()), goal.altitude_tolerance_m);
  for (const State& s : r.trajectory.sample_by_distance(2.0)) {
    ASSERT_TRUE(blob.layers().geometry().contains(s.position_ne()));
    ASSERT_FALSE(blob.layers().is_no_fly(s.position_ne())) << s.time_s;
    ASSERT_GE(s.altitude_m(), 60.0 - 1e-6);  // the problem's altitude band, rounding slack
    ASSERT_LE(s.altitude_m(), 120.0 + 1e-6);
  }
}

TEST_F(NloptSolverTest, CobylaNeverReturnsAWorseOrInfeasibleTrajectory) {
  const TrajectoryProblem p(field, blob.scene(), test::BlobScene::detour(250.0, 1),
                            test::BlobScene::goal(), test::BlobScene::options(3e-8));
  NlpOptions o;
  o.max_iterations = 40;
  const RefinementResult r = refine_trajectory(p, NloptSolver(NloptAlgorithm::cobyla), dla, o);
  EXPECT_EQ(r.summary.solver, "nlopt-cobyla");
  EXPECT_LE(r.final_objective, r.start_objective);
  EXPECT_TRUE(p.violations(r.trajectory).empty());
  EXPECT_EQ(r.improved, r.reason.empty()) << r.reason;
}

}  // namespace
}  // namespace riskplan
