// The exported route is the scored route: waypoints within the cross-track tolerance, measured
// here independently of export_route, and the local route check.

#include <algorithm>
#include <cmath>
#include <numbers>

#include "exchange_fixture.hpp"
#include "riskplan/exchange/route_geometry.hpp"
#include "riskplan/missions/mission.hpp"

namespace riskplan::test {
namespace {

// Largest distance from the scored ground track, sampled every 0.5 m, to the exported leg
// (straight in the mission frame between the waypoints) flown at the same time.
double independent_max_deviation(const Trajectory& traj, const GeoFrame& frame,
                                 const std::vector<exchange::RoutePoint>& points) {
  std::vector<Vec2> ne;
  std::vector<double> times;
  for (const auto& p : points) {
    ne.push_back(frame.to_ned(p.position).head<2>());
    times.push_back(p.time_s);
  }
  double worst = 0.0;
  for (const State& s : traj.sample_by_distance(0.5)) {
    const auto it = std::upper_bound(times.begin(), times.end(), s.time_s);
    const std::size_t j = std::min<std::size_t>(
        times.size() - 2,
        static_cast<std::size_t>(std::max<std::ptrdiff_t>(0, (it - times.begin()) - 1)));
    const Vec2 a = ne[j], ab = ne[j + 1] - ne[j], p = s.position_ne();
    const double len2 = ab.squaredNorm();
    const double u = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    worst = std::max(worst, (a + u * ab - p).norm());
  }
  return worst;
}

TEST(RouteGeometry, ArcDistanceIsTheRadiusAtTheCentre) {
  // A right turn from heading north at 20 m/s, 0.1 rad/s: R = 200 m, centre 200 m east.
  const Trajectory t(Pose{Vec3::Zero(), 0.0}, {{20.0, 0.0, 0.1, 10.0}});
  EXPECT_NEAR(exchange::distance_to_track_piece(t, 0, 0.0, 10.0, Vec2(0.0, 200.0)), 200.0, 1e-9);
  // A point 10 m outside the arc's middle (heading change 0.5 rad, bearing from the centre
  // -pi/2 + 0.5).
  const double phi = -std::numbers::pi / 2 + 0.5;
  const Vec2 out = Vec2(0.0, 200.0) + 210.0 * Vec2(std::cos(phi), std::sin(phi));
  EXPECT_NEAR(exchange::distance_to_track_piece(t, 0, 0.0, 10.0, out), 10.0, 1e-9);
  // Beyond the piece's end the nearest point is the end.
  const State end = t.state_in_primitive(0, 5.0);
  EXPECT_NEAR(exchange::distance_to_track_piece(t, 0, 0.0, 5.0, out),
              (out - end.position_ne()).norm(), 1e-9);
  // A left turn mirrors it.
  const Trajectory left(Pose{Vec3::Zero(), 0.0}, {{20.0, 0.0, -0.1, 10.0}});
  EXPECT_NEAR(exchange::distance_to_track_piece(left, 0, 0.0, 10.0, Vec2(out.x(), -out.y())), 10.0,
              1e-9);
}

TEST(RouteGeometry, TighterTolerancesGiveMoreWaypointsEachWithinItsTolerance) {
  const auto t = sample_track_export();
  std::size_t previous = 0;
  for (double tol : {5.0, 1.0, 0.1, 0.01}) {
    const auto route = exchange::export_route(t.trajectory, t.frame, tol);
    EXPECT_LE(route.max_deviation_m, tol);
    EXPECT_LE(independent_max_deviation(t.trajectory, t.frame, route.points), tol) << tol;
    EXPECT_GT(route.points.size(), previous) << tol;
    previous = route.points.size();
  }
  // The old export put one waypoint per primitive end: the 90 deg turn's chord is
  // R (1 - cos 45 deg) = 55.9 m from the arc at R = 190.7 m.
  const std::vector<exchange::RoutePoint> ends = [&] {
    std::vector<exchange::RoutePoint> out;
    for (const auto& p : exchange::export_route(t.trajectory, t.frame, 1.0).points)
      if (p.primitive_end)
        out.push_back(p);
    return out;
  }();
  EXPECT_GT(independent_max_deviation(t.trajectory, t.frame, ends), 55.0);
}

TEST(RouteGeometry, EveryExampleRouteIsExportedWithinOneMetre) {
  std::size_t routes = 0;
  for (const auto& e : std::filesystem::directory_iterator(source_dir() / "missions/examples")) {
    if (e.path().extension() != ".yaml")
      continue;
    const Mission m = load_mission(e.path());
    for (const NamedTrajectory& n : m.trajectories) {
      const auto route = exchange::export_route(n.trajectory, m.frame, 1.0);
      const double independent = independent_max_deviation(n.trajectory, m.frame, route.points);
      EXPECT_LE(route.max_deviation_m, 1.0) << e.path() << " " << n.name;
      EXPECT_LE(independent, 1.0) << e.path() << " " << n.name;
      ++routes;
    }
  }
  EXPECT_GE(routes, 5u);
}

TEST(RouteGeometry, ViolationsNameTheKindPrimitiveAndCell) {
  Layers layers;
  layers.population_ppm2 = Grid<double>(make_geometry(10, 10, 10.0, 100.0, 0.0), 0.0);
  layers.no_fly = Grid<double>(layers.geometry(), 0.0);
  (*layers.no_fly)(5, 5) = 1.0;  // north 40..50, east 50..60
  layers.obstacle_height_m = Grid<double>(layers.geometry(), 0.0);
  (*layers.obstacle_height_m)(2, 8) = 40.0;  // north 70..80, east 80..90, 40 m tall
  const GeoFrame frame(GeoPoint{55.0, 10.0, 0.0});
  // East along north 45 m at 30 m: through the no-fly cell and out of the map at east 100 m.
  const Trajectory east(Pose{Vec3(45.0, 5.0, -30.0), std::numbers::pi / 2},
                        {{10.0, 0.0, 0.0, 5.0}, {10.0, 0.0, 0.0, 6.0}});
  const auto v = exchange::route_violations(east, layers, frame);
  ASSERT_EQ(v.size(), 2u);
  EXPECT_EQ(v[0].kind, "no_fly");
  EXPECT_EQ(v[0].primitive, 0u);
  EXPECT_NE(v[0].zone.find("row 5, col 5"), std::string::npos) << v[0].zone;
  EXPECT_NEAR(v[0].position_ne.y(), 50.0, 2.5 + 1e-9);  // sampled every quarter cell
  EXPECT_EQ(v[1].kind, "off_map");
  EXPECT_EQ(v[1].primitive, 1u);
  EXPECT_NEAR(v[1].time_s, 9.5, 0.25 + 1e-9);  // east 100 m after 9.5 s
  EXPECT_NE(v[1].describe().find("off_map at primitive 1"), std::string::npos);
  // North along east 85 m: below the obstacle's top at 30 m, above it at 50 m.
  const Trajectory low(Pose{Vec3(55.0, 85.0, -30.0), 0.0}, {{10.0, 0.0, 0.0, 3.0}});
  const auto o = exchange::route_violations(low, layers, frame);
  ASSERT_EQ(o.size(), 1u);
  EXPECT_EQ(o[0].kind, "obstacle");
  EXPECT_NE(o[0].zone.find("row 2, col 8"), std::string::npos) << o[0].zone;
  const Trajectory high(Pose{Vec3(55.0, 85.0, -50.0), 0.0}, {{10.0, 0.0, 0.0, 3.0}});
  EXPECT_TRUE(exchange::route_violations(high, layers, frame).empty());
}

}  // namespace
}  // namespace riskplan::test
