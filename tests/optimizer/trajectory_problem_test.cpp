#include "riskplan/optimizer/trajectory_problem.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "nlp_test_scene.hpp"
#include "riskplan/core/error.hpp"
#include "riskplan/risk/evaluators/dla_corridor.hpp"

namespace riskplan {
namespace {

class TrajectoryProblemTest : public ::testing::Test {
 protected:
  test::BlobScene blob;
  DlaCorridorEvaluator dla;
  RiskField field = RiskField::for_linear_evaluator(dla, blob.scene(), {100.0, 18.0});
};

TEST(GaussLegendre, IntegratesPolynomialsOfDegreeTwoNMinusOneExactly) {
  std::vector<double> x;
  std::vector<double> w;
  for (std::size_t n : {1u, 2u, 5u, 12u}) {
    gauss_legendre(n, x, w);
    for (std::size_t degree = 0; degree < 2 * n; ++degree) {
      double sum = 0.0;
      for (std::size_t i = 0; i < n; ++i)
        sum += w[i] * std::pow(x[i], static_cast<double>(degree));
      const double exact = degree % 2 == 1 ? 0.0 : 2.0 / static_cast<double>(degree + 1);
      EXPECT_NEAR(sum, exact, 1e-13) << n << " nodes, degree " << degree;  // rounding only
    }
  }
  EXPECT_THROW(gauss_legendre(0, x, w), InputError);
}

TEST_F(TrajectoryProblemTest, StartPointMapsBackToTheStartTrajectory) {
  const Trajectory start = test::BlobScene::detour(300.0, 2);
  const TrajectoryProblem p(field, blob.scene(), start, test::BlobScene::goal(),
                            test::BlobScene::options(1e-9));
  EXPECT_EQ(p.variable_count(), 4 * start.size());
  const Trajectory back = p.to_trajectory(p.start_point());
  for (std::size_t k = 0; k < start.size(); ++k) {
    EXPECT_NEAR(back.primitives()[k].airspeed_mps, start.primitives()[k].airspeed_mps, 1e-12);
    EXPECT_NEAR(back.primitives()[k].duration_s, start.primitives()[k].duration_s, 1e-12);
  }
  const auto x = p.start_point();
  for (std::size_t j = 0; j < x.size(); ++j) {
    EXPECT_LE(p.lower_bounds()[j], x[j]);
    EXPECT_GE(p.upper_bounds()[j], x[j]);
  }
}

// The trust region keeps every variable within trust_fraction of its bound range around the
// start, inside the bounds of the full problem; the start stays inside it.
TEST_F(TrajectoryProblemTest, ATrustRegionNarrowsTheBoundsAroundTheStart) {
  const Trajectory start = test::BlobScene::detour(300.0, 2);
  TrajectoryProblemOptions o = test::BlobScene::options(1e-9);
  const TrajectoryProblem full(field, blob.scene(), start, test::BlobScene::goal(), o);
  o.trust_fraction = 0.25;
  const TrajectoryProblem trust(field, blob.scene(), start, test::BlobScene::goal(), o);
  const auto x = trust.start_point();
  ASSERT_EQ(x, full.start_point());
  std::size_t narrowed = 0;
  for (std::size_t j = 0; j < x.size(); ++j) {
    const double range = full.upper_bounds()[j] - full.lower_bounds()[j];
    EXPECT_GE(trust.lower_bounds()[j], full.lower_bounds()[j]);
    EXPECT_LE(trust.upper_bounds()[j], full.upper_bounds()[j]);
    // 1e-12 of the range: the bounds are divided by the variable's scale (rounding only).
    EXPECT_GE(trust.lower_bounds()[j], x[j] - 0.25 * range - 1e-12 * range);
    EXPECT_LE(trust.upper_bounds()[j], x[j] + 0.25 * range + 1e-12 * range);
    EXPECT_LE(trust.lower_bounds()[j], x[j]);
    EXPECT_GE(trust.upper_bounds()[j], x[j]);
    if (trust.upper_bounds()[j] - trust.lower_bounds()[j] < 0.75 * range)
      ++narrowed;
  }
  EXPECT_EQ(narrowed, x.size());  // a quarter each side leaves at most half of every range
  o.trust_fraction = 0.0;
  EXPECT_THROW(TrajectoryProblem(field, blob.scene(), start, test::BlobScene::goal(), o),
               InputError);
}

TEST_F(TrajectoryProblemTest, AFeasibleStartSatisfiesEveryConstraintAndEveryExactCheck) {
  const TrajectoryProblem p(field, blob.scene(), test::BlobScene::detour(300.0, 2),
                            test::BlobScene::goal(), test::BlobScene::options(1e-9));
  const ProblemValues v = p.evaluate(p.start_point());
  ASSERT_EQ(v.constraints.size(), p.constraint_count());
  for (std::size_t i = 0; i < v.constraints.size(); ++i)
    EXPECT_GE(v.constraints[i], 0.0) << p.constraint_name(i);
  EXPECT_NEAR(v.objective, 1.0, 1e-12);  // scaled by its own start value
  EXPECT_TRUE(p.violations(p.start()).empty());
}

TEST_F(TrajectoryProblemTest, ViolationsNameTheGoalMissAndTheNoFlyCell) {
  TrajectoryGoal far = test::BlobScene::goal();
  far.position_ned_m.y() = 1700.0;  // 100 m short of where the detour ends
  const TrajectoryProblem p(field, blob.scene(), test::BlobScene::detour(300.0), far,
                            test::BlobScene::options(0.0));
  const auto v = p.violations(p.start());
  ASSERT_EQ(v.size(), 1u);
  EXPECT_NE(v[0].find("from the goal"), std::string::npos) << v[0];
  // A detour through the no-fly box (550 m north of the blob) is caught by the track check.
  const TrajectoryProblem q(field, blob.scene(), test::BlobScene::detour(550.0),
                            test::BlobScene::goal(), test::BlobScene::options(0.0));
  const auto w = q.violations(q.start());
  ASSERT_FALSE(w.empty());
  EXPECT_NE(w.back().find("no-fly"), std::string::npos) << w.back();
  // ... and the smooth clearance constraint is negative there too.
  const ProblemValues values = q.evaluate(q.start_point());
  EXPECT_LT(*std::min_element(values.constraints.begin(), values.constraints.end()), 0.0);
}

// The detour bent 900 m north comes closer to the north border than the start and the goal
// (200 m from the west and east borders) lie to theirs, and farther than the footprint's
// reach: legal by the reach, not within 20 m more than its closest approach; a distance beyond
// the start's and the goal's own is capped at theirs.
TEST_F(TrajectoryProblemTest, AMinimumBorderDistanceAboveTheReachIsKeptUpToTheStartsAndGoals) {
  const Trajectory near_north = test::BlobScene::detour(900.0);
  double closest_m = std::numeric_limits<double>::infinity();
  for (const State& s : near_north.sample_by_distance(5.0))
    closest_m = std::min(closest_m, field.border_distance_m(s.position_ne()));
  const TrajectoryProblem plain(field, blob.scene(), near_north, test::BlobScene::goal(),
                                test::BlobScene::options(0.0));
  ASSERT_LT(closest_m, 180.0);
  ASSERT_LT(plain.border_distance_kept_m(), closest_m);
  EXPECT_TRUE(plain.violations(near_north).empty());
  TrajectoryProblemOptions o = test::BlobScene::options(0.0);
  o.min_border_distance_m = closest_m + 20.0;
  const TrajectoryProblem kept(field, blob.scene(), near_north, test::BlobScene::goal(), o);
  EXPECT_EQ(kept.border_distance_kept_m(), closest_m + 20.0);
  const auto v = kept.violations(near_north);
  ASSERT_EQ(v.size(), 1u);
  EXPECT_NE(v[0].find("from the map border"), std::string::npos) << v[0];
  o.min_border_distance_m = 1000.0;
  EXPECT_NEAR(TrajectoryProblem(field, blob.scene(), near_north, test::BlobScene::goal(), o)
                  .border_distance_kept_m(),
              200.0, 1e-9);  // the start's distance from the west border, to rounding
  o.min_border_distance_m = -1.0;
  EXPECT_THROW(TrajectoryProblem(field, blob.scene(), near_north, test::BlobScene::goal(), o),
               InputError);
}

TEST_F(TrajectoryProblemTest, FiniteDifferenceDerivativesAgreeWithARichardsonReference) {
  const TrajectoryProblem p(field, blob.scene(), test::BlobScene::detour(300.0, 2),
                            test::BlobScene::goal(), test::BlobScene::options(1e-9));
  const auto x = p.start_point();
  const ProblemDerivatives d = p.derivatives(x);
  const std::size_t n = p.variable_count();
  const std::size_t m = p.constraint_count();
  // Reference: Richardson extrapolation of central differences at h and h/2, (4 D(h/2) - D(h))
  // / 3, error O(h^4) where the surrogate is smooth; h = 1e-3 is 170 times the solver's step.
  auto central = [&](std::size_t j, double h) {
    auto xp = x;
    auto xm = x;
    xp[j] += h;
    xm[j] -= h;
    const ProblemValues a = p.evaluate(xp);
    const ProblemValues b = p.evaluate(xm);
    std::vector<double> out(m + 1);
    out[0] = (a.objective - b.objective) / (2 * h);
    for (std::size_t i = 0; i < m; ++i)
      out[i + 1] = (a.constraints[i] - b.constraints[i]) / (2 * h);
    return out;
  };
  double worst = 0.0;
  double largest = 0.0;
  for (std::size_t j = 0; j < n; ++j) {
    const auto d1 = central(j, 1e-3);
    const auto d2 = central(j, 5e-4);
    for (std::size_t i = 0; i <= m; ++i) {
      const double ref = (4.0 * d2[i] - d1[i]) / 3.0;
      const double fd = i == 0 ? d.objective_gradient[j] : d.constraint_jacobian[(i - 1) * n + j];
      worst = std::max(worst, std::abs(fd - ref));
      largest = std::max(largest, std::abs(ref));
    }
  }
  EXPECT_GT(largest, 0.1);  // the derivatives are of order one after scaling
  // The bicubic field's second derivative jumps on cell lines, so a difference across one is
  // only O(h) accurate: with h = 1e-3 and jumps of order one, 1e-3 of the largest entry bounds
  // the disagreement; away from cell lines the two agree to ~1e-8.
  EXPECT_LT(worst, 1e-3 * largest);
  EXPECT_EQ(d.evaluations, 2 * n + 1);  // no variable sits on a bound at this start
}

TEST_F(TrajectoryProblemTest, SurrogateRiskIsCloseToTheExactDlaRisk) {
  const TrajectoryProblem p(field, blob.scene(), test::BlobScene::detour(300.0, 2),
                            test::BlobScene::goal(), test::BlobScene::options(0.0));
  for (const Trajectory& t :
       {test::BlobScene::detour(300.0, 2), test::BlobScene::detour(100.0, 2)}) {
    const double exact = dla.evaluate(t, blob.scene()).fatalities_per_mission;
    const double surrogate = p.surrogate_risk_per_mission(t);
    // The surrogate ignores the footprint's ~80 m offset ahead of the vehicle and smooths by
    // 40 m; over a blob of sigma 250 m that moves the total by a few per cent, not tens.
    EXPECT_NEAR(surrogate, exact, 0.1 * exact);
  }
}

TEST_F(TrajectoryProblemTest, RefusesAnEmptyStartAndAStartOutsideTheBounds) {
  EXPECT_THROW(TrajectoryProblem(field, blob.scene(), Trajectory{}, test::BlobScene::goal()),
               InputError);
  TrajectoryProblemOptions o = test::BlobScene::options(0.0);
  o.limits.max_airspeed_mps = 15.0;  // the detour flies at 18 m/s
  try {
    TrajectoryProblem(field, blob.scene(), test::BlobScene::detour(), test::BlobScene::goal(), o);
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("start primitive 0 airspeed 18"), std::string::npos)
        << e.what();
  }
  o = test::BlobScene::options(-1.0);
  EXPECT_THROW(
      TrajectoryProblem(field, blob.scene(), test::BlobScene::detour(), test::BlobScene::goal(), o),
      InputError);
}

TEST_F(TrajectoryProblemTest, TakesAStartAirspeedWithinRoundingOfTheBandAsOnIt) {
  // Blending lattice primitives flown at the top of the band averages their airspeeds, which
  // can round a few ulps above it (the coastal town's route did).
  TrajectoryProblemOptions o = test::BlobScene::options(0.0);
  o.limits.max_airspeed_mps = 18.0 * (1.0 - 5e-10);  // the detour flies 18 m/s: 5e-10 above
  const TrajectoryProblem p(field, blob.scene(), test::BlobScene::detour(), test::BlobScene::goal(),
                            o);
  EXPECT_LE(p.to_trajectory(p.start_point()).primitives()[0].airspeed_mps,
            o.limits.max_airspeed_mps * (1.0 + 1e-15));  // clamped onto the bound
  o.limits.max_airspeed_mps = 18.0 * (1.0 - 1e-6);
  EXPECT_THROW(
      TrajectoryProblem(field, blob.scene(), test::BlobScene::detour(), test::BlobScene::goal(), o),
      InputError);
}

// Richardson-extrapolated central differences of (f, g) in every variable: (4 D(h/2) - D(h)) / 3
// with error O(h^4) where the functions are smooth. Entry [j][0] is df/dx_j, [j][1 + i] dg_i/dx_j.
std::vector<std::vector<double>> richardson(const TrajectoryProblem& p,
                                            const std::vector<double>& x, double h) {
  const std::size_t m = p.constraint_count();
  auto central = [&](std::size_t j, double step) {
    auto xp = x;
    auto xm = x;
    xp[j] += step;
    xm[j] -= step;
    const ProblemValues a = p.evaluate(xp);
    const ProblemValues b = p.evaluate(xm);
    std::vector<double> out(m + 1);
    out[0] = (a.objective - b.objective) / (2 * step);
    for (std::size_t i = 0; i < m; ++i)
      out[i + 1] = (a.constraints[i] - b.constraints[i]) / (2 * step);
    return out;
  };
  std::vector<std::vector<double>> out;
  for (std::size_t j = 0; j < x.size(); ++j) {
    const auto d1 = central(j, h);
    const auto d2 = central(j, 0.5 * h);
    std::vector<double> r(m + 1);
    for (std::size_t i = 0; i <= m; ++i)
      r[i] = (4.0 * d2[i] - d1[i]) / 3.0;
    out.push_back(r);
  }
  return out;
}

// A map whose risk field, clearance and terrain are smooth everywhere the track goes: a linear
// rate (Catmull-Rom reproduces it exactly, so the interpolant has no cell-line jumps), no
// smoothing, no blocked cells, a linear terrain, the track far from the border's corners.
// A linear rate field (curved = false) or a quadratic one, which the Catmull-Rom field
// reproduces in the interior, so its curvature is continuous across cell lines.
struct SmoothScene {
  explicit SmoothScene(const Vehicle& v, bool curved = false) : vehicle(v) {
    const GridGeometry g = test::make_geometry(100, 100, 20.0);  // north 0 .. -2000, east 0 .. 2000
    Grid<double> rate(g, 0.0);
    Grid<double> terrain(g, 0.0);
    for (std::size_t r = 0; r < g.rows; ++r) {
      for (std::size_t c = 0; c < g.cols; ++c) {
        const Vec2 at = g.cell_center({r, c});
        const double u = (at.x() + 2000.0) / 2000.0;
        const double w = at.y() / 2000.0;
        const double quadratic = curved ? 2.0 * u * u - 1.5 * u * w + 1.8 * w * w : 0.0;
        rate(r, c) = 1e-4 * (1.0 + 0.4 * u + 0.7 * w + quadratic);
        terrain(r, c) = 5.0 + 0.01 * at.y() - 0.004 * at.x();
      }
    }
    layers.population_ppm2 = Grid<double>(g, 1e-4);
    layers.terrain_height_m = terrain;
    RiskFieldOptions fo;
    fo.smoothing_sigma_m = 1e-6;  // a kernel of one cell whose neighbours weigh exp(-2e14) = 0
    field.emplace(rate, std::nullopt, fo);
  }
  Vehicle vehicle;
  Layers layers;
  std::optional<RiskField> field;
  RiskScene scene{layers, vehicle, Wind{}, FailureRates{1e-3, 0.0, 0.0, 0.0}, 0.0, 1};
};

// The detour of the blob scene with climbs and descents, a heading goal and a budget per hour,
// so that every kind of constraint row is present. Neighbours differ in duration by 1-2%: the
// acceleration limit takes the shorter one's duration, a kink where two are equal (there a
// central difference averages the two one-sided slopes).
Trajectory climbing_detour() {
  const Trajectory t = test::BlobScene::detour(300.0, 2);
  std::vector<Primitive> ps = t.primitives();
  for (std::size_t k = 0; k < ps.size(); ++k) {
    ps[k].climb_rate_mps = k % 2 == 0 ? 0.3 : -0.2;
    ps[k].duration_s *= 1.0 + 0.01 * static_cast<double>(k % 3);
  }
  return Trajectory(t.start(), ps);
}

TrajectoryProblemOptions every_row_options() {
  TrajectoryProblemOptions o = test::BlobScene::options(3e-8);
  o.terrain_clearance_m = 10.0;
  // Limits above the smooth scene's terrain (5-33 m) the band [60, 120] m does not keep over
  // the whole map: floor rows of the higher of 40 m and the clearance, and ceiling rows.
  o.min_agl_m = 40.0;
  o.max_agl_m = 100.0;
  o.risk_budget_per_h = 1e-3;
  return o;
}

TrajectoryGoal heading_goal(const Trajectory& t) {
  TrajectoryGoal g = test::BlobScene::goal();
  g.position_ned_m = t.end().position_ned_m;
  g.heading_rad = t.end().heading_rad + 0.1;
  g.heading_tolerance_rad = 0.5;
  return g;
}

TEST(TrajectoryProblem, KeepsTheAltitudeLimitsAboveTheTerrainUnderEverySample) {
  SmoothScene smooth(test::talon());  // terrain 5 + 0.01 east - 0.004 north [m]: 5-33 m
  const Trajectory start = climbing_detour();
  TrajectoryProblemOptions options = every_row_options();
  // Without the limits the start's samples are fine; with a ceiling 50 m above the terrain
  // (under the detour's altitudes) and with a floor above them, the exact check names them.
  options.min_agl_m = 0.0;
  options.max_agl_m = 1000.0;
  const TrajectoryProblem free(*smooth.field, smooth.scene, start, heading_goal(start), options);
  for (const std::string& v : free.violations(start))
    EXPECT_EQ(v.find("altitude_limits"), std::string::npos) << v;
  double lowest = 1e9, highest = -1e9;
  for (const State& s : start.sample_by_distance(5.0)) {
    const double agl = s.altitude_m() - smooth.layers.terrain_at(s.position_ne()).value();
    lowest = std::min(lowest, agl);
    highest = std::max(highest, agl);
  }
  options.max_agl_m = highest - 1.0;
  const TrajectoryProblem low_ceiling(*smooth.field, smooth.scene, start, heading_goal(start),
                                      options);
  bool named = false;
  for (const std::string& v : low_ceiling.violations(start))
    named = named || v.find("altitude_limits") != std::string::npos;
  EXPECT_TRUE(named);
  // The NLP's rows see it too: the smallest ceiling row is negative at the start.
  const ProblemValues values = low_ceiling.evaluate(low_ceiling.start_point());
  double worst = 1e9;
  for (std::size_t i = 0; i < values.constraints.size(); ++i) {
    if (low_ceiling.constraint_name(i).find("below max_agl_m") != std::string::npos)
      worst = std::min(worst, values.constraints[i]);
  }
  EXPECT_LT(worst, 0.0);
  options.max_agl_m = 1000.0;
  options.min_agl_m = lowest + 1.0;
  const TrajectoryProblem high_floor(*smooth.field, smooth.scene, start, heading_goal(start),
                                     options);
  named = false;
  for (const std::string& v : high_floor.violations(start))
    named = named || v.find("altitude_limits") != std::string::npos;
  EXPECT_TRUE(named);
  options.min_agl_m = 50.0;
  options.max_agl_m = 40.0;
  EXPECT_THROW(TrajectoryProblem(*smooth.field, smooth.scene, start, heading_goal(start), options),
               InputError);
}

TEST(TrajectoryProblemExactDerivatives, AgreeWithCentralDifferencesOnASmoothScene) {
  // Fixed wing and rotorcraft with the smooth-minimum clearance rows, and the fixed wing with
  // one row per sample.
  const std::vector<std::pair<Vehicle, bool>> cases = {
      {test::talon(), true}, {test::phantom(), true}, {test::talon(), false}};
  for (const auto& [vehicle, smooth_min] : cases) {
    SmoothScene smooth(vehicle);
    const Trajectory start = climbing_detour();
    TrajectoryProblemOptions options = every_row_options();
    options.smooth_min_clearance = smooth_min;
    const TrajectoryProblem p(*smooth.field, smooth.scene, start, heading_goal(start), options);
    const auto x = p.start_point();
    const ProblemDerivatives d = p.exact_derivatives(x);
    EXPECT_EQ(d.evaluations, 1u);
    const std::size_t n = p.variable_count();
    const std::size_t m = p.constraint_count();
    // Every kind of row is there, the limits above the terrain included.
    std::size_t ceiling_rows = 0;
    for (std::size_t i = 0; i < m; ++i)
      ceiling_rows += p.constraint_name(i).find("below max_agl_m") != std::string::npos;
    EXPECT_GE(ceiling_rows, start.size()) << vehicle.name;
    ASSERT_EQ(d.objective_gradient.size(), n);
    ASSERT_EQ(d.constraint_jacobian.size(), m * n);
    // h = 1e-3 scaled: the Richardson reference's truncation error is O(h^4) ~ 1e-12 times the
    // fifth derivatives (of order one in scaled units), its rounding eps |g| / h ~ 1e-13.
    const auto ref = richardson(p, x, 1e-3);
    double largest = 0.0;
    for (std::size_t j = 0; j < n; ++j) {
      for (std::size_t i = 0; i <= m; ++i) {
        const double exact =
            i == 0 ? d.objective_gradient[j] : d.constraint_jacobian[(i - 1) * n + j];
        largest = std::max(largest, std::abs(ref[j][i]));
        // Relative 1e-5 (the bound) plus an absolute 1e-9 for entries that are zero
        // but whose reference carries rounding (~1e-13, see above).
        EXPECT_NEAR(exact, ref[j][i], 1e-5 * std::abs(ref[j][i]) + 1e-9)
            << vehicle.name << ": d "
            << (i == 0 ? std::string("objective") : p.constraint_name(i - 1)) << " / dx_" << j;
      }
    }
    EXPECT_GT(largest, 0.1);  // the derivatives are of order one after scaling
  }
}

TEST_F(TrajectoryProblemTest, ExactDerivativesGiveTheValuesOfEvaluateBitForBit) {
  const Trajectory start = climbing_detour();
  const TrajectoryProblem p(field, blob.scene(), start, heading_goal(start), every_row_options());
  auto x = p.start_point();
  x[5] *= 1.01;  // off the start, where nothing is at a round value
  const ProblemValues v = p.evaluate(x);
  const ProblemDerivatives d = p.exact_derivatives(x);
  EXPECT_EQ(d.values.objective, v.objective);
  ASSERT_EQ(d.values.constraints.size(), v.constraints.size());
  for (std::size_t i = 0; i < v.constraints.size(); ++i)
    EXPECT_EQ(d.values.constraints[i], v.constraints[i]) << p.constraint_name(i);
}

TEST_F(TrajectoryProblemTest, ExactDerivativesAgreeWithCentralDifferencesOnTheDlaField) {
  // The DLA field with its footprint offset, speed and altitude scaling, smoothing and the
  // no-fly box's distance field, which are bicubic between cell centres.
  const Trajectory start = climbing_detour();
  const TrajectoryProblem p(field, blob.scene(), start, heading_goal(start), every_row_options());
  const auto x = p.start_point();
  const ProblemDerivatives d = p.exact_derivatives(x);
  const std::size_t n = p.variable_count();
  const std::size_t m = p.constraint_count();
  const auto ref = richardson(p, x, 1e-4);
  double largest = 0.0;
  double worst = 0.0;
  for (std::size_t j = 0; j < n; ++j) {
    for (std::size_t i = 0; i <= m; ++i) {
      const double exact =
          i == 0 ? d.objective_gradient[j] : d.constraint_jacobian[(i - 1) * n + j];
      largest = std::max(largest, std::abs(ref[j][i]));
      worst = std::max(worst, std::abs(exact - ref[j][i]));
    }
  }
  EXPECT_GT(largest, 0.1);
  // The bicubic's second derivative jumps on cell lines, so a central difference whose
  // interval straddles one is only O(h) accurate there: with h = 1e-4 scaled (~1e-4 m of
  // track), jumps of order one per cell squared and cells of 20 m that error is ~1e-7 of an
  // order-one entry, within the 1e-5 relative to the largest entry.
  EXPECT_LT(worst, 1e-5 * largest);
}

TEST_F(TrajectoryProblemTest, SmoothMinimumClearanceRowsNeverExceedTheirClosestSample) {
  const Trajectory start = climbing_detour();
  TrajectoryProblemOptions per_sample = every_row_options();
  per_sample.smooth_min_clearance = false;
  const TrajectoryProblem a(field, blob.scene(), start, heading_goal(start), per_sample);
  const TrajectoryProblem b(field, blob.scene(), start, heading_goal(start), every_row_options());
  const auto x = a.start_point();
  const ProblemValues va = a.evaluate(x);
  const ProblemValues vb = b.evaluate(x);
  EXPECT_EQ(va.objective, vb.objective);
  EXPECT_LT(b.constraint_count(), a.constraint_count());
  // For each primitive and kind, the smooth minimum lies in [min - 0.05 log(n), min] of the
  // per-sample rows (in cells; 0.05 cell is its smoothing length).
  std::size_t checked = 0;
  for (std::size_t i = 0; i < b.constraint_count(); ++i) {
    const std::string& name = b.constraint_name(i);
    const auto open = name.find(" (smooth minimum of ");
    if (open == std::string::npos)
      continue;
    const std::string prefix = name.substr(0, open) + " at ";
    double smallest = std::numeric_limits<double>::infinity();
    std::size_t samples = 0;
    for (std::size_t j = 0; j < a.constraint_count(); ++j) {
      if (a.constraint_name(j).rfind(prefix, 0) == 0) {
        smallest = std::min(smallest, va.constraints[j]);
        ++samples;
      }
    }
    ASSERT_GT(samples, 1u) << name;
    EXPECT_LE(vb.constraints[i], smallest) << name;
    EXPECT_GE(vb.constraints[i], smallest - 0.05 * std::log(static_cast<double>(samples)) - 1e-12)
        << name;  // 1e-12: rounding of the log-sum-exp
    ++checked;
  }
  EXPECT_EQ(checked, 2 * start.size());  // clearance and footprint rows (no terrain layer)
}

// one_row_per_band: each two-sided limit becomes one row equal to the smaller of its two
// sides, every other row is unchanged, and the objective is the same; at points on both sides
// of the limits (the start, and steps towards the bounds that break some of them).
TEST_F(TrajectoryProblemTest, OneRowPerBandIsTheSmallerOfItsTwoSides) {
  const Trajectory start = climbing_detour();
  TrajectoryProblemOptions banded = every_row_options();
  banded.one_row_per_band = true;
  const TrajectoryProblem a(field, blob.scene(), start, heading_goal(start), every_row_options());
  const TrajectoryProblem b(field, blob.scene(), start, heading_goal(start), banded);
  ASSERT_EQ(blob.scene().vehicle.type, VehicleType::fixed_wing);
  // Climb/sink, altitude, bank, roll per primitive; acceleration after the first.
  EXPECT_EQ(a.constraint_count() - b.constraint_count(), 5 * start.size() - 1);
  const std::vector<std::pair<std::string, std::pair<std::string, std::string>>> bands = {
      {"airspeed above climb and sink rate",
       {"airspeed above climb rate", "airspeed above sink rate"}},
      {"end within the altitude band", {"end above min altitude", "end below max altitude"}},
      {"bank (right and left)", {"bank (right)", "bank (left)"}},
      {"roll rate (right and left)", {"roll rate (right)", "roll rate (left)"}},
      {"acceleration and deceleration", {"acceleration", "deceleration"}}};
  const auto row_of = [](const TrajectoryProblem& p, const std::string& name) {
    for (std::size_t i = 0; i < p.constraint_count(); ++i)
      if (p.constraint_name(i) == name)
        return i;
    ADD_FAILURE() << "no row " << name;
    return std::size_t{0};
  };
  std::vector<double> x = a.start_point();
  std::size_t broken = 0;
  for (double towards_bound : {0.0, 0.5, 0.9}) {
    for (std::size_t j = 0; j < x.size(); ++j) {
      const double bound = j % 3 == 0 ? a.lower_bounds()[j] : a.upper_bounds()[j];
      x[j] += towards_bound * (bound - x[j]);
    }
    const ProblemValues va = a.evaluate(x);
    const ProblemValues vb = b.evaluate(x);
    EXPECT_EQ(va.objective, vb.objective);
    std::size_t banded_rows = 0;
    for (std::size_t i = 0; i < b.constraint_count(); ++i) {
      const std::string& name = b.constraint_name(i);
      std::optional<double> expected;
      for (const auto& [both, sides] : bands) {
        const auto at = name.find(both);
        if (at == std::string::npos || at + both.size() != name.size())
          continue;
        const std::string prefix = name.substr(0, at);
        expected = std::min(va.constraints[row_of(a, prefix + sides.first)],
                            va.constraints[row_of(a, prefix + sides.second)]);
        ++banded_rows;
      }
      if (!expected)
        expected = va.constraints[row_of(a, name)];
      EXPECT_EQ(vb.constraints[i], *expected) << name << " at step " << towards_bound;
      broken += vb.constraints[i] < 0.0 ? 1 : 0;
    }
    EXPECT_EQ(banded_rows, 5 * start.size() - 1);
  }
  EXPECT_GT(broken, 0u);  // the steps reached the infeasible side of some limit
}

TEST(SparseTrajectoryProblem, StartsOnTheSingleShootingStartWithContinuityHolding) {
  SmoothScene smooth(test::talon());
  const Trajectory start = climbing_detour();
  const TrajectoryProblem p(*smooth.field, smooth.scene, start, heading_goal(start),
                            every_row_options());
  const SparseTrajectoryProblem s(p);
  ASSERT_EQ(s.variable_count(), p.variable_count() + 4 * (start.size() - 1));
  ASSERT_EQ(s.constraint_count(), p.constraint_count() + s.equality_count());
  const auto x = s.start_point();
  EXPECT_EQ(s.primitive_variables(x), p.start_point());
  const ProblemValues sv = s.evaluate(x);
  const ProblemValues pv = p.evaluate(p.start_point());
  // The states carry the single-shooting positions; only the unwrapped heading rounds
  // differently (a few ulps of a few radians, moving positions by ~1e-12 m).
  EXPECT_NEAR(sv.objective, pv.objective, 1e-12);
  for (std::size_t i = 0; i < p.constraint_count(); ++i)
    EXPECT_NEAR(sv.constraints[i], pv.constraints[i], 1e-9) << p.constraint_name(i);
  for (std::size_t i = p.constraint_count(); i < s.constraint_count(); ++i)
    EXPECT_NEAR(sv.constraints[i], 0.0, 1e-9) << "continuity row " << i;
  EXPECT_THROW(s.evaluate(p.start_point()), InputError);  // the primitive variables alone
}

TEST(SparseTrajectoryProblem, SparseDerivativesAgreeWithCentralDifferencesAndCoverEveryEntry) {
  const std::vector<std::pair<Vehicle, bool>> cases = {{test::talon(), true},
                                                       {test::phantom(), false}};
  for (const auto& [vehicle, smooth_min] : cases) {
    SmoothScene smooth(vehicle);
    const Trajectory start = climbing_detour();
    TrajectoryProblemOptions options = every_row_options();
    options.smooth_min_clearance = smooth_min;
    const TrajectoryProblem p(*smooth.field, smooth.scene, start, heading_goal(start), options);
    const SparseTrajectoryProblem s(p);
    auto x = s.start_point();
    for (std::size_t j = p.variable_count(); j < x.size(); ++j)
      x[j] += 0.01 * std::sin(static_cast<double>(j));  // off continuity: the rows are nonzero
    const SparseDerivatives d = s.derivatives(x);
    const ProblemValues v = s.evaluate(x);
    EXPECT_EQ(d.values.objective, v.objective);
    EXPECT_EQ(d.values.constraints, v.constraints);
    const std::size_t n = s.variable_count();
    const std::size_t m = s.constraint_count();
    ASSERT_EQ(d.jacobian_values.size(), s.jacobian_rows().size());
    // Sparse: a row depends on at most 12 local directions, the budget row on 8 per primitive.
    EXPECT_LE(d.jacobian_values.size(), 12 * m + 8 * start.size());
    std::vector<double> dense(m * n, 0.0);
    for (std::size_t e = 0; e < d.jacobian_values.size(); ++e)
      dense[s.jacobian_rows()[e] * n + s.jacobian_cols()[e]] += d.jacobian_values[e];
    // Richardson central differences with h = 1e-3 as in the single-shooting test above; an
    // entry missing from the structure shows up as a nonzero reference against a zero.
    const double h = 1e-3;
    for (std::size_t j = 0; j < n; ++j) {
      auto at = [&](double step) {
        auto y = x;
        y[j] += step;
        return s.evaluate(y);
      };
      const ProblemValues a1 = at(h), b1 = at(-h), a2 = at(0.5 * h), b2 = at(-0.5 * h);
      auto ref = [&](double fa1, double fb1, double fa2, double fb2) {
        return (4.0 * (fa2 - fb2) / h - (fa1 - fb1) / (2 * h)) / 3.0;
      };
      const double df = ref(a1.objective, b1.objective, a2.objective, b2.objective);
      EXPECT_NEAR(d.objective_gradient[j], df, 1e-5 * std::abs(df) + 1e-9) << "df/dx_" << j;
      for (std::size_t i = 0; i < m; ++i) {
        const double r =
            ref(a1.constraints[i], b1.constraints[i], a2.constraints[i], b2.constraints[i]);
        EXPECT_NEAR(dense[i * n + j], r, 1e-5 * std::abs(r) + 1e-9)
            << vehicle.name << ": row " << i << " / x_" << j;
      }
    }
  }
}

TEST(SparseTrajectoryProblem, LagrangianHessianAgreesWithDifferencesOfTheExactGradient) {
  // Vehicle, smooth-minimum clearance rows, curved field (whose second derivatives the Hessian
  // must carry; the linear one has none).
  const std::vector<std::tuple<Vehicle, bool, bool>> cases = {
      {test::talon(), true, false}, {test::phantom(), false, false}, {test::talon(), true, true}};
  for (const auto& [vehicle, smooth_min, curved] : cases) {
    SmoothScene smooth(vehicle, curved);
    const Trajectory start = climbing_detour();
    TrajectoryProblemOptions options = every_row_options();
    options.smooth_min_clearance = smooth_min;
    const TrajectoryProblem p(*smooth.field, smooth.scene, start, heading_goal(start), options);
    const SparseTrajectoryProblem s(p);
    auto x = s.start_point();
    for (std::size_t j = p.variable_count(); j < x.size(); ++j)
      x[j] += 0.01 * std::sin(static_cast<double>(j));
    const std::size_t n = s.variable_count();
    const std::size_t m = s.constraint_count();
    std::vector<double> lambda(m);
    for (std::size_t i = 0; i < m; ++i)
      lambda[i] = 0.3 + std::sin(static_cast<double>(i));  // every row weighs in, both signs
    const double sigma = 1.7;
    const std::vector<double> h = s.hessian(x, sigma, lambda);
    ASSERT_EQ(h.size(), s.hessian_rows().size());
    std::vector<double> dense(n * n, 0.0);
    for (std::size_t e = 0; e < h.size(); ++e) {
      ASSERT_GE(s.hessian_rows()[e], s.hessian_cols()[e]);  // lower triangle
      dense[s.hessian_rows()[e] * n + s.hessian_cols()[e]] += h[e];
      if (s.hessian_rows()[e] != s.hessian_cols()[e])
        dense[s.hessian_cols()[e] * n + s.hessian_rows()[e]] += h[e];
    }
    // The gradient of the Lagrangian sigma f + lambda . g from the exact first derivatives.
    auto gradient = [&](const std::vector<double>& y) {
      const SparseDerivatives d = s.derivatives(y);
      std::vector<double> out(n);
      for (std::size_t j = 0; j < n; ++j)
        out[j] = sigma * d.objective_gradient[j];
      for (std::size_t e = 0; e < d.jacobian_values.size(); ++e)
        out[s.jacobian_cols()[e]] += lambda[s.jacobian_rows()[e]] * d.jacobian_values[e];
      return out;
    };
    // Richardson central differences of the exact gradient, h = 1e-3 scaled: truncation
    // O(h^4) times fourth derivatives of order one, rounding eps |grad| / h ~ 1e-12. An entry
    // missing from the structure shows as a nonzero reference against a zero.
    const double step = 1e-3;
    for (std::size_t j = 0; j < n; ++j) {
      auto at = [&](double dx) {
        auto y = x;
        y[j] += dx;
        return gradient(y);
      };
      const auto a1 = at(step), b1 = at(-step), a2 = at(0.5 * step), b2 = at(-0.5 * step);
      for (std::size_t i = 0; i < n; ++i) {
        const double ref = (4.0 * (a2[i] - b2[i]) / step - (a1[i] - b1[i]) / (2 * step)) / 3.0;
        EXPECT_NEAR(dense[i * n + j], ref, 1e-5 * std::abs(ref) + 1e-8)
            << vehicle.name << ": d2L / dx_" << i << " dx_" << j;
      }
    }
  }
}

}  // namespace
}  // namespace riskplan
