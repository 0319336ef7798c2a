#include "riskplan/api/plan.hpp"

#include <gtest/gtest.h>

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

TEST(ApiPlan, MissionWithoutAGoalIsRefused) {
  Mission m = api::load(source_dir() / "missions/examples/coastal_town.yaml");
  m.goal.reset();
  EXPECT_THROW(api::planning_problem(m), InputError);
}

}  // namespace
}  // namespace riskplan::test
