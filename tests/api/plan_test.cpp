#include "riskplan/api/plan.hpp"

#include <gtest/gtest.h>

#include "riskplan_test/refinement_rounds.hpp"
#include "riskplan_test/support.hpp"

namespace riskplan::test {
namespace {

TEST(ApiPlan, CoastalRouteReachesTheGoalAndCarriesItsExactRisk) {
  const Mission m = api::load(source_dir() / "missions/examples/coastal_town.yaml");
  const PlanResult r = api::plan(m);
  ASSERT_EQ(r.status, PlanStatus::planned) << r.message;
  const Vec3 end = r.trajectory.end().position_ned_m;
  EXPECT_LE((end.head<2>() - m.goal->pose.position_ned_m.head<2>()).norm(),
            m.goal->position_tolerance_m);
  // The reported risk is the DLA's of the route flown.
  const RiskResult again = api::evaluate(m, r.trajectory);
  EXPECT_EQ(r.risk.fatalities_per_mission, again.fatalities_per_mission);
  EXPECT_EQ(r.risk.primitives.size(), r.trajectory.size());
}

// On the coastal town the rounds after the first gain under 2% (DLA: 0.3%, then 1%) or are
// rejected (risk map: three trust-region halvings of 84 iterations each, none accepted): the
// refinement stops after the second round.
TEST(ApiPlan, RefinementRoundsStopOnceOneGainsLittleOrIsRejectedAfterAnImprovement) {
  const Mission m = api::load(source_dir() / "missions/examples/coastal_town.yaml");
  for (const char* method : {"dla", "map"}) {
    api::PlanRequest request;
    request.evaluation.method = method;
    request.solver = "nlopt";
    request.nlp_iterations = 100;  // the CLI's default, with which the rounds above were seen
    const PlanResult r = api::plan(m, request);
    ASSERT_EQ(r.status, PlanStatus::planned) << r.message;
    ASSERT_TRUE(r.refinement.has_value());
    expect_rounds_follow_the_stopping_rules(*r.refinement, method);
    EXPECT_EQ(r.refinement->rounds, 2u) << method;
  }
}

TEST(ApiPlan, MissionWithoutAGoalIsRefused) {
  Mission m = api::load(source_dir() / "missions/examples/coastal_town.yaml");
  m.goal.reset();
  EXPECT_THROW(api::planning_problem(m), InputError);
}

}  // namespace
}  // namespace riskplan::test
