#include "riskplan/risk/descent/uncertainty.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "riskplan/core/error.hpp"
#include "riskplan/risk/descent/ballistic.hpp"

namespace riskplan {
namespace {

struct LogNormalFit {
  double mu = 0.0, sigma = 0.0;
};

/// Maximum-likelihood log-normal: mean and standard deviation of ln x.
LogNormalFit fit_log_normal(const ImpactSampleSet& set) {
  double s = 0.0, s2 = 0.0;
  for (const auto& x : set.samples) {
    const double l = std::log(x.descent.distance_m);
    s += l;
    s2 += l * l;
  }
  const double n = static_cast<double>(set.samples.size());
  const double mu = s / n;
  return {mu, std::sqrt(s2 / n - mu * mu)};
}

TEST(UncertaintyTest, Table2Of003LogNormalDistanceFits) {
  // 003 Table I aircraft with the paper's rho 1.3 and g 9.82, 20000 draws per case. Table I
  // writes N(a, b); b is read as a variance, as 004 Fig. 2 writes N(mu = 1.14, sigma^2 = 0.2):
  // read as a standard deviation the Phantom's sigma of ln x comes out 0.35, twice the printed
  // 0.17, and the Talon's sigma stops growing with altitude; read as a variance both match.
  struct Aircraft {
    const char* name;
    double mass, area;
    Distribution cd, vx, vy;
  };
  const Aircraft talon{"Talon",
                       3.75,
                       0.1,
                       Distribution::normal(0.9, std::sqrt(0.2)),
                       Distribution::normal(18, std::sqrt(3.0)),
                       Distribution::normal(0, std::sqrt(4.0))};
  const Aircraft phantom{"Phantom",
                         1.4,
                         0.02,
                         Distribution::normal(0.7, std::sqrt(0.2)),
                         Distribution::normal(10, std::sqrt(3.0)),
                         Distribution::normal(0, std::sqrt(2.0))};
  struct Row {
    const Aircraft* aircraft;
    double altitude, mu, sigma;  // printed log-normal fit of 003 Table II
  };
  const std::vector<Row> rows{{&talon, 50, 3.79, 0.139},    {&talon, 100, 4.02, 0.180},
                              {&talon, 200, 4.19, 0.247},   {&phantom, 50, 3.41, 0.167},
                              {&phantom, 100, 3.69, 0.174}, {&phantom, 200, 3.93, 0.200}};
  std::printf(
      "[003 Table II] aircraft   h | 003: mu    sigma | accurate: mu sigma | printed "
      "form: mu sigma\n");
  for (const Row& row : rows) {
    DescentUncertainty u;
    u.altitude_m = Distribution::fixed(row.altitude);
    u.drag_coef = row.aircraft->cd;
    u.airspeed_mps = row.aircraft->vx;
    u.vertical_speed_mps = row.aircraft->vy;
    const BallisticParams p{row.aircraft->mass, row.aircraft->area, 1.3, 9.82};
    const auto accurate =
        sample_impacts(BallisticDescent(p), u, WindModel(), 20000, 7, ImpactFrame::air);
    const auto printed = sample_impacts(BallisticDescent(p, BallisticMethod::printed_003), u,
                                        WindModel(), 20000, 7, ImpactFrame::air);
    const LogNormalFit a = fit_log_normal(accurate), b = fit_log_normal(printed);
    std::printf(
        "[003 Table II] %-8s %3.0f |      %.2f  %.3f |       %.3f %.3f |        %.3f "
        "%.3f\n",
        row.aircraft->name, row.altitude, row.mu, row.sigma, a.mu, a.sigma, b.mu, b.sigma);
    // mu is the log of the median distance. The accurate model's distances are the ODE's (0.2%,
    // BallisticTest); 003's come from its printed closed form and a least-squares fit to the
    // PDF, and are longer: by 0.05 in mu at 50 m up to 0.14 for the Talon at 200 m (the printed
    // form's own error grows with the fall; Monte Carlo error is sigma/sqrt(20000) < 0.002).
    // 0.15 (16% in distance) bounds that known difference; the printed values are above.
    EXPECT_NEAR(a.mu, row.mu, 0.15) << row.aircraft->name << " " << row.altitude;
    // sigma agrees to ~12% with the variance reading; 20% keeps a margin for the fit method.
    EXPECT_NEAR(a.sigma, row.sigma, 0.2 * row.sigma) << row.aircraft->name << " " << row.altitude;
    // Negative drag coefficients and speeds are rejected and counted (003 III-B).
    EXPECT_GT(accurate.rejected, 0u);
    EXPECT_EQ(accurate.drawn, 20000u);
    EXPECT_EQ(accurate.samples.size() + accurate.rejected, accurate.drawn);
  }
}

TEST(UncertaintyTest, SameSeedSameSamplesDifferentSeedDifferentSamples) {
  const BallisticDescent model({3.75, 0.1, 1.225, 9.81});
  DescentUncertainty u;
  u.altitude_m = Distribution::normal(50, 5);
  u.airspeed_mps = Distribution::normal(18, 2.5);
  u.drag_coef = Distribution::normal(0.9, 0.2);
  u.heading_rad = Distribution::uniform(0, 2 * kPi);
  const WindModel wind(Distribution::normal(5, 1), Distribution::normal(0.5, 0.1));
  const auto a = sample_impacts(model, u, wind, 500, 42);
  const auto b = sample_impacts(model, u, wind, 500, 42);
  const auto c = sample_impacts(model, u, wind, 500, 43);
  ASSERT_EQ(a.samples.size(), b.samples.size());
  for (std::size_t i = 0; i < a.samples.size(); ++i) {
    EXPECT_EQ(a.samples[i].position_ne, b.samples[i].position_ne);
    EXPECT_EQ(a.samples[i].energy_j, b.samples[i].energy_j);
  }
  EXPECT_NE(a.samples[0].position_ne, c.samples[0].position_ne);
}

TEST(UncertaintyTest, WindFromTheNorthMovesTheImpactSouth) {
  const BallisticDescent model({3.75, 0.1, 1.225, 9.81});
  DescentUncertainty u = DescentUncertainty::fixed({100.0, 0.0, 0.0, 0.0, 0.9});
  const auto calm = sample_impacts(model, u, WindModel(), 1, 1);
  const auto north =
      sample_impacts(model, u, WindModel(Distribution::fixed(8), Distribution::fixed(0)), 1, 1);
  const double t = calm.samples[0].descent.time_s;
  EXPECT_NEAR(north.samples[0].position_ne.x(), -8.0 * t, 1e-9);
  EXPECT_NEAR(north.samples[0].position_ne.y(), 0.0, 1e-9);
  // In the ground frame the impact velocity carries the wind; in the air frame it does not.
  EXPECT_NEAR(north.samples[0].velocity_ned.x(), -8.0, 1e-12);
  const auto air = sample_impacts(
      model, u, WindModel(Distribution::fixed(8), Distribution::fixed(0)), 1, 1, ImpactFrame::air);
  EXPECT_NEAR(air.samples[0].velocity_ned.x(), 0.0, 1e-12);
}

TEST(UncertaintyTest, TrackOffsetTurnsClockwiseFromNorth) {
  const Vec2 east = track_offset_ne(10.0, 0.0, kPi / 2);  // heading east
  EXPECT_NEAR(east.x(), 0.0, 1e-12);
  EXPECT_NEAR(east.y(), 10.0, 1e-12);
  const Vec2 right = track_offset_ne(0.0, 5.0, 0.0);  // right of a northbound track is east
  EXPECT_NEAR(right.x(), 0.0, 1e-12);
  EXPECT_NEAR(right.y(), 5.0, 1e-12);
}

TEST(UncertaintyTest, UnphysicalDrawsAreRejectedOnlyForInputsTheModelUses) {
  DescentUncertainty u;
  u.parachute_drag_coef = Distribution::normal(0.0, 1.0);  // half the draws negative
  const BallisticDescent ballistic({1.0, 0.1, 1.225, 9.81});
  const auto set = sample_impacts(ballistic, u, WindModel(), 200, 3);
  EXPECT_EQ(set.rejected, 0u) << "ballistic ignores the parachute drag coefficient";
  const ParachuteDescent parachute({1.0, 0.1, 1.0, 0.0, 1.225, 9.81});
  const auto chute = sample_impacts(parachute, u, WindModel(), 2000, 3);
  // Binomial(2000, 0.5): 4 standard deviations are +-89.
  EXPECT_NEAR(static_cast<double>(chute.rejected), 1000.0, 89.0);
  EXPECT_THROW(sample_impacts(ballistic, u, WindModel(), 0, 3), InputError);
  DescentInput in;
  in.drag_coef = -0.1;
  EXPECT_FALSE(is_physical(ballistic, in));
  EXPECT_TRUE(is_physical(parachute, in));  // no deployment delay: C_D unused
}

}  // namespace
}  // namespace riskplan
