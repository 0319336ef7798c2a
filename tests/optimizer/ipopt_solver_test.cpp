#include "riskplan/optimizer/ipopt_solver.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "nlp_test_scene.hpp"
#include "riskplan/optimizer/nlopt_solver.hpp"
#include "riskplan/risk/evaluators/dla_corridor.hpp"

namespace riskplan {
namespace {

// The blob scene without its no-fly box and a detour of the blob's north side.
class IpoptSolverTest : public ::testing::Test {
 protected:
  test::BlobScene blob{false};
  DlaCorridorEvaluator dla;
  RiskField field = RiskField::for_linear_evaluator(dla, blob.scene(), {100.0, 18.0});
  TrajectoryProblem p{field, blob.scene(), test::BlobScene::detour(250.0, 2),
                      test::BlobScene::goal(), test::BlobScene::options(3e-8)};
};

TEST_F(IpoptSolverTest, LowersTheRiskWithinTheFlightLimitsAsNloptDoes) {
  // Without the no-fly box there is one way around the blob, so both backends find the same
  // optimum (with the box, a detour between blob and box is a second local optimum).
  NlpOptions o;
  o.max_iterations = 150;  // Ipopt's risk no longer changes after ~150 iterations (measured)
  const RefinementResult a = refine_trajectory(p, IpoptSolver{}, dla, o);
  const RefinementResult b = refine_trajectory(p, NloptSolver{}, dla, o);
  ASSERT_TRUE(a.improved) << a.reason;
  ASSERT_TRUE(b.improved) << b.reason;
  EXPECT_EQ(a.summary.solver, "ipopt");
  for (const RefinementResult* r : {&a, &b}) {
    EXPECT_LE(r->final_fatalities_per_mission, r->start_fatalities_per_mission);
    EXPECT_TRUE(p.violations(r->trajectory).empty());
  }
  // Both backends must lower the exact risk within the flight limits. Since the NLP keeps the
  // bank, roll-rate and acceleration limits (issue 11) the two no longer meet at one optimum on
  // this scene (measured: Ipopt 2.63e-7, SLSQP 3.93e-7, from 1.12e-6); that each backend reaches
  // a known optimum is shown by nlp_known_optimum_test.cpp.
  EXPECT_LT(a.final_fatalities_per_mission, 0.5 * a.start_fatalities_per_mission);
  EXPECT_LT(b.final_fatalities_per_mission, 0.5 * b.start_fatalities_per_mission);
}

// Ipopt reads ./ipopt.opt unless told not to: a stray file there would change routes unseen.
TEST_F(IpoptSolverTest, AnOptionsFileInTheWorkingDirectoryChangesNothing) {
  NlpOptions o;
  o.max_iterations = 30;
  std::vector<double> plain = p.start_point();
  const NlpSummary a = IpoptSolver{}.solve(p, plain, o);
  ASSERT_GT(a.iterations, 1u);  // so that the file's one-iteration limit would show
  const test::TempDir dir;
  test::write_text(dir / "ipopt.opt", "max_iter 1\n");
  const std::filesystem::path before = std::filesystem::current_path();
  std::filesystem::current_path(dir.path());
  std::vector<double> in_dir = p.start_point();
  const NlpSummary b = IpoptSolver{}.solve(p, in_dir, o);
  std::filesystem::current_path(before);
  EXPECT_EQ(b.iterations, a.iterations);
  EXPECT_EQ(in_dir, plain);
}

// The budget search stops a try it no longer needs through NlpOptions::stop_requested.
TEST_F(IpoptSolverTest, AStopRequestEndsTheSolveAfterTheIteration) {
  NlpOptions o;
  o.max_iterations = 30;
  std::size_t asked = 0;
  o.stop_requested = [&asked] { return ++asked > 3; };
  std::vector<double> x = p.start_point();
  const NlpSummary stopped = IpoptSolver{}.solve(p, x, o);
  EXPECT_EQ(stopped.status, "stopped");
  EXPECT_FALSE(stopped.converged);
  EXPECT_EQ(asked, 4u);  // once per iteration (iteration 0 included), none after the stop
  EXPECT_LE(stopped.iterations, 3u);
  EXPECT_EQ(x.size(), p.variable_count());
}

}  // namespace
}  // namespace riskplan
