#include "riskplan/plot/draw.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace riskplan::plot {
namespace {

// Stamps a thickness x thickness square centred on p.
void stamp(Image& image, const Vec2& p, int thickness, Rgb colour, const ClipRect& clip) {
  const int x0 = static_cast<int>(std::floor(p.x() - 0.5 * (thickness - 1)));
  const int y0 = static_cast<int>(std::floor(p.y() - 0.5 * (thickness - 1)));
  for (int dy = 0; dy < thickness; ++dy)
    for (int dx = 0; dx < thickness; ++dx)
      if (clip.contains(x0 + dx, y0 + dy))
        image.set(x0 + dx, y0 + dy, colour);
}

// Walks a segment in half-pixel steps, calling draw(point, distance from a).
template <typename Draw>
void walk(const Vec2& a, const Vec2& b, Draw&& draw) {
  const double len = (b - a).norm();
  if (!std::isfinite(len))
    return;
  const int steps = std::max(1, static_cast<int>(std::ceil(len * 2.0)));
  for (int s = 0; s <= steps; ++s) {
    const double f = static_cast<double>(s) / steps;
    draw(a + (b - a) * f, f * len);
  }
}

// Clips segment a-b to the rectangle [lo, hi]^2 (Liang-Barsky); false when nothing is left. Keeps
// pixel walks short and every later int conversion in range for points far off the image.
bool clip_segment(Vec2& a, Vec2& b, const Vec2& lo, const Vec2& hi) {
  double t0 = 0.0, t1 = 1.0;
  const Vec2 d = b - a;
  for (int k = 0; k < 2; ++k) {
    for (const auto& [p, q] : {std::pair{-d[k], a[k] - lo[k]}, std::pair{d[k], hi[k] - a[k]}}) {
      if (p == 0.0) {
        if (q < 0.0)
          return false;
        continue;
      }
      const double r = q / p;
      if (p < 0.0)
        t0 = std::max(t0, r);
      else
        t1 = std::min(t1, r);
      if (t0 > t1)
        return false;
    }
  }
  const Vec2 a0 = a;
  a = a0 + t0 * d;
  b = a0 + t1 * d;
  return true;
}

// The image rectangle with a margin of `pad` pixels.
std::pair<Vec2, Vec2> image_box(const Image& image, double pad) {
  return {Vec2(-pad, -pad), Vec2(image.width() + pad, image.height() + pad)};
}

}  // namespace

void fill_rect(Image& image, int x, int y, int width, int height, Rgb colour) {
  for (int v = std::max(0, y); v < std::min(image.height(), y + height); ++v)
    for (int u = std::max(0, x); u < std::min(image.width(), x + width); ++u)
      image.set(u, v, colour);
}

void stroke_rect(Image& image, int x, int y, int width, int height, Rgb colour) {
  if (width <= 0 || height <= 0)
    return;
  fill_rect(image, x, y, width, 1, colour);
  fill_rect(image, x, y + height - 1, width, 1, colour);
  fill_rect(image, x, y, 1, height, colour);
  fill_rect(image, x + width - 1, y, 1, height, colour);
}

void fill_disc(Image& image, double cx, double cy, double radius, Rgb colour) {
  if (!(cx + radius >= 0.0 && cy + radius >= 0.0 && cx - radius <= image.width() &&
        cy - radius <= image.height()))
    return;  // off the image (or NaN): nothing to draw
  const int x0 = static_cast<int>(std::floor(cx - radius)), x1 = static_cast<int>(cx + radius);
  const int y0 = static_cast<int>(std::floor(cy - radius)), y1 = static_cast<int>(cy + radius);
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x)
      if (std::hypot(x + 0.5 - cx, y + 0.5 - cy) <= radius)
        image.set(x, y, colour);
}

void fill_polygon(Image& image, std::span<const Vec2> poly, Rgb colour, double alpha) {
  if (poly.size() < 3)
    return;
  double y_lo = INFINITY, y_hi = -INFINITY;
  for (const Vec2& p : poly) {
    y_lo = std::min(y_lo, p.y());
    y_hi = std::max(y_hi, p.y());
  }
  if (!(y_hi >= 0.0 && y_lo <= image.height()))
    return;
  const int ya = static_cast<int>(std::floor(std::max(0.0, y_lo)));
  const int yb = static_cast<int>(std::ceil(std::min<double>(image.height() - 1, y_hi)));
  std::vector<double> xs;
  for (int y = ya; y <= yb; ++y) {
    const double cy = y + 0.5;
    xs.clear();
    for (std::size_t i = 0; i < poly.size(); ++i) {
      const Vec2& a = poly[i];
      const Vec2& b = poly[(i + 1) % poly.size()];
      // Half-open rule on y so a vertex on the scan line is counted once.
      if ((a.y() <= cy) != (b.y() <= cy))
        xs.push_back(a.x() + (cy - a.y()) / (b.y() - a.y()) * (b.x() - a.x()));
    }
    for (double& x : xs)
      x = std::clamp(x, -1.0, image.width() + 1.0);
    std::sort(xs.begin(), xs.end());
    for (std::size_t k = 0; k + 1 < xs.size(); k += 2) {
      const int xa = std::max(0, static_cast<int>(std::ceil(xs[k] - 0.5)));
      const int xb = std::min(image.width() - 1, static_cast<int>(std::ceil(xs[k + 1] - 0.5)) - 1);
      for (int x = xa; x <= xb; ++x)
        image.blend(x, y, colour, alpha);
    }
  }
}

void draw_path(Image& image, std::span<const Vec2> points, Rgb colour, int thickness,
               const ClipRect& clip) {
  const auto [lo, hi] = image_box(image, thickness + 2.0);
  for (std::size_t i = 0; i + 1 < points.size(); ++i) {
    Vec2 a = points[i], b = points[i + 1];
    if (clip_segment(a, b, lo, hi))
      walk(a, b,
           [&](const Vec2& p, double) { stamp(image, p, std::max(1, thickness), colour, clip); });
  }
}

void draw_dashed(Image& image, const Vec2& from, const Vec2& to, Rgb colour, int thickness,
                 const ClipRect& clip) {
  Vec2 a = from, b = to;
  const auto [lo, hi] = image_box(image, thickness + 2.0);
  if (!clip_segment(a, b, lo, hi))
    return;
  walk(a, b, [&](const Vec2& p, double d) {
    if (std::fmod(d, 14.0) < 8.0)
      stamp(image, p, std::max(1, thickness), colour, clip);
  });
}

void blit(Image& target, const Image& source, int x, int y) {
  for (int v = 0; v < source.height(); ++v)
    for (int u = 0; u < source.width(); ++u)
      target.set(x + u, y + v, source.at(u, v));
}

}  // namespace riskplan::plot
