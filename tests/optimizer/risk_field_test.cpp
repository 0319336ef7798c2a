#include "riskplan/optimizer/risk_field.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include "nlp_test_scene.hpp"
#include "riskplan/core/error.hpp"
#include "riskplan/core/random.hpp"
#include "riskplan/risk/evaluators/dla_corridor.hpp"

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

// 8 x 8 cells of 2 m (north 10..-6 m, east -4..12 m) of uniform random values in [0, 1).
Grid<double> random_grid(std::uint64_t seed) {
  Grid<double> g(make_geometry(8, 8, 2.0, 10.0, -4.0), 0.0);
  Rng rng(seed);
  for (double& v : g.values())
    v = rng.uniform(0.0, 1.0);
  return g;
}

TEST(SampleBicubic, GradientMatchesCentralDifferencesInsideCells) {
  const Grid<double> g = random_grid(11);
  const double h = 1e-5;  // [m], cells of 2 m: the points below stay > 1e-3 m off cell lines
  for (const Vec2& p : {Vec2(4.3, 0.7), Vec2(0.1, 5.2), Vec2(-2.9, 2.6)}) {
    Vec2 grad;
    const double value = sample_bicubic(g, p, &grad);
    EXPECT_EQ(value, sample_bicubic(g, p));  // the same value, bit for bit
    const double dn =
        (sample_bicubic(g, p + Vec2(h, 0.0)) - sample_bicubic(g, p - Vec2(h, 0.0))) / (2 * h);
    const double de =
        (sample_bicubic(g, p + Vec2(0.0, h)) - sample_bicubic(g, p - Vec2(0.0, h))) / (2 * h);
    // Truncation h^2 f''' / 6 ~ 1e-11 (values of order one over 2 m cells), rounding
    // eps / h ~ 2e-11.
    EXPECT_NEAR(grad.x(), dn, 1e-8) << p.transpose();
    EXPECT_NEAR(grad.y(), de, 1e-8) << p.transpose();
  }
  // Clamped onto the outermost centres (north of the first row): no slope along north.
  Vec2 grad;
  (void)sample_bicubic(g, Vec2(12.0, 1.0), &grad);
  EXPECT_EQ(grad.x(), 0.0);
}

TEST(SampleBicubic, HessianMatchesCentralDifferencesOfTheGradientInsideCells) {
  const Grid<double> g = random_grid(13);
  const double h = 1e-5;  // [m], as in the gradient test: the points stay off cell lines
  for (const Vec2& p : {Vec2(4.3, 0.7), Vec2(0.1, 5.2), Vec2(-2.9, 2.6)}) {
    Vec2 grad;
    Eigen::Matrix2d hess = Eigen::Matrix2d::Constant(std::nan(""));  // every entry is written
    const double value = sample_bicubic(g, p, &grad, &hess);
    EXPECT_EQ(value, sample_bicubic(g, p));
    auto gradient_at = [&](const Vec2& q) {
      Vec2 out;
      (void)sample_bicubic(g, q, &out);
      return out;
    };
    const Vec2 dn = (gradient_at(p + Vec2(h, 0.0)) - gradient_at(p - Vec2(h, 0.0))) / (2 * h);
    const Vec2 de = (gradient_at(p + Vec2(0.0, h)) - gradient_at(p - Vec2(0.0, h))) / (2 * h);
    // Within a cell the gradient is a polynomial: truncation h^2 (third derivative of the
    // gradient) / 6 ~ 1e-11 and rounding eps |grad| / h ~ 1e-11, where a missing or mis-scaled
    // term is of order 0.1 (order-one values over 2 m cells).
    EXPECT_NEAR(hess(0, 0), dn.x(), 1e-7) << p.transpose();
    EXPECT_NEAR(hess(1, 0), dn.y(), 1e-7) << p.transpose();
    EXPECT_NEAR(hess(0, 1), de.x(), 1e-7) << p.transpose();
    EXPECT_NEAR(hess(1, 1), de.y(), 1e-7) << p.transpose();
    EXPECT_GT(hess.norm(), 1e-3) << "random data curves";
  }
  // Clamped onto the outermost centres (north of the first row): no curvature along north.
  Vec2 grad;
  Eigen::Matrix2d hess;
  (void)sample_bicubic(g, Vec2(12.0, 1.0), &grad, &hess);
  EXPECT_EQ(hess(0, 0), 0.0);
  EXPECT_EQ(hess(0, 1), 0.0);
}

