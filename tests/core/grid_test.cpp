#include "riskplan/core/grid.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "riskplan/core/random.hpp"
#include "riskplan_test/support.hpp"

namespace riskplan {
namespace {

using test::make_geometry;

Grid<double> random_density(const GridGeometry& g, std::uint64_t seed) {
  Rng rng(seed);
  Grid<double> grid(g, 0.0);
  for (double& v : grid.values())
    v = rng.uniform(0.0, 0.01);
  return grid;
}

// Area of the intersection of two axis-aligned rectangles given by their edges.
double rectangle_overlap_m2(double n_lo, double n_hi, double e_lo, double e_hi, double n_lo2,
                            double n_hi2, double e_lo2, double e_hi2) {
  const double dn = std::min(n_hi, n_hi2) - std::max(n_lo, n_lo2);
  const double de = std::min(e_hi, e_hi2) - std::max(e_lo, e_lo2);
  return dn > 0.0 && de > 0.0 ? dn * de : 0.0;
}

TEST(GridGeometry, ValidateRefusesNonFiniteCornerBadCellAndEmptyShape) {
  EXPECT_NO_THROW(make_geometry(2, 3, 10.0).validate());
  EXPECT_THROW(make_geometry(2, 3, 0.0).validate(), InputError);
  EXPECT_THROW(make_geometry(2, 3, -5.0).validate(), InputError);
  EXPECT_THROW(make_geometry(2, 3, std::nan("")).validate(), InputError);
  EXPECT_THROW(make_geometry(0, 3, 10.0).validate(), InputError);
  EXPECT_THROW(make_geometry(2, 0, 10.0).validate(), InputError);
  EXPECT_THROW(make_geometry(2, 3, 10.0, std::nan("")).validate(), InputError);
  EXPECT_THROW(make_geometry(2, 3, 10.0, 0.0, std::numeric_limits<double>::infinity()).validate(),
               InputError);
}

TEST(GridGeometry, CellCenterIsHalfACellInsideTheNorthWestCorner) {
  const GridGeometry g = make_geometry(3, 4, 10.0, 100.0, -50.0);
  EXPECT_EQ(g.cell_center({0, 0}), Vec2(95.0, -45.0));
  EXPECT_EQ(g.cell_center({2, 3}), Vec2(75.0, -15.0));
  EXPECT_DOUBLE_EQ(g.south_m(), 70.0);
  EXPECT_DOUBLE_EQ(g.east_m(), -10.0);
}

TEST(GridGeometry, CellOfPutsNorthAndWestEdgesInTheFirstRowAndColumn) {
  const GridGeometry g = make_geometry(3, 4, 10.0, 100.0, -50.0);
  EXPECT_EQ(g.cell_of({100.0, -50.0}), (CellIndex{0, 0}));
  EXPECT_EQ(g.cell_of({100.0, -25.0}), (CellIndex{0, 2}));
  EXPECT_EQ(g.cell_of({85.0, -50.0}), (CellIndex{1, 0}));
}

TEST(GridGeometry, CellOfPutsInnerEdgesInTheCellToTheSouthAndEast) {
  const GridGeometry g = make_geometry(3, 4, 10.0, 100.0, -50.0);
  // The line between rows 0 and 1 is the north edge of row 1.
  EXPECT_EQ(g.cell_of({90.0, -45.0}), (CellIndex{1, 0}));
  // The line between columns 0 and 1 is the west edge of column 1.
  EXPECT_EQ(g.cell_of({95.0, -40.0}), (CellIndex{0, 1}));
}

TEST(GridGeometry, CellOfLeavesSouthAndEastEdgesOutside) {
  const GridGeometry g = make_geometry(3, 4, 10.0, 100.0, -50.0);
  EXPECT_FALSE(g.cell_of({70.0, -45.0}));
  EXPECT_FALSE(g.cell_of({95.0, -10.0}));
  EXPECT_FALSE(g.cell_of({100.0 + 1e-9, -45.0}));
  EXPECT_FALSE(g.cell_of({95.0, -50.0 - 1e-9}));
  EXPECT_FALSE(g.cell_of({std::nan(""), -45.0}));
  EXPECT_EQ(g.cell_of({70.0 + 1e-9, -10.0 - 1e-9}), (CellIndex{2, 3}));
}

TEST(GridGeometry, CellOfEdgeRuleHoldsForCellSizesThatAreNotExactInBinary) {
  // 0.3 m cells: north - 3 * 0.3 and the division below round, the edge rule must not.
  const GridGeometry g = make_geometry(3, 3, 0.3, 0.1, -0.7);
  EXPECT_FALSE(g.cell_of({g.south_m(), -0.6}));
  EXPECT_FALSE(g.cell_of({0.0, g.east_m()}));
  const double just_north = std::nextafter(g.south_m(), 1.0);
  const double just_west = std::nextafter(g.east_m(), -1.0);
  EXPECT_EQ(g.cell_of({just_north, just_west}), (CellIndex{2, 2}));
}

TEST(GridGeometry, ContainsIncludesEveryOuterEdge) {
  const GridGeometry g = make_geometry(3, 4, 10.0, 100.0, -50.0);
  EXPECT_TRUE(g.contains({100.0, -50.0}));
  EXPECT_TRUE(g.contains({70.0, -10.0}));
  EXPECT_TRUE(g.contains({85.0, -30.0}));
  EXPECT_FALSE(g.contains({69.999, -30.0}));
  EXPECT_FALSE(g.contains({85.0, -9.999}));
}

TEST(GridGeometry, SameAsToleratesAMillionthOfACell) {
  const GridGeometry g = make_geometry(3, 4, 10.0, 100.0, -50.0);
  EXPECT_TRUE(g.same_as(make_geometry(3, 4, 10.0, 100.0 + 5e-6, -50.0 - 5e-6)));
  EXPECT_FALSE(g.same_as(make_geometry(3, 4, 10.0, 100.0 + 2e-5, -50.0)));
  EXPECT_FALSE(g.same_as(make_geometry(3, 4, 10.0 + 2e-5, 100.0, -50.0)));
  EXPECT_FALSE(g.same_as(make_geometry(4, 3, 10.0, 100.0, -50.0)));
}

TEST(GridGeometry, DescribeNamesShapeCellSizeAndCorner) {
  EXPECT_EQ(make_geometry(300, 400, 10.0, 1500.0, -2000.0).describe(),
            "300 x 400 cells of 10 m, north 1500 m, west -2000 m");
  EXPECT_EQ(make_geometry(1, 2, 0.25, 1e6, 3.5).describe(),
            "1 x 2 cells of 0.25 m, north 1000000 m, west 3.5 m");
}

TEST(Grid, ConstructorRefusesAValueCountThatDoesNotMatchTheShape) {
  EXPECT_THROW(Grid<double>(make_geometry(2, 3, 1.0), std::vector<double>(5, 0.0)), InputError);
  EXPECT_THROW(Grid<double>(make_geometry(0, 3, 1.0), 0.0), InputError);
  const Grid<double> grid(make_geometry(2, 3, 1.0), std::vector<double>{1, 2, 3, 4, 5, 6});
  EXPECT_EQ(grid(1, 0), 4.0);
  EXPECT_EQ(grid.value_at({-1.5, 2.5}), 6.0);
  EXPECT_FALSE(grid.value_at({-2.0, 0.5}));
}

TEST(WindowGeometry, MovesTheCornerByWholeCellsOnTheGridsLattice) {
  const GridGeometry g = make_geometry(37, 23, 12.5, 1500.0, -2000.0);
  const GridGeometry w = window_geometry(g, {5, 7, 11, 3});
  EXPECT_EQ(w.rows, 11u);
  EXPECT_EQ(w.cols, 3u);
  EXPECT_EQ(w.cell_m, g.cell_m);
  // 12.5 m cells are exact in binary: the corner is exact too.
  EXPECT_EQ(w.north_m, 1500.0 - 5 * 12.5);
  EXPECT_EQ(w.west_m, -2000.0 + 7 * 12.5);
  // Every cell of the window is the grid's cell (same centre), up to the last one.
  EXPECT_EQ(w.cell_center({10, 2}), g.cell_center({15, 9}));
  EXPECT_EQ(window_geometry(g, {0, 0, 37, 23}), g);
  EXPECT_EQ(whole_window(g), (GridWindow{0, 0, 37, 23}));
  EXPECT_EQ(window_geometry(g, {36, 22, 1, 1}).cell_center({0, 0}), g.cell_center({36, 22}));
}

TEST(WindowGeometry, RefusesEmptyWindowsAndWindowsReachingOutsideTheGrid) {
  const GridGeometry g = make_geometry(3, 2, 10.0);
  for (const GridWindow w : {GridWindow{0, 0, 0, 2}, GridWindow{0, 0, 3, 0}, GridWindow{1, 0, 3, 2},
                             GridWindow{0, 1, 3, 2}, GridWindow{3, 0, 1, 1}, GridWindow{0, 2, 1, 1},
                             // rows + row wraps around: still outside.
                             GridWindow{1, 0, std::numeric_limits<std::size_t>::max(), 1}}) {
    try {
      window_geometry(g, w);
      ADD_FAILURE() << "no InputError for " << w.row << ", " << w.col << ", " << w.rows << ", "
                    << w.cols;
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("at row " + std::to_string(w.row) + ", col " + std::to_string(w.col)),
                std::string::npos)
          << what;
      EXPECT_NE(what.find("3 x 2 cells"), std::string::npos) << what;
    }
  }
}

TEST(Slice, HoldsTheWindowsCellsOnItsGeometry) {
  const GridGeometry g = make_geometry(6, 5, 10.0, 100.0, -30.0);
  Grid<double> grid(g, 0.0);
  for (std::size_t i = 0; i < grid.size(); ++i)
    grid.values()[i] = static_cast<double>(i);
  const GridWindow w{2, 1, 3, 4};
  const Grid<double> part = slice(grid, w);
  EXPECT_EQ(part.geometry(), window_geometry(g, w));
  for (std::size_t r = 0; r < w.rows; ++r) {
    for (std::size_t c = 0; c < w.cols; ++c)
      EXPECT_EQ(part(r, c), grid(w.row + r, w.col + c)) << r << ", " << c;
  }
  EXPECT_EQ(slice(grid, {0, 0, 6, 5}), grid);
  EXPECT_THROW(slice(grid, {4, 0, 3, 5}), InputError);
}

TEST(SampleBilinear, IsExactOnALinearField) {
  const GridGeometry g = make_geometry(20, 30, 7.5, 400.0, -100.0);
  Grid<double> grid(g, 0.0);
  const auto field = [](const Vec2& p) { return 3.0 + 0.2 * p.x() - 0.7 * p.y(); };
  for (std::size_t r = 0; r < g.rows; ++r) {
    for (std::size_t c = 0; c < g.cols; ++c)
      grid(r, c) = field(g.cell_center({r, c}));
  }
  Rng rng(7);
  const Vec2 first = g.cell_center({0, 0});
  const Vec2 last = g.cell_center({g.rows - 1, g.cols - 1});
  for (int i = 0; i < 2000; ++i) {
    const Vec2 p(rng.uniform(last.x(), first.x()), rng.uniform(first.y(), last.y()));
    // Field values are below 300; the interpolation costs a few roundings, so 1e-10 is ~1e4 ulp.
    EXPECT_NEAR(*sample_bilinear(grid, p), field(p), 1e-10);
  }
}

TEST(SampleBilinear, UsesEdgeValuesWithinHalfACellOfTheBorder) {
  const GridGeometry g = make_geometry(3, 4, 10.0, 100.0, -50.0);
  const Grid<double> grid = random_density(g, 3);
  EXPECT_EQ(*sample_bilinear(grid, {100.0, -50.0}), grid(0, 0));
  EXPECT_EQ(*sample_bilinear(grid, {70.0, -10.0}), grid(2, 3));
  EXPECT_EQ(*sample_bilinear(grid, {98.0, -12.0}), grid(0, 3));
  // On the west border half-cell, between the centres of rows 1 and 2: linear in rows only.
  const double halfway = 0.5 * (grid(1, 0) + grid(2, 0));
  EXPECT_NEAR(*sample_bilinear(grid, {80.0, -48.0}), halfway, 1e-15);  // values < 0.01
  EXPECT_FALSE(sample_bilinear(grid, {69.0, -30.0}));
  EXPECT_FALSE(sample_bilinear(grid, {85.0, -51.0}));
}

TEST(Integrate, SumsValueTimesCellArea) {
  const Grid<double> grid(make_geometry(2, 3, 10.0), std::vector<double>{1, 2, 3, 4, 5, 6});
  EXPECT_EQ(integrate(grid), 2100.0);
  Grid<double> bad = grid;
  bad(1, 2) = std::nan("");
  EXPECT_THROW(integrate(bad), InputError);
}

// Resampling conserves the integral up to rounding; the issue asks for 1e-9 relative, and the
// measured error is about 1e-15.
void expect_resampling_conserves_people(double from_cell_m, std::size_t rows, std::size_t cols,
                                        double to_cell_m) {
  const Grid<double> density =
      random_density(make_geometry(rows, cols, from_cell_m, 1234.5, -987.0), 11);
  const Grid<double> resampled = resample_density(density, to_cell_m);
  EXPECT_EQ(resampled.geometry().cell_m, to_cell_m);
  EXPECT_EQ(resampled.geometry().north_m, density.geometry().north_m);
  EXPECT_EQ(resampled.geometry().west_m, density.geometry().west_m);
  EXPECT_GE(resampled.geometry().south_m(), density.geometry().south_m() - to_cell_m);
  EXPECT_LE(resampled.geometry().south_m(), density.geometry().south_m());
  const double people = integrate(density);
  EXPECT_NEAR(integrate(resampled), people, 1e-9 * people);
}

TEST(ResampleDensity, ConservesPeopleFrom10To25Metres) {
  expect_resampling_conserves_people(10.0, 100, 120, 25.0);
}

TEST(ResampleDensity, ConservesPeopleFrom10To7Metres) {
  expect_resampling_conserves_people(10.0, 100, 120, 7.0);
}

TEST(ResampleDensity, ConservesPeopleFrom30To10Metres) {
  expect_resampling_conserves_people(30.0, 40, 50, 10.0);
}

TEST(ResampleDensity, ExactMultipleDoesNotAddASliverRow) {
  const Grid<double> density = random_density(make_geometry(100, 120, 10.0), 5);
  const Grid<double> resampled = resample_density(density, 25.0);
  EXPECT_EQ(resampled.rows(), 40u);
  EXPECT_EQ(resampled.cols(), 48u);
}

TEST(ResampleDensity, CoarseCellIsTheAreaWeightedMean) {
  // 3 x 3 cells of 10 m onto 15 m: the first new cell covers all of (0,0), half of (0,1) and
  // (1,0) and a quarter of (1,1).
  const Grid<double> density(make_geometry(3, 3, 10.0),
                             std::vector<double>{1, 2, 3, 4, 5, 6, 7, 8, 9});
  const Grid<double> resampled = resample_density(density, 15.0);
  ASSERT_EQ(resampled.rows(), 2u);
  EXPECT_NEAR(resampled(0, 0), (100.0 * 1 + 50.0 * 2 + 50.0 * 4 + 25.0 * 5) / 225.0, 1e-14);
  EXPECT_NEAR(resampled(1, 1), (25.0 * 5 + 50.0 * 6 + 50.0 * 8 + 100.0 * 9) / 225.0, 1e-14);
}

TEST(ResampleDensity, UniformDensityStaysUniformAndPartialCellsCountMissingAreaAsZero) {
  const Grid<double> density(make_geometry(100, 100, 10.0), 0.003);
  const Grid<double> resampled = resample_density(density, 7.0);
  ASSERT_EQ(resampled.cols(), 143u);  // 1000 m / 7 m = 142.86
  // Relative rounding of a handful of sums of ~4 terms: 1e-13 is generous.
  EXPECT_NEAR(resampled(10, 10), 0.003, 1e-13 * 0.003);
  // The last column covers 1000 - 142 * 7 = 6 m of its 7 m.
  EXPECT_NEAR(resampled(10, 142), 0.003 * 6.0 / 7.0, 1e-13 * 0.003);
  EXPECT_NEAR(resampled(142, 142), 0.003 * 36.0 / 49.0, 1e-13 * 0.003);
}

TEST(ResampleDensity, SameCellSizeKeepsValues) {
  const Grid<double> density = random_density(make_geometry(9, 11, 12.5, 50.0, 20.0), 9);
  const Grid<double> resampled = resample_density(density, 12.5);
  ASSERT_TRUE(resampled.geometry().same_as(density.geometry()));
  for (std::size_t i = 0; i < density.size(); ++i) {
    // One multiplication and one division by the cell area: 1e-15 relative covers both.
    EXPECT_NEAR(resampled.values()[i], density.values()[i], 1e-15 * density.values()[i]);
  }
}

TEST(ResampleDensity, OntoAnOffsetTargetConservesPeopleInTheOverlap) {
  const GridGeometry source = make_geometry(40, 50, 10.0, 300.0, -200.0);
  const Grid<double> density = random_density(source, 21);
  // Shifted by fractions of a cell and partly outside the source on every side.
  const GridGeometry target = make_geometry(30, 30, 13.0, 323.7, -231.1);
  const Grid<double> resampled = resample_density(density, target);
  EXPECT_EQ(resampled.geometry(), target);
  double expected = 0.0;
  for (std::size_t r = 0; r < source.rows; ++r) {
    for (std::size_t c = 0; c < source.cols; ++c) {
      const Vec2 center = source.cell_center({r, c});
      const double h = 0.5 * source.cell_m;
      expected +=
          density(r, c) * rectangle_overlap_m2(center.x() - h, center.x() + h, center.y() - h,
                                               center.y() + h, target.south_m(), target.north_m,
                                               target.west_m, target.east_m());
    }
  }
  EXPECT_GT(expected, 0.1 * integrate(density));
  EXPECT_LT(expected, 0.9 * integrate(density));
  // Sums of ~2000 terms with rounding in the edge positions: 1e-9 relative is ample.
  EXPECT_NEAR(integrate(resampled), expected, 1e-9 * expected);
}

TEST(ResampleDensity, RefusesBadCellSizeOrNonFiniteDensity) {
  const Grid<double> density(make_geometry(3, 3, 10.0), 0.001);
  EXPECT_THROW(resample_density(density, 0.0), InputError);
  EXPECT_THROW(resample_density(density, -3.0), InputError);
  EXPECT_THROW(resample_density(density, std::nan("")), InputError);
  EXPECT_THROW(resample_density(density, make_geometry(0, 3, 10.0)), InputError);
  Grid<double> bad = density;
  bad(0, 1) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(resample_density(bad, 5.0), InputError);
}

}  // namespace
}  // namespace riskplan
