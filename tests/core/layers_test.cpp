#include "riskplan/core/layers.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "riskplan/core/random.hpp"
#include "riskplan_test/support.hpp"

namespace riskplan {
namespace {

using test::make_geometry;

const GridGeometry kGeometry = make_geometry(5, 6, 10.0, 100.0, -30.0);

Layers full_layers() {
  Layers layers;
  layers.population_ppm2 = Grid<double>(kGeometry, 0.002);
  layers.sheltering = Grid<double>(kGeometry, 5.0);
  layers.obstacle_height_m = Grid<double>(kGeometry, 0.0);
  layers.terrain_height_m = Grid<double>(kGeometry, -12.0);
  layers.no_fly = Grid<double>(kGeometry, 0.0);
  return layers;
}

void expect_input_error(const Layers& layers, const std::string& expected) {
  try {
    layers.validate();
    ADD_FAILURE() << "no InputError thrown, expected: " << expected;
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), expected);
  }
}

void expect_input_error_containing(const Layers& layers, const std::string& fragment) {
  try {
    layers.validate();
    ADD_FAILURE() << "no InputError thrown, expected: " << fragment;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(Layers, ValidateAcceptsConsistentLayersAndPopulationAlone) {
  EXPECT_NO_THROW(full_layers().validate());
  Layers population_only;
  population_only.population_ppm2 = Grid<double>(kGeometry, 0.0);
  EXPECT_NO_THROW(population_only.validate());
}

TEST(Layers, ValidateNamesTheShelteringCellOutsideItsRange) {
  Layers layers = full_layers();
  (*layers.sheltering)(3, 4) = 11.0;
  expect_input_error(layers, "sheltering layer: value 11 at row 3, col 4 outside [0, 10]");
  (*layers.sheltering)(3, 4) = -0.5;
  expect_input_error(layers, "sheltering layer: value -0.5 at row 3, col 4 outside [0, 10]");
  (*layers.sheltering)(3, 4) = 10.0;
  EXPECT_NO_THROW(layers.validate());
}

TEST(Layers, ValidateRefusesNegativeOrNaNPopulation) {
  Layers layers = full_layers();
  layers.population_ppm2(0, 2) = -1e-3;
  expect_input_error(layers, "population layer: value -0.001 at row 0, col 2 is negative");
  layers.population_ppm2(0, 2) = std::nan("");
  expect_input_error(layers, "population layer: value nan at row 0, col 2 is not finite");
}

TEST(Layers, ValidateRefusesBadObstacleTerrainAndNoFlyValues) {
  Layers layers = full_layers();
  (*layers.obstacle_height_m)(1, 1) = -2.0;
  expect_input_error(layers, "obstacle height layer: value -2 at row 1, col 1 is negative");
  layers = full_layers();
  (*layers.terrain_height_m)(4, 5) = std::numeric_limits<double>::infinity();
  expect_input_error(layers, "terrain height layer: value inf at row 4, col 5 is not finite");
  layers = full_layers();
  (*layers.no_fly)(2, 0) = 0.5;
  expect_input_error(layers, "no-fly layer: value 0.5 at row 2, col 0 is neither 0 nor 1");
}

TEST(Layers, ValidateRefusesLayersOnAnotherGeometry) {
  Layers layers = full_layers();
  layers.no_fly = Grid<double>(make_geometry(5, 6, 10.0, 100.0, -20.0), 0.0);
  expect_input_error_containing(layers, "no-fly layer: geometry 5 x 6 cells of 10 m");
  layers = full_layers();
  layers.sheltering = Grid<double>(make_geometry(6, 5, 10.0, 100.0, -30.0), 0.0);
  expect_input_error_containing(layers, "sheltering layer: geometry");
}

TEST(Layers, ValidateRefusesAMissingPopulationLayer) {
  Layers layers = full_layers();
  layers.population_ppm2 = Grid<double>();
  expect_input_error(layers, "population layer: is empty");
}

TEST(Layers, TerrainIsZeroWithoutALayerAndTheCellValueWithOne) {
  Layers layers = full_layers();
  (*layers.terrain_height_m)(1, 2) = 33.0;
  EXPECT_EQ(layers.terrain_at({85.0, -5.0}), 33.0);  // row 1, col 2
  EXPECT_EQ(layers.terrain_at({55.0, 25.0}), -12.0);
  EXPECT_FALSE(layers.terrain_at({49.0, 0.0}));  // south of the map
  layers.terrain_height_m.reset();
  EXPECT_EQ(layers.terrain_at({85.0, -5.0}), 0.0);
  EXPECT_FALSE(layers.terrain_at({85.0, 31.0}));  // east of the map
}

TEST(Layers, NoFlyIsTrueOnlyInMarkedCellsOnTheMap) {
  Layers layers = full_layers();
  (*layers.no_fly)(4, 0) = 1.0;
  EXPECT_TRUE(layers.is_no_fly({51.0, -29.0}));
  EXPECT_FALSE(layers.is_no_fly({61.0, -29.0}));
  EXPECT_FALSE(layers.is_no_fly({49.0, -29.0}));
  layers.no_fly.reset();
  EXPECT_FALSE(layers.is_no_fly({51.0, -29.0}));
}

TEST(Layers, SliceCutsEveryPresentLayerToTheWindow) {
  Layers layers = full_layers();
  layers.population_ppm2(3, 2) = 0.5;
  layers.terrain_height_m->values()[0] = 7.0;
  const GridWindow w{1, 2, 3, 4};
  const Layers part = slice(layers, w);
  EXPECT_EQ(part.geometry(), window_geometry(kGeometry, w));
  EXPECT_NO_THROW(part.validate());
  EXPECT_EQ(part.population_ppm2(2, 0), 0.5);
  ASSERT_TRUE(part.sheltering && part.obstacle_height_m && part.terrain_height_m && part.no_fly);
  EXPECT_EQ(*part.terrain_height_m, slice(*layers.terrain_height_m, w));
  EXPECT_EQ(part.terrain_height_m->values()[0], -12.0);  // the corner cell is outside the window
  Layers alone;
  alone.population_ppm2 = layers.population_ppm2;
  const Layers alone_part = slice(alone, w);
  EXPECT_FALSE(alone_part.sheltering || alone_part.obstacle_height_m ||
               alone_part.terrain_height_m || alone_part.no_fly);
  // A population not read yet (a mission loaded by window) stays empty; the others are cut.
  Layers unread = full_layers();
  unread.population_ppm2 = Grid<double>();
  const Layers unread_part = slice(unread, w);
  EXPECT_TRUE(unread_part.population_ppm2.empty());
  ASSERT_TRUE(unread_part.sheltering);
  EXPECT_EQ(unread_part.sheltering->geometry(), window_geometry(kGeometry, w));
  EXPECT_THROW(slice(layers, {3, 0, 3, 6}), InputError);
}

TEST(Layers, PeoplePerCellBecomesDensityThatIntegratesToThePeople) {
  Rng rng(5);
  Grid<double> people(make_geometry(8, 9, 30.0), 0.0);
  double total = 0.0;
  for (double& v : people.values()) {
    v = std::floor(rng.uniform(0.0, 200.0));
    total += v;
  }
  const Grid<double> density = people_per_cell_to_density(people);
  EXPECT_EQ(density.geometry(), people.geometry());
  EXPECT_DOUBLE_EQ(density(3, 3), people(3, 3) / 900.0);
  // Divide then multiply by 900 m^2 per cell: a few ulps over 72 cells.
  EXPECT_NEAR(integrate(density), total, 1e-12 * total);
  people(2, 2) = -1.0;
  EXPECT_THROW(people_per_cell_to_density(people), InputError);
}

}  // namespace
}  // namespace riskplan
