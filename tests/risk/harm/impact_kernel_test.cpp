#include "riskplan/risk/harm/impact_kernel.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>
#include <utility>

#include "riskplan/core/error.hpp"
#include "riskplan/risk/descent/ballistic.hpp"
#include "riskplan/risk/descent/quadrature.hpp"

namespace riskplan {
namespace {

constexpr double kG = 9.81;

/// The Talon of 003 Table I / 001 Table 2 in ballistic descent from 100 m.
DescentUncertainty talon_inputs() {
  DescentUncertainty u;
  u.altitude_m = Distribution::fixed(100.0);
  u.airspeed_mps = Distribution::normal(18.0, 2.5);
  u.vertical_speed_mps = Distribution::normal(0.0, 1.0);
  u.drag_coef = Distribution::normal(0.9, 0.2);
  u.heading_rad = Distribution::fixed(0.3);
  return u;
}

const BallisticDescent& talon() {
  static const BallisticDescent model({3.75, 0.1, 1.225, kG});
  return model;
}

/// 004 Table 3 wind: speed N(7, 3), direction N(0.44, 0.17) rad (there as psi, here as "from").
WindModel table3_wind() {
  return WindModel(Distribution::normal(7.0, 3.0), Distribution::normal(0.44, 0.17));
}

TEST(ImpactKernelTest, SampleKernelEqualsTheHistogramOfTheSamples) {
  const auto set = sample_impacts(talon(), talon_inputs(), table3_wind(), 20000, 5);
  KernelOptions o;
  o.cell_m = 5.0;
  const ImpactKernel k = kernel_from_samples(set, o);
  EXPECT_EQ(k.lost_mass(), 0.0);  // the automatic extent holds every sample
  // The histogram, counted here independently over the kernel's cells.
  std::map<std::pair<std::size_t, std::size_t>, std::pair<double, double>> hist;  // p, p E
  const double w = 1.0 / static_cast<double>(set.samples.size());
  for (const auto& s : set.samples) {
    const auto cell = k.geometry().cell_of(s.position_ne);
    ASSERT_TRUE(cell.has_value());
    auto& h = hist[{cell->row, cell->col}];
    h.first += w;
    h.second += w * s.energy_j;
  }
  double total = 0.0;
  for (std::size_t r = 0; r < k.probability().rows(); ++r) {
    for (std::size_t c = 0; c < k.probability().cols(); ++c) {
      const auto it = hist.find({r, c});
      const double p = it == hist.end() ? 0.0 : it->second.first;
      // Same terms summed in the same order: equal to rounding.
      EXPECT_NEAR(k.probability()(r, c), p, 1e-15);
      if (p > 0) {
        EXPECT_NEAR(k.mean_energy_j()(r, c), it->second.second / p, 1e-9 * it->second.second / p);
      }
      total += k.probability()(r, c);
    }
  }
  EXPECT_NEAR(total, 1.0, 1e-12);
  EXPECT_NEAR(k.rejected_fraction(),
              static_cast<double>(set.rejected) / static_cast<double>(set.drawn), 1e-15);
}

TEST(ImpactKernelTest, ExplicitExtentReportsTheLostMass) {
  const auto set = sample_impacts(talon(), talon_inputs(), table3_wind(), 5000, 9);
  KernelOptions o;
  o.cell_m = 5.0;
  o.half_extent_m = 40.0;  // 8.5 cells each side of the event cell: [-42.5, 42.5] m
  const ImpactKernel k = kernel_from_samples(set, o);
  double outside = 0.0;
  for (const auto& s : set.samples) {
    if (std::abs(s.position_ne.x()) > 42.5 || std::abs(s.position_ne.y()) > 42.5)
      outside += 1.0;
  }
  outside /= static_cast<double>(set.samples.size());
  EXPECT_GT(outside, 0.05);  // the Talon lands ~50 m out: part of the mass is outside
  EXPECT_NEAR(k.lost_mass(), outside, 1e-12);
  EXPECT_NEAR(k.mass() + k.lost_mass(), 1.0, 1e-12);
}

TEST(ImpactKernelTest, Equation6KernelAgreesWithMonteCarlo) {
  KernelOptions o;
  o.cell_m = 5.0;
  const ImpactKernel q = build_kernel(talon(), talon_inputs(), table3_wind(), o);
  const auto set = sample_impacts(talon(), talon_inputs(), table3_wind(), 100000, 3);
  const ImpactKernel mc = kernel_from_samples(set, o);
  EXPECT_NEAR(q.mass(), 1.0, 1e-12);
  EXPECT_EQ(q.lost_mass(), 0.0);
  // Means: Monte Carlo standard error is sd / sqrt(1e5) ~ 0.05 m; the quadrature of the inputs
  // with 16 strata each and the cell-centre moments of the MC histogram add ~0.1 m.
  const Vec2 dm = q.mean_position_ne() - mc.mean_position_ne();
  EXPECT_LT(dm.norm(), 0.3) << dm.transpose();
  // Spread: the bilinear deposits (of atoms and of wind nodes) add cell^2 / 6 each per axis, the
  // histogram's nearest-cell binning cell^2 / 12, so the difference expected is cell^2 / 4.
  // After removing it the covariances agree to 3% (16-stratum variance loss and MC error ~1%).
  const Eigen::Matrix2d cq = q.covariance_ne() - Eigen::Matrix2d::Identity() * 25.0 / 4.0;
  const Eigen::Matrix2d cm = mc.covariance_ne();
  EXPECT_NEAR(cq(0, 0), cm(0, 0), 0.03 * cm(0, 0));
  EXPECT_NEAR(cq(1, 1), cm(1, 1), 0.03 * cm(1, 1));
  EXPECT_NEAR(cq(0, 1), cm(0, 1), 0.03 * std::sqrt(cm(0, 0) * cm(1, 1)));
  // Energy in the ground frame: expected value to 1%.
  EXPECT_NEAR(q.expected_energy_j(), mc.expected_energy_j(), 0.01 * mc.expected_energy_j());
  EXPECT_NEAR(q.rejected_fraction(), mc.rejected_fraction(), 0.01);
}

TEST(ImpactKernelTest, WindFromTheNorthMovesTheKernelSouth) {
  const DescentInput in{100.0, 18.0, 0.0, 0.0, 0.9};
  const DescentUncertainty u = DescentUncertainty::fixed(in);
  const DescentResult d = talon().descend(in);
  KernelOptions o;
  o.cell_m = 5.0;
  const ImpactKernel calm = build_kernel(talon(), u, WindModel(), o);
  const ImpactKernel north =
      build_kernel(talon(), u, WindModel(Distribution::fixed(6.0), Distribution::fixed(0.0)), o);
  // Bilinear deposits keep the mean exactly: north by the descent distance (heading north),
  // then 6 m/s x t south.
  EXPECT_NEAR(calm.mean_position_ne().x(), d.distance_m, 1e-9);
  EXPECT_NEAR(north.mean_position_ne().x(), d.distance_m - 6.0 * d.time_s, 1e-9);
  EXPECT_NEAR(north.mean_position_ne().y(), 0.0, 1e-9);
}

TEST(ImpactKernelTest, UniformHeadingIsARotationAveragedKernel) {
  const DescentInput in{50.0, 18.0, 0.0, 0.0, 0.9};
  DescentUncertainty u = DescentUncertainty::fixed(in);
  u.heading_rad = Distribution::uniform(0.0, 2 * kPi);  // 001's uniform heading
  KernelOptions o;
  o.cell_m = 5.0;
  const ImpactKernel k = build_kernel(talon(), u, WindModel(), o);
  const double r = talon().descend(in).distance_m;
  EXPECT_NEAR(k.mass(), 1.0, 1e-12);
  EXPECT_LT(k.mean_position_ne().norm(), 0.05);  // 64+ headings cancel to far below a cell
  // A ring of radius r: variance r^2 / 2 per axis, plus the bilinear cell^2 / 6.
  const Eigen::Matrix2d c = k.covariance_ne();
  EXPECT_NEAR(c(0, 0), 0.5 * r * r + 25.0 / 6.0, 0.01 * r * r);
  EXPECT_NEAR(c(1, 1), c(0, 0), 0.01 * r * r);
  EXPECT_NEAR(c(0, 1), 0.0, 0.01 * r * r);
}

TEST(ImpactKernelTest, PerCellImpactConditionsFollowTheFrame) {
  const DescentInput in{100.0, 18.0, 0.0, 0.0, 0.9};
  const DescentUncertainty u = DescentUncertainty::fixed(in);
  const DescentResult d = talon().descend(in);
  const WindModel east_wind(Distribution::fixed(5.0), Distribution::fixed(-kPi / 2));  // from W
  KernelOptions o;
  o.cell_m = 5.0;
  o.frame = ImpactFrame::ground;
  const ImpactKernel ground = build_kernel(talon(), u, east_wind, o);
  o.frame = ImpactFrame::air;
  const ImpactKernel air = build_kernel(talon(), u, east_wind, o);
  // Ground: v = (vx, 5 east, vy); air: the model's impact.
  const double e_ground =
      0.5 * 3.75 * (d.impact_vx_mps * d.impact_vx_mps + 25.0 + d.impact_vy_mps * d.impact_vy_mps);
  const double angle_ground = std::atan2(d.impact_vy_mps, std::hypot(d.impact_vx_mps, 5.0));
  int cells = 0;
  for (std::size_t i = 0; i < ground.probability().size(); ++i) {
    if (ground.probability().values()[i] <= 0)
      continue;
    ++cells;
    EXPECT_NEAR(ground.mean_energy_j().values()[i], e_ground, 1e-9 * e_ground);
    EXPECT_NEAR(ground.mean_angle_rad().values()[i], angle_ground, 1e-12);
    EXPECT_NEAR(air.mean_energy_j().values()[i], d.impact_energy_j, 1e-9 * e_ground);
    EXPECT_NEAR(air.mean_angle_rad().values()[i], d.impact_angle_rad, 1e-9);
  }
  EXPECT_GE(cells, 1);
  EXPECT_LE(cells, 9);  // one point: bilinear atom (2 x 2) convolved with bilinear wind (2 x 2)
}

TEST(ImpactKernelTest, UnphysicalDrawsAreConditionedAwayAndReported) {
  DescentUncertainty u = talon_inputs();
  u.drag_coef = Distribution::normal(0.2, 0.2);  // P(C_D < 0) = Phi(-1) = 0.159
  KernelOptions o;
  o.cell_m = 5.0;
  const ImpactKernel k = build_kernel(talon(), u, WindModel(), o);
  EXPECT_NEAR(k.mass(), 1.0, 1e-12);
  // The quadrature conditions C_D on >= 0 exactly, as Monte Carlo rejection does.
  EXPECT_NEAR(k.rejected_fraction(), normal_cdf(-1.0), 1e-12);
}

TEST(ImpactKernelTest, GlideKernelMeanIsTheMeanGlidePlusTheMeanDrift) {
  const GlideDescent glide({16.0, 16.0});
  DescentUncertainty u;
  u.altitude_m = Distribution::fixed(100.0);
  u.glide_ratio = Distribution::normal(12.0, 2.0);
  u.heading_rad = Distribution::fixed(kPi / 2);  // east
  const WindModel wind(Distribution::normal(7.0, 3.0), Distribution::normal(0.44, 0.17));
  KernelOptions o = KernelOptions::for_event(DescentEvent::glide);
  const ImpactKernel k = build_kernel(glide, u, wind, o);
  // Position = gamma h (east) + w gamma h / v_g: linear in gamma, wind independent of it, so the
  // mean is E[gamma] h (1 east + E[w] / v_g), with the speed conditioned on >= 0 (truncated
  // normal mean 7 + 3 phi(7/3) / Phi(7/3)) and E[(cos, sin)] = exp(-s^2/2) (cos, sin)(mu) for the
  // direction. The quadrature reproduces these to ~1e-4 relative (0.1 m here).
  const double s = 0.17;
  const double z = 7.0 / 3.0;
  const double speed = 7.0 + 3.0 * std::exp(-0.5 * z * z) / std::sqrt(2 * kPi) / normal_cdf(z);
  const Vec2 mean_wind = -speed * std::exp(-0.5 * s * s) * Vec2(std::cos(0.44), std::sin(0.44));
  const Vec2 expected = 1200.0 * (Vec2(0.0, 1.0) + mean_wind / 16.0);
  EXPECT_NEAR(k.mean_position_ne().x(), expected.x(), 0.5);
  EXPECT_NEAR(k.mean_position_ne().y(), expected.y(), 0.5);
  EXPECT_NEAR(k.mass() + k.lost_mass(), 1.0, 1e-12);
  EXPECT_EQ(k.cell_m(), 50.0);
}

TEST(ImpactKernelTest, FlyawayKernelHoldsItsMassAndLeansDownwind) {
  FlyawayParams p;
  p.max_range_m = 20000.0;
  p.cruise_speed_mps = 21.0;
  p.beta = 0.01;
  p.sigma_va_m = 4000.0;
  p.wind_ne = wind_velocity_ne(0.0, 7.0);  // from the north
  p.mass_kg = 16.0;
  p.impact_speed_mps = 16.0;
  p.impact_angle_rad = std::atan(1.0 / 12.0);
  const FlyawayDensity density(p);
  const ImpactKernel k =
      build_flyaway_kernel(density, KernelOptions::for_event(DescentEvent::flyaway));
  EXPECT_NEAR(k.mass(), 1.0, 1e-12);
  EXPECT_NEAR(k.lost_mass(), 0.0, 1e-12);
  EXPECT_LT(k.mean_position_ne().x(), -1000.0);
  EXPECT_NEAR(k.expected_energy_j(), 0.5 * 16.0 * 256.0, 1e-9);
  KernelOptions small = KernelOptions::for_event(DescentEvent::flyaway);
  small.half_extent_m = 10000.0;
  const ImpactKernel cut = build_flyaway_kernel(density, small);
  EXPECT_GT(cut.lost_mass(), 0.1);
  EXPECT_NEAR(cut.mass() + cut.lost_mass(), 1.0, 1e-12);
}

TEST(ImpactKernelTest, Table4CellSizesAndNames) {
  EXPECT_EQ(table4_kernel_cell_m(DescentEvent::ballistic), 5.0);
  EXPECT_EQ(table4_kernel_cell_m(DescentEvent::glide), 50.0);
  EXPECT_EQ(table4_kernel_cell_m(DescentEvent::parachute), 20.0);
  EXPECT_EQ(table4_kernel_cell_m(DescentEvent::flyaway), 1000.0);
  EXPECT_EQ(table4_population_cell_m(DescentEvent::ballistic), 25.0);
  EXPECT_EQ(table4_population_cell_m(DescentEvent::glide), 250.0);
  EXPECT_EQ(table4_population_cell_m(DescentEvent::parachute), 100.0);
  EXPECT_EQ(KernelOptions::for_event(DescentEvent::parachute).cell_m, 20.0);
  EXPECT_EQ(parse_descent_event("uncontrolled_glide"), DescentEvent::glide);
  EXPECT_EQ(to_string(DescentEvent::flyaway), "flyaway");
  EXPECT_THROW(parse_descent_event("spin"), InputError);
}

TEST(ImpactKernelTest, BadInputIsRefused) {
  KernelOptions o;
  o.cell_m = 1e-3;
  o.max_cells = 1000;
  try {
    (void)build_kernel(talon(), talon_inputs(), table3_wind(), o);
    ADD_FAILURE() << "a kernel over max_cells was built";
  } catch (const InputError& e) {
    // The cell as the user gave it: std::to_string printed "0.001000" (and 1e-6 as "0.000001").
    EXPECT_NE(std::string(e.what()).find("cells of 0.001 m exceeds max_cells 1000"),
              std::string::npos)
        << e.what();
  }
  o = {};
  o.node_spacing_cells = 0.0;
  EXPECT_THROW(o.validate(), InputError);
  const GridGeometry g{0.0, 0.0, 1.0, 2, 2};
  const GridGeometry other{0.0, 0.0, 1.0, 3, 2};
  EXPECT_THROW(ImpactKernel(Grid<double>(g), Grid<double>(other), Grid<double>(g), Grid<double>(g),
                            Grid<double>(g), 0.0, 0.0),
               InputError);
  EXPECT_THROW(ImpactKernel(Grid<double>(g, -1.0), Grid<double>(g), Grid<double>(g),
                            Grid<double>(g), Grid<double>(g), 0.0, 0.0),
               InputError);
  ImpactSampleSet empty;
  EXPECT_THROW(kernel_from_samples(empty, KernelOptions{}), InputError);
}

}  // namespace
}  // namespace riskplan

namespace riskplan {
namespace {

TEST(DescentEventRates, EachEventReadsItsOwnRateAndOnlyEventKeepsJustThatOne) {
  const FailureRates all{1.0, 2.0, 3.0, 4.0};
  const DescentEvent events[] = {DescentEvent::ballistic, DescentEvent::glide,
                                 DescentEvent::parachute, DescentEvent::flyaway};
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(failure_rate_per_h(all, events[i]), static_cast<double>(i + 1));
    const FailureRates one = only_event(all, events[i]);
    EXPECT_EQ(one.total_per_h(), failure_rate_per_h(all, events[i]));  // the others are 0
    EXPECT_EQ(failure_rate_per_h(one, events[i]), failure_rate_per_h(all, events[i]));
  }
}

}  // namespace
}  // namespace riskplan
