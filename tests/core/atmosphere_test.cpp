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

}  // namespace
}  // namespace riskplan
