// Tolerances of 1e-6 and below (relative, or in m and m^2 for values of order 1-1000) are the
// floating-point rounding of constructions that are exact; every other tolerance says why where
// it is used.
#include "riskplan/risk/evaluators/dla_corridor.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "corridor_test_support.hpp"
#include "riskplan/core/error.hpp"
#include "riskplan/risk/harm/fatality.hpp"

namespace riskplan {
namespace {

using test::corridor_scene;
using test::corridor_test_vehicle;
using test::rotated;
using test::translated;

constexpr double kRoot7 = 2.6457513110645907;

// Scene 60 x 60 cells of 10 m, north edge 0, west edge 0: north in [-600, 0], east in [0, 600];
// the test trajectories and their corridors stay inside from here.
const Vec2 kStart(-560.0, 100.0);

DescentResult parabolic_fall(double h, double v, double hdot = 0.0) {
  return ParabolicDescent({3.75}).descend({h, v, -hdot, 0.0});
}

double total(const RiskEvaluator& e, const Trajectory& t, const Layers& layers,
             double rate = 0.01) {
  const Vehicle v = corridor_test_vehicle();
  return e.evaluate(t, corridor_scene(layers, v, rate)).fatalities_per_mission;
}

TEST(DlaFootprint, PlacesTheSkidLengthBeyondTheImpactPoint) {
  const DescentResult fall = parabolic_fall(50.0, 20.0);
  const PersonSize person{0.3, 1.8};
  const DlaFootprint f = dla_footprint(fall, 1.718, person);
  const double d = 1.8 / std::tan(fall.impact_angle_rad);
  const double ls = kRoot7 * (0.3 + 0.5 * 1.718);
  EXPECT_NEAR(f.final_segment_m, d, 1e-12);
  EXPECT_NEAR(f.length_m, kRoot7 * (1.718 + 0.6 + d), 1e-12);
  EXPECT_NEAR(f.width_m, kRoot7 * (1.718 + 0.6), 1e-12);
  EXPECT_NEAR(f.area_m2, f.length_m * f.width_m, 1e-12);
  EXPECT_NEAR(f.half_width_m, ls, 1e-12);
  // 000 eq 8: the rear edge L_r = d + L_s behind the impact point, the front L_b = (sqrt7 - 1) d
  // + L_s beyond it.
  EXPECT_NEAR(fall.distance_m - f.along_lo_m, d + ls, 1e-12);
  EXPECT_NEAR(f.along_hi_m - fall.distance_m, (kRoot7 - 1.0) * d + ls, 1e-12);
  // A failure on the ground has no finite DLA.
  EXPECT_THROW(dla_footprint(parabolic_fall(0.0, 20.0), 1.718, person), InputError);
}

TEST(DlaExposure, StraightExposureFallsWithSpeedAndDivergesTowardsHover) {
  // 000 Fig. 9b: t_e = l / V0 against V0 for several h_hat = h0 / h_p.
  const PersonSize person{0.3, 1.8};
  for (double h_hat : {5.0, 30.0, 100.0}) {
    double previous = INFINITY;
    for (double v = 1e-3; v <= 80.0; v *= 1.25) {
      const DlaFootprint f = dla_footprint(parabolic_fall(h_hat * 1.8, v), 1.718, person);
      const double te = dla_straight_exposure_s(f, v);
      EXPECT_LT(te, previous) << "h_hat " << h_hat << ", V0 " << v;
      previous = te;
    }
    // As V0 -> 0 the DLA shrinks to its skid disc, so t_e V0 -> sqrt7 (b + 2 r_p) > 0 and t_e
    // grows like 1 / V0 without bound. At V0 = 1e-4 m/s the final segment d = h_p V0 /
    // sqrt(2 g h0) is below 1e-4 m, hence the tolerance.
    const double v = 1e-4;
    const DlaFootprint f = dla_footprint(parabolic_fall(h_hat * 1.8, v), 1.718, person);
    EXPECT_NEAR(dla_straight_exposure_s(f, v) * v, kRoot7 * (1.718 + 0.6), 1e-4);
    EXPECT_GT(dla_straight_exposure_s(f, v), 5e4);
  }
  EXPECT_THROW(dla_straight_exposure_s(dla_footprint(parabolic_fall(50, 20), 1.7, person), 0.0),
               InputError);
}

TEST(DlaExposure, TurnAverageApproachesTheStraightValueForWideTurns) {
  const PersonSize person{0.3, 1.8};
  const DlaFootprint f = dla_footprint(parabolic_fall(40.0, 20.0), 1.718, person);
  const double straight = dla_straight_exposure_s(f, 20.0);
  // The DLA lies D ahead of the vehicle, which widens the ring by about l D / (R W) relative
  // (0.4% at R = 20 km): at R = 2000 km the annulus is the straight band to 1e-4.
  const double far = dla_turn_exposure_s(f, 20.0, 1e-5);
  EXPECT_NEAR(far, straight, 1e-4 * straight);
  // ... and the difference falls like 1 / R (a hundredfold from 20 km to 2000 km, allow 50).
  const double near = dla_turn_exposure_s(f, 20.0, 1e-3);
  EXPECT_GT(std::abs(near - straight), 50.0 * std::abs(far - straight));
  // Tighter turns spread the DLA over a wider ring, so the average time is shorter.
  EXPECT_LT(dla_turn_exposure_s(f, 20.0, 0.6), straight);
}

TEST(DlaCorridorEvaluator, UniformDensityGivesTheAnalyticValue) {
  // p_F A_l rho (flight time / mission time) per flight hour; here all the flight is over the
  // uniform map, and A_l is constant in level flight.
  const double rho = 3e-3, rate = 0.02;
  const Layers layers = test::uniform_layers(60, 60, 10.0, rho);
  const Vehicle v = corridor_test_vehicle();
  const Trajectory t = test::level_test_trajectory(kStart, 0.0);
  const RiskResult r = DlaCorridorEvaluator().evaluate(t, corridor_scene(layers, v, rate));
  const double area = dla_footprint(parabolic_fall(50.0, 20.0), 1.718, {}).area_m2;
  const double expected = rate * area * rho * t.duration_s() / 3600.0;
  EXPECT_LT(r.lost_mass, 1e-12);  // inside the map, up to the rounding of the cell areas
  // Straight bands and turning sectors both conserve sum A_c t_e = A_l dt by construction, so
  // only rounding separates them from the analytic value.
  EXPECT_NEAR(r.fatalities_per_mission, expected, 1e-9 * expected);
  EXPECT_NEAR(r.fatalities_per_flight_hour, rate * area * rho, 1e-9 * rate * area * rho);
  ASSERT_EQ(r.primitives.size(), t.size());
  for (std::size_t k = 0; k < t.size(); ++k) {
    const double dt = t.primitives()[k].duration_s;
    EXPECT_NEAR(r.primitives[k].fatalities_per_mission, rate * area * rho * dt / 3600.0,
                1e-9 * expected);
    EXPECT_NEAR(r.primitives[k].fatalities_per_flight_hour, rate * area * rho, 1e-9 * expected);
  }
  EXPECT_EQ(r.method, "dla");
  EXPECT_NEAR(r.events_per_flight_hour.at("ballistic"), r.fatalities_per_flight_hour, 1e-15);
  std::cout << "  " << r.report << "\n";
}

TEST(DlaCorridorEvaluator, ClimbsMatchTheTimeIntegralOfTheLethalArea) {
  // Over uniform density the exact answer is p_F rho integral A_l(h(t)) dt; the pieces take
  // A_l at their midpoints.
  const double rho = 2e-3, rate = 0.01;
  const Layers layers = test::uniform_layers(60, 60, 10.0, rho);
  const Vehicle v = corridor_test_vehicle();
  const Trajectory t = test::climbing_test_trajectory(kStart, 0.3);
  const RiskResult r = DlaCorridorEvaluator().evaluate(t, corridor_scene(layers, v, rate));
  double integral = 0.0;
  const int steps = 20000;
  for (int i = 0; i < steps; ++i) {
    const State s = t.state_at((i + 0.5) * t.duration_s() / steps);
    const Primitive& p = t.primitives()[s.primitive_index];
    const DescentResult fall =
        parabolic_fall(s.altitude_m(), p.ground_speed_mps(), p.climb_rate_mps);
    integral += dla_footprint(fall, 1.718, {}).area_m2 * t.duration_s() / steps;
  }
  const double expected = rate / 3600.0 * rho * integral;
  ASSERT_LT(r.lost_mass, 1e-12);  // inside the map, up to the rounding of the cell areas
  // Midpoint rule on 5 m pieces of a smooth A_l(h): error far below 0.1%.
  EXPECT_NEAR(r.fatalities_per_mission, expected, 1e-4 * expected);
}

TEST(DlaCorridorEvaluator, ClimbPiecesAreFineEnoughForOneTenthOfAPercent) {
  const Layers layers = test::random_layers(60, 60, 10.0, 2e-3, 11);
  const Trajectory t = test::climbing_test_trajectory(kStart, 0.3);
  CorridorOptions fine;
  fine.piece_length_m = 0.5;
  const double coarse_total = total(DlaCorridorEvaluator(), t, layers);
  const double fine_total = total(DlaCorridorEvaluator(fine), t, layers);
  const double change = std::abs(coarse_total - fine_total) / fine_total;
  std::cout << "  climb pieces 5 m vs 0.5 m: relative change " << change << "\n";
  EXPECT_LT(change, 1e-3);  // issue 4: the total changes by less than 0.1%
  // One piece per primitive is not fine enough, which is why the pieces exist.
  CorridorOptions one;
  one.piece_length_m = 1e6;
  const double single = total(DlaCorridorEvaluator(one), t, layers);
  EXPECT_GT(std::abs(single - fine_total) / fine_total, change);
}

TEST(DlaCorridorEvaluator, TranslatingOrRotatingTheSceneLeavesTotalsUnchanged) {
  const Layers layers = test::random_layers(60, 60, 10.0, 2e-3, 5);
  const DlaCorridorEvaluator e;
  for (const Trajectory& t :
       {test::level_test_trajectory(kStart, 0.0), test::climbing_test_trajectory(kStart, 0.3)}) {
    const double base = total(e, t, layers);
    ASSERT_GT(base, 0.0);
    const Vec2 shift(1234.5, -987.25);
    // Rounding of the shifted coordinates only (1e-12 of a few km).
    EXPECT_NEAR(total(e, translated(t, shift), translated(layers, shift)), base, 1e-9 * base);
    Layers l = layers;
    Trajectory tr = t;
    for (int quarter = 1; quarter <= 3; ++quarter) {
      l = rotated(l);
      tr = rotated(tr);
      EXPECT_NEAR(total(e, tr, l), base, 1e-9 * base) << quarter << " quarter turns";
    }
  }
}

TEST(DlaCorridorEvaluator, ScalesLinearlyWithFailureRateAndDensity) {
  Layers layers = test::random_layers(60, 60, 10.0, 2e-3, 9);
  const Trajectory t = test::level_test_trajectory(kStart, 0.0);
  const DlaCorridorEvaluator e;
  const double base = total(e, t, layers, 0.01);
  EXPECT_NEAR(total(e, t, layers, 0.03), 3.0 * base, 1e-12 * base);
  for (double& x : layers.population_ppm2.values())
    x *= 2.5;
  EXPECT_NEAR(total(e, t, layers, 0.01), 2.5 * base, 1e-12 * base);
  for (double& x : layers.population_ppm2.values())
    x = 0.0;
  EXPECT_EQ(total(e, t, layers, 0.01), 0.0);
  EXPECT_EQ(total(e, t, test::random_layers(60, 60, 10.0, 2e-3, 9), 0.0), 0.0);
}

TEST(DlaCorridorEvaluator, CellContributionsAddUpToThePrimitives) {
  const Layers layers = test::random_layers(60, 60, 10.0, 2e-3, 3);
  const Vehicle v = corridor_test_vehicle();
  const RiskResult r = DlaCorridorEvaluator().evaluate(test::level_test_trajectory(kStart, 0.0),
                                                       corridor_scene(layers, v));
  for (const PrimitiveRisk& p : r.primitives) {
    double sum = 0.0;
    for (const CellContribution& c : p.cells)
      sum += c.fatalities_per_mission;
    EXPECT_FALSE(p.cells.empty());
    EXPECT_NEAR(sum, p.fatalities_per_mission, 1e-12 * p.fatalities_per_mission);
  }
  CorridorOptions no_cells;
  no_cells.keep_cells = false;
  const RiskResult bare = DlaCorridorEvaluator(no_cells).evaluate(
      test::level_test_trajectory(kStart, 0.0), corridor_scene(layers, v));
  EXPECT_TRUE(bare.primitives[0].cells.empty());
  EXPECT_DOUBLE_EQ(bare.fatalities_per_mission, r.fatalities_per_mission);
}

TEST(DlaCorridorEvaluator, TurningCorridorSpansTheRadiiOfEq8) {
  const Layers layers = test::uniform_layers(60, 60, 10.0, 1e-3);
  const Vehicle v = corridor_test_vehicle();
  // Level right turn at 20 m/s, 0.15 rad/s: R = 133.3 m; the DLA lies ahead of the vehicle.
  const Trajectory t({Vec3(-480.0, 120.0, -50.0), 0.0}, {{20.0, 0.0, 0.15, 8.0}});
  const CorridorEvaluation ev =
      DlaCorridorEvaluator().evaluate_with_corridors(t, corridor_scene(layers, v));
  const DescentResult fall = parabolic_fall(50.0, 20.0);
  const DlaFootprint f = dla_footprint(fall, 1.718, {});
  const double radius = 20.0 / 0.15;
  const AnnulusRadii eq8 =
      eq8_radii(radius, fall.distance_m, f.final_segment_m, f.half_width_m, 7.0);
  const Vec2 center(-480.0, 120.0 + radius);
  ASSERT_FALSE(ev.pieces.empty());
  for (const CorridorPiece& p : ev.pieces) {
    for (const Vec2& q : p.polygon) {
      const double r = (q - center).norm();
      EXPECT_TRUE(std::abs(r - eq8.inner_m) < 1e-9 || std::abs(r - eq8.outer_m) < 1e-9) << r;
    }
  }
  // The sector starts where the DLA's centre is at the start of the turn.
  const Vec2 first_inner = ev.pieces.front().polygon[0];
  const double phi = std::atan2(first_inner.y() - center.y(), first_inner.x() - center.x());
  const double expected_phi =
      std::atan2(-radius, f.center_along_m());  // DLA centre at (centre_along, 0) from the start
  EXPECT_NEAR(phi, expected_phi, 1e-12);
}

TEST(DlaCorridorEvaluator, HoverUsesTheDlaItselfForThePrimitivesDuration) {
  Vehicle v = corridor_test_vehicle();
  v.type = VehicleType::rotorcraft;
  v.rotorcraft = {0.2, 4, 1.15, 0.05, 15.0};
  v.descent.characteristic_radius_m = 0.4;
  const double rho = 4e-3, rate = 0.01;
  const Layers layers = test::uniform_layers(60, 60, 10.0, rho);
  const Trajectory t({Vec3(-300.0, 300.0, -30.0), 1.0},
                     {{0.0, 0.0, 0.0, 20.0}, {3.0, 3.0, 0.0, 10.0}, {0.0, 0.0, 0.1, 15.0}});
  const CorridorEvaluation ev =
      DlaCorridorEvaluator().evaluate_with_corridors(t, corridor_scene(layers, v, rate));
  // A vertical fall: d = 0, so A_l = 7 (b + 2 r_p)^2 with b = 0.8 m, for every primitive.
  const double area = 7.0 * (0.8 + 0.6) * (0.8 + 0.6);
  EXPECT_NEAR(ev.result.fatalities_per_mission, rate / 3600.0 * area * rho * 45.0,
              1e-9 * ev.result.fatalities_per_mission);
  ASSERT_EQ(ev.pieces.size(), 3u);
  EXPECT_NEAR(polygon_area_m2(ev.pieces[0].polygon), area, 1e-9);
}

TEST(DlaCorridorEvaluator, FailureRateSourceSelectsP_F) {
  const Layers layers = test::random_layers(60, 60, 10.0, 2e-3, 4);
  const Vehicle v = corridor_test_vehicle();
  const Trajectory t = test::level_test_trajectory(kStart, 0.0);
  RiskScene scene = corridor_scene(layers, v, 0.005);
  scene.failure_rates.glide_per_h = 0.005;
  scene.failure_rates.parachute_per_h = 0.01;
  scene.failure_rates.flyaway_per_h = 0.004;
  const double ballistic = DlaCorridorEvaluator().evaluate(t, scene).fatalities_per_mission;
  CorridorOptions all;
  all.failure_rate = FailureRateSource::total;
  const RiskResult r = DlaCorridorEvaluator(all).evaluate(t, scene);
  EXPECT_NEAR(r.fatalities_per_mission, ballistic * 0.024 / 0.005, 1e-12 * ballistic);
  EXPECT_TRUE(r.events_per_flight_hour.empty());
  EXPECT_EQ(parse_failure_rate_source("total"), FailureRateSource::total);
  EXPECT_THROW(parse_failure_rate_source("some"), InputError);
}

TEST(DlaCorridorEvaluator, ShelteringReducesRiskAsConfigured) {
  Layers layers = test::uniform_layers(60, 60, 10.0, 2e-3);
  const Vehicle v = corridor_test_vehicle();
  const Trajectory t = test::level_test_trajectory(kStart, 0.0);
  const double open = total(DlaCorridorEvaluator(), t, layers);
  layers.sheltering = Grid<double>(layers.geometry(), 4.0);
  // Linear: p_S = 0.4 everywhere.
  EXPECT_NEAR(total(DlaCorridorEvaluator(), t, layers), 0.6 * open, 1e-12 * open);
  CorridorOptions none;
  none.sheltering = ShelteringModel::none;
  EXPECT_NEAR(total(DlaCorridorEvaluator(none), t, layers), open, 1e-12 * open);
  // 001 eq 8 at the impact energy (about 2.9 kJ here) and S = 4.
  CorridorOptions f001;
  f001.sheltering = ShelteringModel::fatality_001;
  const DescentResult fall = parabolic_fall(50.0, 20.0);
  const double expected =
      open * fatality_001(0.5 * 3.75 * fall.impact_speed_mps * fall.impact_speed_mps, 4.0);
  EXPECT_NEAR(total(DlaCorridorEvaluator(f001), t, layers), expected, 1e-9 * open);
}

TEST(DlaCorridorEvaluator, DragFallIsSelectable) {
  const Layers layers = test::uniform_layers(60, 60, 10.0, 2e-3);
  const Vehicle v = corridor_test_vehicle();
  const Trajectory t = test::level_test_trajectory(kStart, 0.0);
  CorridorOptions drag;
  drag.fall_model = FallModel::ballistic;
  const CorridorEvaluation a =
      DlaCorridorEvaluator().evaluate_with_corridors(t, corridor_scene(layers, v));
  const CorridorEvaluation b =
      DlaCorridorEvaluator(drag).evaluate_with_corridors(t, corridor_scene(layers, v));
  // Drag shortens the throw, so the first band starts closer to the vehicle, and steepens the
  // impact, so the DLA (and the uniform-density risk) is smaller.
  const double start_a = (a.pieces.front().polygon[0] - kStart).norm();
  const double start_b = (b.pieces.front().polygon[0] - kStart).norm();
  EXPECT_LT(start_b, start_a);
  EXPECT_LT(b.result.fatalities_per_mission, a.result.fatalities_per_mission);
  EXPECT_GT(b.result.fatalities_per_mission, 0.0);
}

TEST(DlaCorridorEvaluator, RefusesTrajectoriesOffTheMapOrUnderground) {
  const Layers layers = test::uniform_layers(60, 60, 10.0, 2e-3);
  const Vehicle v = corridor_test_vehicle();
  const DlaCorridorEvaluator e;
  const Trajectory off({Vec3(-100.0, 300.0, -50.0), 0.0}, {{20.0, 0.0, 0.0, 10.0}});
  try {
    e.evaluate(off, corridor_scene(layers, v));
    FAIL() << "expected InputError";
  } catch (const InputError& err) {
    EXPECT_NE(std::string(err.what()).find("leaves the map"), std::string::npos) << err.what();
  }
  EXPECT_THROW(e.evaluate(Trajectory(), corridor_scene(layers, v)), InputError);
  Layers high = layers;
  high.terrain_height_m = Grid<double>(layers.geometry(), 60.0);
  try {
    e.evaluate(test::level_test_trajectory(kStart, 0.0), corridor_scene(high, v));
    FAIL() << "expected InputError";
  } catch (const InputError& err) {
    EXPECT_NE(std::string(err.what()).find("height above ground"), std::string::npos) << err.what();
  }
  CorridorOptions bad;
  bad.spatial_step_m = 0.0;
  EXPECT_THROW(DlaCorridorEvaluator{bad}, InputError);
  RiskScene negative = corridor_scene(layers, v, -1.0);
  EXPECT_THROW(e.evaluate(test::level_test_trajectory(kStart, 0.0), negative), InputError);
}

TEST(DlaCorridorEvaluator, FlatTerrainLayerSplitsButDoesNotChangeTheTotal) {
  Layers layers = test::random_layers(60, 60, 10.0, 2e-3, 21);
  const Trajectory t = test::level_test_trajectory(kStart, 0.0);
  const double plain = total(DlaCorridorEvaluator(), t, layers);
  layers.terrain_height_m = Grid<double>(layers.geometry(), 0.0);
  // With terrain the pieces are 5 m long but the DLA is the same; straight bands tile exactly,
  // and the turning sectors differ only by where the arcs' chords fall (sagitta of a 5 m chord
  // on R_e ~ 140 m: 2 cm, against a corridor 6 m wide).
  const double split = total(DlaCorridorEvaluator(), t, layers);
  std::cout << "  flat terrain layer: relative change " << std::abs(split - plain) / plain << "\n";
  EXPECT_NEAR(split, plain, 1e-3 * plain);
  // Terrain 10 m up: 40 m above ground, a shallower impact and a longer DLA.
  Layers uniform = test::uniform_layers(60, 60, 10.0, 2e-3);
  const double at50 = total(DlaCorridorEvaluator(), t, uniform);
  uniform.terrain_height_m = Grid<double>(uniform.geometry(), 10.0);
  EXPECT_GT(total(DlaCorridorEvaluator(), t, uniform), at50);
}

TEST(DlaCorridorEvaluator, StraightPiecesTileTheWholePrimitiveBand) {
  Layers layers = test::random_layers(60, 60, 10.0, 2e-3, 22);
  const Trajectory t({Vec3(-480.0, 120.0, -50.0), 0.4}, {{20.0, 0.0, 0.0, 15.0}});
  const double plain = total(DlaCorridorEvaluator(), t, layers);
  layers.terrain_height_m = Grid<double>(layers.geometry(), 0.0);
  EXPECT_NEAR(total(DlaCorridorEvaluator(), t, layers), plain, 1e-9 * plain);
}

}  // namespace
}  // namespace riskplan
