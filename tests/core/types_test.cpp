#include "riskplan/core/types.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace riskplan {
namespace {

TEST(WrapPi, MapsIntoHalfOpenInterval) {
  EXPECT_DOUBLE_EQ(wrap_pi(kPi), kPi);
  EXPECT_DOUBLE_EQ(wrap_pi(-kPi), kPi);
  EXPECT_NEAR(wrap_pi(3.0 * kPi / 2.0), -kPi / 2.0, 1e-15);
  EXPECT_NEAR(wrap_pi(-5.0 * kPi / 2.0), -kPi / 2.0, 1e-15);
  for (double a = -20.0; a < 20.0; a += 0.37) {
    const double w = wrap_pi(a);
    EXPECT_GT(w, -kPi);
    EXPECT_LE(w, kPi);
    // Same direction: difference is a whole number of turns (1e-12: rounding of a few ops).
    EXPECT_NEAR(std::remainder(a - w, 2.0 * kPi), 0.0, 1e-12);
  }
}

TEST(WrapTwoPi, MapsIntoZeroToTwoPi) {
  EXPECT_DOUBLE_EQ(wrap_two_pi(0.0), 0.0);
  EXPECT_NEAR(wrap_two_pi(-kPi / 2.0), 3.0 * kPi / 2.0, 1e-15);
  EXPECT_LT(wrap_two_pi(-1e-18), 2.0 * kPi);
}

TEST(Degrees, RoundTrip) {
  EXPECT_DOUBLE_EQ(deg_to_rad(180.0), kPi);
  EXPECT_DOUBLE_EQ(rad_to_deg(deg_to_rad(37.5)), 37.5);
}

}  // namespace
}  // namespace riskplan
