#include "riskplan/risk/harm/impact_probability.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "riskplan/core/error.hpp"
#include "riskplan/risk/descent/ballistic.hpp"
#include "riskplan_test/support.hpp"

namespace riskplan {
namespace {

/// A Talon ballistic kernel with uncertain drag and a fixed wind.
ImpactKernel talon_kernel() {
  static const BallisticDescent model({3.75, 0.1, 1.225, 9.81});
  DescentUncertainty u;
  u.altitude_m = Distribution::fixed(100.0);
  u.airspeed_mps = Distribution::normal(18.0, 2.5);
  u.drag_coef = Distribution::normal(0.9, 0.2);
  u.heading_rad = Distribution::fixed(1.0);
  const WindModel wind(Distribution::normal(5.0, 1.0), Distribution::normal(0.3, 0.1));
  return build_kernel(model, u, wind, KernelOptions::for_event(DescentEvent::ballistic));
}

TEST(ImpactProbabilityTest, UniformDensityGivesExposureTimesAreaTimesDensity) {
  const ImpactKernel k = talon_kernel();
  // 4 km square at 25 m (004 Table 4 population resolution), 1000 people / km^2.
  const Grid<double> population(test::make_geometry(160, 160, 25.0, 2000.0, -2000.0), 1e-3);
  const auto p = person_impact_probability_004(k, Vec2(100.0, -50.0), population, 0.3, 0.3);
  // 004 eq 7 with D constant: S A D sum(PDF) = S A D (area-weighted means are exact here).
  EXPECT_NEAR(p.probability, 0.3 * 0.3 * 1e-3 * k.mass(), 1e-15);
  EXPECT_EQ(p.mass_off_map, 0.0);
  // Linear in density; the same anywhere on a uniform map.
  const Grid<double> doubled(population.geometry(), 2e-3);
  EXPECT_NEAR(person_impact_probability_004(k, Vec2(100.0, -50.0), doubled, 0.3, 0.3).probability,
              2.0 * p.probability, 1e-15);
  EXPECT_NEAR(
      person_impact_probability_004(k, Vec2(-700.0, 900.0), population, 0.3, 0.3).probability,
      p.probability, 1e-15);
}

TEST(ImpactProbabilityTest, SinglePopulatedCellMatchesABruteForceSum) {
  const ImpactKernel k = talon_kernel();
  Grid<double> population(test::make_geometry(40, 40, 25.0, 500.0, -500.0), 0.0);
  const Vec2 event(0.0, 0.0);
  // Populate the 25 m cell holding the kernel's mean impact point.
  const Vec2 target = event + k.mean_position_ne();
  const auto cell = population.geometry().cell_of(target);
  ASSERT_TRUE(cell.has_value());
  population[*cell] = 0.01;
  // Brute force: each kernel cell contributes its probability times the density averaged over
  // it, i.e. 0.01 times the fraction of the kernel cell inside the populated cell.
  const GridGeometry placed = k.placed_at(event);
  const Vec2 pc = population.geometry().cell_center(*cell);
  const double half_pop = 12.5, half_k = 0.5 * placed.cell_m;
  const auto overlap = [](double a0, double a1, double b0, double b1) {
    return std::max(0.0, std::min(a1, b1) - std::max(a0, b0));
  };
  double expected = 0.0;
  for (std::size_t r = 0; r < placed.rows; ++r) {
    for (std::size_t c = 0; c < placed.cols; ++c) {
      const Vec2 kc = placed.cell_center({r, c});
      const double fraction =
          overlap(kc.x() - half_k, kc.x() + half_k, pc.x() - half_pop, pc.x() + half_pop) *
          overlap(kc.y() - half_k, kc.y() + half_k, pc.y() - half_pop, pc.y() + half_pop) /
          (placed.cell_m * placed.cell_m);
      expected += k.probability()(r, c) * 0.01 * fraction;
    }
  }
  const auto p = person_impact_probability_004(k, event, population, 1.0, 1.0);
  EXPECT_GT(expected, 0.0);
  EXPECT_NEAR(p.probability, expected, 1e-12 * expected);  // same sum, different order
}

TEST(ImpactProbabilityTest, KernelOverTheMapEdgeReportsTheMassOffTheMap) {
  const ImpactKernel k = talon_kernel();
  const Grid<double> population(test::make_geometry(40, 40, 25.0, 0.0, 0.0), 1e-3);
  // Event on the north-west corner of the map: the kernel falls mostly outside.
  const auto p = person_impact_probability_004(k, Vec2(0.0, 0.0), population, 0.3, 0.3);
  EXPECT_GT(p.mass_off_map, 0.5);
  EXPECT_NEAR(p.probability, 0.3 * 0.3 * 1e-3 * (k.mass() - p.mass_off_map), 1e-12);
  EXPECT_THROW(person_impact_probability_004(k, Vec2(0, 0), population, 1.5, 0.3), InputError);
  EXPECT_THROW(person_impact_probability_004(k, Vec2(0, 0), population, 0.3, 0.0), InputError);
}

TEST(ImpactProbabilityTest, Equations7To10Of001MatchADirectSum) {
  const ImpactKernel k = talon_kernel();
  Layers layers;
  layers.population_ppm2 = Grid<double>(test::make_geometry(80, 80, 25.0, 1000.0, -1000.0), 2e-3);
  layers.sheltering = Grid<double>(layers.population_ppm2.geometry(), 2.5);
  const ExposedArea001 area(0.88);
  const Fatality001 fatality({35700.0, 34.0});
  const auto r = casualty_expectation_001(k, Vec2(0.0, 0.0), layers, area, fatality);
  double p_impact = 0.0;
  for (std::size_t i = 0; i < k.probability().size(); ++i) {
    const double p = k.probability().values()[i];
    if (p > 0)
      p_impact += p * 2e-3 * area.area_m2(k.mean_angle_rad().values()[i]);
  }
  EXPECT_NEAR(r.p_impact, p_impact, 1e-12 * p_impact);                                  // eq 7
  EXPECT_NEAR(r.expected_energy_j, k.expected_energy_j(), 1e-9 * r.expected_energy_j);  // eq 9
  EXPECT_NEAR(r.expected_sheltering, 2.5, 1e-12);                                       // eq 10
  EXPECT_NEAR(r.p_fatality, fatality.probability(k.expected_energy_j(), 2.5), 1e-12);   // eq 8
  EXPECT_NEAR(r.p_casualty, r.p_impact * r.p_fatality, 1e-15);
  // Without a sheltering layer the stated default is used; an empty map gives zero risk.
  Layers bare = layers;
  bare.sheltering.reset();
  EXPECT_NEAR(
      casualty_expectation_001(k, Vec2(0, 0), bare, area, fatality, 7.5).expected_sheltering, 7.5,
      1e-12);
  Layers empty = layers;
  empty.population_ppm2 = Grid<double>(layers.population_ppm2.geometry(), 0.0);
  EXPECT_EQ(casualty_expectation_001(k, Vec2(0, 0), empty, area, fatality).p_casualty, 0.0);
}

}  // namespace
}  // namespace riskplan