TEST(RiskField, ClearanceAndBorderGradientsPointAwayFromTheNearestObstacle) {
  test::BlobScene blob;
  const RiskField field(Grid<double>(blob.layers().geometry(), 1e-6), blob.layers().no_fly);
  Vec2 grad;
  // 30 m inside the west border, far from the no-fly box: the border's inward normal is east.
  EXPECT_DOUBLE_EQ(field.border_distance_m(Vec2(-1000.0, 30.0), grad), 30.0);
  EXPECT_EQ(grad, Vec2(0.0, 1.0));
  EXPECT_EQ(field.clearance_m(Vec2(-1000.0, 30.0), grad), field.clearance_m(Vec2(-1000.0, 30.0)));
  EXPECT_EQ(grad, Vec2(0.0, 1.0));
  // Just south of the no-fly box (north -450 .. -350 m, east 900 .. 1100 m): the distance grows
  // southward, i.e. d/dnorth < 0, and matches a central difference of the bicubic distance.
  const Vec2 p(-480.3, 1003.7);
  const double value = field.clearance_m(p, grad);
  EXPECT_EQ(value, field.clearance_m(p));
  const double h = 1e-4;
  const double dn =
      (field.clearance_m(p + Vec2(h, 0.0)) - field.clearance_m(p - Vec2(h, 0.0))) / (2 * h);
  EXPECT_LT(grad.x(), 0.0);
  // Truncation h^2 f''' / 6 with f''' ~ 1 / cell^2 ~ 3e-3 per m^2: ~1e-11; rounding ~1e-12.
  EXPECT_NEAR(grad.x(), dn, 1e-7);
}

TEST(FlightScaling, FactorDerivativesMatchCentralDifferences) {
  FlightScaling s;
  s.airspeed_ref_mps = 18.0;
  s.altitude_ref_m = 100.0;
  s.airspeed_exponent = 1.7;
  s.altitude_exponent = 0.6;
  double dv = 0.0;
  double dh = 0.0;
  const double f = s.factor(21.0, 80.0, dv, dh);
  EXPECT_EQ(f, s.factor(21.0, 80.0));
  const double h = 1e-4;
  // Smooth power laws: truncation h^2 f''' / 6 ~ 1e-13, rounding eps f / h ~ 1e-12.
  EXPECT_NEAR(dv, (s.factor(21.0 + h, 80.0) - s.factor(21.0 - h, 80.0)) / (2 * h), 1e-9);
  EXPECT_NEAR(dh, (s.factor(21.0, 80.0 + h) - s.factor(21.0, 80.0 - h)) / (2 * h), 1e-9);
  EXPECT_NEAR(dv, 1.7 * f / 21.0, 1e-15);
  // Below the 10% floor the factor is held: no derivative.
  (void)s.factor(1.0, 5.0, dv, dh);
  EXPECT_EQ(dv, 0.0);
  EXPECT_EQ(dh, 0.0);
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

// With no failure rate the method counts, every route scores zero and there is no field to plan
// on: refused, naming the mission's failure rates (a plan of such a mission said only "scores no
// risk").
TEST(RiskField, ZeroFailureRatesAreRefusedNamingThem) {
  test::BlobScene blob(false);
  Layers flat;
  flat.population_ppm2 = Grid<double>(blob.layers().geometry(), 4e-4);
  FailureRates none;
  none.flyaway_per_h = 0.004;  // a rate the DLA corridor does not count
  const RiskScene scene{flat, blob.scene().vehicle, Wind{}, none, 0.0, 1};
  try {
    (void)RiskField::for_linear_evaluator(DlaCorridorEvaluator(), scene, {100.0, 18.0});
    ADD_FAILURE() << "a field over zero risk was built";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("failure_rates_per_h are ballistic 0, glide 0, parachute 0, flyaway 0.004"),
              std::string::npos)
        << what;
  }
}

// The field applies the sheltering factor the evaluator applies (RiskEvaluator::
// sheltering_model): over a uniform S = 6, linear scores 0.4 of the open-air rate and none the
// open-air rate itself; fatality_001 has no per-cell factor and is refused.
TEST(RiskField, TakesTheShelteringFactorOfTheEvaluator) {
  test::BlobScene blob(false);
  Layers sheltered;
  sheltered.population_ppm2 = Grid<double>(blob.layers().geometry(), 4e-4);
  sheltered.sheltering = Grid<double>(blob.layers().geometry(), 6.0);
  const RiskScene scene{sheltered, blob.scene().vehicle, Wind{}, blob.scene().failure_rates, 0.0,
                        1};
  CorridorOptions none;
  none.sheltering = ShelteringModel::none;
  const Vec2 at(-700.0, 900.0);
  const double open_air =
      RiskField::for_linear_evaluator(DlaCorridorEvaluator(none), scene, {100.0, 18.0})
          .rate_per_h(at);
  const double linear =
      RiskField::for_linear_evaluator(DlaCorridorEvaluator(), scene, {100.0, 18.0}).rate_per_h(at);
  ASSERT_GT(open_air, 0.0);
  // Uniform fields: the smoothing keeps them uniform, so the ratio is 1 - 6/10 to rounding.
  EXPECT_NEAR(linear / open_air, 0.4, 1e-12);
  CorridorOptions energy;
  energy.sheltering = ShelteringModel::fatality_001;
  EXPECT_THROW(RiskField::for_linear_evaluator(DlaCorridorEvaluator(energy), scene, {100.0, 18.0}),
               InputError);
}

}  // namespace
}  // namespace riskplan
