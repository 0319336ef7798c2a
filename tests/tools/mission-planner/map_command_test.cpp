// End-to-end tests of `mission-planner map` (the risk map of 001) on the city example.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "cli_test_support.hpp"
#include "riskplan/core/geo_frame.hpp"
#include "riskplan/core/raster_io.hpp"
#include "riskplan/plot/png_writer.hpp"
#include "riskplan_test/geotiff_missions.hpp"

namespace riskplan::test {
namespace {

const char* const kCity = "missions/examples/city_center.yaml";
const char* const kEvents[] = {"ballistic", "glide", "parachute", "flyaway"};

nlohmann::json map_json_of(const std::string& mission, const TempDir& out,
                           const std::string& extra);

nlohmann::json map_json(const TempDir& out, const std::string& extra) {
  return map_json_of(kCity, out, extra);
}

TEST(MapCommand, JsonHasTheIssueKeysAndTheMapsAreWritten) {
  TempDir out;
  const auto json = map_json(out, "--cell-m 50");
  for (const char* key : {"cells", "seconds", "events", "final", "no_fly_cells", "lost_mass"})
    EXPECT_TRUE(json.contains(key)) << key;
  // 4.05 km x 3.52 km in 50 m cells: 81 x 71 (70.4 rounded up).
  EXPECT_EQ(json.at("cells").get<std::size_t>(), 81u * 71u);
  EXPECT_GT(json.at("no_fly_cells").get<std::size_t>(), 0u);
  double sum_of_means = 0.0;
  for (const char* e : kEvents) {
    const auto& s = json.at("events").at(e);
    EXPECT_LE(s.at("min").get<double>(), s.at("mean").get<double>()) << e;
    EXPECT_LE(s.at("mean").get<double>(), s.at("max").get<double>()) << e;
    EXPECT_GT(s.at("max").get<double>(), 0.0) << e;
    sum_of_means += s.at("mean").get<double>();
  }
  const auto& f = json.at("final");
  // The final map is the sum of the event maps on the flyable cells, so are their means
  // (rounding only).
  EXPECT_NEAR(f.at("mean").get<double>(), sum_of_means, 1e-12 * sum_of_means);
  const double share = f.at("share_below_threshold").get<double>();
  EXPECT_GE(share, 0.0);
  EXPECT_LE(share, 1.0);
  for (const char* name : {"ballistic", "glide", "parachute", "flyaway", "final"}) {
    EXPECT_TRUE(std::filesystem::exists(out / (std::string(name) + ".tif"))) << name;
    EXPECT_GT(std::filesystem::file_size(out / (std::string(name) + ".png")), 1000u) << name;
  }
  // The GeoTIFF holds the map: -1 (its NoData value) exactly on the blocked cells, finite risk
  // elsewhere.
  RasterReadOptions keep_nodata;
  keep_nodata.nodata_fill = -1.0;
  const Grid<double> final = read_raster(out / "final.tif", keep_nodata);
  EXPECT_EQ(final.size(), json.at("cells").get<std::size_t>());
  std::size_t blocked = 0;
  for (double v : final.values()) {
    ASSERT_TRUE(v == -1.0 || (std::isfinite(v) && v >= 0.0)) << v;
    blocked += v == -1.0 ? 1 : 0;
  }
  EXPECT_EQ(blocked, json.at("no_fly_cells").get<std::size_t>() +
                         json.at("obstacle_cells").get<std::size_t>());
}

// What `gdalinfo` (gdal-bin, installed by tools/setup.sh) says about a map GeoTIFF: the mission
// CRS, NoData -1, Float32, DEFLATE, COG layout and overviews.
TEST(MapCommand, GdalinfoShowsTheMissionCrsNodataAndCogLayout) {
  TempDir out;
  map_json(out, "--cell-m 25 --no-png");
  const auto tif = out / "final.tif";
  const auto r = run_command("gdalinfo -json " + shell_quote(tif.string()));
  ASSERT_EQ(r.exit_code, 0) << "gdalinfo (gdal-bin, tools/setup.sh) failed: " << r.stderr_text;
  const auto info = nlohmann::json::parse(r.stdout_text);
  // The mission frame: azimuthal equidistant around the reference `check` reports.
  const auto check = run_planner(std::string("check ") + kCity + " --json");
  const auto reference = nlohmann::json::parse(check.stdout_text).at("mission").at("reference");
  const GeoFrame frame(GeoPoint{reference.at("lat_deg").get<double>(),
                                reference.at("lon_deg").get<double>(),
                                reference.at("alt_m").get<double>()});
  EXPECT_TRUE(same_crs(info.at("coordinateSystem").at("wkt").get<std::string>(), frame.crs_wkt()));
  const auto& band = info.at("bands").at(0);
  EXPECT_EQ(band.at("noDataValue").get<double>(), -1.0);
  EXPECT_EQ(band.at("type").get<std::string>(), "Float32");
  const auto& structure = info.at("metadata").at("IMAGE_STRUCTURE");
  EXPECT_EQ(structure.at("COMPRESSION").get<std::string>(), "DEFLATE");
  EXPECT_EQ(structure.at("LAYOUT").get<std::string>(), "COG");
  // 162 x 141 cells in 64-pixel tiles: overviews of 81 x 70 and 40 x 35.
  EXPECT_EQ(band.at("overviews").size(), 2u) << band.dump();
  EXPECT_EQ(band.at("block").at(0).get<int>(), 64);
}

TEST(MapCommand, HalvingTheCellSizeChangesTheMeanByLessThanTenPercent) {
  TempDir coarse, fine;
  const auto a = map_json(coarse, "--cell-m 50 --no-png");
  const auto b = map_json(fine, "--cell-m 25 --no-png");
  EXPECT_EQ(b.at("cells").get<std::size_t>(), 162u * 141u);
  const double ma = a.at("final").at("mean").get<double>();
  const double mb = b.at("final").at("mean").get<double>();
  // The peers' error (dividing by the cell area) would make this 4x; 10% is the issue's bound.
  EXPECT_LT(std::abs(mb / ma - 1.0), 0.1) << ma << " at 50 m, " << mb << " at 25 m";
}

TEST(MapCommand, HumanOutputIsATableLikeTable4) {
  TempDir out;
  const auto r = run_planner(std::string("map ") + kCity + " --out " +
                             shell_quote(out.path().string()) + " --cell-m 80 --no-png");
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  for (const char* word : {"ballistic", "glide", "parachute", "flyaway", "final", "min", "max",
                           "mean", "flyable cells", "final.tif"}) {
    EXPECT_NE(r.stdout_text.find(word), std::string::npos) << word << "\n" << r.stdout_text;
  }
}

TEST(MapCommand, BadInputExitsWithTwoAndSaysWhy) {
  TempDir out;
  const auto r = run_planner("map missions/examples/no_such_city.yaml --out " +
                             shell_quote(out.path().string()));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.stderr_text.find("no_such_city.yaml"), std::string::npos) << r.stderr_text;
}

nlohmann::json map_json_of(const std::string& mission, const TempDir& out,
                           const std::string& extra) {
  const auto r = run_planner("map " + shell_quote(mission) + " --out " +
                             shell_quote(out.path().string()) + " --json " + extra);
  EXPECT_EQ(r.exit_code, 0) << r.stderr_text;
  return nlohmann::json::parse(r.stdout_text);  // stdout holds only the JSON
}

// Checks that the five GeoTIFFs in `a` and `b` hold the same values to `relative` and returns
// how many cells differ at all.
std::size_t expect_same_maps(const TempDir& a, const TempDir& b, double relative) {
  RasterReadOptions keep_nodata;
  keep_nodata.nodata_fill = -1.0;
  std::size_t differ = 0;
  for (const char* name : {"ballistic", "glide", "parachute", "flyaway", "final"}) {
    const Grid<double> x = read_raster(a / (std::string(name) + ".tif"), keep_nodata);
    const Grid<double> y = read_raster(b / (std::string(name) + ".tif"), keep_nodata);
    EXPECT_EQ(x.geometry(), y.geometry()) << name;
    if (x.geometry() != y.geometry())
      return x.size();
    std::size_t differ_here = 0;
    for (std::size_t i = 0; i < x.size(); ++i) {
      EXPECT_NEAR(y.values()[i], x.values()[i], relative * std::abs(x.values()[i]))
          << name << " cell " << i;
      differ_here += x.values()[i] != y.values()[i] ? 1 : 0;
    }
    // Tiles' round-off rarely moves a Float32 value at all.
    EXPECT_LT(differ_here, x.size() / 100) << name;
    differ += differ_here;
  }
  return differ;
}

// Float32 files: the tiles' FFT round-off (~1e-15 of the largest value) can move a value by at
// most one float step (6e-8 relative), and rarely does.
constexpr double kFloatStep = 6e-8;

TEST(MapCommand, TiledMapWritesTheSameGeoTiffValuesAsTheWholeMap) {
  TempDir whole, tiled;
  const auto a = map_json(whole, "--no-png");
  // Tiles of 150 cells: 3 x 3 tiles over 405 x 352 cells, the last ones partial.
  const auto b = map_json(tiled, "--tile-cells 150");
  EXPECT_EQ(b.at("tiles").get<std::size_t>(), 9u);
  EXPECT_EQ(b.at("cells"), a.at("cells"));
  EXPECT_EQ(b.at("flyable_cells"), a.at("flyable_cells"));
  // Summary means summed in another order: rounding only.
  const double ma = a.at("final").at("mean").get<double>();
  EXPECT_NEAR(b.at("final").at("mean").get<double>(), ma, 1e-12 * ma);
  expect_same_maps(whole, tiled, kFloatStep);
  // No PNG in tiled mode (it would need the whole map).
  for (const char* name : {"ballistic", "glide", "parachute", "flyaway", "final"})
    EXPECT_FALSE(std::filesystem::exists(tiled / (std::string(name) + ".png"))) << name;
}

TEST(MapCommand, GeoTiffLayersReadByWindowGiveTheMapOfTheSameCellsReadWhole) {
  // The city with its four layers as GeoTIFFs, which `map` reads by window (the ASCII
  // original's layers are read whole by the loader).
  TempDir data, ascii, whole, tiled;
  const auto tif_mission = write_geotiff_example("city_center.yaml", data.path()).string();
  const auto a = map_json(ascii, "--no-png");
  const auto b = map_json_of(tif_mission, whole, "--no-png");
  EXPECT_EQ(b.at("final"), a.at("final"));  // min, max, mean: the same cells, the same sums
  EXPECT_EQ(expect_same_maps(ascii, whole, 0.0), 0u);
  const auto c = map_json_of(tif_mission, tiled, "--tile-cells 150");
  EXPECT_EQ(c.at("tiles").get<std::size_t>(), 9u);
  EXPECT_EQ(c.at("flyable_cells"), a.at("flyable_cells"));
  expect_same_maps(ascii, tiled, kFloatStep);
}

// The coastal town's no-fly zone is a GeoJSON polygon, which `map` reads by window, not at load:
// the figures must draw it from the layers the map read (they once drew Mission::layers, empty
// in that mode, and lost the hatching). Pixels of the no-fly colour (20, 60, 200) in final.png:
// the hatched zone and its legend swatch; nothing else on the map is drawn in that blue.
TEST(MapCommand, FiguresHatchANoFlyZoneReadByWindow) {
  TempDir out;
  const auto r = run_planner("map missions/examples/coastal_town.yaml --out " +
                             shell_quote(out.path().string()));
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  const plot::Image image = plot::read_png(out.path() / "final.png");
  std::size_t blue = 0;
  for (int y = 0; y < image.height(); ++y) {
    for (int x = 0; x < image.width(); ++x) {
      const plot::Rgb c = image.at(x, y);
      // Within 12 levels per channel: anti-aliased edges blend the colour with its background.
      if (std::abs(c.r - 20) <= 12 && std::abs(c.g - 60) <= 12 && std::abs(c.b - 200) <= 12)
        ++blue;
    }
  }
  // Measured 3092 such pixels; 0 when the figures were given Mission::layers.
  EXPECT_GT(blue, 1000u) << blue;
}

}  // namespace
}  // namespace riskplan::test
