#include "riskplan/optimizer/ipopt_solver.hpp"

#include <gtest/gtest.h>

#include "nlp_test_scene.hpp"
#include "riskplan/optimizer/nlopt_solver.hpp"
#include "riskplan/risk/dla_corridor.hpp"

namespace riskplan {
namespace {

TEST(IpoptSolver, LowersTheRiskAndAgreesWithNloptWithinFivePercent) {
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
  const RefinementResult b = refine_trajectory(p, NloptSolver{}, dla);
  ASSERT_TRUE(a.improved) << a.reason;
  ASSERT_TRUE(b.improved) << b.reason;
  EXPECT_EQ(a.summary.solver, "ipopt");
  for (const RefinementResult* r : {&a, &b}) {
    EXPECT_LE(r->final_fatalities_per_mission, r->start_fatalities_per_mission);
    EXPECT_TRUE(p.violations(r->trajectory).empty());
  }
  // Measured: 2.61e-7 and 2.63e-7 (0.9% apart) from 1.12e-6; 5% is the bound.
  EXPECT_NEAR(a.final_fatalities_per_mission, b.final_fatalities_per_mission,
              0.05 * b.final_fatalities_per_mission);
}

}  // namespace
}  // namespace riskplan
