#include "riskplan/optimizer/nlp_solver.hpp"

#include <gtest/gtest.h>

#include "nlp_test_scene.hpp"
#include "riskplan/core/error.hpp"
#include "riskplan/risk/evaluators/dla_corridor.hpp"

namespace riskplan {
namespace {

class NlpSolverTest : public ::testing::Test {
 protected:
  test::BlobScene blob;
  DlaCorridorEvaluator dla;
  RiskField field = RiskField::for_linear_evaluator(dla, blob.scene(), {100.0, 18.0});
};

TEST_F(NlpSolverTest, OneIterationNeverReturnsAWorseOrInfeasibleTrajectory) {
  const TrajectoryProblem p(field, blob.scene(), test::BlobScene::detour(250.0, 2),
                            test::BlobScene::goal(), test::BlobScene::options(3e-8));
  NlpOptions o;
  o.max_iterations = 1;
  for (const char* name : {"nlopt", "nlopt-cobyla", "ipopt", "ipopt-exact"}) {
    const RefinementResult r = refine_trajectory(p, *make_nlp_solver(name), dla, o);
    EXPECT_LE(r.final_objective, r.start_objective) << name;
    EXPECT_TRUE(p.violations(r.trajectory).empty()) << name;
    EXPECT_FALSE(r.summary.converged) << name;  // one iteration cannot converge here
    if (!r.improved) {
      EXPECT_FALSE(r.reason.empty()) << name;
      EXPECT_EQ(r.trajectory.primitives(), p.start().primitives()) << name;
      EXPECT_EQ(r.improvement(), 0.0) << name;
    }
  }
}

TEST_F(NlpSolverTest, KeepsTheStartAndSaysWhyWhenTheGoalCannotBeReached) {
  // The goal lies 150 m east of the map: no track that stays on the map can end there.
  TrajectoryGoal goal = test::BlobScene::goal();
  goal.position_ned_m.y() = 2150.0;
  const TrajectoryProblem p(field, blob.scene(), test::BlobScene::detour(250.0), goal,
                            test::BlobScene::options(0.0));
  const RefinementResult r = refine_trajectory(p, *make_nlp_solver("nlopt"), dla);
  EXPECT_FALSE(r.improved);
  EXPECT_EQ(r.trajectory.primitives(), p.start().primitives());
  EXPECT_FALSE(r.start_violations.empty());
  EXPECT_NE(r.start_violations.front().find("from the goal"), std::string::npos);
  EXPECT_NE(r.reason.find("breaks constraints"), std::string::npos) << r.reason;
}

TEST(NlpSolverFactory, KnowsTheBackendsByNameAndRefusesOthers) {
  EXPECT_EQ(make_nlp_solver("nlopt")->name(), "nlopt-slsqp");
  EXPECT_EQ(make_nlp_solver("cobyla")->name(), "nlopt-cobyla");
  EXPECT_EQ(make_nlp_solver("ipopt")->name(), "ipopt");
  EXPECT_EQ(make_nlp_solver("ipopt-exact")->name(), "ipopt-exact");
  EXPECT_EQ(make_nlp_solver("ipopt-dense")->name(), "ipopt-dense");
  try {
    make_nlp_solver("snopt");
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'snopt'"), std::string::npos);
  }
}

TEST(NlpOptions, RefuseZeroIterationsAndLooseConstraintTolerances) {
  NlpOptions o;
  EXPECT_NO_THROW(o.validate());
  o.max_iterations = 0;
  EXPECT_THROW(o.validate(), InputError);
  o = NlpOptions{};
  o.constraint_tolerance = 1e-2;
  EXPECT_THROW(o.validate(), InputError);
}

}  // namespace
}  // namespace riskplan
