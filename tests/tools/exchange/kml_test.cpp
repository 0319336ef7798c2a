#include "exchange_fixture.hpp"
#include "ogr_reader.hpp"
#include "riskplan/core/format.hpp"

namespace riskplan::test {
namespace {

TEST(Kml, GdalReadsTheTrackAndOnePointPerWaypoint) {
  TempDir dir;
  auto t = sample_track_export();
  t.risk = sample_risk(t.trajectory);
  exchange::write_text_file(dir / "t.kml", exchange::to_kml(t));
  const auto features = read_with_ogr(dir / "t.kml");
  ASSERT_FALSE(features.empty()) << "OGR could not open the KML";
  const auto route = exchange::route_points(t);
  ASSERT_EQ(features.size(), 1 + route.size());
  EXPECT_EQ(features[0].geometry, "Line String");
  EXPECT_EQ(features[0].points.size(), exchange::track_samples(t).size());
  std::vector<GeoPoint> read;
  for (std::size_t i = 1; i < features.size(); ++i) {
    ASSERT_EQ(features[i].points.size(), 1u);
    const OGRPoint& p = features[i].points[0];
    read.push_back({p.getY(), p.getX(), p.getZ()});
  }
  expect_same_waypoints(route, read);
}

TEST(Kml, EscapesNamesAndCarriesTheRisk) {
  auto t = sample_track_export();
  t.risk = sample_risk(t.trajectory);
  const std::string kml = exchange::to_kml(t);
  EXPECT_NE(kml.find("Sample &amp; test: T1"), std::string::npos);
  EXPECT_EQ(kml.find("Sample & test"), std::string::npos);
  EXPECT_NE(kml.find("<Data name=\"fatalities_per_mission\"><value>" +
                     format_exact(t.risk->primitives[2].fatalities_per_mission)),
            std::string::npos);
}

}  // namespace
}  // namespace riskplan::test
