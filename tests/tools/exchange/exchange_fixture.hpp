#pragma once
// The trajectory, frame, risk and no-fly mask every exchange test exports.

#include <cmath>
#include <memory>
#include <numbers>

#include <gtest/gtest.h>

#include "riskplan/exchange/export.hpp"
#include "riskplan/exchange/import.hpp"
#include "riskplan_test/support.hpp"

namespace riskplan::test {

/// Straight at 20 m/s, a climbing right turn, then a slower descent: one airspeed change and
/// heights that vary, near the coastal-town reference with a non-zero reference altitude.
inline exchange::TrackExport sample_track_export() {
  exchange::TrackExport t;
  t.mission_name = "Sample & test";
  t.trajectory_name = "T1";
  t.frame = GeoFrame(GeoPoint{40.14, 18.478, 12.0});
  const double deg = std::numbers::pi / 180.0;
  t.trajectory = Trajectory(Pose{Vec3(100.0, 120.0, -50.0), 0.0}, {{20.0, 0.0, 0.0, 10.0},
                                                                   {20.0, 1.0, 6.0 * deg, 15.0},
                                                                   {15.0, -0.5, 0.0, 12.0},
                                                                   {15.0, 0.0, -4.0 * deg, 10.0}});
  t.cruise_speed_mps = 20.0;
  t.geoid = egm96();
  return t;
}

/// A risk result for the sample trajectory (one primitive per primitive, distinct values).
inline RiskResult sample_risk(const Trajectory& trajectory) {
  RiskResult r;
  r.method = "dla";
  r.duration_s = trajectory.duration_s();
  for (std::size_t k = 0; k < trajectory.size(); ++k) {
    PrimitiveRisk p;
    p.index = k;
    p.duration_s = trajectory.primitives()[k].duration_s;
    p.fatalities_per_mission = 1e-9 * static_cast<double>(k + 1);
    p.fatalities_per_flight_hour = p.fatalities_per_mission * 3600.0 / p.duration_s;
    r.fatalities_per_mission += p.fatalities_per_mission;
    r.primitives.push_back(p);
  }
  r.fatalities_per_flight_hour = r.fatalities_per_mission * 3600.0 / r.duration_s;
  return r;
}

/// A 6 x 8 mask of 50 m cells (north-west corner at north 600 m, west 0 m) with an L of three
/// cells, a ring of eight cells around an allowed cell, and two cells touching at a corner.
inline Grid<double> sample_no_fly() {
  Grid<double> g(make_geometry(6, 8, 50.0, 600.0, 0.0), 0.0);
  g(0, 0) = g(1, 0) = g(1, 1) = 1.0;  // L
  for (std::size_t r = 2; r <= 4; ++r)
    for (std::size_t c = 4; c <= 6; ++c)
      g(r, c) = (r == 3 && c == 5) ? 0.0 : 1.0;  // ring around (3, 5)
  g(4, 0) = g(5, 1) = 1.0;                       // corner contact
  return g;
}

/// The datum an export's own files are read back with.
inline exchange::RouteDatum datum_of(const exchange::TrackExport& t) {
  return {t.frame, t.geoid, t.terrain_height_m};
}

/// The route read back from a file lands on the exported waypoints: 1e-7 degrees (GeoJSON's 7
/// decimals round to 5e-8) and 1 mm in height (GeoJSON rounds heights to 0.5 mm; the
/// QGroundControl formats subtract and add back the same geoid undulation).
inline void expect_same_waypoints(const exchange::TrackExport& t,
                                  const exchange::ImportedRoute& read) {
  const auto written = exchange::route_points(t);
  const auto ned = exchange::route_ned(read, datum_of(t));
  ASSERT_EQ(written.size(), ned.size());
  for (std::size_t i = 0; i < ned.size(); ++i) {
    const GeoPoint g = t.frame.to_geo(ned[i]);
    EXPECT_NEAR(g.lat_deg, written[i].position.lat_deg, 1e-7) << "waypoint " << i;
    EXPECT_NEAR(g.lon_deg, written[i].position.lon_deg, 1e-7) << "waypoint " << i;
    EXPECT_NEAR(g.alt_m, written[i].position.alt_m, 1e-3) << "waypoint " << i;
  }
}

}  // namespace riskplan::test
