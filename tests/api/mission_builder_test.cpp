#include <gtest/gtest.h>

#include "riskplan/api/api.hpp"
#include "riskplan_test/support.hpp"

namespace riskplan::test {
namespace {

api::MissionSpec uniform_spec(double density_ppm2) {
  api::MissionSpec s;
  s.name = "built";
  s.reference = {55.49, 9.47, 10.0};
  s.vehicle_name = "Talon";
  s.layers.population_ppm2 = Grid<double>(make_geometry(40, 40, 25.0, 500.0, -500.0), density_ppm2);
  s.failure_rates.ballistic_per_h = 1e-3;
  s.start = Pose{Vec3(0.0, 0.0, -60.0), 0.0};
  return s;
}

TEST(ApiMissionBuilder, BuiltMissionEvaluatesAndScalesWithDensity) {
  Mission low = api::build_mission(uniform_spec(1e-4));
  Mission high = api::build_mission(uniform_spec(3e-4));
  const Trajectory t(Pose{Vec3(-300.0, -200.0, -60.0), 0.5}, {{20.0, 0.0, 0.05, 20.0}});
  api::add_trajectory(low, "T", t);
  api::add_trajectory(high, "T", t);
  EXPECT_EQ(low.vehicle.name, "Talon");
  const double r_low = api::evaluate(low, "T").fatalities_per_mission;
  const double r_high = api::evaluate(high, "T").fatalities_per_mission;
  EXPECT_GT(r_low, 0.0);
  // Risk is linear in density (000: Gamma_j sums A_c t_e rho); rounding only.
  EXPECT_NEAR(r_high, 3.0 * r_low, 1e-12 * r_high);
}

TEST(ApiMissionBuilder, WaypointRouteKeepsItsPoints) {
  Mission m = api::build_mission(uniform_spec(1e-4));
  const std::vector<Vec3> points{Vec3(-300, -300, -50), Vec3(0, 0, -60), Vec3(300, 100, -60)};
  api::add_waypoint_route(m, "W", points, WaypointOptions{18.0, 0.3});
  const NamedTrajectory* w = m.find_trajectory("W");
  ASSERT_NE(w, nullptr);
  EXPECT_EQ(w->source, "waypoints");
  EXPECT_EQ(w->waypoints_ned_m, points);
  // The route ends exactly at the last waypoint (trajectory_from_waypoints); 1e-9 m of rounding.
  EXPECT_LT((w->trajectory.end().position_ned_m - points.back()).norm(), 1e-9);
}

TEST(ApiMissionBuilder, RefusesBadSpecsAndTrajectories) {
  auto spec = uniform_spec(1e-4);
  spec.vehicle_name = "Concorde";
  EXPECT_THROW(api::build_mission(spec), InputError);
  spec = uniform_spec(1e-4);
  spec.start.position_ned_m = Vec3(900.0, 0.0, -50.0);
  EXPECT_THROW(api::build_mission(spec), InputError);
  Mission m = api::build_mission(uniform_spec(1e-4));
  const Trajectory off(Pose{Vec3(0.0, 0.0, -60.0), 0.0}, {{20.0, 0.0, 0.0, 40.0}});  // 800 m north
  try {
    api::add_trajectory(m, "off", off);
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("trajectory 'off'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("leaves the map"), std::string::npos) << e.what();
  }
  const Trajectory ok(Pose{Vec3(0.0, 0.0, -60.0), 0.0}, {{20.0, 0.0, 0.0, 10.0}});
  api::add_trajectory(m, "ok", ok);
  EXPECT_THROW(api::add_trajectory(m, "ok", ok), InputError);
}

}  // namespace
}  // namespace riskplan::test
