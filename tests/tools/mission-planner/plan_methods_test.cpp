// `mission-planner plan --method dla|sif|pof|map` on the examples with a goal (issue 11 part 8):
// every method plans (exit 0), the route is flyable by the independent checker of tests/support
// (from the returned primitives only), and the planned exact risk is no higher than that of
// every legal start-to-goal baseline.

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

  // Issue 11: no higher than every legal start-to-goal baseline (the JSON marks legality with
  // the route checker; the coastal straight line crosses the hospital helipad and the city's
  // crosses two no-fly squares, so they are listed but not legal).
  for (const auto& b : j.at("baselines")) {
    if (b.at("legal").get<bool>() && b.at("start_to_goal").get<bool>()) {
      EXPECT_LE(planned.at("fatalities_per_mission").get<double>(),
                b.at("fatalities_per_mission").get<double>())
          << c.method << " vs " << b.at("name");
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    Examples, PlanMethods,
    ::testing::Values(Case{"coastal_town", "dla"}, Case{"coastal_town", "sif"},
                      Case{"coastal_town", "pof"}, Case{"coastal_town", "map"},
                      Case{"city_crossing", "dla"}, Case{"city_crossing", "sif"},
                      Case{"city_crossing", "pof"}, Case{"city_crossing", "map"}),
    [](const ::testing::TestParamInfo<Case>& info) {
      return std::string(info.param.mission) + "_" + info.param.method;
    });

}  // namespace
}  // namespace riskplan::test
