#include "riskplan/optimizer/nlopt_solver.hpp"

#include <gtest/gtest.h>

#include "nlp_test_scene.hpp"
#include "riskplan/primitives/feasibility.hpp"
#include "riskplan/risk/evaluators/dla_corridor.hpp"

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

TEST_F(NloptSolverTest, AStartOffTheGoalIsMovedOntoItEvenWhenTheSolverStopsAtOnce) {
  // The detour ends 20 m west of a goal with a 15 m tolerance; one evaluation stops SLSQP on
  // the start itself, so only the restoration of its final point (Gauss-Newton steps with the
  // exact Jacobian, nlp_support.hpp) can reach the goal.
  const Trajectory start = test::BlobScene::detour(250.0, 2);
  TrajectoryGoal goal = test::BlobScene::goal();
  goal.position_ned_m = start.end().position_ned_m + Vec3(0.0, 20.0, 0.0);
  goal.position_tolerance_m = 15.0;
  const TrajectoryProblem p(field, blob.scene(), start, goal, test::BlobScene::options(3e-8));
  ASSERT_FALSE(p.violations(start).empty());
  NlpOptions o;
  o.max_iterations = 1;
  const RefinementResult r = refine_trajectory(p, NloptSolver{}, dla, o);
  ASSERT_TRUE(r.improved) << r.reason;
  EXPECT_TRUE(p.violations(r.trajectory).empty());
  EXPECT_LE((r.trajectory.end().position_ne() - goal.position_ned_m.head<2>()).norm(),
            goal.position_tolerance_m);
  // A small move: the same route shifted by some 10 m keeps its risk within a quarter.
  EXPECT_NEAR(r.final_fatalities_per_mission, r.start_fatalities_per_mission,
              0.25 * r.start_fatalities_per_mission);
  // With central differences the final point is not restored, and the start is kept.
  o.derivatives = NlpDerivatives::central_differences;
  const RefinementResult c = refine_trajectory(p, NloptSolver{}, dla, o);
  EXPECT_FALSE(c.improved);
}

// The budget search stops a try it no longer needs through NlpOptions::stop_requested.
TEST_F(NloptSolverTest, AStopRequestEndsTheSolveAtTheNextEvaluation) {
  const TrajectoryProblem p(field, blob.scene(), test::BlobScene::detour(250.0, 2),
                            test::BlobScene::goal(), test::BlobScene::options(3e-8));
  NlpOptions o;
  o.max_iterations = 50;
  std::vector<double> free_x = p.start_point();
  const NlpSummary free_run = NloptSolver{}.solve(p, free_x, o);
  ASSERT_GT(free_run.iterations, 10u);  // so that a stop after 5 asks shows
  std::size_t asked = 0;
  o.stop_requested = [&asked] { return ++asked > 5; };
  std::vector<double> x = p.start_point();
  const NlpSummary stopped = NloptSolver{}.solve(p, x, o);
  EXPECT_EQ(stopped.status, "stopped");
  EXPECT_FALSE(stopped.converged);
  EXPECT_LE(stopped.iterations, 5u);
  // SLSQP evaluates f and g together: one ask each, and none after the stop.
  EXPECT_LE(asked, 2 * 5 + 2);
  EXPECT_EQ(x.size(), p.variable_count());
}

}  // namespace
}  // namespace riskplan
