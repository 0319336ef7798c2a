#include "riskplan/core/physical_ranges.hpp"

#include <gtest/gtest.h>

#include <limits>

#include "riskplan/core/error.hpp"

namespace riskplan {
namespace {

TEST(PhysicalRange, ClosedAndOpenBounds) {
  EXPECT_TRUE(ranges::wind_speed_mps.contains(0.0));
  EXPECT_TRUE(ranges::wind_speed_mps.contains(100.0));
  EXPECT_FALSE(ranges::wind_speed_mps.contains(100.000001));
  EXPECT_FALSE(ranges::mass_kg.contains(0.0));  // open at 0: a vehicle has mass
  EXPECT_TRUE(ranges::mass_kg.contains(1e-3));
  EXPECT_FALSE(ranges::mass_kg.contains(1e308));
}

TEST(PhysicalRange, NeverContainsNanOrInfinity) {
  for (const PhysicalRange& r :
       {ranges::altitude_m, ranges::vertical_speed_mps, ranges::position_m}) {
    EXPECT_FALSE(r.contains(std::numeric_limits<double>::quiet_NaN()));
    EXPECT_FALSE(r.contains(std::numeric_limits<double>::infinity()));
    EXPECT_FALSE(r.contains(-std::numeric_limits<double>::infinity()));
  }
}

TEST(PhysicalRange, DescribesBoundsAndUnit) {
  EXPECT_EQ(ranges::mass_kg.describe(), "(0, 10000] kg");
  EXPECT_EQ(ranges::vertical_speed_mps.describe(), "[-300, 300] m/s");
  EXPECT_EQ(ranges::drag_coef.describe(), "[0, 10]");
}

TEST(PhysicalRange, RefusalNamesWhatValueAndRange) {
  try {
    require_in_range(150.5, ranges::wind_speed_mps, "--wind-speed-mps");
    FAIL() << "150.5 m/s accepted";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "--wind-speed-mps = 150.5 is outside the accepted range [0, 100] m/s");
  }
  EXPECT_NO_THROW(require_in_range(25.0, ranges::wind_speed_mps, "--wind-speed-mps"));
}

}  // namespace
}  // namespace riskplan
