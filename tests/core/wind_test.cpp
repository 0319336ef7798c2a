#include "riskplan/core/wind.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "riskplan/core/error.hpp"

namespace riskplan {
namespace {

TEST(WindVelocity, WindFromTheNorthBlowsSouth) {
  const Vec2 v = wind_velocity_ne(0.0, 5.0);
  EXPECT_NEAR(v.x(), -5.0, 1e-12);  // north component
  EXPECT_NEAR(v.y(), 0.0, 1e-12);
}

TEST(WindVelocity, WindFromTheWestBlowsEast) {
  const Vec2 v = wind_velocity_ne(deg_to_rad(270.0), 3.0);
  EXPECT_NEAR(v.x(), 0.0, 1e-12);
  EXPECT_NEAR(v.y(), 3.0, 1e-12);
}

// 003/004 write psi as the direction the air moves to, counter-clockwise from east.
TEST(PsiConvention, MatchesTheVelocityDirection) {
  for (double from_deg = 0.0; from_deg < 360.0; from_deg += 15.0) {
    const double from = deg_to_rad(from_deg);
    const Vec2 v = wind_velocity_ne(from, 1.0);
    const double psi = psi_from_meteorological(from);
    // psi counter-clockwise from east: east = cos psi, north = sin psi (1e-12: rounding).
    EXPECT_NEAR(v.y(), std::cos(psi), 1e-12) << from_deg;
    EXPECT_NEAR(v.x(), std::sin(psi), 1e-12) << from_deg;
    EXPECT_NEAR(meteorological_from_psi(psi), wrap_two_pi(from), 1e-12) << from_deg;
  }
}

TEST(PsiConvention, NamedDirections) {
  EXPECT_NEAR(psi_from_meteorological(deg_to_rad(270.0)), 0.0, 1e-12);        // to the east
  EXPECT_NEAR(psi_from_meteorological(0.0), -kPi / 2.0, 1e-12);               // to the south
  EXPECT_NEAR(psi_from_meteorological(deg_to_rad(180.0)), kPi / 2.0, 1e-12);  // to the north
}

TEST(Wind, ValidateRefusesNegativeSpeed) {
  Wind wind;
  wind.speed_mps = -1.0;
  EXPECT_THROW(wind.validate(), InputError);
  wind.speed_mps = 1.0;
  wind.speed_std_mps = std::nan("");
  EXPECT_THROW(wind.validate(), InputError);
}

}  // namespace
}  // namespace riskplan
