// `mission-planner plan --method dla|sif|pof|map` on the examples with a goal (issue 11 parts 6
// and 8, "Must show"): every method plans (exit 0), the route is flyable by the independent
// checker of tests/support (from the returned primitives only), at least one legal start-to-goal
// baseline is compared, and the planned route is no worse than every one of them by the exact
// evaluator of the method. And on the coastal town, planning between the start and the end of
// route A, of B and of C beats A, B and C themselves.

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli_test_support.hpp"
#include "riskplan/missions/mission.hpp"
#include "riskplan_test/flyability.hpp"

namespace riskplan::test {
namespace {

// Every violation the independent checker finds in the plan's primitives, one per line.
std::string flyability_problems(const nlohmann::json& j, const Mission& m) {
  std::vector<Primitive> ps;
  for (const auto& p : j.at("planned").at("primitives")) {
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
  return all;
}

struct Case {
  const char* mission;
  const char* method;
  const char* solver;
  /// Plan with --lambda 0 (minimum risk) instead of the mission's time weight.
  bool min_risk = false;
};

class PlanMethods : public ::testing::TestWithParam<Case> {};

TEST_P(PlanMethods, PlansAFlyableRouteNoWorseThanEveryLegalStartToGoalBaseline) {
  const Case c = GetParam();
  const std::string file = std::string("missions/examples/") + c.mission + ".yaml";
  const CommandResult r = run_planner("plan " + file + " --json --method " + c.method +
                                      " --solver " + c.solver + (c.min_risk ? " --lambda 0" : ""));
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
  const std::string problems = flyability_problems(j, m);
  EXPECT_TRUE(problems.empty()) << problems;
  // Issue 11 part 1: the surrogate the search or the NLP minimised is within 5% of the exact
  // risk at the returned route (the design target; the examples show at most 3.8%,
  // the lattice's POF stencil on the city crossing, whose 25 m population cells the stencil
  // sees from a probe frame).
  EXPECT_LT(std::abs(planned.at("surrogate_error_relative").get<double>()), 0.05)
      << planned.at("surrogate_fatalities_per_mission") << " vs "
      << planned.at("fatalities_per_mission");
  if (std::string(c.solver) != "none") {
    // The NLP ran (a start it refuses, e.g. by rounding at the edge of the band, is a bug).
    EXPECT_NE(j.at("nlp").at("status").get<std::string>(), "NOT_RUN") << j.at("nlp").dump();
  }

  // The planner minimises exact risk + lambda T (lambda = 0, the default, is minimum risk:
  // coastal_town and city_center; city_crossing weighs a second at 1e-7 and so trades risk
  // for time, and is also planned with --lambda 0 for the comparison of risk alone). Each legal
  // start-to-goal baseline must cost at least as much by that measure, i.e. have at least the
  // planned exact risk when lambda = 0. The straight lines cross no-fly zones; each example holds a
  // hand-made legal route (around_hospital, south_bypass, south_detour), so the comparison is never
  // empty.
  const double lambda = j.at("lambda_per_s").get<double>();
  EXPECT_EQ(lambda, c.min_risk ? 0.0 : m.planning.lambda_per_s);
  const double planned_risk = planned.at("fatalities_per_mission").get<double>();
  const double planned_cost = planned_risk + lambda * planned.at("duration_s").get<double>();
  std::size_t compared = 0;
  for (const auto& b : j.at("baselines")) {
    if (!b.at("legal").get<bool>())
      continue;
    ASSERT_TRUE(b.at("start_to_goal").get<bool>()) << b.dump();
    ++compared;
    const double risk = b.at("fatalities_per_mission").get<double>();
    const double cost = risk + lambda * b.at("duration_s").get<double>();
    EXPECT_LE(planned_cost, cost) << c.method << " vs " << b.at("name") << ": planned risk "
                                  << planned_risk << ", baseline risk " << risk;
    if (lambda == 0.0) {
      EXPECT_LE(planned_risk, risk) << c.method << " vs " << b.at("name");
    }
  }
  EXPECT_GE(compared, 1u) << "no legal start-to-goal baseline: " << j.at("baselines").dump();
  // The planner's own route beats them: none was returned as a reference route
  // (PlanOptions::reference_routes), which would make the comparison above hold by construction.
  EXPECT_TRUE(j.at("reference_route").is_null()) << j.at("reference_route");
}

// The coastal town plans with the NLP (each run takes under 10 s); the cities' lattice routes
// (--solver none) already beat their baselines, and the NLP keeps only answers that lower the
// exact risk + lambda T (plan_pipeline_test), so the claim carries over to its refinements.
// The city_center goal lies 625 m inside the east border: the POF glide footprint of a 50 m
// flight reaches a few hundred metres ahead, and planning holds every move to
// planning.max_lost_mass_fraction (0.1%) of impacts off the map.
INSTANTIATE_TEST_SUITE_P(
    Examples, PlanMethods,
    ::testing::Values(Case{"coastal_town", "dla", "nlopt"}, Case{"coastal_town", "sif", "nlopt"},
                      Case{"coastal_town", "pof", "nlopt"}, Case{"coastal_town", "map", "nlopt"},
                      Case{"city_center", "dla", "none"}, Case{"city_center", "sif", "none"},
                      Case{"city_center", "pof", "none"}, Case{"city_center", "map", "none"},
                      Case{"city_crossing", "dla", "none"}, Case{"city_crossing", "sif", "none"},
                      Case{"city_crossing", "pof", "none"}, Case{"city_crossing", "map", "none"},
                      Case{"city_crossing", "dla", "none", true},
                      Case{"city_crossing", "sif", "none", true},
                      Case{"city_crossing", "pof", "none", true},
                      Case{"city_crossing", "map", "none", true}),
    [](const ::testing::TestParamInfo<Case>& info) {
      return std::string(info.param.mission) + "_" + info.param.method +
             (info.param.min_risk ? "_min_risk" : "");
    });

struct RouteCase {
  const char* route;
  const char* method;
};

class PlanBetweenRouteEnds : public ::testing::TestWithParam<RouteCase> {};

// The coastal town with the planning start at the route's start pose and the goal at its end
// pose (with the example goal's tolerances: 25 m, 5 m, 30 deg), the route as its only
// trajectory; the route is then a legal start-to-goal baseline scored by the same evaluator.
TEST_P(PlanBetweenRouteEnds, PlannedRouteIsNoRiskierThanTheRouteItself) {
  const RouteCase c = GetParam();
  Mission m = load_mission(source_dir() / "missions/examples/coastal_town.yaml");
  ASSERT_TRUE(m.goal.has_value());
  ASSERT_EQ(m.planning.lambda_per_s, 0.0);  // minimum risk: the comparison is of risk alone
  const NamedTrajectory* route = m.find_trajectory(c.route);
  ASSERT_NE(route, nullptr);
  const NamedTrajectory kept = *route;
  const State end = kept.trajectory.end();
  m.start = kept.trajectory.start();
  m.goal->pose = Pose{end.position_ned_m, end.heading_rad};
  m.trajectories = {kept};
  const TempDir dir;
  const auto file = dir / (std::string("route_") + c.route + ".yaml");
  save_mission(m, file);
  const CommandResult r =
      run_planner("plan " + shell_quote(file.string()) + " --json --method " + c.method);
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  const auto j = nlohmann::json::parse(r.stdout_text);
  const auto& planned = j.at("planned");
  ASSERT_TRUE(planned.at("feasible").get<bool>());
  ASSERT_TRUE(j.at("limits").at("within").get<bool>()) << j.at("limits").dump();
  const std::string problems = flyability_problems(j, m);
  EXPECT_TRUE(problems.empty()) << problems;
  const nlohmann::json* baseline = nullptr;
  for (const auto& b : j.at("baselines")) {
    if (b.at("name").get<std::string>() == c.route)
      baseline = &b;
  }
  ASSERT_NE(baseline, nullptr) << c.route << " is not a baseline: " << j.dump();
  ASSERT_TRUE(baseline->at("start_to_goal").get<bool>()) << baseline->dump();
  ASSERT_TRUE(baseline->at("legal").get<bool>()) << baseline->dump();
  EXPECT_LE(planned.at("fatalities_per_mission").get<double>(),
            baseline->at("fatalities_per_mission").get<double>())
      << c.method << ": planned vs route " << c.route;
}

// pof is not planned here: A, B and C run 10-50 m from the map's west border or 105 m from its
// north border, and the POF glide footprint of a 50 m flight reaches hundreds of metres ahead
// (A, B and C themselves put 83%, 18% and 60% of their glide impacts off the map, which POF then
// counts as no risk), so no lattice move leaves their start poses (or reaches C's end) within
// planning.max_lost_mass_fraction (0.1%): the planner refuses (start_blocked or no_path) what
// the routes only seem to do safely.
INSTANTIATE_TEST_SUITE_P(CoastalTown, PlanBetweenRouteEnds,
                         ::testing::Values(RouteCase{"A", "dla"}, RouteCase{"A", "sif"},
                                           RouteCase{"A", "map"}, RouteCase{"B", "dla"},
                                           RouteCase{"B", "sif"}, RouteCase{"B", "map"},
                                           RouteCase{"C", "dla"}, RouteCase{"C", "sif"},
                                           RouteCase{"C", "map"}),
                         [](const ::testing::TestParamInfo<RouteCase>& info) {
                           return std::string(info.param.route) + "_" + info.param.method;
                         });

}  // namespace
}  // namespace riskplan::test
