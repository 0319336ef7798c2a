#include "riskplan/risk/descent/flyaway.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "riskplan/core/error.hpp"
#include "riskplan/core/wind.hpp"

namespace riskplan {
namespace {

FlyawayParams params(const Vec2& wind) {
  FlyawayParams p;
  p.max_range_m = 10000.0;
  p.cruise_speed_mps = 21.0;
  p.beta = 0.3;
  p.sigma_va_m = 1500.0;
  p.wind_ne = wind;
  p.mass_kg = 16.0;
  p.impact_speed_mps = 16.0;
  p.impact_angle_rad = std::atan(1.0 / 12.0);
  return p;
}

struct Moments {
  double mass = 0.0;
  Vec2 mean = Vec2::Zero();
  double mean_radius = 0.0;
};

/// Midpoint rule on 25 m cells over +-25 km (f vanishes beyond 10 km / (1 - 1/3) = 15 km, g
/// beyond 6 sigma = 9 km).
Moments integrate(const FlyawayDensity& d) {
  Moments m;
  const double h = 25.0;
  for (double n = -25000 + h / 2; n < 25000; n += h) {
    for (double e = -25000 + h / 2; e < 25000; e += h) {
      const Vec2 p(n, e);
      const double w = d.density(p) * h * h;
      m.mass += w;
      m.mean += w * p;
      m.mean_radius += w * p.norm();
    }
  }
  return m;
}

TEST(FlyawayTest, DensityIntegratesToOneOnAFineGrid) {
  const FlyawayDensity calm(params(Vec2::Zero()));
  const FlyawayDensity windy(params(wind_velocity_ne(0.0, 7.0)));
  // The midpoint rule on 25 m cells errs at the cone's apex and rim, ~(h / R)^2 ~ 1e-5.
  EXPECT_NEAR(integrate(calm).mass, 1.0, 1e-4);
  EXPECT_NEAR(integrate(windy).mass, 1.0, 1e-4);
  // The closed-form integral of f (eq 3) in calm air is the cone volume pi R^3 / 3.
  EXPECT_NEAR(calm.linear_part_integral(), kPi * 1e12 / 3.0, 1e-3);
}

TEST(FlyawayTest, WindMovesMassDownwind) {
  const FlyawayDensity calm(params(Vec2::Zero()));
  const FlyawayDensity windy(params(wind_velocity_ne(0.0, 7.0)));  // from the north
  const Moments c = integrate(calm), w = integrate(windy);
  EXPECT_NEAR(c.mean.norm(), 0.0, 1.0);  // symmetric
  EXPECT_LT(w.mean.x(), -500.0);         // mass moved south, well beyond grid error
  EXPECT_NEAR(w.mean.y(), 0.0, 1.0);
  EXPECT_GT(windy.density(Vec2(-12000, 0)), 0.0);    // reach grows downwind ...
  EXPECT_EQ(windy.linear_part(Vec2(9000, 0)), 0.0);  // ... and shrinks upwind (10 km / (4/3))
  EXPECT_GT(calm.linear_part(Vec2(9000, 0)), 0.0);
}

TEST(FlyawayTest, MeanDistanceClosedFormMatchesIntegration) {
  for (const Vec2& wind : {Vec2(Vec2::Zero()), wind_velocity_ne(1.0, 7.0)}) {
    const FlyawayDensity d(params(wind));
    // Same 25 m midpoint rule as above: ~1e-4 relative.
    EXPECT_NEAR(integrate(d).mean_radius, d.mean_distance_m(), 1e-3 * d.mean_distance_m());
  }
}

TEST(FlyawayTest, SamplesFollowTheDensity) {
  const FlyawayDensity d(params(wind_velocity_ne(0.0, 7.0)));
  Rng rng(11);
  const int n = 40000;
  double radius = 0.0, north = 0.0;
  for (int i = 0; i < n; ++i) {
    const Vec2 p = d.sample(rng);
    radius += p.norm() / n;
    north += p.x() / n;
  }
  const Moments m = integrate(d);
  // Standard error of the mean of radius/position is sd / sqrt(n) ~ 5000 / 200 = 25 m: 4 se.
  EXPECT_NEAR(radius, d.mean_distance_m(), 100.0);
  EXPECT_NEAR(north, m.mean.x(), 100.0);
}

TEST(FlyawayTest, InvalidParametersAreRefused) {
  FlyawayParams p = params(wind_velocity_ne(0.0, 21.0));  // wind as fast as the aircraft
  try {
    (void)FlyawayDensity{p};
    ADD_FAILURE() << "a wind faster than the flyaway was accepted";
  } catch (const InputError& e) {
    // Both speeds as numbers a user reads (not "21.000000"), and the keys they come from.
    const std::string what = e.what();
    EXPECT_NE(what.find("mean wind speed 21 m/s (a mission's wind.speed_mps)"), std::string::npos)
        << what;
    EXPECT_NE(what.find("cruise_speed_mps"), std::string::npos) << what;
  }
  p = params(Vec2::Zero());
  p.beta = 1.5;
  EXPECT_THROW(FlyawayDensity{p}, InputError);
  p = params(Vec2::Zero());
  p.sigma_va_m = 0.0;
  EXPECT_THROW(FlyawayDensity{p}, InputError);
}

}  // namespace
}  // namespace riskplan
