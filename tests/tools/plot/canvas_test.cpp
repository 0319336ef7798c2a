#include "canvas.hpp"

#include <gtest/gtest.h>

#include "riskplan/plot/figure.hpp"

namespace riskplan::plot {
namespace {

TEST(Canvas, TextIsMeasuredInARealFontWithProportionalWidths) {
  const Measure m;
  // A proportional font: "i" is narrower than "W"; non-ASCII glyphs have width too.
  EXPECT_GT(m.width("W"), m.width("i"));
  EXPECT_GT(m.width("λ"), 0.0);
  EXPECT_NEAR(m.width("gg"), 2.0 * m.width("g"), 0.5);  // advance widths add (sub-pixel)
  EXPECT_GT(m.width("goal", 2.0 * kFontSize), 1.9 * m.width("goal"));
}

TEST(Canvas, RenderedFigureStartsWhiteAndShowsWhatWasDrawn) {
  const Image image = render_figure(40, 20, [](cairo_t* cr) {
    cairo_rectangle(cr, 0, 0, 10, 20);
    set_colour(cr, {10, 200, 30});
    cairo_fill(cr);
  });
  EXPECT_EQ(image.width(), 40);
  EXPECT_EQ(image.at(5, 10), (Rgb{10, 200, 30}));
  EXPECT_EQ(image.at(30, 10), (Rgb{255, 255, 255}));
}

TEST(Canvas, TextLeavesInkWhereItIsDrawn) {
  const Image image = render_figure(80, 30, [](cairo_t* cr) {
    set_colour(cr, {0, 0, 0});
    draw_text(cr, 5, 5, "goal", HAlign::left, VAlign::top);
  });
  int dark = 0, right = 0;
  for (int y = 0; y < 30; ++y)
    for (int x = 0; x < 80; ++x) {
      const bool ink = image.at(x, y).r < 128;
      dark += ink;
      right += ink && x > 60;  // "goal" at 13 px is about 30 px wide
    }
  EXPECT_GT(dark, 30);
  EXPECT_EQ(right, 0);
}

}  // namespace
}  // namespace riskplan::plot
