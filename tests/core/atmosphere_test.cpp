#include "riskplan/core/atmosphere.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "riskplan/core/error.hpp"

namespace riskplan {
namespace {

// ISA table values (ICAO Doc 7488, geopotential altitude): 1.2250 at 0 m, 1.1116 at 1000 m,
// 0.7361 at 5000 m, 0.3639 at 11000 m. Tabulated to 4 decimals, hence the 1e-4 tolerance.
TEST(IsaDensity, MatchesStandardTable) {
  EXPECT_NEAR(isa_density_kgpm3(0.0), 1.2250, 1e-4);
  EXPECT_NEAR(isa_density_kgpm3(1000.0), 1.1116, 1e-4);
  EXPECT_NEAR(isa_density_kgpm3(5000.0), 0.7361, 1e-4);
  EXPECT_NEAR(isa_density_kgpm3(11000.0), 0.3639, 1e-4);
}

TEST(IsaDensity, DecreasesWithAltitude) {
  EXPECT_GT(isa_density_kgpm3(50.0), isa_density_kgpm3(150.0));
}

TEST(IsaDensity, RefusesAltitudesOutsideTheTroposphereAndNan) {
  EXPECT_THROW(isa_density_kgpm3(12000.0), InputError);
  EXPECT_THROW(isa_density_kgpm3(-1000.0), InputError);
  EXPECT_THROW(isa_density_kgpm3(std::nan("")), InputError);
}

TEST(IsaDensitySlope, MatchesACentralDifferenceOfTheDensity) {
  for (double h : {-400.0, 0.0, 120.0, 3000.0, 10900.0}) {
    const double step = 1.0;  // [m]
    const double fd = (isa_density_kgpm3(h + step) - isa_density_kgpm3(h - step)) / (2.0 * step);
    const double slope = isa_density_slope_kgpm4(h);
    EXPECT_LT(slope, 0.0);
    // Relative error of the central difference: step^2 (d3 rho) / (6 d rho) ~ 1e-9 for a 1 m
    // step (the density's scale height is ~10 km), and rounding eps rho / (step d rho) ~ 1e-12.
    EXPECT_NEAR(slope, fd, 1e-7 * std::abs(fd)) << h;
  }
  EXPECT_THROW(isa_density_slope_kgpm4(12000.0), InputError);
}

TEST(IsaDensityCurvature, MatchesACentralDifferenceOfTheSlope) {
  for (double h : {-400.0, 0.0, 120.0, 3000.0, 10900.0}) {
    const double step = 1.0;  // [m]
    const double fd =
        (isa_density_slope_kgpm4(h + step) - isa_density_slope_kgpm4(h - step)) / (2.0 * step);
    const double curvature = isa_density_curvature_kgpm5(h);
    EXPECT_GT(curvature, 0.0);
    // As for the slope: truncation ~1e-9 relative over a 10 km scale height, rounding ~1e-8
    // (the slope is ~1e-4 kg/m^4 and changes by ~1e-8 of itself per metre).
    EXPECT_NEAR(curvature, fd, 1e-6 * std::abs(fd)) << h;
  }
  EXPECT_THROW(isa_density_curvature_kgpm5(-1000.0), InputError);
}

}  // namespace
}  // namespace riskplan
