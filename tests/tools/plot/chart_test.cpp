#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "riskplan/core/error.hpp"
#include "riskplan/plot/figure.hpp"
#include "riskplan_test/support.hpp"

namespace riskplan::plot {
namespace {

Rgb pixel_at(const Image& image, const Vec2& px) {
  return image.at(static_cast<int>(std::floor(px.x())), static_cast<int>(std::floor(px.y())));
}

TEST(LineChart, LogAxisSpacesDecadesEvenlyAndPointsSitOnThem) {
  LineChart chart;
  chart.log_y = true;
  chart.series.push_back({"risk", {30.0, 60.0, 90.0}, {1e-7, 1e-6, 1e-5}, Rgb{200, 0, 200}});
  const ChartFrame f = chart.frame();
  EXPECT_NEAR(f.y_pixel(1e-6) - f.y_pixel(1e-7), f.y_pixel(1e-5) - f.y_pixel(1e-6), 1e-9);
  EXPECT_LT(f.y_pixel(1e-5), f.y_pixel(1e-7));  // larger values higher up
  const Image image = chart.render();
  for (std::size_t i = 0; i < 3; ++i)
    EXPECT_EQ(pixel_at(image, {f.x_pixel(chart.series[0].x[i]), f.y_pixel(chart.series[0].y[i])}),
              (Rgb{200, 0, 200}));
}

TEST(LineChart, ReferenceLineIsDashedAtItsValue) {
  LineChart chart;
  chart.log_y = true;
  chart.series.push_back({"a", {0.0, 1.0}, {1e-8, 1e-4}, std::nullopt});
  chart.reference_lines.push_back({1e-6, "1e-6 per h"});
  const ChartFrame f = chart.frame();
  const Image image = chart.render();
  const int row = static_cast<int>(std::floor(f.y_pixel(1e-6)));
  const Rgb grey{70, 70, 70};
  int on = 0, gaps = 0;
  // Across the left half, away from the series line and the label at the right end.
  for (int x = f.left + 2; x < f.left + f.width / 3; ++x) {
    const bool is = image.at(x, row) == grey || image.at(x, row + 1) == grey;
    on += is;
    gaps += !is;
  }
  EXPECT_GT(on, 0);
  EXPECT_GT(gaps, 0);
}

TEST(LineChart, LongLegendMovesBelowThePlot) {
  LineChart chart;
  chart.series.push_back({"a", {0.0, 1.0}, {1.0, 2.0}, std::nullopt});
  const ChartFrame short_names = chart.frame();
  EXPECT_GT(short_names.legend_left, short_names.left + short_names.width);
  chart.series[0].name = std::string(40, 'x');  // 480 px at scale 2: over a third of 900
  const ChartFrame long_names = chart.frame();
  EXPECT_GT(long_names.legend_top, long_names.top + long_names.height);
  EXPECT_GT(long_names.width, short_names.width);  // the plot takes the freed width
  const Image image = chart.render();
  int legend_ink = 0;  // the legend line swatch, below the frame
  for (int y = long_names.legend_top; y < long_names.legend_top + 22; ++y)
    for (int x = long_names.legend_left; x < long_names.legend_left + 24; ++x)
      legend_ink += image.at(x, y) == series_colour(0);
  EXPECT_GT(legend_ink, 0);
}

TEST(LineChart, BadInputThrowsInputError) {
  LineChart chart;
  EXPECT_THROW(chart.render(), InputError);  // nothing to draw
  chart.series.push_back({"a", {1.0, 2.0}, {1.0}, std::nullopt});
  EXPECT_THROW(chart.render(), InputError);  // x and y differ in length
  chart.series[0].y = {std::nan(""), std::nan("")};
  EXPECT_THROW(chart.render(), InputError);  // no finite point
  chart.series[0].y = {-1.0, 0.0};
  chart.log_y = true;
  EXPECT_THROW(chart.render(), InputError);  // nothing positive on a log axis
  chart.series[0].y = {1.0, 2.0};
  chart.reference_lines.push_back({0.0, "zero"});
  EXPECT_THROW(chart.render(), InputError);  // a reference at 0 on a log axis
  chart.reference_lines.clear();
  EXPECT_THROW(chart.render(100, 100), InputError);
  EXPECT_NO_THROW(chart.render());
}

TEST(BarChart, BarHeightsFollowTheirValues) {
  BarChart chart;
  chart.labels = {"0", "1", "2", "3"};
  chart.values = {1.0, 4.0, 0.0, 2.5};
  const ChartFrame f = chart.frame();
  const Image image = chart.render();
  const Rgb bar = series_colour(0);
  for (std::size_t i = 0; i < 4; ++i) {
    const int x = static_cast<int>(f.x_pixel(static_cast<double>(i)));
    int height = 0;
    for (int y = f.top; y < f.top + f.height; ++y)
      height += image.at(x, y) == bar;
    // Bar tops are rounded to whole pixels.
    EXPECT_NEAR(height, f.y_pixel(0.0) - f.y_pixel(chart.values[i]), 1.0) << i;
  }
}

TEST(BarChart, BadInputThrowsInputError) {
  BarChart chart;
  EXPECT_THROW(chart.render(), InputError);
  chart.labels = {"a", "b"};
  chart.values = {1.0};
  EXPECT_THROW(chart.render(), InputError);
  chart.values = {1.0, -2.0};
  EXPECT_THROW(chart.render(), InputError);
  chart.values = {1.0, std::nan("")};
  EXPECT_THROW(chart.render(), InputError);
  chart.values = {0.0, 0.0};
  chart.log_y = true;
  EXPECT_THROW(chart.render(), InputError);
}

TEST(LineChart, MoreThanSixSeriesBecomeSmallMultiplesByPanel) {
  LineChart chart;
  for (int p = 0; p < 4; ++p)
    for (int k = 0; k < 2; ++k) {
      Series s{"line " + std::to_string(k), {0.0, 1.0}, {1.0 + k, 2.0 + p}, std::nullopt};
      s.panel = "panel " + std::to_string(p);
      chart.series.push_back(s);
    }
  ASSERT_TRUE(chart.small_multiples());
  const ChartFrame single = [] {
    LineChart one;
    one.series.push_back({"a", {0.0, 1.0}, {1.0, 2.0}, std::nullopt});
    return one.frame();
  }();
  const ChartFrame first = chart.frame();
  // Four panels in a 2 x 2 grid: the first is less than half as wide as a single plot.
  EXPECT_LT(first.width, single.width / 2);
  EXPECT_LT(first.height, single.height / 2);
  // The legend sits outside every panel, to the right.
  EXPECT_GT(first.legend_left, first.left + 2 * first.width);
  // Six series stay one chart.
  chart.series.resize(6);
  EXPECT_FALSE(chart.small_multiples());
  EXPECT_NO_THROW(chart.render());
}

TEST(LineChart, SvgTextIsAnSvgDocumentOfTheRequestedSize) {
  LineChart chart;
  chart.series.push_back({"a", {0.0, 1.0}, {1.0, 2.0}, std::nullopt});
  const std::string svg = chart.svg(640, 400);
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("width=\"640"), std::string::npos);
  EXPECT_NE(svg.find("height=\"400"), std::string::npos);
  EXPECT_THROW(LineChart{}.svg(), InputError);
}

TEST(LineChart, FlaggedPointsAreCrossedInRedAndLabelsWritten) {
  LineChart chart;
  Series s{"a", {0.0, 1.0, 2.0}, {1.0, 2.0, 3.0}, Rgb{0, 0, 200}};
  s.flagged = {false, true, false};
  s.point_labels = {"", "λ = 10", ""};
  chart.series.push_back(s);
  const ChartFrame f = chart.frame();
  const Image image = chart.render();
  const auto reddish = [&](double x, double y) {
    int n = 0;
    for (int dy = -4; dy <= 4; ++dy)
      for (int dx = -4; dx <= 4; ++dx) {
        const Rgb c = image.at(static_cast<int>(x) + dx, static_cast<int>(y) + dy);
        n += c.r > 150 && c.g < 80 && c.b < 80;
      }
    return n;
  };
  EXPECT_GT(reddish(f.x_pixel(1.0), f.y_pixel(2.0)), 5);
  EXPECT_EQ(reddish(f.x_pixel(0.0), f.y_pixel(1.0)), 0);
  EXPECT_EQ(reddish(f.x_pixel(2.0), f.y_pixel(3.0)), 0);
  chart.series[0].flagged = {true};
  EXPECT_THROW(chart.render(), InputError);  // one flag per point
  chart.series[0].flagged.clear();
  chart.series[0].point_labels = {"x"};
  EXPECT_THROW(chart.render(), InputError);
}

}  // namespace
}  // namespace riskplan::plot
