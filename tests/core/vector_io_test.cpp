#include "riskplan/core/vector_io.hpp"

#include <gdal_priv.h>
#include <gtest/gtest.h>
#include <ogr_spatialref.h>
#include <ogrsf_frmts.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "riskplan/core/random.hpp"
#include "riskplan_test/support.hpp"

namespace riskplan {
namespace {

using test::expect_file_error;

using test::make_geometry;
using test::TempDir;
using test::write_text;

using Ring = std::vector<Vec2>;

const GeoFrame kFrame(GeoPoint{45.07, 7.68, 240.0});

std::string number(double value) {
  std::ostringstream out;
  out.precision(17);
  out << value;
  return out.str();
}

// "lon,lat" of a local point, separated as the format wants.
std::string lon_lat(const Vec2& ne, const std::string& separator) {
  const GeoPoint p = kFrame.to_geo({ne.x(), ne.y(), 0.0});
  return number(p.lon_deg) + separator + number(p.lat_deg);
}

// A GeoJSON ring (closed, as the format requires) from local points.
std::string geojson_ring(const Ring& ring) {
  std::string text = "[";
  for (std::size_t i = 0; i <= ring.size(); ++i) {
    text += (i ? ",[" : "[") + lon_lat(ring[i % ring.size()], ",") + "]";
  }
  return text + "]";
}

std::string geojson_polygon(const std::vector<Ring>& rings) {
  std::string text = "[";
  // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) on `(i ? "," : "") + string`.
  for (std::size_t i = 0; i < rings.size(); ++i) {
    text += i ? "," : "";
    text += geojson_ring(rings[i]);
  }
  return text + "]";
}

std::string geojson_feature(const std::string& geometry, const std::string& properties = "{}") {
  return "{\"type\":\"Feature\",\"properties\":" + properties + ",\"geometry\":" + geometry + "}";
}

std::string geojson_collection(const std::vector<std::string>& features) {
  std::string text = "{\"type\":\"FeatureCollection\",\"features\":[";
  for (std::size_t i = 0; i < features.size(); ++i) {
    text += i ? "," : "";
    text += features[i];
  }
  return text + "]}";
}

std::string polygon_geometry(const std::vector<Ring>& rings) {
  return "{\"type\":\"Polygon\",\"coordinates\":" + geojson_polygon(rings) + "}";
}

// Points in the file go through lon/lat and back; a point d metres away from the reference
// moves by about d^3 / (2 R^2) (the ellipsoid falls away from the tangent plane), under 1e-7 m
// for the 300 m used here, plus text rounding at 17 digits (~1e-9 m).
constexpr double kRoundTripM = 1e-6;

void expect_ring_near(const Ring& actual, const Ring& expected) {
  ASSERT_EQ(actual.size(), expected.size());
  for (std::size_t i = 0; i < actual.size(); ++i) {
    EXPECT_NEAR(actual[i].x(), expected[i].x(), kRoundTripM) << "point " << i;
    EXPECT_NEAR(actual[i].y(), expected[i].y(), kRoundTripM) << "point " << i;
  }
}

const Ring kSquare = {{100, -50}, {100, 150}, {-100, 150}, {-100, -50}};
const Ring kHole = {{20, 20}, {20, 60}, {-20, 60}, {-20, 20}};

TEST(ReadPolygons, GeoJsonPolygonWithHoleArrivesInTheLocalFrame) {
  TempDir dir;
  write_text(dir / "zones.geojson",
             geojson_collection({geojson_feature(polygon_geometry({kSquare, kHole}))}));
  const auto polygons = read_polygons(dir / "zones.geojson", kFrame);
  ASSERT_EQ(polygons.size(), 1u);
  ASSERT_EQ(polygons[0].rings.size(), 2u);
  expect_ring_near(polygons[0].rings[0], kSquare);
  expect_ring_near(polygons[0].rings[1], kHole);
  EXPECT_EQ(polygons[0].value, 0.0);
}

TEST(ReadPolygons, MultiPolygonGivesOnePolygonPerPartWithTheFeatureValue) {
  TempDir dir;
  const Ring far = {{-200, -300}, {-150, -300}, {-150, -250}};
  const std::string multi = "{\"type\":\"MultiPolygon\",\"coordinates\":[" +
                            geojson_polygon({kSquare, kHole}) + "," + geojson_polygon({far}) + "]}";
  write_text(dir / "zones.geojson",
             geojson_collection({geojson_feature(multi, "{\"height_m\": 35.5}"),
                                 geojson_feature(polygon_geometry({far}), "{\"height_m\": 4}")}));
  const auto polygons = read_polygons(dir / "zones.geojson", kFrame, std::string("height_m"));
  ASSERT_EQ(polygons.size(), 3u);
  EXPECT_EQ(polygons[0].rings.size(), 2u);
  expect_ring_near(polygons[1].rings[0], far);
  EXPECT_EQ(polygons[0].value, 35.5);
  EXPECT_EQ(polygons[1].value, 35.5);
  EXPECT_EQ(polygons[2].value, 4.0);
}

TEST(ReadPolygons, KmlPolygonWithHole) {
  TempDir dir;
  const auto kml_ring = [](const Ring& ring) {
    std::string text = "<LinearRing><coordinates>";
    for (std::size_t i = 0; i <= ring.size(); ++i) {
      text += lon_lat(ring[i % ring.size()], ",") + ",0 ";
    }
    return text + "</coordinates></LinearRing>";
  };
  write_text(dir / "zones.kml",
             "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
             "<kml xmlns=\"http://www.opengis.net/kml/2.2\"><Document><Placemark><name>zone</name>"
             "<Polygon><outerBoundaryIs>" +
                 kml_ring(kSquare) + "</outerBoundaryIs><innerBoundaryIs>" + kml_ring(kHole) +
                 "</innerBoundaryIs></Polygon></Placemark></Document></kml>\n");
  const auto polygons = read_polygons(dir / "zones.kml", kFrame);
  ASSERT_EQ(polygons.size(), 1u);
  ASSERT_EQ(polygons[0].rings.size(), 2u);
  expect_ring_near(polygons[0].rings[0], kSquare);
  expect_ring_near(polygons[0].rings[1], kHole);
}

// UTM zone 32N at the equator on its central meridian (9 deg E): northing 0 is latitude 0 and
// easting 500 km is 9 deg E exactly, and distances there are grid distances / k0 = 0.9996 with
// zero grid convergence. A frame at (0, 9) must see a UTM square as that square scaled by
// 1 / 0.9996; 1e-4 m covers the scale change 100 m off the meridian (x^2 / 2R^2 ~ 1e-10) and
// the tangent-plane curvature (~1e-7 m), far below the 0.04 m the scale factor itself shows.
const GeoFrame kEquatorFrame(GeoPoint{0.0, 9.0, 0.0});
const Ring kUtmSquare = {{100, -60}, {100, 40}, {0, 40}, {0, -60}};  // (northing, easting - 500 km)

void expect_utm_square(const std::vector<LocalPolygon>& polygons) {
  ASSERT_EQ(polygons.size(), 1u);
  Ring expected;
  for (const Vec2& p : kUtmSquare)
    expected.push_back(p / 0.9996);
  ASSERT_EQ(polygons[0].rings[0].size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_NEAR(polygons[0].rings[0][i].x(), expected[i].x(), 1e-4);
    EXPECT_NEAR(polygons[0].rings[0][i].y(), expected[i].y(), 1e-4);
  }
}

TEST(ReadPolygons, ProjectedGeoJsonIsTransformedToWgs84First) {
  TempDir dir;
  std::string ring = "[";
  for (std::size_t i = 0; i <= kUtmSquare.size(); ++i) {
    const Vec2& p = kUtmSquare[i % kUtmSquare.size()];
    ring += (i ? ",[" : "[") + number(500000.0 + p.y()) + "," + number(p.x()) + "]";
  }
  ring += "]";
  write_text(dir / "utm.geojson",
             "{\"type\":\"FeatureCollection\",\"crs\":{\"type\":\"name\",\"properties\":"
             "{\"name\":\"urn:ogc:def:crs:EPSG::32632\"}},\"features\":[" +
                 geojson_feature("{\"type\":\"Polygon\",\"coordinates\":[" + ring + "]}") + "]}");
  expect_utm_square(read_polygons(dir / "utm.geojson", kEquatorFrame));
}

TEST(ReadPolygons, ShapefileInUtmIsTransformedToWgs84First) {
  TempDir dir;
  const auto path = dir / "zones.shp";
  {
    GDALAllRegister();
    GDALDriver* driver = GetGDALDriverManager()->GetDriverByName("ESRI Shapefile");
    ASSERT_NE(driver, nullptr);
    GDALDataset* dataset = driver->Create(path.c_str(), 0, 0, 0, GDT_Unknown, nullptr);
    ASSERT_NE(dataset, nullptr);
    OGRSpatialReference utm;
    utm.importFromEPSG(32632);
    OGRLayer* layer = dataset->CreateLayer("zones", &utm, wkbPolygon, nullptr);
    ASSERT_NE(layer, nullptr);
    OGRLinearRing ring;
    for (const Vec2& p : kUtmSquare)
      ring.addPoint(500000.0 + p.y(), p.x());
    ring.closeRings();
    OGRPolygon polygon;
    polygon.addRing(&ring);
    OGRFeature feature(layer->GetLayerDefn());
    feature.SetGeometry(&polygon);
    ASSERT_EQ(layer->CreateFeature(&feature), OGRERR_NONE);
    GDALClose(GDALDataset::ToHandle(dataset));
  }
  expect_utm_square(read_polygons(path, kEquatorFrame));
}

TEST(ReadPolygons, NonPolygonGeometryIsRefusedNamingTheFeature) {
  TempDir dir;
  const auto path = dir / "mixed.geojson";
  write_text(path, geojson_collection(
                       {geojson_feature(polygon_geometry({kSquare})),
                        geojson_feature("{\"type\":\"LineString\",\"coordinates\":[[7.68,45.07],"
                                        "[7.69,45.08]]}")}));
  expect_file_error([&] { read_polygons(path, kFrame); },
                    {path.string(), "feature 1", "Line String"});
}

TEST(ReadPolygons, ValueFieldErrorsNameFileFieldAndFeature) {
  TempDir dir;
  const auto path = dir / "zones.geojson";
  write_text(path, geojson_collection(
                       {geojson_feature(polygon_geometry({kSquare}), "{\"height_m\": 3}"),
                        geojson_feature(polygon_geometry({kHole}), "{\"height_m\": null}")}));
  expect_file_error([&] { read_polygons(path, kFrame, std::string("height_m")); },
                    {path.string(), "feature 1", "height_m"});
  expect_file_error([&] { read_polygons(path, kFrame, std::string("depth_m")); },
                    {path.string(), "no field 'depth_m'"});
  write_text(path, geojson_collection(
                       {geojson_feature(polygon_geometry({kSquare}), "{\"height_m\": \"tall\"}")}));
  expect_file_error([&] { read_polygons(path, kFrame, std::string("height_m")); },
                    {path.string(), "feature 0", "'tall'"});
}

TEST(ReadPolygons, MissingOrMalformedFilesAreRefusedNamingTheFile) {
  TempDir dir;
  expect_file_error([&] { read_polygons(dir / "absent.geojson", kFrame); },
                    {(dir / "absent.geojson").string(), "not found"});
  write_text(dir / "broken.geojson", "{\"type\": \"FeatureCollection\", \"features\": [");
  expect_file_error([&] { read_polygons(dir / "broken.geojson", kFrame); },
                    {(dir / "broken.geojson").string()});
}

TEST(ReadPolygons, ProjectedCoordinatesWithoutACrsAreRefused) {
  TempDir dir;
  const auto path = dir / "nocrs.geojson";
  write_text(path, geojson_collection({geojson_feature(
                       "{\"type\":\"Polygon\",\"coordinates\":[[[500000,0],[500100,0],"
                       "[500100,100],[500000,0]]]}")}));
  expect_file_error([&] { read_polygons(path, kFrame); },
                    {path.string(), "feature 0", "longitude/latitude"});
}

TEST(ReadPolygons, LocalMetresReadAsDegreesAreRefusedNamingFileAndFeature) {
  TempDir dir;
  const auto path = dir / "metres.geojson";
  // A no-fly square written in local metres (north 100..300, east 100..300) with no CRS: read as
  // WGS84 degrees its latitudes reach 300.
  write_text(
      path, geojson_collection({geojson_feature(polygon_geometry({kSquare})),
                                geojson_feature("{\"type\":\"Polygon\",\"coordinates\":[[[100,100],"
                                                "[300,100],[300,300],[100,300],[100,100]]]}")}));
  expect_file_error([&] { read_polygons(path, kFrame); },
                    {path.string(), "feature 1", "(100, 100)", "longitude/latitude"});
}

TEST(ReadPolygons, AnUnknownGeoJsonCrsIsRefused) {
  TempDir dir;
  const auto path = dir / "unknown.geojson";
  write_text(path,
             "{\"type\":\"FeatureCollection\",\"crs\":{\"type\":\"name\",\"properties\":"
             "{\"name\":\"urn:ogc:def:crs:EPSG::999999\"}},\"features\":[" +
                 geojson_feature(polygon_geometry({kSquare})) + "]}");
  expect_file_error([&] { read_polygons(path, kFrame); }, {path.string(), "CRS"});
}

TEST(ReadPolygons, AShapefileWithoutPrjIsRefused) {
  TempDir dir;
  const auto path = dir / "zones.shp";
  {
    GDALAllRegister();
    GDALDriver* driver = GetGDALDriverManager()->GetDriverByName("ESRI Shapefile");
    ASSERT_NE(driver, nullptr);
    GDALDataset* dataset = driver->Create(path.c_str(), 0, 0, 0, GDT_Unknown, nullptr);
    ASSERT_NE(dataset, nullptr);
    OGRLayer* layer = dataset->CreateLayer("zones", nullptr, wkbPolygon, nullptr);
    ASSERT_NE(layer, nullptr);
    OGRLinearRing ring;
    for (const Vec2& p : {Vec2{45.07, 7.68}, Vec2{45.08, 7.68}, Vec2{45.08, 7.69}})
      ring.addPoint(p.y(), p.x());
    ring.closeRings();
    OGRPolygon polygon;
    polygon.addRing(&ring);
    OGRFeature feature(layer->GetLayerDefn());
    feature.SetGeometry(&polygon);
    ASSERT_EQ(layer->CreateFeature(&feature), OGRERR_NONE);
    GDALClose(GDALDataset::ToHandle(dataset));
  }
  ASSERT_FALSE(std::filesystem::exists(dir / "zones.prj"));
  expect_file_error([&] { read_polygons(path, kFrame); },
                    {path.string(), "layer 'zones'", "declares no CRS", ".prj"});
}

TEST(ReadPolygons, AWholeWorldPolygonCoversEveryCellOfTheMap) {
  TempDir dir;
  const auto path = dir / "world.geojson";
  write_text(path, geojson_collection({geojson_feature(
                       "{\"type\":\"Polygon\",\"coordinates\":[[[-180,-90],[180,-90],[180,90],"
                       "[-180,90],[-180,-90]]]}")}));
  const GridGeometry map = make_geometry(40, 50, 20.0, 400.0, -500.0);
  // Without the map the poles and the antimeridian fold the ring up in the projection: it marks
  // only part of the map (0 cells in the report, 80 of 2000 here).
  const auto folded = read_polygons(path, kFrame);
  ASSERT_EQ(folded.size(), 1u);
  EXPECT_LT(touched_cell_count(folded[0], map), map.size());
  const auto clipped = read_polygons(path, kFrame, std::nullopt, map);
  ASSERT_EQ(clipped.size(), 1u);
  EXPECT_EQ(clipped[0].feature, "layer 'world', feature 0");
  EXPECT_EQ(touched_cell_count(clipped[0], map), map.size());
  const Grid<double> mask = rasterize_mask(clipped, map);
  EXPECT_EQ(std::count(mask.values().begin(), mask.values().end(), 1.0),
            static_cast<std::ptrdiff_t>(map.size()));
}

TEST(ReadPolygons, ClippingToTheMapKeepsASmallPolygonAndEmptiesAFarOne) {
  TempDir dir;
  const auto path = dir / "zones.geojson";
  // kSquare lies on the map; a square 50 km north of it lies outside the window.
  Ring far = kSquare;
  for (Vec2& p : far)
    p.x() += 50000.0;
  write_text(path, geojson_collection({geojson_feature(polygon_geometry({kSquare, kHole})),
                                       geojson_feature(polygon_geometry({far}))}));
  const GridGeometry map = make_geometry(40, 50, 20.0, 405.0, -505.0);
  const auto plain = read_polygons(path, kFrame);
  const auto clipped = read_polygons(path, kFrame, std::nullopt, map);
  ASSERT_EQ(clipped.size(), 2u);
  // Split edges add vertices within a millimetre of the straight edges (lon/lat lines bend by
  // L^2 tan(lat) / 8R = 0.8 mm over 200 m); the square's edges lie 5 m from cell edges, so the
  // same cells.
  EXPECT_EQ(rasterize_mask({clipped[0]}, map).values(), rasterize_mask({plain[0]}, map).values());
  EXPECT_TRUE(clipped[1].rings.empty());
  EXPECT_EQ(clipped[1].feature, "layer 'zones', feature 1");
  EXPECT_EQ(touched_cell_count(clipped[1], map), 0u);
}

// ---------------------------------------------------------------- rasterisation

// 3 x 3 cells of 10 m with the north-west corner at (30, 0): cell (r, c) spans northing
// [20 - 10 r, 30 - 10 r] and easting [10 c, 10 c + 10].
const GridGeometry kSmall = make_geometry(3, 3, 10.0, 30.0, 0.0);

LocalPolygon polygon(std::vector<Ring> rings, double value = 0.0) {
  return LocalPolygon{std::move(rings), value, "", ""};
}

std::vector<CellIndex> touched_cells(const Grid<double>& mask) {
  std::vector<CellIndex> cells;
  for (std::size_t r = 0; r < mask.rows(); ++r) {
    for (std::size_t c = 0; c < mask.cols(); ++c) {
      if (mask(r, c) != 0.0)
        cells.push_back({r, c});
    }
  }
  return cells;
}

TEST(Rasterize, DiamondCentredOnACellTouchesAPlusShape) {
  // Vertices poke into the four edge neighbours; the diagonal cells are beyond n + e = 37.
  const auto diamond = polygon({{{22, 15}, {15, 22}, {8, 15}, {15, 8}}});
  EXPECT_EQ(touched_cells(rasterize_mask({diamond}, kSmall)),
            (std::vector<CellIndex>{{0, 1}, {1, 0}, {1, 1}, {1, 2}, {2, 1}}));
}

TEST(Rasterize, TinyPolygonInsideOneCellTouchesOnlyThatCell) {
  const auto speck = polygon({{{14, 14}, {14, 14.5}, {13.5, 14}}});
  EXPECT_EQ(touched_cells(rasterize_mask({speck}, kSmall)), (std::vector<CellIndex>{{1, 1}}));
}

TEST(Rasterize, CellCoveredByTheCornerOfATriangleIsTouched) {
  // The edge n + e = 39.8 leaves a 0.02 m^2 triangle of cell (1,1) around its corner (20, 20).
  const auto triangle = polygon({{{25, 14.8}, {14.8, 25}, {25, 25}}});
  EXPECT_TRUE(polygon_touches_cell(triangle, kSmall, {1, 1}));
  EXPECT_EQ(touched_cells(rasterize_mask({triangle}, kSmall)),
            (std::vector<CellIndex>{{0, 1}, {0, 2}, {1, 1}, {1, 2}}));
}

TEST(Rasterize, CellCrossedOnlyByAThinStripNearItsCornerIsTouched) {
  // A strip 39.8 <= n + e <= 39.9: no vertex in cell (1,1), its corner (20,20) outside.
  const auto strip = polygon({{{25, 14.8}, {14.8, 25}, {14.9, 25}, {25, 14.9}}});
  EXPECT_TRUE(polygon_touches_cell(strip, kSmall, {1, 1}));
  EXPECT_FALSE(polygon_touches_cell(strip, kSmall, {1, 0}));
  EXPECT_FALSE(polygon_touches_cell(strip, kSmall, {2, 2}));
}

TEST(Rasterize, CellInsideAHoleIsNotTouchedButCellsOnTheHoleEdgeAre) {
  // Outer square covers everything; the hole holds cell (1,1) with a 1 m margin.
  const auto frame =
      polygon({{{35, -5}, {35, 35}, {-5, 35}, {-5, -5}}, {{21, 9}, {21, 21}, {9, 21}, {9, 9}}});
  const Grid<double> mask = rasterize_mask({frame}, kSmall);
  EXPECT_FALSE(polygon_touches_cell(frame, kSmall, {1, 1}));
  EXPECT_EQ(mask(1, 1), 0.0);
  EXPECT_EQ(touched_cells(mask).size(), 8u);
  // A hole smaller than the cell does not free it.
  const auto small_hole =
      polygon({{{35, -5}, {35, 35}, {-5, 35}, {-5, -5}}, {{19, 11}, {19, 19}, {11, 19}, {11, 11}}});
  EXPECT_TRUE(polygon_touches_cell(small_hole, kSmall, {1, 1}));
}

TEST(Rasterize, CellsWhollyInsideAreTouchedAndEdgeContactCounts) {
  const auto big = polygon({{{29, 1}, {29, 29}, {1, 29}, {1, 1}}});
  EXPECT_EQ(touched_cells(rasterize_mask({big}, kSmall)).size(), 9u);
  // A zero-area contact (an edge lying on a cell line) counts, to err on the safe side.
  const auto on_line = polygon({{{20, 12}, {20, 18}, {15, 18}, {15, 12}}});
  EXPECT_TRUE(polygon_touches_cell(on_line, kSmall, {0, 1}));
  EXPECT_TRUE(polygon_touches_cell(on_line, kSmall, {1, 1}));
  EXPECT_FALSE(polygon_touches_cell(on_line, kSmall, {2, 1}));
}

TEST(Rasterize, PolygonsPartlyOffTheMapMarkOnlyCellsOnIt) {
  const auto half_off = polygon({{{100, 25}, {100, 100}, {-100, 100}, {-100, 25}}});
  EXPECT_EQ(touched_cells(rasterize_mask({half_off}, kSmall)),
            (std::vector<CellIndex>{{0, 2}, {1, 2}, {2, 2}}));
  const auto far_away = polygon({{{500, 500}, {500, 600}, {400, 600}}});
  EXPECT_TRUE(touched_cells(rasterize_mask({far_away}, kSmall)).empty());
}

TEST(Rasterize, MaxValueTakesTheLargestTouchingPolygon) {
  const auto low = polygon({{{29, 1}, {29, 19}, {11, 19}, {11, 1}}}, 5.0);    // rows 0-1, cols 0-1
  const auto high = polygon({{{19, 11}, {19, 29}, {1, 29}, {1, 11}}}, 12.0);  // rows 1-2, cols 1-2
  const Grid<double> heights = rasterize_max_value({low, high}, kSmall);
  EXPECT_EQ(heights.values(), (std::vector<double>{5, 5, 0, 5, 12, 12, 0, 12, 12}));
  const Grid<double> reversed = rasterize_max_value({high, low}, kSmall);
  EXPECT_EQ(reversed.values(), heights.values());
}

TEST(Rasterize, RefusesNonFinitePolygonsAndCellsOffTheGrid) {
  const auto bad = polygon({{{1, 1}, {std::nan(""), 2}, {2, 2}}});
  EXPECT_THROW(rasterize_mask({bad}, kSmall), InputError);
  EXPECT_THROW(rasterize_max_value({polygon({{{1, 1}, {1, 2}, {2, 2}}}, std::nan(""))}, kSmall),
               InputError);
  EXPECT_THROW(polygon_touches_cell(polygon({{{1, 1}, {1, 2}, {2, 2}}}), kSmall, {3, 0}),
               InputError);
}

// Area of `subject` inside the axis-aligned box, by Sutherland-Hodgman clipping against each
// box side (valid for any simple subject polygon against a convex window).
double clipped_area(const Ring& subject, double n_lo, double n_hi, double e_lo, double e_hi) {
  Ring ring = subject;
  const auto clip = [&](const std::function<double(const Vec2&)>& inside_distance) {
    Ring out;
    for (std::size_t i = 0; i < ring.size(); ++i) {
      const Vec2& a = ring[i];
      const Vec2& b = ring[(i + 1) % ring.size()];
      const double da = inside_distance(a);
      const double db = inside_distance(b);
      if (da >= 0)
        out.push_back(a);
      if ((da >= 0) != (db >= 0))
        out.push_back(a + (b - a) * (da / (da - db)));
    }
    ring = out;
  };
  clip([&](const Vec2& p) { return p.x() - n_lo; });
  clip([&](const Vec2& p) { return n_hi - p.x(); });
  clip([&](const Vec2& p) { return p.y() - e_lo; });
  clip([&](const Vec2& p) { return e_hi - p.y(); });
  double twice_area = 0.0;
  for (std::size_t i = 0; i < ring.size(); ++i) {
    const Vec2& a = ring[i];
    const Vec2& b = ring[(i + 1) % ring.size()];
    twice_area += a.x() * b.y() - b.x() * a.y();
  }
  return 0.5 * std::abs(twice_area);
}

// A star-shaped ring around a centre with radii drawn per vertex, so it is simple.
Ring random_star(Rng& rng, const Vec2& center, double r_min, double r_max, std::size_t points) {
  Ring ring;
  for (std::size_t i = 0; i < points; ++i) {
    const double angle = 2.0 * kPi * static_cast<double>(i) / static_cast<double>(points);
    const double radius = rng.uniform(r_min, r_max);
    ring.push_back(center + radius * Vec2(std::cos(angle), std::sin(angle)));
  }
  return ring;
}

TEST(Rasterize, MaskEqualsCellsWithPositiveOverlapAreaOnRandomPolygons) {
  const GridGeometry g = make_geometry(24, 30, 10.0, 120.0, -150.0);
  Rng rng(2024);
  for (int trial = 0; trial < 20; ++trial) {
    const Vec2 center(rng.uniform(-60.0, 80.0), rng.uniform(-120.0, 120.0));
    // Radii up to 90 m so that some polygons run off the 240 x 300 m map.
    const Ring outer = random_star(rng, center, 40.0, 90.0, 23);
    const Ring hole = random_star(rng, center, 5.0, 35.0, 11);
    const LocalPolygon zone = polygon({outer, hole});
    const Grid<double> mask = rasterize_mask({zone}, g);
    for (std::size_t r = 0; r < g.rows; ++r) {
      for (std::size_t c = 0; c < g.cols; ++c) {
        const Vec2 m = g.cell_center({r, c});
        const double h = 0.5 * g.cell_m;
        const double area = clipped_area(outer, m.x() - h, m.x() + h, m.y() - h, m.y() + h) -
                            clipped_area(hole, m.x() - h, m.x() + h, m.y() - h, m.y() + h);
        // Random vertices never meet cell lines exactly, so touching means positive area;
        // 1e-9 m^2 is far above the rounding of the clipped areas (~1e-12 m^2).
        EXPECT_EQ(mask(r, c) == 1.0, area > 1e-9)
            << "trial " << trial << " cell " << r << "," << c << " area " << area;
        EXPECT_EQ(mask(r, c) == 1.0, polygon_touches_cell(zone, g, {r, c}));
      }
    }
  }
}

TEST(Rasterize, AWindowGetsTheSameCellsAsTheWholeMap) {
  const GridGeometry g = make_geometry(24, 30, 10.0, 120.0, -150.0);
  Rng rng(77);
  std::vector<LocalPolygon> zones;
  for (int i = 0; i < 6; ++i) {
    const Vec2 center(rng.uniform(-60.0, 80.0), rng.uniform(-120.0, 120.0));
    LocalPolygon zone = polygon({random_star(rng, center, 10.0, 60.0, 13)});
    zone.value = rng.uniform(5.0, 50.0);
    zones.push_back(zone);
  }
  // Edges exactly on cell lines (contact of zero area counts) in windows that start on them.
  zones.push_back(polygon({{{50.0, -100.0}, {50.0, -60.0}, {10.0, -60.0}, {10.0, -100.0}}}));
  const Grid<double> mask = rasterize_mask(zones, g);
  const Grid<double> heights = rasterize_max_value(zones, g);
  std::size_t masked = 0;
  for (std::size_t row = 0; row < g.rows; row += 7) {
    for (std::size_t col = 0; col < g.cols; col += 8) {
      const RasterWindow w{row, col, std::min<std::size_t>(7, g.rows - row),
                           std::min<std::size_t>(8, g.cols - col)};
      const Grid<double> m = rasterize_mask(zones, g, w);
      const Grid<double> h = rasterize_max_value(zones, g, w);
      ASSERT_EQ(m.rows(), w.rows);
      ASSERT_EQ(m.cols(), w.cols);
      EXPECT_EQ(m.geometry().north_m, g.north_m - static_cast<double>(row) * g.cell_m);
      EXPECT_EQ(m.geometry().west_m, g.west_m + static_cast<double>(col) * g.cell_m);
      for (std::size_t r = 0; r < w.rows; ++r) {
        for (std::size_t c = 0; c < w.cols; ++c) {
          EXPECT_EQ(m(r, c), mask(row + r, col + c)) << row + r << "," << col + c;
          EXPECT_EQ(h(r, c), heights(row + r, col + c)) << row + r << "," << col + c;
          masked += m(r, c) == 1.0 ? 1 : 0;
        }
      }
    }
  }
  EXPECT_EQ(masked,
            static_cast<std::size_t>(std::count(mask.values().begin(), mask.values().end(), 1.0)));
  EXPECT_GT(masked, 0u);
  EXPECT_THROW(rasterize_mask(zones, g, {20, 0, 5, 30}), InputError);  // rows 20..24 of 24
  EXPECT_THROW(rasterize_max_value(zones, g, {0, 0, 3, 0}), InputError);
}

TEST(Rasterize, EveryFineSamplePointInsideThePolygonLiesInAMaskedCell) {
  const GridGeometry g = make_geometry(20, 20, 5.0, 50.0, -50.0);
  Rng rng(99);
  const Ring outer = random_star(rng, Vec2(0.0, 0.0), 20.0, 45.0, 17);
  const Ring hole = random_star(rng, Vec2(0.0, 0.0), 3.0, 15.0, 9);
  const Grid<double> mask = rasterize_mask({polygon({outer, hole})}, g);
  const auto inside = [](const Ring& ring, const Vec2& p) {
    bool in = false;
    for (std::size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++) {
      if ((ring[i].x() > p.x()) != (ring[j].x() > p.x()) &&
          p.y() < ring[j].y() + (p.x() - ring[j].x()) * (ring[i].y() - ring[j].y()) /
                                    (ring[i].x() - ring[j].x())) {
        in = !in;
      }
    }
    return in;
  };
  // 0.25 m lattice: 400 samples per cell.
  std::size_t samples_inside = 0;
  for (double n = 49.875; n > -50.0; n -= 0.25) {
    for (double e = -49.875; e < 50.0; e += 0.25) {
      const Vec2 p(n, e);
      if (!inside(outer, p) || inside(hole, p))
        continue;
      ++samples_inside;
      const auto cell = g.cell_of(p);
      ASSERT_TRUE(cell);
      EXPECT_EQ(mask[*cell], 1.0) << "sample " << n << ", " << e;
    }
  }
  EXPECT_GT(samples_inside, 10000u);
}

}  // namespace
}  // namespace riskplan
