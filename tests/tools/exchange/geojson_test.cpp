#include <algorithm>
#include <cmath>

#include <nlohmann/json.hpp>

#include "exchange_fixture.hpp"
#include "ogr_reader.hpp"

namespace riskplan::test {
namespace {

using nlohmann::json;

exchange::TrackExport full_export() {
  auto t = sample_track_export();
  t.risk = sample_risk(t.trajectory);
  t.no_fly = sample_no_fly();
  CorridorPiece piece;
  piece.primitive = 1;
  piece.polygon = {Vec2(0, 0), Vec2(0, 10), Vec2(10, 10), Vec2(10, 0)};
  piece.fatalities_per_density_area = 2e-7;
  t.corridors = {piece, piece};
  t.risk_map_per_h = Grid<double>(make_geometry(2, 3, 100.0, 300.0, 0.0), 1e-7);
  (*t.risk_map_per_h)(0, 0) = -1.0;
  return t;
}

std::size_t count_kind(const json& doc, const std::string& kind) {
  std::size_t n = 0;
  for (const json& f : doc["features"])
    n += f["properties"].value("kind", "") == kind ? 1 : 0;
  return n;
}

TEST(GeoJson, RouteParsesBackToTheSameWaypoints) {
  const auto t = full_export();
  const auto read = exchange::parse_geojson_route(exchange::to_geojson(t), "t.geojson");
  expect_same_waypoints(t, read);
}

TEST(GeoJson, FeatureCollectionHoldsPrimitivesWithRiskAndEveryArea) {
  const auto t = full_export();
  const json doc = json::parse(exchange::to_geojson(t));
  EXPECT_EQ(doc["type"], "FeatureCollection");
  EXPECT_EQ(count_kind(doc, "route"), 1u);
  EXPECT_EQ(count_kind(doc, "track"), 1u);
  EXPECT_EQ(count_kind(doc, "primitive"), t.trajectory.size());
  EXPECT_EQ(count_kind(doc, "corridor"), 2u);
  EXPECT_EQ(count_kind(doc, "risk_map_cell"), 6u);
  EXPECT_EQ(count_kind(doc, "no_fly"), 4u);  // geofence_test: four merged outlines
  for (const json& f : doc["features"]) {
    if (f["properties"]["kind"] != "primitive")
      continue;
    const std::size_t k = f["properties"]["index"];
    EXPECT_EQ(f["properties"]["fatalities_per_mission"].get<double>(),
              t.risk->primitives[k].fatalities_per_mission);
    EXPECT_EQ(f["properties"]["method"], "dla");
    // Each primitive's line starts at its start and ends at its end.
    const auto& c = f["geometry"]["coordinates"];
    const GeoPoint end = t.frame.to_geo(t.trajectory.primitive_start(k + 1).position_ned_m);
    // 7 decimals (RFC 7946 11.2) round by at most 5e-8 deg.
    EXPECT_NEAR(c.back()[0].get<double>(), end.lon_deg, 5e-8 + 1e-15);
    EXPECT_NEAR(c.back()[1].get<double>(), end.lat_deg, 5e-8 + 1e-15);
  }
}

TEST(GeoJson, Rfc7946CounterClockwiseRingsSevenDecimalsAndBoundingBoxes) {
  const auto t = full_export();
  const json doc = json::parse(exchange::to_geojson(t));
  double west = 1e9, east = -1e9, south = 1e9, north = -1e9;
  std::size_t rings = 0;
  for (const json& f : doc["features"]) {
    ASSERT_TRUE(f.contains("bbox"));
    const json& g = f["geometry"];
    auto visit = [&](const json& pos) {
      const double lon = pos[0], lat = pos[1];
      west = std::min(west, lon), east = std::max(east, lon);
      south = std::min(south, lat), north = std::max(north, lat);
      // At most 7 decimals: the value times 1e7 is an integer up to the double's rounding.
      EXPECT_NEAR(lon * 1e7, std::round(lon * 1e7), 1e-3) << pos;
      EXPECT_NEAR(lat * 1e7, std::round(lat * 1e7), 1e-3) << pos;
    };
    if (g["type"] == "Polygon") {
      const json& ring = g["coordinates"][0];
      EXPECT_EQ(ring.front(), ring.back());
      double area2 = 0.0;  // shoelace in (lon, lat): positive counter-clockwise
      for (std::size_t i = 0; i + 1 < ring.size(); ++i) {
        area2 += ring[i][0].get<double>() * ring[i + 1][1].get<double>() -
                 ring[i + 1][0].get<double>() * ring[i][1].get<double>();
        visit(ring[i]);
      }
      EXPECT_GT(area2, 0.0) << f["properties"].dump();
      EXPECT_EQ(f["bbox"].size(), 4u);
      ++rings;
    } else {
      for (const json& pos : g["coordinates"])
        visit(pos);
      EXPECT_EQ(f["bbox"].size(), 6u);  // lines carry heights
    }
  }
  EXPECT_EQ(rings, 2u + 6u + 4u);  // corridors, risk map cells, no-fly outlines
  // The collection's box: 2D since the polygons have no heights, and tight around everything.
  ASSERT_EQ(doc["bbox"].size(), 4u);
  EXPECT_EQ(doc["bbox"][0].get<double>(), west);
  EXPECT_EQ(doc["bbox"][1].get<double>(), south);
  EXPECT_EQ(doc["bbox"][2].get<double>(), east);
  EXPECT_EQ(doc["bbox"][3].get<double>(), north);
}

TEST(GeoJson, GdalReadsTheExportWithTheRouteVertices) {
  TempDir dir;
  const auto t = full_export();
  exchange::write_text_file(dir / "t.geojson", exchange::to_geojson(t));
  const auto features = read_with_ogr(dir / "t.geojson");
  ASSERT_FALSE(features.empty()) << "OGR could not open the GeoJSON";
  const auto route = exchange::route_points(t);
  ASSERT_EQ(features[0].kind, "route");
  ASSERT_EQ(features[0].points.size(), route.size());
  for (std::size_t i = 0; i < route.size(); ++i) {
    EXPECT_NEAR(features[0].points[i].getY(), route[i].position.lat_deg, 1e-7);
    EXPECT_NEAR(features[0].points[i].getZ(), route[i].position.alt_m, 1e-3);  // mm rounding
  }
}

TEST(GeoJson, ReadsABareLineStringAndAFeature) {
  const std::string line =
      R"({"type": "LineString", "coordinates": [[18.5, 40.1, 30], [18.51, 40.11, 40.5]]})";
  const auto a = exchange::parse_geojson_route(line, "a.geojson");
  ASSERT_EQ(a.waypoints.size(), 2u);
  EXPECT_EQ(a.waypoints[1].lat_deg, 40.11);
  EXPECT_EQ(a.waypoints[1].alt_m, 40.5);
  const auto b = exchange::parse_geojson_route(
      R"({"type": "Feature", "properties": {}, "geometry": )" + line + "}", "b.geojson");
  EXPECT_EQ(b.waypoints.size(), 2u);
}

TEST(GeoJson, BadFilesNameTheFileAndTheKeyOrLine) {
  expect_file_error([] { exchange::parse_geojson_route("{\n\"type\": ,}", "bad.geojson"); },
                    {"bad.geojson:2", "not valid JSON"});
  expect_file_error(
      [] {
        exchange::parse_geojson_route(
            R"({"type": "LineString", "coordinates": [[18.5, 40.1, 30], [18.51, 40.11]]})",
            "flat.geojson");
      },
      {"flat.geojson", "coordinates[1]", "altitude"});
  expect_file_error(
      [] {
        exchange::parse_geojson_route(
            R"({"type": "LineString", "coordinates": [[18.5, 95, 30], [18.51, 40.11, 3]]})",
            "lat.geojson");
      },
      {"lat.geojson", "coordinates[0][1]", "out of range"});
  const std::string line_feature =
      R"({"type": "Feature", "properties": {},
          "geometry": {"type": "LineString", "coordinates": []}})";
  const std::string two_lines =
      R"({"type": "FeatureCollection", "features": [)" + line_feature + "," + line_feature + "]}";
  expect_file_error([&] { exchange::parse_geojson_route(two_lines, "two.geojson"); },
                    {"two.geojson", "found 2"});
  expect_file_error(
      [] {
        exchange::parse_geojson_route(R"({"type": "LineString", "coordinates": [[1, 2, 3]]})",
                                      "one.geojson");
      },
      {"one.geojson", "at least two waypoints"});
}

}  // namespace
}  // namespace riskplan::test
