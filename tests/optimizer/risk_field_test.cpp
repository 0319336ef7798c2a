#include "riskplan/optimizer/risk_field.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "nlp_test_scene.hpp"
#include "riskplan/core/error.hpp"
#include "riskplan/core/random.hpp"
#include "riskplan/risk/dla_corridor.hpp"

namespace riskplan {
namespace {

using test::make_geometry;

TEST(GaussianSmooth, KeepsAUniformFieldUniformUpToTheBorder) {
  const Grid<double> g(make_geometry(20, 30, 10.0), 2.5);
  const Grid<double> s = gaussian_smooth(g, 25.0);
  for (double v : s.values())
    EXPECT_NEAR(v, 2.5, 1e-12);  // weights renormalised per cell: only rounding remains
}

TEST(GaussianSmooth, SpreadsAPointLikeTheSampledGaussianAwayFromTheBorder) {
  Grid<double> g(make_geometry(41, 41, 10.0), 0.0);
  g(20, 20) = 1.0;
  const double sigma_m = 20.0;  // 2 cells, kernel radius 6 cells: inside the map
  const Grid<double> s = gaussian_smooth(g, sigma_m);
  double norm = 0.0;
  for (int i = -6; i <= 6; ++i)
    norm += std::exp(-0.5 * (i / 2.0) * (i / 2.0));
  for (int dr : {0, 1, 3}) {
    for (int dc : {0, 2, 5}) {
      const double expect = std::exp(-0.5 * (dr * dr + dc * dc) / 4.0) / (norm * norm);
      EXPECT_NEAR(s(20 + dr, 20 + dc), expect, 1e-15) << dr << "," << dc;  // same sums
    }
  }
  double total = 0.0;
  for (double v : s.values())
    total += v;
  EXPECT_NEAR(total, 1.0, 1e-12);  // an interior point keeps its mass
}

TEST(GaussianSmooth, RefusesANegativeSigma) {
  const Grid<double> g(make_geometry(4, 4, 10.0), 1.0);
  EXPECT_THROW(gaussian_smooth(g, -1.0), InputError);
}

TEST(SampleBicubic, ReproducesCellCentresAndLinearFunctions) {
  const GridGeometry geo = make_geometry(10, 12, 5.0, 100.0, -30.0);
  Grid<double> g(geo, 0.0);
  for (std::size_t r = 0; r < geo.rows; ++r) {
    for (std::size_t c = 0; c < geo.cols; ++c) {
      const Vec2 p = geo.cell_center({r, c});
      g(r, c) = 3.0 + 0.5 * p.x() - 0.25 * p.y();
    }
  }
  EXPECT_NEAR(sample_bicubic(g, geo.cell_center({4, 7})), g(4, 7), 1e-12);
  // Catmull-Rom reproduces linear data exactly in the interior (rounding only).
  for (const Vec2& p : {Vec2(88.3, -12.1), Vec2(75.01, -4.99), Vec2(60.0, 0.0)})
    EXPECT_NEAR(sample_bicubic(g, p), 3.0 + 0.5 * p.x() - 0.25 * p.y(), 1e-11);
  EXPECT_THROW(sample_bicubic(g, Vec2(std::nan(""), 0.0)), InputError);
}

TEST(SampleBicubic, HasAContinuousSlopeAcrossCellLines) {
  const GridGeometry geo = make_geometry(8, 8, 1.0);
  Grid<double> g(geo, 0.0);
  Rng rng(7);
  for (double& v : g.values())
    v = rng.uniform(0.0, 1.0);
  // The centre line between columns 3 and 4 is at east = 4.0; rows fixed mid-cell.
  const double h = 1e-6;
  const double left =
      (sample_bicubic(g, Vec2(-3.3, 4.0)) - sample_bicubic(g, Vec2(-3.3, 4.0 - h))) / h;
  const double right =
      (sample_bicubic(g, Vec2(-3.3, 4.0 + h)) - sample_bicubic(g, Vec2(-3.3, 4.0))) / h;
  // One-sided differences carry O(h f'') ~ 1e-5 error; a slope jump would be O(1).
  EXPECT_NEAR(left, right, 1e-4);
}

TEST(RiskField, BlockedDistanceMatchesABruteForceSearch) {
  const GridGeometry geo = make_geometry(30, 40, 10.0);
  Grid<double> rate(geo, 1.0);
  Grid<double> nf(geo, 0.0);
  Rng rng(3);
  for (double& v : nf.values())
    v = rng.uniform(0.0, 1.0) < 0.03 ? 1.0 : 0.0;
  const RiskField field(rate, nf);
  for (std::size_t r = 0; r < geo.rows; ++r) {
    for (std::size_t c = 0; c < geo.cols; ++c) {
      const bool blocked = nf(r, c) == 1.0;
      double best = std::numeric_limits<double>::infinity();
      for (std::size_t r2 = 0; r2 < geo.rows; ++r2) {
        for (std::size_t c2 = 0; c2 < geo.cols; ++c2) {
          if ((nf(r2, c2) == 1.0) != blocked) {
            const double dr = static_cast<double>(r) - static_cast<double>(r2);
            const double dc = static_cast<double>(c) - static_cast<double>(c2);
            best = std::min(best, std::hypot(dr, dc));
          }
        }
      }
      const double expect = (blocked ? -1.0 : 1.0) * (best - 0.5) * geo.cell_m;
      EXPECT_NEAR(field.blocked_distance_m()(r, c), expect, 1e-9) << r << "," << c;
    }
  }
}

TEST(RiskField, ClearanceIsNegativeInsideNoFlyCellsAndOutsideTheMap) {
  const GridGeometry geo = make_geometry(20, 20, 10.0);
  Grid<double> rate(geo, 1.0);
  rate(10, 10) = -1.0;  // a risk map's blocked cell (001 eq 12)
  const RiskField field(rate, std::nullopt);
  EXPECT_LT(field.clearance_m(geo.cell_center({10, 10})), 0.0);
  EXPECT_GT(field.clearance_m(geo.cell_center({10, 14})), 30.0);  // 4 cells away, edge at 3.5
  EXPECT_NEAR(field.clearance_m(Vec2(-5.0, 100.0)), 5.0, 1e-12);  // 5 m from the north edge
  EXPECT_LT(field.clearance_m(Vec2(10.0, 100.0)), 0.0);
  // The blocked cell takes the map's highest rate before smoothing: no dip towards it.
  EXPECT_NEAR(field.rate_per_h(geo.cell_center({10, 10})), 1.0, 1e-12);
}

TEST(RiskField, RefusesANoFlyGridOfAnotherShape) {
  const Grid<double> rate(make_geometry(10, 10, 10.0), 1.0);
  const Grid<double> nf(make_geometry(10, 11, 10.0), 0.0);
  EXPECT_THROW(RiskField(rate, nf), InputError);
}

TEST(RiskField, LinearCalibrationReproducesTheDlaRiskOverUniformDensity) {
  test::BlobScene blob(false);
  Layers flat;
  flat.population_ppm2 = Grid<double>(blob.layers().geometry(), 4e-4);
  const RiskScene scene{flat, blob.scene().vehicle, Wind{}, blob.scene().failure_rates, 0.0, 1};
  const DlaCorridorEvaluator dla;
  const RiskField field = RiskField::for_linear_evaluator(dla, scene, {100.0, 18.0});
  const Trajectory t(Pose{Vec3(-500.0, 300.0, -100.0), 1.0}, {Primitive{18.0, 0.0, 0.0, 40.0}});
  const double exact = dla.evaluate(t, scene).fatalities_per_mission;
  const double surrogate = field.rate_per_h(Vec2(-700.0, 900.0)) * 40.0 / 3600.0;
  // Straight level DLA risk is p_F A_l rho t in both (000): equal to rounding.
  EXPECT_NEAR(surrogate, exact, 1e-9 * exact);
  EXPECT_GT(exact, 0.0);
}

}  // namespace
}  // namespace riskplan
