// Tolerances of 1e-6 and below (relative, or in m and m^2 for values of order 1-1000) are the
// floating-point rounding of constructions that are exact; every other tolerance says why where
// it is used.
#include "riskplan/risk/evaluators/corridor_geometry.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <map>

#include "corridor_test_support.hpp"
#include "riskplan/core/error.hpp"

namespace riskplan {
namespace {

using test::make_geometry;

// 1 inside a convex quad, 1/2 on an edge (lattice points on edges through grid vertices are
// common), 0 outside.
double inside_convex(const Quad& q, const Vec2& p) {
  int sign = 0;
  bool on_edge = false;
  for (std::size_t i = 0; i < 4; ++i) {
    const Vec2 a = q[i], b = q[(i + 1) % 4];
    const Vec2 e = b - a;
    if (e.squaredNorm() == 0.0)
      continue;
    const double c = e.x() * (p - a).y() - e.y() * (p - a).x();
    if (std::abs(c) <= 1e-9 * e.norm()) {
      on_edge = true;
      continue;
    }
    const int s = c > 0 ? 1 : -1;
    if (sign != 0 && s != sign)
      return 0.0;
    sign = s;
  }
  return on_edge ? 0.5 : 1.0;
}

// Area of the polygon in each cell by counting points of a fine lattice (spacing h dividing the
// cell size, points at sub-cell centres), the independent reference for clip_polygon_to_cells.
std::map<std::pair<std::size_t, std::size_t>, double> sampled_cells(const GridGeometry& g,
                                                                    const Quad& q, double h) {
  double n0 = INFINITY, n1 = -INFINITY, e0 = INFINITY, e1 = -INFINITY;
  for (const Vec2& p : q) {
    n0 = std::min(n0, p.x());
    n1 = std::max(n1, p.x());
    e0 = std::min(e0, p.y());
    e1 = std::max(e1, p.y());
  }
  std::map<std::pair<std::size_t, std::size_t>, double> out;
  for (double n = (std::floor(n0 / h) + 0.5) * h; n < n1; n += h) {
    for (double e = (std::floor(e0 / h) + 0.5) * h; e < e1; e += h) {
      const Vec2 p(n, e);
      const double w = inside_convex(q, p);
      if (w == 0.0)
        continue;
      if (auto c = g.cell_of(p))
        out[{c->row, c->col}] += w * h * h;
    }
  }
  return out;
}

void expect_matches_sampling(const GridGeometry& g, const Quad& q, double h) {
  std::vector<CellArea> cells;
  const double inside = clip_polygon_to_cells(g, q, cells);
  const auto sampled = sampled_cells(g, q, h);
  double sum = 0.0, worst = 0.0;
  std::size_t checked = 0;
  for (const CellArea& c : cells) {
    sum += c.area_m2;
    const auto it = sampled.find({c.cell.row, c.cell.col});
    const double s = it == sampled.end() ? 0.0 : it->second;
    // 0.5% per cell (issue 4). The lattice itself errs by about perimeter-in-cell x h / 2
    // (< 0.1 m^2 here), so cells smaller than 20 m^2 are held to an absolute 0.1 m^2 instead.
    if (c.area_m2 >= 20.0) {
      EXPECT_NEAR(c.area_m2, s, 0.005 * c.area_m2) << "cell " << c.cell.row << "," << c.cell.col;
      worst = std::max(worst, std::abs(c.area_m2 - s) / c.area_m2);
      ++checked;
    } else {
      EXPECT_NEAR(c.area_m2, s, 0.1) << "cell " << c.cell.row << "," << c.cell.col;
    }
  }
  EXPECT_GT(checked, 0u);
  std::cout << "  " << checked << " cells, largest difference to point sampling " << 100.0 * worst
            << "%\n";
  // Every sampled cell is listed (with a non-trivial area).
  for (const auto& [rc, s] : sampled) {
    bool found = false;
    for (const CellArea& c : cells)
      found = found || (c.cell.row == rc.first && c.cell.col == rc.second);
    EXPECT_TRUE(found || s < 0.1) << "cell " << rc.first << "," << rc.second << " missing";
  }
  EXPECT_NEAR(sum, inside, 1e-9 * inside);
}

TEST(PolygonArea, SquareTriangleAndOrientation) {
  const std::vector<Vec2> square{{0, 0}, {0, 2}, {2, 2}, {2, 0}};
  EXPECT_DOUBLE_EQ(polygon_area_m2(square), 4.0);
  const std::vector<Vec2> reversed{{2, 0}, {2, 2}, {0, 2}, {0, 0}};
  EXPECT_DOUBLE_EQ(polygon_area_m2(reversed), 4.0);
  const std::vector<Vec2> triangle{{1e6, 1e6}, {1e6 + 3, 1e6}, {1e6, 1e6 + 4}};
  EXPECT_DOUBLE_EQ(polygon_area_m2(triangle), 6.0);
}

TEST(ClipPolygonToCells, AlignedSquareFillsExactlyItsCells) {
  const GridGeometry g = make_geometry(4, 4, 10.0, 40.0, 0.0);
  const Quad q{Vec2(30, 10), Vec2(30, 30), Vec2(10, 30), Vec2(10, 10)};
  std::vector<CellArea> cells;
  const double inside = clip_polygon_to_cells(g, q, cells);
  EXPECT_NEAR(inside, 400.0, 1e-9);
  ASSERT_EQ(cells.size(), 4u);
  for (const CellArea& c : cells) {
    EXPECT_NEAR(c.area_m2, 100.0, 1e-9);
    EXPECT_TRUE(c.cell.row >= 1 && c.cell.row <= 2 && c.cell.col >= 1 && c.cell.col <= 2);
  }
}

TEST(ClipPolygonToCells, DiagonalBandThroughCellCornersMatchesPointSampling) {
  // A band whose centre line and edges pass exactly through grid vertices at 45 degrees.
  const GridGeometry g = make_geometry(10, 10, 10.0, 100.0, 0.0);
  const Quad q =
      band_quad({85.0, 15.0}, {15.0, 85.0}, 0.75 * kPi, -7.0710678118654755, 7.0710678118654755);
  expect_matches_sampling(g, q, 10.0 / 270.0);
}

TEST(ClipPolygonToCells, SkewBandCrossingCornersMatchesPointSampling) {
  const GridGeometry g = make_geometry(12, 12, 10.0, 60.0, -60.0);
  const Quad q = band_quad({-40.0, -45.0}, {35.0, 40.0}, std::atan2(85.0, 75.0), -6.3, 4.1);
  expect_matches_sampling(g, q, 10.0 / 270.0);
}

TEST(ClipPolygonToCells, AnnulusSectorPiecesMatchPointSampling) {
  const GridGeometry g = make_geometry(10, 10, 10.0, 50.0, -50.0);
  const auto quads = annulus_sector_quads({0.0, 0.0}, 24.0, 37.0, -0.3, 2.1, 5.0);
  ASSERT_GT(quads.size(), 5u);
  double total = 0.0;
  for (const Quad& q : quads) {
    std::vector<CellArea> cells;
    total += clip_polygon_to_cells(g, q, cells);
  }
  // The quads tile the polygonal sector: sum = (n/2)(r2^2 - r1^2) sin(dphi/n).
  const double n = static_cast<double>(quads.size());
  EXPECT_NEAR(total, 0.5 * n * (37.0 * 37.0 - 24.0 * 24.0) * std::sin(2.1 / n), 1e-9 * total);
  // Per cell against sampling, for the pieces that cross cell boundaries.
  for (std::size_t i = 0; i < quads.size(); i += 3)
    expect_matches_sampling(g, quads[i], 10.0 / 800.0);
}

TEST(ClipPolygonToCells, PartsOutsideTheMapAreNotCounted) {
  const GridGeometry g = make_geometry(2, 2, 10.0, 20.0, 0.0);
  const Quad q{Vec2(25, -5), Vec2(25, 15), Vec2(5, 15), Vec2(5, -5)};  // 20 x 20, 15 x 15 inside
  std::vector<CellArea> cells;
  EXPECT_NEAR(clip_polygon_to_cells(g, q, cells), 225.0, 1e-9);
  EXPECT_NEAR(polygon_area_m2(q), 400.0, 1e-9);
  const Quad away{Vec2(100, 100), Vec2(100, 110), Vec2(90, 110), Vec2(90, 100)};
  cells.clear();
  EXPECT_EQ(clip_polygon_to_cells(g, away, cells), 0.0);
  EXPECT_TRUE(cells.empty());
}

TEST(ClipPolygonToCells, FarFromTheOriginKeepsPrecision) {
  const GridGeometry g = make_geometry(3, 3, 10.0, 5e6 + 30.0, 3e6);
  const Quad q{Vec2(5e6 + 25, 3e6 + 5), Vec2(5e6 + 25, 3e6 + 25), Vec2(5e6 + 5, 3e6 + 25),
               Vec2(5e6 + 5, 3e6 + 5)};
  std::vector<CellArea> cells;
  EXPECT_NEAR(clip_polygon_to_cells(g, q, cells), 400.0, 1e-6);
  EXPECT_EQ(cells.size(), 9u);
}

TEST(ClipPolygonToCells, RefusesBadPolygons) {
  const GridGeometry g = make_geometry(2, 2, 10.0);
  std::vector<CellArea> cells;
  const std::vector<Vec2> dart{{0, 0}, {-10, 5}, {-2, 0}, {-10, -5}};
  EXPECT_THROW(clip_polygon_to_cells(g, dart, cells), InputError);
  const std::vector<Vec2> nan{{0, 0}, {-10, NAN}, {-10, 5}};
  EXPECT_THROW(clip_polygon_to_cells(g, nan, cells), InputError);
  std::vector<Vec2> many;
  for (int i = 0; i < 30; ++i)
    many.emplace_back(-5 + std::cos(i * 0.2), 5 + std::sin(i * 0.2));
  EXPECT_THROW(clip_polygon_to_cells(g, many, cells), InputError);
}

TEST(AnnulusSectorQuads, ChordsAndAnglesStayWithinTheirLimits) {
  const auto quads = annulus_sector_quads({10.0, -4.0}, 50.0, 60.0, 1.0, -1.5, 4.0);
  for (const Quad& q : quads) {
    EXPECT_LE((q[2] - q[1]).norm(), 4.0 + 1e-9);
    EXPECT_NEAR((q[1] - Vec2(10.0, -4.0)).norm(), 60.0, 1e-9);
    EXPECT_NEAR((q[0] - Vec2(10.0, -4.0)).norm(), 50.0, 1e-9);
  }
  // A full circle of radius 1 with a coarse chord still uses pieces of at most pi/16.
  EXPECT_EQ(annulus_sector_quads({0, 0}, 0.0, 1.0, 0.0, 2.0 * kPi, 100.0).size(), 32u);
  EXPECT_TRUE(annulus_sector_quads({0, 0}, 1.0, 2.0, 0.0, 0.0, 1.0).empty());
  EXPECT_THROW(annulus_sector_quads({0, 0}, 2.0, 1.0, 0.0, 1.0, 1.0), InputError);
  EXPECT_THROW(annulus_sector_quads({0, 0}, 1.0, 2.0, 0.0, 1.0, 0.0), InputError);
}

TEST(TurnRadii, RectangleAheadOfTheVehicleGivesEq8) {
  // D >= L_r: the whole DLA lies ahead of the vehicle, where eq 8 holds.
  const double root7 = std::sqrt(7.0);
  for (double radius : {40.0, 133.0, 500.0}) {
    for (double fall : {20.0, 64.0}) {
      const double d = 3.1, ls = root7 * (0.3 + 0.859);
      const double lo = fall - d - ls, hi = fall + (root7 - 1.0) * d + ls;
      ASSERT_GE(lo, 0.0);
      const AnnulusRadii mine = rectangle_turn_radii(lo, hi, -ls, ls, radius);
      const AnnulusRadii eq8 = eq8_radii(radius, fall, d, ls, 7.0);
      EXPECT_NEAR(mine.inner_m, eq8.inner_m, 1e-9 * radius);
      EXPECT_NEAR(mine.outer_m, eq8.outer_m, 1e-9 * radius);
      // A left turn mirrors it.
      const AnnulusRadii left = rectangle_turn_radii(lo, hi, -ls, ls, -radius);
      EXPECT_NEAR(left.inner_m, eq8.inner_m, 1e-9 * radius);
      EXPECT_NEAR(left.outer_m, eq8.outer_m, 1e-9 * radius);
    }
  }
}

TEST(TurnRadii, RectangleAbeamOfTheVehicleHasInnerRadiusRMinusLs) {
  // A DLA reaching behind the vehicle (slow flight, e.g. a climb): eq 8's rear corner is not
  // the nearest point; the inner edge abeam of the centre is.
  const AnnulusRadii r = rectangle_turn_radii(-3.0, 12.0, -4.0, 4.0, 30.0);
  EXPECT_NEAR(r.inner_m, 26.0, 1e-12);
  EXPECT_NEAR(r.outer_m, std::hypot(12.0, 34.0), 1e-12);
  EXPECT_GT(eq8_radii(30.0, 1.0, 0.0, 4.0, 7.0).inner_m, r.inner_m);
  // The turn centre inside the rectangle: inner radius 0.
  EXPECT_EQ(rectangle_turn_radii(-3.0, 12.0, -4.0, 4.0, 2.0).inner_m, 0.0);
}

TEST(TurnRadii, PolygonCircleAboutAnOutsideCentre) {
  std::vector<Vec2> circle;
  for (int i = 0; i < 100; ++i)
    circle.emplace_back(50.0 + 5.0 * std::cos(i * 2 * kPi / 100),
                        5.0 * std::sin(i * 2 * kPi / 100));
  const AnnulusRadii r = polygon_turn_radii(circle, {0.0, 0.0});
  // 100 points: the chord sagitta is 5 (1 - cos(pi/100)) = 2.5 mm.
  EXPECT_NEAR(r.inner_m, 45.0, 3e-3);
  EXPECT_NEAR(r.outer_m, 55.0, 1e-12);
  EXPECT_EQ(polygon_turn_radii(circle, {50.0, 1.0}).inner_m, 0.0);
}

TEST(CorridorAccumulator, WeightsDensityShelteringAndLostExposure) {
  Layers layers = test::uniform_layers(2, 2, 10.0, 0.01, 20.0, 0.0);
  layers.population_ppm2(0, 0) = 0.03;
  layers.sheltering = Grid<double>(layers.geometry(), 0.0);
  (*layers.sheltering)(0, 1) = 5.0;
  CorridorAccumulator acc(layers, ShelteringModel::linear, true, true);
  // North 5-25, east -5-15: cells (0,0) 100 m^2, (0,1) 50, (1,0) 50, (1,1) 25; 175 outside.
  const Quad q{Vec2(25, -5), Vec2(25, 15), Vec2(5, 15), Vec2(5, -5)};
  acc.add(3, 0, q, 2.0, 1.0);
  PrimitiveRisk pr;
  acc.finish_primitive(pr);
  // (0,1) is half sheltered (S = 5).
  EXPECT_NEAR(pr.fatalities_per_mission, 2.0 * (100 * 0.03 + 50 * 0.005 + 50 * 0.01 + 25 * 0.01),
              1e-12);
  ASSERT_EQ(pr.cells.size(), 4u);
  EXPECT_EQ(pr.cells[0].cell, (CellIndex{0, 0}));
  EXPECT_NEAR(pr.cells[0].fatalities_per_mission, 2.0 * 100.0 * 0.03, 1e-12);
  EXPECT_NEAR(acc.lost_fraction(), 175.0 / 400.0, 1e-12);
  ASSERT_EQ(acc.pieces().size(), 1u);
  EXPECT_EQ(acc.pieces()[0].primitive, 3u);

  CorridorAccumulator none(layers, ShelteringModel::none, false, false);
  none.add(0, 0, q, 2.0, 1.0);
  none.finish_primitive(pr);
  EXPECT_NEAR(pr.fatalities_per_mission, 2.0 * (100 * 0.03 + 50 * 0.01 + 50 * 0.01 + 25 * 0.01),
              1e-12);
  EXPECT_TRUE(pr.cells.empty());
}

TEST(CorridorAccumulator, RefusesInvalidCellsAndWeights) {
  Layers layers = test::uniform_layers(2, 2, 10.0, 0.01, 20.0, 0.0);
  layers.population_ppm2(1, 1) = NAN;
  CorridorAccumulator acc(layers, ShelteringModel::linear, true, false);
  const Quad q{Vec2(15, 5), Vec2(15, 15), Vec2(5, 15), Vec2(5, 5)};
  try {
    acc.add(0, 0, q, 1.0, 1.0);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("row 1, column 1"), std::string::npos) << e.what();
  }
  EXPECT_THROW(acc.add(0, 0, q, -1.0, 1.0), InputError);
}

TEST(ShelteringModel, NamesRoundTrip) {
  for (auto m : {ShelteringModel::none, ShelteringModel::linear, ShelteringModel::fatality_001})
    EXPECT_EQ(parse_sheltering_model(to_string(m)), m);
  EXPECT_THROW(parse_sheltering_model("some"), InputError);
}

}  // namespace
}  // namespace riskplan
