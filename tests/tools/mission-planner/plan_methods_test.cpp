// `mission-planner plan --method dla|sif|pof|map` on the examples with a goal (issue 11 part 8):
// every method plans (exit 0), the route is flyable by the independent checker of tests/support
// (from the returned primitives only), and on the coastal town, whose straight line from the
// start to the goal is a legal route, the planned exact risk is no higher than the straight
// line's.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cli_test_support.hpp"
#include "riskplan/missions/mission.hpp"
#include "riskplan_test/flyability.hpp"

namespace riskplan::test {
namespace {

struct Case {
  const char* mission;
  const char* method;
  bool straight_line_legal;  // the straight start-goal line avoids no-fly zones and obstacles
};

class PlanMethods : public ::testing::TestWithParam<Case> {};

TEST_P(PlanMethods, PlansAFlyableRouteNoRiskierThanTheLegalStraightLine) {
  const Case c = GetParam();
  const std::string file = std::string("missions/examples/") + c.mission + ".yaml";
  const CommandResult r =
      run_planner("plan " + file + " --solver none --json --method " + std::string(c.method));
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  const auto j = nlohmann::json::parse(r.stdout_text);
  const auto& planned = j.at("planned");
  ASSERT_TRUE(planned.at("feasible").get<bool>());
  ASSERT_TRUE(j.at("limits").at("within").get<bool>()) << j.at("limits").dump();
  const Mission m = load_mission(source_dir() / file);
  // The default lattice flies three airspeeds; city_crossing lists its own (one).
  if (m.planning.airspeeds_mps.empty()) {
    EXPECT_EQ(j.at("lattice").at("airspeeds_mps").size(), 3u);
  }
  std::vector<Primitive> ps;
  for (const auto& p : planned.at("primitives")) {
    ps.push_back({p.at("airspeed_mps").get<double>(), p.at("climb_rate_mps").get<double>(),
                  p.at("turn_rate_radps").get<double>(), p.at("duration_s").get<double>()});
  }
  const auto& l = j.at("limits");
  FlyabilityLimits lim;
  lim.min_airspeed_mps = l.at("min_airspeed_mps").at("limit").get<double>();
  lim.max_airspeed_mps = l.at("max_airspeed_mps").at("limit").get<double>();
  lim.power_reserve_fraction = m.planning.power_reserve_fraction;
  lim.max_bank_deg = m.planning.max_bank_deg;
  lim.max_roll_rate_deg_s = m.planning.max_roll_rate_deg_s;
  lim.max_accel_mps2 = m.planning.max_accel_mps2;
  lim.min_primitive_s = m.planning.min_primitive_s;
  std::string all;
  for (const auto& v :
       check_flyability(ps, -m.start.position_ned_m.z(), m.vehicle, lim, m.reference.alt_m))
    all += v + "\n";
  EXPECT_TRUE(all.empty()) << all;

  if (c.straight_line_legal) {
    double straight = -1.0;
    for (const auto& b : j.at("baselines")) {
      if (b.at("name") == "straight line")
        straight = b.at("fatalities_per_mission").get<double>();
    }
    ASSERT_GT(straight, 0.0);
    EXPECT_LE(planned.at("fatalities_per_mission").get<double>(), straight) << c.method;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Examples, PlanMethods,
    ::testing::Values(Case{"coastal_town", "dla", true}, Case{"coastal_town", "sif", true},
                      Case{"coastal_town", "pof", true}, Case{"coastal_town", "map", true},
                      Case{"city_crossing", "dla", false}, Case{"city_crossing", "sif", false},
                      Case{"city_crossing", "pof", false}, Case{"city_crossing", "map", false}),
    [](const ::testing::TestParamInfo<Case>& info) {
      return std::string(info.param.mission) + "_" + info.param.method;
    });

}  // namespace
}  // namespace riskplan::test
