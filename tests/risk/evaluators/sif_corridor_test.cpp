// Tolerances of 1e-6 and below (relative, or in m and m^2 for values of order 1-1000) are the
// floating-point rounding of constructions that are exact; every other tolerance says why where
// it is used.
#include "riskplan/risk/evaluators/sif_corridor.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <map>

#include "corridor_test_support.hpp"
#include "riskplan/core/error.hpp"
#include "riskplan/missions/mission.hpp"

namespace riskplan {
namespace {

using test::corridor_scene;
using test::corridor_test_vehicle;

// Inside the 60 x 60 x 10 m test maps (north in [-600, 0], east in [0, 600]).
const Vec2 kStart(-560.0, 100.0);

const ParabolicDescent kParabola({3.75});

double total(const RiskEvaluator& e, const Trajectory& t, const Layers& layers,
             double rate = 0.01) {
  const Vehicle v = corridor_test_vehicle();
  return e.evaluate(t, corridor_scene(layers, v, rate)).fatalities_per_mission;
}

SifOptions with_errors(double h, double v, double hdot, double s, double vs) {
  SifOptions o;
  o.sigma_altitude_m = h;
  o.sigma_airspeed_mps = v;
  o.sigma_climb_rate_mps = hdot;
  o.sigma_cross_track_m = s;
  o.sigma_cross_speed_mps = vs;
  return o;
}

TEST(SifRingMasses, MatchTheValuesPrintedIn000) {
  const auto p = sif_ring_masses();
  // 000 prints three decimals, and 0.394 for the innermost ring although its own cumulative
  // value is 0.393 (1 - e^-1/2 = 0.39347): one unit of the third decimal.
  EXPECT_NEAR(p[0], 0.394, 1e-3);
  EXPECT_NEAR(p[1], 0.471, 5e-4);
  EXPECT_NEAR(p[2], 0.124, 5e-4);
  // Cumulative 0.393, 0.865, 0.989 (DESIGN.md): 1 - e^(-k^2/2).
  EXPECT_NEAR(p[0] + p[1], 1.0 - std::exp(-2.0), 1e-15);
  EXPECT_NEAR(p[0] + p[1] + p[2], 0.98889, 1e-5);
}

TEST(SifMonteCarlo, IsReproducibleForASeed) {
  const SifState st{20.0, 50.0, 0.0};
  const SifOptions o;
  const SifStats a = sif_monte_carlo(st, o, kParabola, 0.9, 42);
  const SifStats b = sif_monte_carlo(st, o, kParabola, 0.9, 42);
  const SifStats c = sif_monte_carlo(st, o, kParabola, 0.9, 43);
  EXPECT_EQ(a.sigma_along_m, b.sigma_along_m);
  EXPECT_EQ(a.mean_along_m, b.mean_along_m);
  EXPECT_EQ(a.correlation, b.correlation);
  EXPECT_NE(a.sigma_along_m, c.sigma_along_m);
}

TEST(SifMonteCarlo, AgreesWithFirstOrderPropagationForSmallErrors) {
  SifOptions o = with_errors(0.5, 0.3, 0.2, 1.0, 0.2);
  o.samples = 20000;
  for (const SifState st :
       {SifState{20.0, 100.0, 0.0}, SifState{15.0, 60.0, 2.0}, SifState{25.0, 80.0, -3.0}}) {
    const SifStats mc = sif_monte_carlo(st, o, kParabola, 0.9, 3);
    const SifStats lin = sif_linearised_parabolic(st, o);
    // Standard error of a sample sigma is sigma / sqrt(2N) = 0.5%; the second-order terms of
    // these small errors are below 0.5%: 2% is four standard errors.
    EXPECT_NEAR(mc.sigma_along_m, lin.sigma_along_m, 0.02 * lin.sigma_along_m);
    EXPECT_NEAR(mc.sigma_cross_m, lin.sigma_cross_m, 0.02 * lin.sigma_cross_m);
    // The mean within 4 standard errors sigma / sqrt(N) plus second order 0.1%.
    EXPECT_NEAR(mc.mean_along_m, lin.mean_along_m,
                4.0 * mc.sigma_along_m / std::sqrt(20000.0) + 1e-3 * lin.mean_along_m);
    EXPECT_NEAR(mc.mean_cross_m, 0.0, 4.0 * mc.sigma_cross_m / std::sqrt(20000.0));
    // Independent errors: correlation zero within 4 / sqrt(N).
    EXPECT_NEAR(mc.correlation, 0.0, 4.0 / std::sqrt(20000.0));
    EXPECT_EQ(mc.below_ground_draws, 0u);
  }
}

TEST(SifMonteCarlo, GrowsWithEachNavigationError) {
  const SifState st{20.0, 54.0, 0.0};  // h_hat = 30 as in 000 Figs 7-8
  const SifOptions base = with_errors(2.0, 1.0, 0.5, 2.0, 0.5);
  const SifStats b = sif_monte_carlo(st, base, kParabola, 0.9, 1);
  // Along track: sigma_h, sigma_V, sigma_hdot (000 Fig. 7).
  for (int i = 0; i < 3; ++i) {
    SifOptions o = base;
    (i == 0 ? o.sigma_altitude_m : i == 1 ? o.sigma_airspeed_mps : o.sigma_climb_rate_mps) *= 2.0;
    EXPECT_GT(sif_monte_carlo(st, o, kParabola, 0.9, 1).sigma_along_m, b.sigma_along_m) << i;
  }
  // Across: sigma_s and sigma_v (000 Fig. 8).
  for (int i = 0; i < 2; ++i) {
    SifOptions o = base;
    (i == 0 ? o.sigma_cross_track_m : o.sigma_cross_speed_mps) *= 2.0;
    EXPECT_GT(sif_monte_carlo(st, o, kParabola, 0.9, 1).sigma_cross_m, b.sigma_cross_m) << i;
  }
}

TEST(SifMonteCarlo, GrowsWithTheEnergyParameterPi) {
  // 000 Figs 7-8: L = 3 sigma_x and W = 3 sigma_y over h0 against Pi for h_hat = 30 and fixed
  // scaled errors (sigma_h / h0, sigma_V / V0, ...).
  const double h0 = 30.0 * 1.8, g = kStandardGravity_mps2;
  double last_l = 0.0, last_w = 0.0;
  for (double pi : {0.25, 0.5, 1.0, 2.0, 4.0, 8.0, 16.0}) {
    const double v0 = std::sqrt(pi * g * h0);
    const SifOptions o = with_errors(0.02 * h0, 0.05 * v0, 0.05 * v0, 0.02 * h0, 0.05 * v0);
    const SifStats s = sif_monte_carlo({v0, h0, 0.0}, o, kParabola, 0.9, 5);
    const double l = 3.0 * s.sigma_along_m / h0, w = 3.0 * s.sigma_cross_m / h0;
    std::cout << "  Pi " << pi << ": L/h0 = " << l << ", W/h0 = " << w << "\n";
    EXPECT_GT(l, last_l);
    EXPECT_GT(w, last_w);
    last_l = l;
    last_w = w;
  }
}

TEST(SifMonteCarlo, DrawsBelowTheGroundFallWhereTheyAre) {
  const SifOptions o = with_errors(3.0, 1.0, 0.5, 2.0, 0.5);
  const SifStats s = sif_monte_carlo({10.0, 1.0, 0.0}, o, kParabola, 0.9, 8);
  // P(1 + 3 z <= 0) = Phi(-1/3) = 0.37.
  EXPECT_NEAR(static_cast<double>(s.below_ground_draws) / o.samples, 0.3694, 0.05);
  EXPECT_TRUE(std::isfinite(s.sigma_along_m));
  EXPECT_THROW(sif_monte_carlo({10.0, 0.0, 0.0}, o, kParabola, 0.9, 8), InputError);
}

TEST(SifStraightWeights, ConserveTheRingMasses) {
  const SifStats s{60.0, 0.0, 3.0, 2.0, 0.3, 0};
  const auto p = sif_ring_masses();
  const double v = 20.0;
  const SifStraightWeights w = sif_straight_weights(s, p, SifWeighting::conserving, v);
  // Per metre of track (1/V seconds) corridor m has area 2 sigma_y; the ring masses must add.
  double mass = 0.0;
  for (double x : w.weight_s_per_m2)
    mass += 2.0 * s.sigma_cross_m * x * v;
  EXPECT_NEAR(mass, p[0] + p[1] + p[2], 1e-12);
  // Inner corridors carry more weight per m^2.
  EXPECT_GT(w.weight_s_per_m2[0], w.weight_s_per_m2[1]);
  EXPECT_GT(w.weight_s_per_m2[1], w.weight_s_per_m2[2]);
  EXPECT_THROW(sif_straight_weights({60.0, 0.0, 0.0, 2.0, 0.0, 0}, p, SifWeighting::conserving, v),
               InputError);
}

// Strip of a disc of radius r within |y| <= a (a <= r): 2 (a sqrt(r^2 - a^2) + r^2 asin(a / r)).
double strip(double r, double a) {
  return 2.0 * (a * std::sqrt(r * r - a * a) + r * r * std::asin(a / r));
}

TEST(SifCorridorEvaluator, UniformDensityMatchesTheDlaAndTheAnalyticValue) {
  // 000 "Equivalence of approaches over uniform areas".
  const double rho = 3e-3, rate = 0.02;
  const Layers layers = test::uniform_layers(60, 60, 10.0, rho);
  const Vehicle v = corridor_test_vehicle();
  SifOptions drop;
  drop.tail_mass = SifTailMass::drop;
  for (const Trajectory& t :
       {test::level_test_trajectory(kStart, 0.0), test::climbing_test_trajectory(kStart, 0.3)}) {
    const RiskScene scene = corridor_scene(layers, v, rate);
    const RiskResult dla = DlaCorridorEvaluator().evaluate(t, scene);
    const RiskResult sif = SifCorridorEvaluator().evaluate(t, scene);
    const RiskResult dropped = SifCorridorEvaluator(drop).evaluate(t, scene);
    std::cout << "  DLA " << dla.fatalities_per_mission << ", SIF " << sif.fatalities_per_mission
              << " (ratio " << sif.fatalities_per_mission / dla.fatalities_per_mission
              << "), SIF without the tail " << dropped.fatalities_per_mission << "\n";
    ASSERT_LT(sif.lost_mass, 1e-12);  // inside the map, up to rounding of the cell areas
    // Both corridors conserve sum A t_e = A_l dt (times the ring mass for the SIF) by
    // construction, so they agree to rounding - well inside the 1%.
    EXPECT_NEAR(sif.fatalities_per_mission, dla.fatalities_per_mission,
                1e-9 * dla.fatalities_per_mission);
    const double mass = 1.0 - std::exp(-4.5);
    EXPECT_NEAR(dropped.fatalities_per_mission, mass * dla.fatalities_per_mission,
                1e-9 * dla.fatalities_per_mission);
    for (std::size_t k = 0; k < t.size(); ++k) {
      EXPECT_NEAR(sif.primitives[k].fatalities_per_mission,
                  dla.primitives[k].fatalities_per_mission, 1e-9 * dla.fatalities_per_mission);
    }
  }
  // Level flight: the analytic p_F A_l rho T.
  const Trajectory level = test::level_test_trajectory(kStart, 0.0);
  const DescentResult fall = kParabola.descend({50.0, 20.0, 0.0, 0.0});
  const double area = dla_footprint(fall, 1.718, {}).area_m2;
  const double expected = rate / 3600.0 * area * rho * level.duration_s();
  EXPECT_NEAR(total(SifCorridorEvaluator(), level, layers, rate), expected, 1e-9 * expected);
}

TEST(SifCorridorEvaluator, PrintedWeightingOvercountsUniformDensityByAHalf) {
  // 000's printed Gamma_j divides corridor m by A_m sigma. Over uniform density that weighs
  // the time in ring k inside corridor m by p_k / A_m sigma instead of p_k / (ring area):
  // sum_m sum_{k >= m} p_k (E_k,m - E_k-1,m) / A_m, E_k,m = area of ellipse k in strip m.
  const auto p = sif_ring_masses();
  double factor = 0.0;
  for (int m = 1; m <= 3; ++m) {
    for (int k = m; k <= 3; ++k) {
      auto e = [&](int kk) {
        if (kk < m)
          return 0.0;
        return strip(kk, std::min<double>(m, kk)) - strip(kk, m - 1.0);
      };
      factor += p[k - 1] * (e(k) - e(k - 1)) / (kPi * m * m);
    }
  }
  factor /= p[0] + p[1] + p[2];  // the tail is spread in both
  const Layers layers = test::uniform_layers(60, 60, 10.0, 2e-3);
  const Trajectory straight({Vec3(-560.0, 100.0, -50.0), 0.3}, {{20.0, 0.0, 0.0, 20.0}});
  SifOptions printed;
  printed.weighting = SifWeighting::printed_000;
  const double ratio = total(SifCorridorEvaluator(printed), straight, layers) /
                       total(DlaCorridorEvaluator(), straight, layers);
  std::cout << "  printed 000 weighting over uniform density: " << ratio << " x the DLA\n";
  EXPECT_NEAR(ratio, factor, 1e-9);
  EXPECT_NEAR(ratio, 1.515, 1e-3);  // the figure quoted in sif_corridor.hpp ("about 1.5")
}

TEST(SifCorridorEvaluator, TranslatingOrRotatingTheSceneLeavesTotalsUnchanged) {
  const Layers layers = test::random_layers(60, 60, 10.0, 2e-3, 5);
  const SifCorridorEvaluator e;
  const Trajectory t = test::level_test_trajectory(kStart, 0.0);
  const double base = total(e, t, layers);
  ASSERT_GT(base, 0.0);
  const Vec2 shift(1234.5, -987.25);
  // Rounding of the shifted coordinates only.
  EXPECT_NEAR(total(e, test::translated(t, shift), test::translated(layers, shift)), base,
              1e-9 * base);
  Layers l = layers;
  Trajectory tr = t;
  for (int quarter = 1; quarter <= 3; ++quarter) {
    l = test::rotated(l);
    tr = test::rotated(tr);
    EXPECT_NEAR(total(e, tr, l), base, 1e-9 * base) << quarter << " quarter turns";
  }
}

TEST(SifCorridorEvaluator, ScalesLinearlyWithFailureRateAndDensity) {
  Layers layers = test::random_layers(60, 60, 10.0, 2e-3, 9);
  const Trajectory t = test::level_test_trajectory(kStart, 0.0);
  const SifCorridorEvaluator e;
  const double base = total(e, t, layers, 0.01);
  EXPECT_NEAR(total(e, t, layers, 0.04), 4.0 * base, 1e-12 * base);
  for (double& x : layers.population_ppm2.values())
    x *= 0.5;
  EXPECT_NEAR(total(e, t, layers, 0.01), 0.5 * base, 1e-12 * base);
  for (double& x : layers.population_ppm2.values())
    x = 0.0;
  EXPECT_EQ(total(e, t, layers, 0.01), 0.0);
}

TEST(SifCorridorEvaluator, ReachesPeopleTheDlaCorridorMisses) {
  // 000 "Application of the SIF": the footprint spreads the risk beyond the DLA's corridor. A
  // populated strip 5.5-7.5 m from the track lies outside the DLA's band (half width 3.1 m) but
  // inside 3 sigma_y (about 7.8 m).
  Layers layers = test::uniform_layers(60, 600, 1.0, 0.0, 0.0, 0.0);
  for (std::size_t row = 0; row < 60; ++row)
    for (std::size_t col = 0; col < 600; ++col)
      if (row >= 23 && row < 25)
        layers.population_ppm2(row, col) = 0.01;
  // East along north = -30.5 (rows 30); the strip is rows 23-24, north -23 .. -25.
  const Trajectory t({Vec3(-30.5, 20.0, -50.0), 0.5 * kPi}, {{20.0, 0.0, 0.0, 20.0}});
  EXPECT_EQ(total(DlaCorridorEvaluator(), t, layers), 0.0);
  EXPECT_GT(total(SifCorridorEvaluator(), t, layers), 0.0);
}

TEST(SifCorridorEvaluator, HoverUsesTheRingsThemselves) {
  Vehicle v = corridor_test_vehicle();
  v.type = VehicleType::rotorcraft;
  v.rotorcraft = {0.2, 4, 1.15, 0.05, 15.0};
  v.descent.characteristic_radius_m = 0.4;
  const double rho = 4e-3, rate = 0.01;
  const Layers layers = test::uniform_layers(60, 60, 10.0, rho);
  const Trajectory t({Vec3(-300.0, 300.0, -30.0), 1.0},
                     {{0.0, 0.0, 0.0, 20.0}, {0.0, 0.0, 0.1, 15.0}});
  const CorridorEvaluation ev =
      SifCorridorEvaluator().evaluate_with_corridors(t, corridor_scene(layers, v, rate));
  const double area = 7.0 * (0.8 + 0.6) * (0.8 + 0.6);  // vertical fall, b = 0.8 m
  EXPECT_NEAR(ev.result.fatalities_per_mission, rate / 3600.0 * area * rho * 35.0,
              1e-9 * ev.result.fatalities_per_mission);
  // Two primitives x three rings x 100 points.
  EXPECT_EQ(ev.pieces.size(), 600u);
}

TEST(SifCorridorEvaluator, RefusesDegenerateErrors) {
  EXPECT_THROW(SifCorridorEvaluator{with_errors(0.0, 0.0, 0.0, 1.0, 1.0)}, InputError);
  EXPECT_THROW(SifCorridorEvaluator{with_errors(1.0, 1.0, 1.0, 0.0, 0.0)}, InputError);
  SifOptions few;
  few.samples = 10;
  EXPECT_THROW(SifCorridorEvaluator{few}, InputError);
  EXPECT_EQ(parse_sif_tail_mass("drop"), SifTailMass::drop);
  EXPECT_EQ(parse_sif_weighting("printed_000"), SifWeighting::printed_000);
  EXPECT_THROW(parse_sif_weighting("x"), InputError);
}

TEST(CoastalExample, CIsRiskiestAndALeastRiskyByBothMethods) {
  // 000 Fig. 17: trajectory C over the town centre has the highest risk, A over the suburbs
  // the lowest, whichever method is used. The three routes last about 40 s each, so the order
  // holds per flight hour and per mission alike.
  const Mission m = load_mission(test::source_dir() / "missions/examples/coastal_town.yaml");
  RiskScene scene{m.layers, m.vehicle, m.wind, m.failure_rates, m.reference.alt_m, m.seed};
  const DlaCorridorEvaluator dla;
  const SifCorridorEvaluator sif;
  std::map<std::string, std::pair<double, double>> totals;
  std::map<std::string, std::pair<double, double>> per_mission;
  for (const std::string name : {"A", "B", "C"}) {
    const NamedTrajectory* t = m.find_trajectory(name);
    ASSERT_NE(t, nullptr) << name;
    const RiskResult d = dla.evaluate(t->trajectory, scene);
    const RiskResult s = sif.evaluate(t->trajectory, scene);
    totals[name] = {d.fatalities_per_flight_hour, s.fatalities_per_flight_hour};
    per_mission[name] = {d.fatalities_per_mission, s.fatalities_per_mission};
    std::cout << "  trajectory " << name << ": DLA " << d.fatalities_per_flight_hour
              << " fatalities/h (" << d.fatalities_per_mission << " per mission), SIF "
              << s.fatalities_per_flight_hour << " fatalities/h (" << s.fatalities_per_mission
              << " per mission)\n";
  }
  EXPECT_GT(totals["C"].first, totals["B"].first);
  EXPECT_GT(totals["B"].first, totals["A"].first);
  EXPECT_GT(totals["C"].second, totals["B"].second);
  EXPECT_GT(totals["B"].second, totals["A"].second);
  EXPECT_GT(per_mission["C"].first, per_mission["B"].first);
  EXPECT_GT(per_mission["B"].first, per_mission["A"].first);
  EXPECT_GT(per_mission["C"].second, per_mission["B"].second);
  EXPECT_GT(per_mission["B"].second, per_mission["A"].second);
}

}  // namespace
}  // namespace riskplan
