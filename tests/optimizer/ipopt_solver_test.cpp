#include "riskplan/optimizer/ipopt_solver.hpp"

#include <gtest/gtest.h>

#include "nlp_test_scene.hpp"
#include "riskplan/optimizer/nlopt_solver.hpp"
#include "riskplan/risk/evaluators/dla_corridor.hpp"

namespace riskplan {
namespace {

TEST(IpoptSolver, LowersTheRiskWithinTheFlightLimitsAsNloptDoes) {
  // Without the no-fly box there is one way around the blob, so both backends find the same
  // optimum (with the box, a detour between blob and box is a second local optimum).
  test::BlobScene blob(false);
  const DlaCorridorEvaluator dla;
  const RiskField field = RiskField::for_linear_evaluator(dla, blob.scene(), {100.0, 18.0});
  const TrajectoryProblem p(field, blob.scene(), test::BlobScene::detour(250.0, 2),
                            test::BlobScene::goal(), test::BlobScene::options(3e-8));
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

}  // namespace
}  // namespace riskplan
