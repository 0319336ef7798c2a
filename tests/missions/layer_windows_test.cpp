// LayerWindowReader and LayerLoading::by_window: a mission's GeoTIFF and vector layers left on
// disk at load and read window by window give the cells of the mission loaded whole.

#include "riskplan/missions/layer_windows.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <tuple>
#include <utility>

#include "mission_fixture.hpp"
#include "riskplan/core/error.hpp"
#include "riskplan/core/raster_io.hpp"
#include "riskplan_test/geotiff_missions.hpp"
#include "riskplan_test/support.hpp"

namespace riskplan::test {
namespace {

using ::testing::HasSubstr;

MissionLoadOptions by_window() {
  MissionLoadOptions o;
  o.layers = LayerLoading::by_window;
  return o;
}

// The cells of `window` of a whole grid.
std::vector<double> cells_of(const Grid<double>& whole, const RasterWindow& w) {
  std::vector<double> out;
  for (std::size_t r = 0; r < w.rows; ++r)
    for (std::size_t c = 0; c < w.cols; ++c)
      out.push_back(whole(w.row + r, w.col + c));
  return out;
}

TEST(LayerWindows, ByWindowLeavesTheGeoTiffAndVectorLayersUnreadOnTheSameGrid) {
  TempDir dir;
  const auto file = write_geotiff_example("coastal_town.yaml", dir.path());
  const Mission whole = load_mission(file);
  const Mission lazy = load_mission(file, by_window());
  EXPECT_TRUE(lazy.layers.population_ppm2.empty());
  EXPECT_FALSE(lazy.layers.sheltering || lazy.layers.terrain_height_m || lazy.layers.no_fly);
  EXPECT_TRUE(lazy.has_unread_layers());
  EXPECT_FALSE(whole.has_unread_layers());
  ASSERT_EQ(lazy.layer_sources.size(), 4u);  // population, sheltering, terrain, no_fly
  for (const LayerSource& s : lazy.layer_sources)
    EXPECT_TRUE(s.by_window) << s.layer;
  EXPECT_EQ(lazy.map_geometry(), whole.map_geometry());
  EXPECT_EQ(lazy.input_files(), whole.input_files());
  EXPECT_EQ(lazy.trajectories.size(), whole.trajectories.size());
}

TEST(LayerWindows, EveryWindowEqualsTheSameCellsOfTheMissionLoadedWhole) {
  TempDir dir;
  const auto file = write_geotiff_example("coastal_town.yaml", dir.path());
  const Mission whole = load_mission(file);
  const Mission lazy = load_mission(file, by_window());
  const LayerWindowReader reader(lazy);
  const GridGeometry& g = reader.geometry();
  // Windows of 3 x 4 cells over the 10 x 10 map, the last row and column of windows partial.
  std::size_t windows = 0, no_fly_cells = 0;
  for (std::size_t row = 0; row < g.rows; row += 3) {
    for (std::size_t col = 0; col < g.cols; col += 4) {
      const RasterWindow w{row, col, std::min<std::size_t>(3, g.rows - row),
                           std::min<std::size_t>(4, g.cols - col)};
      const Layers l = reader.read(w);
      ++windows;
      EXPECT_EQ(l.population_ppm2.values(), cells_of(whole.layers.population_ppm2, w));
      EXPECT_EQ(l.sheltering->values(), cells_of(*whole.layers.sheltering, w));
      EXPECT_EQ(l.terrain_height_m->values(), cells_of(*whole.layers.terrain_height_m, w));
      EXPECT_EQ(l.no_fly->values(), cells_of(*whole.layers.no_fly, w));
      EXPECT_DOUBLE_EQ(l.geometry().north_m, g.north_m - static_cast<double>(row) * g.cell_m);
      EXPECT_DOUBLE_EQ(l.geometry().west_m, g.west_m + static_cast<double>(col) * g.cell_m);
      no_fly_cells += static_cast<std::size_t>(
          std::count(l.no_fly->values().begin(), l.no_fly->values().end(), 1.0));
    }
  }
  EXPECT_EQ(windows, 12u);
  // The example's no-fly polygon is rasterised window by window, not lost at the edges.
  EXPECT_EQ(no_fly_cells,
            static_cast<std::size_t>(std::count(whole.layers.no_fly->values().begin(),
                                                whole.layers.no_fly->values().end(), 1.0)));
  EXPECT_GT(no_fly_cells, 0u);
}

TEST(LayerWindows, UnreadTerrainAboveSeaLevelIsConvertedAsTerrainReadWhole) {
  TempDir dir;
  const auto file = write_geotiff_example("coastal_town.yaml", dir.path());
  // EGM96's N is about 37.4 m at Otranto: a reference 40 m above the ellipsoid keeps the
  // example's 50 m routes above its minimum height over ground.
  std::string text = replaced(read_text(file), "alt_m: 0}", "alt_m: 40}");
  text = replaced(text, "terrain: {file: terrain.tif}",
                  "terrain: {file: terrain.tif, vertical_datum: egm96}");
  write_text(file, text);
  const Mission whole = load_mission(file);
  const Mission lazy = load_mission(file, by_window());
  const Grid<double> raw = read_raster(dir / "terrain.tif");
  const LayerWindowReader reader(lazy);
  const GridGeometry& g = reader.geometry();
  for (std::size_t row = 0; row < g.rows; row += 4) {
    for (std::size_t col = 0; col < g.cols; col += 3) {
      const RasterWindow w{row, col, std::min<std::size_t>(4, g.rows - row),
                           std::min<std::size_t>(3, g.cols - col)};
      const Layers l = reader.read(w);
      EXPECT_EQ(l.terrain_height_m->values(), cells_of(*whole.layers.terrain_height_m, w));
    }
  }
  // Converted, not the file's heights: H + N - 40 m with N within 37-38 m here.
  for (std::size_t i = 0; i < raw.size(); ++i) {
    const double shift = whole.layers.terrain_height_m->values()[i] - raw.values()[i];
    EXPECT_GT(shift, 37.0 - 40.0);
    EXPECT_LT(shift, 38.0 - 40.0);
  }
}

TEST(LayerWindows, AMissionLoadedWholeIsSlicedTheSameWay) {
  const Mission whole = load_mission(source_dir() / "missions/examples/coastal_town.yaml");
  const LayerWindowReader reader(whole);
  const RasterWindow w{2, 5, 6, 5};
  const Layers l = reader.read(w);
  EXPECT_EQ(l.population_ppm2.values(), cells_of(whole.layers.population_ppm2, w));
  EXPECT_EQ(l.no_fly->values(), cells_of(*whole.layers.no_fly, w));
}

TEST(LayerWindows, AWindowReachingOutsideTheMapIsRefused) {
  const Mission whole = load_mission(source_dir() / "missions/examples/coastal_town.yaml");
  const LayerWindowReader reader(whole);
  try {
    reader.read({8, 0, 3, 10});
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("reaches outside the map"));
  }
  EXPECT_THROW(reader.read({0, 0, 0, 4}), InputError);
}

TEST(LayerWindows, ACellOutsideItsRangeIsRefusedWhenItsWindowIsRead) {
  TempDir dir;
  const auto file = write_geotiff_example("coastal_town.yaml", dir.path());
  // Sheltering 12 at row 5, col 6: 001 eq 8 allows [0, 10].
  Grid<double> shelter = read_raster(dir / "sheltering.tif");
  shelter(5, 6) = 12.0;
  write_raster(dir / "sheltering.tif", shelter);
  try {
    load_mission(file);
    FAIL() << "the whole load accepted sheltering 12";
  } catch (const FileError& e) {
    EXPECT_THAT(e.what(), HasSubstr("cell (row 5, col 6) holds 12"));
  }
  const Mission lazy = load_mission(file, by_window());
  const LayerWindowReader reader(lazy);
  EXPECT_NO_THROW(reader.read({0, 0, 5, 10}));  // rows 0-4 hold no bad cell
  try {
    reader.read({4, 4, 3, 3});
    FAIL() << "the window holding sheltering 12 was read";
  } catch (const FileError& e) {
    EXPECT_THAT(e.what(), HasSubstr("sheltering.tif"));
    EXPECT_THAT(e.what(), HasSubstr("cell (row 5, col 6) holds 12"));  // in the whole raster
    EXPECT_THAT(e.what(), HasSubstr("layers.sheltering"));
  }
}

TEST(LayerWindows, TheStartIsCheckedAgainstUnreadTerrainAsAgainstTerrainReadWhole) {
  TempDir dir;
  const auto file = write_geotiff_example("coastal_town.yaml", dir.path());
  // Terrain 40 m everywhere: the start at 50 m is 10 m above ground, under min_agl_m 30.
  Grid<double> terrain = read_raster(dir / "terrain.tif");
  std::fill(terrain.values().begin(), terrain.values().end(), 40.0);
  write_raster(dir / "terrain.tif", terrain);
  // The refusal of loading the mission whole, and by window.
  auto refusals = [&] {
    std::pair<std::string, std::string> out;
    try {
      load_mission(file);
    } catch (const InputError& e) {
      out.first = e.what();
    }
    try {
      load_mission(file, by_window());
    } catch (const InputError& e) {
      out.second = e.what();
    }
    return out;
  };
  auto [whole_error, lazy_error] = refusals();
  EXPECT_THAT(whole_error, HasSubstr("outside altitude_limits"));
  EXPECT_EQ(lazy_error, whole_error);
  // The same with the example's terrain above mean sea level and the reference 20 m above the
  // ellipsoid: N is about 37.4 m, so the terrain rises by 17.4 m and the start at 50 m is under
  // 30 m above ground, which only the converted heights show.
  write_raster(dir / "terrain.tif",
               read_raster(source_dir() / "missions/examples/data/terrain.asc"));
  std::string text = replaced(read_text(file), "alt_m: 0}", "alt_m: 20}");
  write_text(file, replaced(text, "terrain: {file: terrain.tif}",
                            "terrain: {file: terrain.tif, vertical_datum: egm96}"));
  std::tie(whole_error, lazy_error) = refusals();
  EXPECT_THAT(whole_error, HasSubstr("outside altitude_limits"));
  EXPECT_EQ(lazy_error, whole_error);
}

TEST(LayerWindows, AByWindowMissionSavesAsTheWholeOne) {
  TempDir dir;
  const auto file = write_geotiff_example("coastal_town.yaml", dir.path());
  EXPECT_EQ(mission_to_yaml(load_mission(file, by_window()), dir.path()),
            mission_to_yaml(load_mission(file), dir.path()));
}

}  // namespace
}  // namespace riskplan::test
