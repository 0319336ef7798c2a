#include "chart_support.hpp"

#include <gtest/gtest.h>

#include "riskplan/core/error.hpp"

namespace riskplan::plot {
namespace {

TEST(ChartSupport, TicksAreRoundStepsInsideTheRange) {
  EXPECT_DOUBLE_EQ(nice_step(10.0, 5), 2.0);
  EXPECT_DOUBLE_EQ(nice_step(0.7, 6), 0.2);
  const auto t = linear_ticks(-1000.0, 2000.0, 6);
  ASSERT_FALSE(t.empty());
  EXPECT_DOUBLE_EQ(t.front(), -1000.0);
  EXPECT_DOUBLE_EQ(t.back(), 2000.0);
  EXPECT_DOUBLE_EQ(t[1] - t[0], 500.0);
  const auto d = decade_ticks(2e-9, 5e-4);
  ASSERT_EQ(d.size(), 5u);  // 1e-8 .. 1e-4
  EXPECT_DOUBLE_EQ(d.front(), 1e-8);
}

TEST(ChartSupport, SizesOutsideTheLimitsAreRefused) {
  EXPECT_THROW(require_size(199, 400, "chart"), InputError);
  EXPECT_THROW(require_size(400, 8001, "chart"), InputError);
  EXPECT_NO_THROW(require_size(200, 150, "chart"));
}

TEST(ChartSupport, LegendIsAsWideAsItsLongestText) {
  const int short_w = legend_width({{LegendEntry::Swatch::line, {}, "a"}});
  const int long_w = legend_width({{LegendEntry::Swatch::line, {}, "a"},
                                   {LegendEntry::Swatch::fill, {}, "a much longer entry"}});
  EXPECT_GT(short_w, kSwatch);
  EXPECT_GT(long_w, short_w + 50);
}

}  // namespace
}  // namespace riskplan::plot
