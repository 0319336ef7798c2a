#include <ogrsf_frmts.h>
#include <map>
#include <sstream>

#include "exchange_fixture.hpp"
#include "ogr_reader.hpp"
#include "riskplan/core/format.hpp"

namespace riskplan::test {
namespace {

exchange::TrackExport kml_export() {
  auto t = sample_track_export();
  t.risk = sample_risk(t.trajectory);
  t.no_fly = sample_no_fly();
  CorridorPiece piece;
  piece.primitive = 1;
  piece.polygon = {Vec2(0, 0), Vec2(10, 0), Vec2(10, 10), Vec2(0, 10)};  // clockwise from above
  piece.fatalities_per_density_area = 2e-7;
  t.corridors = {piece};
  return t;
}

TEST(Kml, GdalReadsTheRouteOnePointPerWaypointAndThePolygons) {
  TempDir dir;
  const auto t = kml_export();
  exchange::write_text_file(dir / "t.kml", exchange::to_kml(t));
  const auto features = read_with_ogr(dir / "t.kml");
  ASSERT_FALSE(features.empty()) << "OGR could not open the KML";
  const auto route = exchange::route_points(t);
  // The route line, its waypoints, four no-fly outlines (geofence_test) and one corridor.
  ASSERT_EQ(features.size(), 1 + route.size() + 4 + 1);
  EXPECT_EQ(features[0].geometry, "Line String");
  EXPECT_EQ(features[0].points.size(), route.size());
  for (std::size_t i = 0; i < route.size(); ++i) {
    ASSERT_EQ(features[i + 1].points.size(), 1u);
    const OGRPoint& p = features[i + 1].points[0];
    const GeoPoint& w = route[i].position;
    EXPECT_NEAR(p.getY(), w.lat_deg, 1e-9) << i;
    EXPECT_NEAR(p.getX(), w.lon_deg, 1e-9) << i;
    // altitudeMode absolute is AMSL: the ellipsoidal height minus N (1e-6 m: shortest decimals).
    EXPECT_NEAR(p.getZ(), w.alt_m - t.geoid->undulation_m(w.lat_deg, w.lon_deg), 1e-6) << i;
  }
  std::size_t polygons = 0;
  for (const auto& f : features)
    polygons += f.geometry == "Polygon" ? 1 : 0;
  EXPECT_EQ(polygons, 5u);
}

TEST(Kml, AttributesAreTypedBySchema) {
  TempDir dir;
  const auto t = kml_export();
  exchange::write_text_file(dir / "t.kml", exchange::to_kml(t));
  GDALAllRegister();
  GDALDataset* ds = static_cast<GDALDataset*>(
      GDALOpenEx((dir / "t.kml").c_str(), GDAL_OF_VECTOR, nullptr, nullptr, nullptr));
  ASSERT_NE(ds, nullptr);
  std::map<std::string, OGRFieldType> types;
  for (OGRLayer* layer : ds->GetLayers()) {
    const OGRFeatureDefn* defn = layer->GetLayerDefn();
    for (int i = 0; i < defn->GetFieldCount(); ++i)
      types[defn->GetFieldDefn(i)->GetNameRef()] = defn->GetFieldDefn(i)->GetType();
  }
  GDALClose(ds);
  EXPECT_EQ(types.at("fatalities_per_mission"), OFTReal);
  EXPECT_EQ(types.at("time_s"), OFTReal);
  EXPECT_EQ(types.at("primitive"), OFTInteger);
  EXPECT_EQ(types.at("method"), OFTString);
  EXPECT_EQ(types.at("fatalities_per_density_area"), OFTReal);
}

TEST(Kml, EscapesNamesCarriesTheRiskAndWindsRingsCounterClockwise) {
  const auto t = kml_export();
  const std::string kml = exchange::to_kml(t);
  EXPECT_NE(kml.find("Sample &amp; test: T1"), std::string::npos);
  EXPECT_EQ(kml.find("Sample & test"), std::string::npos);
  EXPECT_NE(kml.find("<SimpleData name=\"fatalities_per_mission\">" +
                     format_exact(t.risk->primitives[2].fatalities_per_mission)),
            std::string::npos);
  EXPECT_NE(kml.find("<SimpleField type=\"double\" name=\"fatalities_per_mission\"/>"),
            std::string::npos);
  // Whatever order the corridor's corners come in, the KML ring is counter-clockwise in
  // (lon, lat) (positive shoelace area).
  const std::size_t corridor = kml.find("<name>corridor 1</name>");
  ASSERT_NE(corridor, std::string::npos);
  const std::size_t start = kml.find("<coordinates>", corridor) + 13;
  std::istringstream ring(kml.substr(start, kml.find("</coordinates>", start) - start));
  std::vector<std::pair<double, double>> pts;
  for (std::string tok; ring >> tok;) {
    const auto comma = tok.find(',');
    pts.emplace_back(std::stod(tok.substr(0, comma)), std::stod(tok.substr(comma + 1)));
  }
  ASSERT_EQ(pts.size(), 5u);
  double area2 = 0.0;
  for (std::size_t i = 0; i + 1 < pts.size(); ++i)
    area2 += pts[i].first * pts[i + 1].second - pts[i + 1].first * pts[i].second;
  EXPECT_GT(area2, 0.0);
}

}  // namespace
}  // namespace riskplan::test
