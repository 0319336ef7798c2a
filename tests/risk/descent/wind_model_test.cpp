#include "riskplan/risk/descent/wind_model.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "riskplan/core/error.hpp"
#include "riskplan/risk/descent/quadrature.hpp"

namespace riskplan {
namespace {

TEST(WindModelTest, WindFromTheNorthBlowsSouth) {
  const WindModel w = WindModel::from_wind({0.0, 0.0, 6.0, 0.0});
  Rng rng(1);
  const auto v = w.sample(rng);
  ASSERT_TRUE(v.has_value());
  EXPECT_NEAR(v->x(), -6.0, 1e-12);
  EXPECT_NEAR(v->y(), 0.0, 1e-12);
  EXPECT_NEAR(w.mean_velocity_ne().x(), -6.0, 1e-12);
  const WindNodes nodes = w.nodes(8, 8);
  ASSERT_EQ(nodes.nodes.size(), 1u);  // fixed speed and direction: one node
  EXPECT_TRUE(WindModel().is_calm());
}

TEST(WindModelTest, NodeMeanMatchesTheExpectedVelocity) {
  // Direction N(mu, s): E[(cos, sin)] = exp(-s^2 / 2) (cos mu, sin mu); speed independent.
  const double mu = 0.44, s = 0.17, speed = 7.0;
  const WindModel w(Distribution::normal(speed, 2.0), Distribution::normal(mu, s));
  const WindNodes nodes = w.nodes(32, 32);
  Vec2 mean = Vec2::Zero();
  double total = 0.0;
  for (const auto& n : nodes.nodes)
    mean += n.weight * n.velocity_ne, total += n.weight;
  EXPECT_NEAR(total, 1.0, 1e-12);
  // Negative speeds (P = Phi(-3.5)) are conditioned away: truncated-normal mean speed
  // mu + sigma phi(a) / Phi(a), a = 3.5. The 32 direction strata reproduce the circular mean to
  // ~1e-5 relative (their variance deficit), i.e. < 1e-4 m/s here.
  const double a = speed / 2.0;
  const double truncated =
      speed + 2.0 * std::exp(-0.5 * a * a) / std::sqrt(2 * kPi) / normal_cdf(a);
  const Vec2 expected = -truncated * std::exp(-0.5 * s * s) * Vec2(std::cos(mu), std::sin(mu));
  EXPECT_NEAR(mean.x(), expected.x(), 1e-3);
  EXPECT_NEAR(mean.y(), expected.y(), 1e-3);
  EXPECT_NEAR(nodes.rejected_weight, normal_cdf(-3.5), 1e-15);
}

TEST(WindModelTest, NegativeSpeedDrawsAreRejected) {
  const WindModel w(Distribution::normal(1.0, 1.0), Distribution::fixed(0.0));
  Rng rng(5);
  int rejected = 0;
  for (int i = 0; i < 10000; ++i)
    rejected += w.sample(rng).has_value() ? 0 : 1;
  // P = Phi(-1) = 0.1587; binomial sd over 10000 draws is 37, 4 sd = 146.
  EXPECT_NEAR(rejected, 1587, 146);
  // The quadrature conditions on a non-negative speed exactly and reports the tail.
  const WindNodes nodes = w.nodes(16, 1);
  EXPECT_NEAR(nodes.rejected_weight, normal_cdf(-1.0), 1e-15);
  for (const auto& n : nodes.nodes)
    EXPECT_LE(n.velocity_ne.x(), 0.0);                     // from the north: south
  EXPECT_LT(nodes.nodes.front().velocity_ne.norm(), 0.2);  // lowest stratum near zero
}

TEST(WindModelTest, HistogramDirectionsComeFromTheirSector) {
  WindDirectionHistogram h;
  h.weights = {0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0};  // all wind from the south (sector 4)
  const WindModel w(Distribution::fixed(5.0), h);
  Rng rng(2);
  for (int i = 0; i < 100; ++i) {
    const Vec2 v = *w.sample(rng);
    // From the south within +-22.5 degrees: moving north, angle within the sector.
    EXPECT_GT(v.x(), 5.0 * std::cos(kPi / 8) - 1e-12);
  }
  for (const auto& n : w.nodes(1, 32).nodes)
    EXPECT_GT(n.velocity_ne.x(), 0.0);
  EXPECT_NEAR(w.mean_velocity_ne().x(), 5.0, 1e-9);
  WindDirectionHistogram empty;
  EXPECT_THROW(WindModel(Distribution::fixed(5.0), empty), InputError);
  h.weights[1] = -1.0;
  EXPECT_THROW(WindModel(Distribution::fixed(5.0), h), InputError);
}

TEST(WindModelTest, UniformDirectionHasNoMeanWind) {
  const WindModel w(Distribution::fixed(5.0), Distribution::uniform(0.0, 2 * kPi));
  EXPECT_NEAR(w.mean_velocity_ne().norm(), 0.0, 1e-12);
  const auto nodes = w.nodes(1, 64);
  Vec2 mean = Vec2::Zero();
  for (const auto& n : nodes.nodes)
    mean += n.weight * n.velocity_ne;
  EXPECT_NEAR(mean.norm(), 0.0, 1e-12);
  EXPECT_THROW(w.nodes(0, 4), InputError);
}

}  // namespace
}  // namespace riskplan
