#include "riskplan/missions/mission_check.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "mission_fixture.hpp"

namespace riskplan {
namespace {

using test::base_mission_yaml;
using test::MissionFolder;
using test::replaced;
using ::testing::HasSubstr;

TEST(CheckMission, FixtureTrajectoryIsFeasibleWithItsHeightRange) {
  const MissionFolder folder;
  const Mission m = folder.load(base_mission_yaml());
  const auto checks = check_mission(m);
  ASSERT_EQ(checks.size(), 1u);
  EXPECT_TRUE(checks[0].feasible);
  EXPECT_TRUE(checks[0].reasons.empty());
  EXPECT_EQ(checks[0].primitives.size(), m.trajectories[0].trajectory.size());
  // Level flight at 50 m over flat ground: the sampled heights are 50 m to rounding.
  EXPECT_NEAR(checks[0].min_agl_m, 50.0, 1e-9);
  EXPECT_NEAR(checks[0].max_agl_m, 50.0, 1e-9);
  EXPECT_DOUBLE_EQ(checks[0].duration_s, m.trajectories[0].trajectory.duration_s());
}

TEST(CheckMission, SlowPrimitiveIsInfeasibleNamingTheLiftLimit) {
  const MissionFolder folder;
  const Mission m =
      folder.load(replaced(base_mission_yaml(), "airspeed_mps: 20", "airspeed_mps: 8"));
  const auto check = check_trajectory(m, m.trajectories[0]);
  EXPECT_FALSE(check.feasible);
  ASSERT_FALSE(check.reasons.empty());
  EXPECT_THAT(check.reasons[0], HasSubstr("primitive 0"));
  EXPECT_THAT(check.reasons[0], HasSubstr("lift coefficient"));
  EXPECT_FALSE(check.primitives[0].feasible);
}

TEST(CheckMission, DescentBelowTheAltitudeLimitIsInfeasible) {
  const MissionFolder folder;
  // 50 m, then 15 s at -2 m/s: down to 20 m, below min_agl_m = 30.
  const Mission m = folder.load(replaced(base_mission_yaml(), "turn_rate_deg_s: 0, duration_s: 10}",
                                         "turn_rate_deg_s: 0, duration_s: 10}\n      - "
                                         "{airspeed_mps: 20, climb_rate_mps: -2, duration_s: 15}"));
  const auto check = check_trajectory(m, m.trajectories[0]);
  EXPECT_FALSE(check.feasible);
  EXPECT_NEAR(check.min_agl_m, 20.0, 1e-9);  // the end of the descent is a sample
  ASSERT_EQ(check.reasons.size(), 1u);
  EXPECT_THAT(check.reasons[0], HasSubstr("below altitude_limits.min_agl_m 30"));
}

}  // namespace
}  // namespace riskplan
