#pragma once
// Drawing in image pixel coordinates (x right, y down, pixel centres at +0.5): rectangles,
// discs, filled polygons, thick and dashed lines. Everything clips to the image (and to an
// optional rectangle), so callers may draw partly outside.

#include <span>

#include "riskplan/core/types.hpp"
#include "riskplan/plot/png_writer.hpp"

namespace riskplan::plot {

/// Pixels x in [left, right), y in [top, bottom) that drawing may touch.
struct ClipRect {
  int left = -1000000;
  int top = -1000000;
  int right = 1000000;
  int bottom = 1000000;
  bool contains(int x, int y) const { return x >= left && x < right && y >= top && y < bottom; }
};

/// Fills the width x height rectangle whose top-left pixel is (x, y); empty for width or
/// height <= 0.
void fill_rect(Image& image, int x, int y, int width, int height, Rgb colour);
/// The one-pixel outline of that rectangle.
void stroke_rect(Image& image, int x, int y, int width, int height, Rgb colour);
/// Fills the pixels whose centres lie within `radius` of (cx, cy).
void fill_disc(Image& image, double cx, double cy, double radius, Rgb colour);
/// Fills a polygon by the even-odd rule (pixel centres inside), blended with opacity alpha in
/// [0, 1]; fewer than 3 points draw nothing.
void fill_polygon(Image& image, std::span<const Vec2> polygon_px, Rgb colour, double alpha);
/// A polyline `thickness` pixels wide through pixel points.
void draw_path(Image& image, std::span<const Vec2> points_px, Rgb colour, int thickness,
               const ClipRect& clip = {});
/// A dashed line (8 pixels on, 6 off) from a to b.
void draw_dashed(Image& image, const Vec2& a, const Vec2& b, Rgb colour, int thickness,
                 const ClipRect& clip = {});
/// Copies `source` into `target` with its top-left pixel at (x, y).
void blit(Image& target, const Image& source, int x, int y);

}  // namespace riskplan::plot
