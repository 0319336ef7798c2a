#include "riskplan/plot/draw.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace riskplan::plot {
namespace {

constexpr Rgb kInk{0, 0, 0};

int count(const Image& image, Rgb colour) {
  int n = 0;
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x)
      n += image.at(x, y) == colour;
  return n;
}

TEST(Draw, PolygonFillsThePixelsWhoseCentresAreInside) {
  Image image(50, 50);
  // A square with corners on pixel edges covers exactly its area in pixels.
  const std::vector<Vec2> square{{10, 10}, {30, 10}, {30, 25}, {10, 25}};
  fill_polygon(image, square, kInk, 1.0);
  EXPECT_EQ(count(image, kInk), 20 * 15);
  EXPECT_EQ(image.at(10, 10), kInk);
  EXPECT_EQ(image.at(30, 10), (Rgb{255, 255, 255}));
}

TEST(Draw, NonConvexPolygonLeavesItsNotchEmpty) {
  Image image(40, 40);
  // An L: a 20 x 20 square without its top-right 10 x 10 quarter.
  const std::vector<Vec2> ell{{0, 0}, {10, 0}, {10, 10}, {20, 10}, {20, 20}, {0, 20}};
  fill_polygon(image, ell, kInk, 1.0);
  EXPECT_EQ(count(image, kInk), 300);
  EXPECT_EQ(image.at(15, 5), (Rgb{255, 255, 255}));
}

TEST(Draw, DiscAreaIsCloseToPiRSquared) {
  Image image(100, 100);
  fill_disc(image, 50.0, 50.0, 20.0, kInk);
  // Pixel centres inside a circle of radius 20: the count differs from pi r^2 by about the
  // perimeter's worth of partly covered pixels at most (2 pi r ~ 126).
  EXPECT_NEAR(count(image, kInk), M_PI * 400.0, 2.0 * M_PI * 20.0);
}

TEST(Draw, DashedLineHasGapsAndClips) {
  Image image(100, 10);
  draw_dashed(image, {0, 5}, {100, 5}, kInk, 1, ClipRect{0, 0, 60, 10});
  int on = 0, switches = 0;
  for (int x = 0; x < 100; ++x) {
    on += image.at(x, 5) == kInk;
    if (x > 0 && (image.at(x, 5) == kInk) != (image.at(x - 1, 5) == kInk))
      ++switches;
  }
  EXPECT_GT(switches, 4);  // 8 on / 6 off over 60 pixels: at least four dashes
  EXPECT_LT(on, 60);
  for (int x = 60; x < 100; ++x)
    EXPECT_NE(image.at(x, 5), kInk) << "drawn outside the clip rectangle at " << x;
}

TEST(Draw, PathIsAsThickAsAsked) {
  Image image(40, 40);
  draw_path(image, std::vector<Vec2>{{5.5, 20.5}, {35.5, 20.5}}, kInk, 3);
  int column = 0;
  for (int y = 0; y < 40; ++y)
    column += image.at(20, y) == kInk;
  EXPECT_EQ(column, 3);
}

TEST(Draw, ShapesFarOffTheImageAreClippedNotWalked) {
  Image image(20, 20);
  // A line from far away through the image still draws its visible part.
  draw_path(image, std::vector<Vec2>{{-1e12, 10.5}, {1e12, 10.5}}, kInk, 1);
  EXPECT_EQ(image.at(0, 10), kInk);
  EXPECT_EQ(image.at(19, 10), kInk);
  const int row = count(image, kInk);
  EXPECT_EQ(row, 20);
  fill_disc(image, 1e15, -1e15, 3.0, kInk);
  fill_polygon(image, std::vector<Vec2>{{-1e13, -1e13}, {1e13, -1e13}, {0, 1e13}}, kInk, 1.0);
  EXPECT_EQ(count(image, kInk), 400);  // the huge triangle covers every pixel
}

TEST(Draw, BlitCopiesAtTheOffsetAndClips) {
  Image target(10, 10);
  Image source(4, 4, {1, 2, 3});
  blit(target, source, 8, 8);
  EXPECT_EQ(target.at(8, 8), (Rgb{1, 2, 3}));
  EXPECT_EQ(target.at(9, 9), (Rgb{1, 2, 3}));
  EXPECT_EQ(target.at(7, 7), (Rgb{255, 255, 255}));
  EXPECT_EQ(count(target, {1, 2, 3}), 4);
}

TEST(Draw, RectOutlineIsOnePixelWide) {
  Image image(20, 20);
  stroke_rect(image, 2, 3, 10, 5, kInk);
  EXPECT_EQ(count(image, kInk), 2 * 10 + 2 * 3);
}

}  // namespace
}  // namespace riskplan::plot
