#include "riskplan/missions/route_check.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "mission_fixture.hpp"
#include "riskplan/core/error.hpp"
#include "riskplan/core/geo_frame.hpp"
#include "riskplan_test/support.hpp"
#include "riskplan_test/vehicles.hpp"
#include "yaml_support.hpp"

namespace riskplan {
namespace {

using ::testing::HasSubstr;

// A 200 m x 200 m map of 10 m cells centred on the origin (north -100..100, east -100..100),
// flat ground, a Talon; the tests add one layer at a time.
Mission synthetic_mission() {
  Mission m;
  m.name = "synthetic";
  const GridGeometry g = test::make_geometry(20, 20, 10.0, 100.0, -100.0);
  m.layers.population_ppm2 = Grid<double>(g, 1e-3);
  m.vehicle = test::talon();
  m.start = Pose{Vec3(5.0, -90.0, -50.0), kPi / 2.0};
  return m;
}

// Cells of rows [r0, r1] x cols [c0, c1] set to `value`, zero elsewhere.
Grid<double> block(const GridGeometry& g, std::size_t r0, std::size_t r1, std::size_t c0,
                   std::size_t c1, double value) {
  Grid<double> out(g, 0.0);
  for (std::size_t r = r0; r <= r1; ++r) {
    for (std::size_t c = c0; c <= c1; ++c)
      out(r, c) = value;
  }
  return out;
}

// Level flight due east at 20 m/s from east -90 m at `north_m` and `altitude_m`.
NamedTrajectory eastward(double north_m, double altitude_m, double duration_s = 9.0) {
  return NamedTrajectory{"east",
                         Trajectory(Pose{Vec3(north_m, -90.0, -altitude_m), kPi / 2.0},
                                    {Primitive{20.0, 0.0, 0.0, duration_s}}),
                         "primitives",
                         {},
                         {}};
}

// Bisection stops within 1e-6 s of the boundary: at 20 m/s, 2e-5 m.
constexpr double kTimeTol = 2e-6;
constexpr double kPosTol = 1e-4;

// The no-fly square: rows 8-11, cols 8-11 = north -20..20, east -20..20.
Mission with_no_fly_square() {
  Mission m = synthetic_mission();
  m.layers.no_fly = block(m.layers.geometry(), 8, 11, 8, 11, 1.0);
  return m;
}

TEST(RouteCheck, CrossingANoFlySquareIsOneViolationFromEntryToExit) {
  const Mission m = with_no_fly_square();
  const auto all = find_route_violations(m, eastward(5.0, 50.0));
  ASSERT_EQ(all.size(), 1u);
  const RouteViolation& v = all[0];
  EXPECT_EQ(v.kind, RouteViolationKind::no_fly);
  EXPECT_EQ(v.primitive_index, 0u);
  // Enters at east -20 m after 70 m (3.5 s), leaves at east +20 m (5.5 s).
  EXPECT_NEAR(v.time_s, 3.5, kTimeTol);
  EXPECT_NEAR(v.end_time_s, 5.5, kTimeTol);
  EXPECT_NEAR(v.east_m, -20.0, kPosTol);
  EXPECT_NEAR(v.north_m, 5.0, 1e-9);
  EXPECT_NEAR(v.altitude_m, 50.0, 1e-9);
  EXPECT_EQ(v.zone, "row 9, col 8");  // north 10..0, east -20..-10
  EXPECT_THAT(v.message, HasSubstr("trajectory 'east'"));
  EXPECT_THAT(v.message, HasSubstr("no-fly zone (row 9, col 8)"));
  EXPECT_THAT(v.message, HasSubstr("t = 3.5 s"));
  EXPECT_THAT(v.message, HasSubstr("east -20.0 m"));
  EXPECT_THAT(v.message, HasSubstr("for 2.0 s"));
}

TEST(RouteCheck, TouchingAZoneEdgeCountsOnEitherSide) {
  const Mission m = with_no_fly_square();
  // Along the north edge (north 20) and along the south edge (north -20): both touch.
  for (const double north : {20.0, -20.0}) {
    const auto all = find_route_violations(m, eastward(north, 50.0));
    ASSERT_EQ(all.size(), 1u) << north;
    EXPECT_EQ(all[0].kind, RouteViolationKind::no_fly);
    EXPECT_NEAR(all[0].time_s, 3.5, kTimeTol) << north;
    EXPECT_NEAR(all[0].end_time_s, 5.5, kTimeTol) << north;
  }
}

TEST(RouteCheck, PassingHalfACellAwayIsClear) {
  const Mission m = with_no_fly_square();
  EXPECT_TRUE(find_route_violations(m, eastward(25.0, 50.0)).empty());
  EXPECT_TRUE(find_route_violations(m, eastward(-25.0, 50.0)).empty());
}

TEST(RouteCheck, ClippingACornerAlongMoreThanTheStepIsFound) {
  Mission m = synthetic_mission();
  m.layers.no_fly = block(m.layers.geometry(), 0, 0, 19, 19, 1.0);  // north 90..100, east 90..100
  // North-west along north + east = 180 + 3 / sqrt(2): a 3 m chord across the cell's south-west
  // corner (the default step is 2.5 m, so a sample must fall inside it).
  const double c = 180.0 + 3.0 / std::sqrt(2.0);
  NamedTrajectory t{
      "clip",
      Trajectory(Pose{Vec3(85.0, c - 85.0, -50.0), -kPi / 4.0}, {Primitive{20.0, 0.0, 0.0, 1.0}}),
      "primitives",
      {},
      {}};
  const auto all = find_route_violations(m, t);
  ASSERT_EQ(all.size(), 1u);
  EXPECT_EQ(all[0].kind, RouteViolationKind::no_fly);
  EXPECT_EQ(all[0].zone, "row 0, col 19");
  EXPECT_NEAR(all[0].end_time_s - all[0].time_s, 3.0 / 20.0, 2.0 * kTimeTol);
  EXPECT_NEAR(all[0].time_s, 5.0 * std::sqrt(2.0) / 20.0, kTimeTol);  // north 85 -> 90
}

TEST(RouteCheck, ObstacleCountsOnlyBelowItsTopPlusClearance) {
  Mission m = synthetic_mission();
  m.layers.obstacle_height_m = block(m.layers.geometry(), 8, 11, 8, 11, 40.0);
  EXPECT_TRUE(find_route_violations(m, eastward(5.0, 50.0)).empty());  // 10 m above the top
  const auto low = find_route_violations(m, eastward(5.0, 35.0));
  ASSERT_EQ(low.size(), 1u);
  EXPECT_EQ(low[0].kind, RouteViolationKind::obstacle);
  EXPECT_NEAR(low[0].time_s, 3.5, kTimeTol);
  EXPECT_THAT(low[0].message, HasSubstr("obstacle 40.0 m"));
  // 50 m with a 15 m clearance: 5 m short of 55 m.
  RouteCheckOptions options;
  options.clearance_m = 15.0;
  const auto tight = find_route_violations(m, eastward(5.0, 50.0), options);
  ASSERT_EQ(tight.size(), 1u);
  EXPECT_EQ(tight[0].kind, RouteViolationKind::obstacle);
  // The mission's planning clearance is the default.
  m.planning.terrain_clearance_m = 15.0;
  EXPECT_EQ(find_route_violations(m, eastward(5.0, 50.0)).size(), 1u);
}

TEST(RouteCheck, TerrainClearanceIsTheMissionsPlanningClearance) {
  Mission m = synthetic_mission();
  m.layers.terrain_height_m = block(m.layers.geometry(), 0, 19, 15, 19, 45.0);  // east >= 50
  EXPECT_TRUE(find_route_violations(m, eastward(5.0, 50.0)).empty());           // 5 m above ground
  m.planning.terrain_clearance_m = 10.0;
  const auto all = find_route_violations(m, eastward(5.0, 50.0));
  ASSERT_EQ(all.size(), 1u);
  EXPECT_EQ(all[0].kind, RouteViolationKind::terrain);
  EXPECT_NEAR(all[0].time_s, 7.0, kTimeTol);   // east 50 m after 140 m
  EXPECT_NEAR(all[0].end_time_s, 9.0, 1e-12);  // to the end of the trajectory
  EXPECT_THAT(all[0].message, HasSubstr("terrain 45.0 m + clearance 10.0 m = 55.0 m"));
}

TEST(RouteCheck, LeavingTheMapIsOffMapUntilTheEnd) {
  const Mission m = synthetic_mission();
  const auto all = find_route_violations(m, eastward(5.0, 50.0, 11.0));  // to east 130 m
  ASSERT_EQ(all.size(), 1u);
  EXPECT_EQ(all[0].kind, RouteViolationKind::off_map);
  EXPECT_NEAR(all[0].time_s, 9.5, kTimeTol);  // east 100 m after 190 m
  EXPECT_NEAR(all[0].end_time_s, 11.0, 1e-12);
  EXPECT_EQ(all[0].zone, "");
  EXPECT_THAT(all[0].message, HasSubstr("leaves the map"));
}

TEST(RouteCheck, GoalIsCheckedOnlyForRoutesFromThePlanningStart) {
  Mission m = synthetic_mission();
  GoalSpec goal;
  goal.pose = Pose{Vec3(5.0, 90.0, -50.0), kPi / 2.0};
  goal.position_tolerance_m = 10.0;
  goal.altitude_tolerance_m = 5.0;
  goal.heading_tolerance_rad = deg_to_rad(30.0);
  m.goal = goal;
  const NamedTrajectory reaches = eastward(5.0, 50.0);  // 180 m: ends at (5, 90)
  EXPECT_TRUE(flies_start_to_goal(m, reaches.trajectory));
  EXPECT_TRUE(find_route_violations(m, reaches).empty());

  const NamedTrajectory short_of_it = eastward(5.0, 50.0, 8.0);  // ends 20 m short
  EXPECT_TRUE(starts_at_planning_start(m, short_of_it.trajectory));
  EXPECT_FALSE(flies_start_to_goal(m, short_of_it.trajectory));
  const auto missed = find_route_violations(m, short_of_it);
  ASSERT_EQ(missed.size(), 1u);
  EXPECT_EQ(missed[0].kind, RouteViolationKind::goal);
  EXPECT_EQ(missed[0].zone, "goal");
  EXPECT_NEAR(missed[0].time_s, 8.0, 1e-12);
  EXPECT_THAT(missed[0].message, HasSubstr("ends 20.0 m from the goal (tolerance 10.0 m)"));

  // 9.5 m short is within the 10 m tolerance.
  EXPECT_TRUE(find_route_violations(m, eastward(5.0, 50.0, 8.525)).empty());

  // A reference route from elsewhere (60 m north of the start) is not meant to reach the goal.
  const NamedTrajectory elsewhere = eastward(65.0, 50.0, 4.0);
  EXPECT_FALSE(starts_at_planning_start(m, elsewhere.trajectory));
  EXPECT_TRUE(find_route_violations(m, elsewhere).empty());

  RouteCheckOptions no_goal;
  no_goal.check_goal = false;
  EXPECT_TRUE(find_route_violations(m, short_of_it, no_goal).empty());
}

TEST(RouteCheck, GoalHeadingOutsideItsToleranceIsAMiss) {
  Mission m = synthetic_mission();
  GoalSpec goal;
  goal.pose = Pose{Vec3(5.0, 90.0, -50.0), 0.0};  // north, the route arrives heading east
  goal.heading_tolerance_rad = deg_to_rad(30.0);
  m.goal = goal;
  const auto all = find_route_violations(m, eastward(5.0, 50.0));
  ASSERT_EQ(all.size(), 1u);
  EXPECT_THAT(all[0].message, HasSubstr("heading off by 90.0 deg (tolerance 30.0 deg)"));
}

TEST(RouteCheck, UnflyablePrimitiveIsAFeasibilityViolation) {
  const Mission m = synthetic_mission();
  NamedTrajectory slow = eastward(5.0, 50.0);
  // 6 m/s is below the Talon's stall speed (C_L about 2 against C_L,max 1.3).
  slow.trajectory = Trajectory(slow.trajectory.start(),
                               {Primitive{20.0, 0.0, 0.0, 2.0}, Primitive{6.0, 0.0, 0.0, 2.0}});
  const auto all = find_route_violations(m, slow);
  ASSERT_EQ(all.size(), 1u);
  EXPECT_EQ(all[0].kind, RouteViolationKind::feasibility);
  EXPECT_EQ(all[0].primitive_index, 1u);
  EXPECT_NEAR(all[0].time_s, 2.0, 1e-12);
  EXPECT_THAT(all[0].message, HasSubstr("lift coefficient"));
  RouteCheckOptions options;
  options.check_feasibility = false;
  EXPECT_TRUE(find_route_violations(m, slow, options).empty());
}

TEST(RouteCheck, SeveralViolationsComeInTimeOrder) {
  Mission m = with_no_fly_square();
  m.layers.obstacle_height_m = block(m.layers.geometry(), 8, 11, 0, 2, 60.0);  // east -100..-70
  const auto all = find_route_violations(m, eastward(5.0, 50.0));
  ASSERT_EQ(all.size(), 2u);
  EXPECT_EQ(all[0].kind, RouteViolationKind::obstacle);
  EXPECT_NEAR(all[0].time_s, 0.0, 1e-12);         // starts inside it
  EXPECT_NEAR(all[0].end_time_s, 1.0, kTimeTol);  // east -70 m after 20 m
  EXPECT_EQ(all[1].kind, RouteViolationKind::no_fly);
}

TEST(RouteCheck, RefusesAStepAboveHalfACell) {
  const Mission m = synthetic_mission();
  RouteCheckOptions options;
  options.step_m = 6.0;  // cells are 10 m
  try {
    find_route_violations(m, eastward(5.0, 50.0), options);
    FAIL() << "a 6 m step on 10 m cells was accepted";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("step_m"));
  }
  options.step_m = 0.0;
  options.clearance_m = -1.0;
  EXPECT_THROW(find_route_violations(m, eastward(5.0, 50.0), options), InputError);
}

TEST(RouteCheck, KindNamesAreTheJsonNames) {
  EXPECT_EQ(to_string(RouteViolationKind::no_fly), "no_fly");
  EXPECT_EQ(to_string(RouteViolationKind::off_map), "off_map");
  EXPECT_EQ(to_string(RouteViolationKind::feasibility), "feasibility");
}

// A GeoJSON no-fly square north 110-190 m, east 210-290 m: inside cell row 8, col 2 of the
// mission fixture's 100 m grid; `properties` is the feature's JSON properties object.
std::string no_fly_square_geojson(const std::string& properties) {
  const GeoFrame frame(GeoPoint{44.4, 8.93, 0.0});  // the fixture's reference
  std::string ring;
  for (const Vec2& ne :
       {Vec2(110, 210), Vec2(110, 290), Vec2(190, 290), Vec2(190, 210), Vec2(110, 210)}) {
    const GeoPoint p = frame.to_geo(Vec3(ne.x(), ne.y(), 0.0));
    ring += std::string(ring.empty() ? "" : ",") + "[" + missions_detail::format_double(p.lon_deg) +
            "," + missions_detail::format_double(p.lat_deg) + "]";
  }
  return R"({"type":"FeatureCollection","features":[{"type":"Feature","properties":)" + properties +
         R"(,"geometry":{"type":"Polygon","coordinates":[[)" + ring + "]]}}]}";
}

TEST(RouteCheck, ZoneFromAVectorFileIsNamedByItsFeature) {
  const test::MissionFolder folder;
  const std::string yaml =
      test::replaced(test::base_mission_yaml(), "layers: {crs: local,\n",
                     "layers: {crs: local,\n  no_fly: {file: nofly.geojson},\n");
  // The fixture's T flies east along north 100 m (the line between rows 8 and 9) from east
  // 100 m at 20 m/s for 10 s: in the square's cell from east 200 m (5 s) to its end.
  test::write_text(folder / "nofly.geojson", no_fly_square_geojson(R"({"name":"school"})"));
  const Mission named = folder.load(yaml);
  const auto a = find_route_violations(named, named.trajectories[0]);
  ASSERT_EQ(a.size(), 1u);
  EXPECT_EQ(a[0].zone, "school");
  EXPECT_NEAR(a[0].time_s, 5.0, kTimeTol);
  EXPECT_NEAR(a[0].end_time_s, 10.0, 1e-12);
  EXPECT_THAT(a[0].message, HasSubstr("no-fly zone (school)"));

  test::write_text(folder / "nofly.geojson", no_fly_square_geojson("{}"));
  const Mission unnamed = folder.load(yaml);
  const auto b = find_route_violations(unnamed, unnamed.trajectories[0]);
  ASSERT_EQ(b.size(), 1u);
  EXPECT_EQ(b[0].zone, "row 8, col 2");
}

}  // namespace
}  // namespace riskplan
