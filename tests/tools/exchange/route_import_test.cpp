#include "exchange_fixture.hpp"

namespace riskplan::test {
namespace {

// A waypoints trajectory whose corners are far enough apart for the fly-by arcs.
exchange::TrackExport waypoint_export() {
  auto t = sample_track_export();
  t.trajectory = trajectory_from_waypoints(
      {Vec3(100, 100, -50), Vec3(400, 150, -60), Vec3(500, 500, -60), Vec3(800, 520, -40)},
      WaypointOptions{18.0, 0.25});
  return t;
}

TEST(RouteImport, ReadRouteChoosesTheParserByContent) {
  TempDir dir;
  const auto t = waypoint_export();
  exchange::write_text_file(dir / "a.json", exchange::to_qgc_plan(t));
  exchange::write_text_file(dir / "b.json", exchange::to_geojson(t));
  exchange::write_text_file(dir / "c.json", exchange::to_qgc_wpl(t));
  for (const char* name : {"a.json", "b.json", "c.json"})
    expect_same_waypoints(t, exchange::read_route(dir / name));
}

TEST(RouteImport, ImportedRouteBecomesAWaypointsTrajectoryThroughTheSamePoints) {
  const auto t = waypoint_export();
  const auto route = exchange::parse_qgc_plan(exchange::to_qgc_plan(t), "t.plan");
  // The export puts waypoints on the arcs, a polygon inscribed in them: flying it by again with
  // the scored turn rate would need longer legs than the arc pieces have, so the import turns
  // four times as fast (fly-by arcs of 18 m instead of 72 m radius).
  const NamedTrajectory named =
      exchange::route_to_trajectory(route, datum_of(t), "imported", WaypointOptions{18.0, 1.0});
  EXPECT_EQ(named.source, "waypoints");
  EXPECT_EQ(named.name, "imported");
  const auto points = exchange::route_points(t);
  ASSERT_EQ(named.waypoints_ned_m.size(), points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    // 1e-6 m: the WGS84 round trip through shortest decimals loses ~1e-9 m.
    EXPECT_LT((named.waypoints_ned_m[i] - t.frame.to_ned(points[i].position)).norm(), 1e-6);
  }
  EXPECT_NEAR(named.trajectory.end().position_ned_m.x(), 800.0, 1e-6);  // ends at the last point
}

TEST(RouteImport, RefusalsNameTheFileOrTheTrajectory) {
  TempDir dir;
  exchange::write_text_file(dir / "r.txt", "lat,lon\n1,2\n");
  expect_file_error([&] { exchange::read_route(dir / "r.txt"); }, {"r.txt", "not a route file"});
  expect_file_error([&] { exchange::read_route(dir / "missing.plan"); },
                    {"missing.plan", "cannot open"});
  exchange::ImportedRoute back_and_forth;
  const auto e = exchange::AltitudeDatum::ellipsoid;
  back_and_forth.waypoints = {
      {40.14, 18.478, 50, e, "a"}, {40.141, 18.478, 50, e, "b"}, {40.14, 18.478, 50, e, "c"}};
  try {
    exchange::route_to_trajectory(back_and_forth, {GeoFrame(GeoPoint{40.14, 18.478, 0}), {}, {}},
                                  "R", WaypointOptions{});
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("trajectory 'R'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace riskplan::test
