#include "riskplan/core/geo_frame.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include <fstream>
#include <sstream>
#include <vector>

#include <ogr_spatialref.h>

#include "riskplan/core/error.hpp"
#include "riskplan_test/support.hpp"

namespace riskplan {
namespace {

// Waypoints of 004 Table 5 (both paths), as shipped with the Kolding-Aalborg example.
std::vector<GeoPoint> table5_points() {
  std::ifstream in(test::source_dir() / "missions/examples/kolding_aalborg/table5_waypoints.csv");
  EXPECT_TRUE(in) << "missing table5_waypoints.csv";
  std::vector<GeoPoint> points;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line[0] == 'w')
      continue;
    std::stringstream row(line);
    std::string cell;
    std::vector<double> v;
    while (std::getline(row, cell, ','))
      v.push_back(std::stod(cell));
    points.push_back({v[1], v[2], v[3]});
    points.push_back({v[4], v[5], v[6]});
  }
  return points;
}

TEST(GeoFrame, ReferencePointIsTheOrigin) {
  const GeoFrame frame({55.55, 9.48, 30.0});
  const Vec3 ned = frame.to_ned({55.55, 9.48, 30.0});
  EXPECT_NEAR(ned.norm(), 0.0, 1e-9);
}

TEST(GeoFrame, AxesPointNorthEastDown) {
  const GeoFrame frame({55.55, 9.48, 0.0});
  const Vec3 north = frame.to_ned({55.56, 9.48, 0.0});
  const Vec3 east = frame.to_ned({55.55, 9.49, 0.0});
  const Vec3 up = frame.to_ned({55.55, 9.48, 100.0});
  EXPECT_GT(north.x(), 1100.0);  // 0.01 deg of latitude is about 1113 m
  EXPECT_NEAR(north.y(), 0.0, 1e-6);
  EXPECT_GT(east.y(), 600.0);  // 0.01 deg of longitude at 55.5 deg is about 631 m
  EXPECT_NEAR(up.z(), -100.0, 1e-6);
}

// The whole 180 km flight of 004 Table 5 around its first waypoint: the round trip must stay
// within 1 mm (issue requirement); GeographicLib is exact to about 10 nm, so 1 mm is loose.
TEST(GeoFrame, RoundTripWithinOneMillimetreOverThe004Path) {
  const auto points = table5_points();
  ASSERT_EQ(points.size(), 136u);
  const GeoFrame frame(points.front());
  const GeoFrame back_frame(points.front());
  double max_error_m = 0.0;
  double max_distance_m = 0.0;
  for (const auto& p : points) {
    const Vec3 ned = frame.to_ned(p);
    max_distance_m = std::max(max_distance_m, ned.head<2>().norm());
    const GeoPoint q = back_frame.to_geo(ned);
    // Convert the angular error to metres with the local radius (1 deg lat = 111.32 km).
    const double dn = (q.lat_deg - p.lat_deg) * 111320.0;
    const double de = (q.lon_deg - p.lon_deg) * 111320.0 * std::cos(deg_to_rad(p.lat_deg));
    const double err = std::sqrt(dn * dn + de * de + (q.alt_m - p.alt_m) * (q.alt_m - p.alt_m));
    max_error_m = std::max(max_error_m, err);
  }
  EXPECT_GT(max_distance_m, 160000.0);  // the path really spans the 180 km flight
  EXPECT_LT(max_error_m, 1e-3);
}

// Heights are above the reference's ellipsoidal height at every range: a point at the
// reference's height 170 km away has z = 0, not the 2.3 km a tangent plane would give (d^2/2R).
TEST(GeoFrame, HeightsDoNotBendWithRange) {
  const GeoFrame frame({55.49, 9.47, 30.0});
  const Vec3 far = frame.to_ned({57.0, 9.9, 30.0});
  EXPECT_GT(far.head<2>().norm(), 160000.0);
  EXPECT_EQ(far.z(), 0.0);
  EXPECT_EQ(frame.to_ned({57.0, 9.9, 130.0}).z(), -100.0);
  EXPECT_EQ(frame.to_geo(Vec3(120000.0, -80000.0, -55.0)).alt_m, 85.0);
}

// The CRS the frame declares must place points where the frame does: PROJ (through GDAL) is an
// independent implementation of the same projection. 1 mm at 100 and 170 km from the reference.
TEST(GeoFrame, ProjDefinitionAgreesWithProjAt100And170Km) {
  const GeoFrame frame({55.49, 9.47, 30.0});
  OGRSpatialReference geographic, local;
  geographic.importFromEPSG(4326);
  geographic.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  ASSERT_EQ(local.importFromProj4(frame.proj_definition().c_str()), OGRERR_NONE);
  local.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  auto* transform = OGRCreateCoordinateTransformation(&geographic, &local);
  ASSERT_NE(transform, nullptr);
  for (const GeoPoint p :
       {GeoPoint{56.39, 9.47, 0.0}, GeoPoint{56.0, 11.6, 0.0}, GeoPoint{57.01, 9.91, 0.0}}) {
    double x = p.lon_deg, y = p.lat_deg;
    ASSERT_TRUE(transform->Transform(1, &x, &y));
    const Vec3 ned = frame.to_ned(p);
    EXPECT_GT(ned.head<2>().norm(), 99000.0);
    EXPECT_NEAR(ned.y(), x, 1e-3);
    EXPECT_NEAR(ned.x(), y, 1e-3);
    const GeoPoint back = frame.to_geo(ned);
    EXPECT_NEAR(back.lat_deg, p.lat_deg, 1e-3 / 111320.0);
    EXPECT_NEAR(back.lon_deg, p.lon_deg, 1e-3 / 60000.0);
  }
  OGRCoordinateTransformation::DestroyCT(transform);
  EXPECT_NE(frame.crs_wkt().find("Azimuthal"), std::string::npos) << frame.crs_wkt();
}

TEST(GeoFrame, RefusesInvalidReference) {
  EXPECT_THROW(GeoFrame({91.0, 0.0, 0.0}), InputError);
  EXPECT_THROW(GeoFrame({0.0, std::nan(""), 0.0}), InputError);
}

}  // namespace
}  // namespace riskplan
