#include "riskplan/plot/map_plot.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "riskplan/core/error.hpp"

namespace riskplan::plot {

MapView::MapView(const GridGeometry& geometry, int max_pixels) : geometry_(geometry) {
  geometry_.validate();
  if (max_pixels < 16)
    throw InputError("map view needs at least 16 pixels, got " + std::to_string(max_pixels));
  const double w = geometry_.east_m() - geometry_.west_m;
  const double h = geometry_.north_m - geometry_.south_m();
  metres_per_pixel_ = std::max(w, h) / max_pixels;
  width_ = std::max(1, static_cast<int>(std::lround(w / metres_per_pixel_)));
  height_ = std::max(1, static_cast<int>(std::lround(h / metres_per_pixel_)));
}

Vec2 MapView::to_pixel(const Vec2& p) const {
  return {(p.y() - geometry_.west_m) / metres_per_pixel_,
          (geometry_.north_m - p.x()) / metres_per_pixel_};
}

Vec2 MapView::to_map(int x, int y) const {
  return {geometry_.north_m - (y + 0.5) * metres_per_pixel_,
          geometry_.west_m + (x + 0.5) * metres_per_pixel_};
}

namespace {

Rgb lerp(Rgb a, Rgb b, double t) {
  auto m = [t](std::uint8_t x, std::uint8_t y) {
    return static_cast<std::uint8_t>(std::lround(x + t * (y - x)));
  };
  return {m(a.r, b.r), m(a.g, b.g), m(a.b, b.b)};
}

}  // namespace

Rgb heat_colour(double t) {
  const double u = std::clamp(std::isnan(t) ? 0.0 : t, 0.0, 1.0);
  constexpr Rgb stops[] = {
      {255, 255, 178}, {254, 204, 92}, {253, 141, 60}, {240, 59, 32}, {128, 0, 38}};
  const double pos = u * 4.0;
  const int i = std::min(3, static_cast<int>(pos));
  return lerp(stops[i], stops[i + 1], pos - i);
}

Rgb grey_colour(double t) {
  const double u = std::clamp(std::isnan(t) ? 0.0 : t, 0.0, 1.0);
  return lerp({255, 255, 255}, {90, 90, 90}, u);
}

void draw_raster(Image& image, const MapView& view, const Grid<double>& grid,
                 const std::function<Rgb(double)>& colour) {
  for (int y = 0; y < image.height(); ++y) {
    for (int x = 0; x < image.width(); ++x) {
      if (auto v = grid.value_at(view.to_map(x, y)))
        image.set(x, y, colour(*v));
    }
  }
}

void for_each_pixel_in(const MapView& view, std::span<const Vec2> polygon, int width, int height,
                       const std::function<void(int, int, const Vec2&)>& visit) {
  if (polygon.size() < 3)
    return;
  std::vector<Vec2> px;
  double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  for (const Vec2& p : polygon) {
    px.push_back(view.to_pixel(p));
    x0 = std::min(x0, px.back().x());
    x1 = std::max(x1, px.back().x());
    y0 = std::min(y0, px.back().y());
    y1 = std::max(y1, px.back().y());
  }
  const int xa = std::max(0, static_cast<int>(std::floor(x0))),
            xb = std::min(width - 1, static_cast<int>(std::ceil(x1)));
  const int ya = std::max(0, static_cast<int>(std::floor(y0))),
            yb = std::min(height - 1, static_cast<int>(std::ceil(y1)));
  for (int y = ya; y <= yb; ++y) {
    for (int x = xa; x <= xb; ++x) {
      const Vec2 c(x + 0.5, y + 0.5);
      int sign = 0;
      bool inside = true;
      for (std::size_t i = 0; i < px.size() && inside; ++i) {
        const Vec2 e = px[(i + 1) % px.size()] - px[i];
        const Vec2 d = c - px[i];
        const double cr = e.x() * d.y() - e.y() * d.x();
        const int s = cr > 0 ? 1 : (cr < 0 ? -1 : 0);
        if (s != 0) {
          inside = sign == 0 || s == sign;
          sign = s;
        }
      }
      if (inside)
        visit(x, y, view.to_map(x, y));
    }
  }
}

void draw_polyline(Image& image, const MapView& view, std::span<const Vec2> points, Rgb colour,
                   int thickness) {
  const double r = 0.5 * std::max(1, thickness);
  for (std::size_t i = 0; i + 1 < points.size(); ++i) {
    const Vec2 a = view.to_pixel(points[i]), b = view.to_pixel(points[i + 1]);
    const double len = (b - a).norm();
    const int steps = std::max(1, static_cast<int>(std::ceil(len * 2.0)));
    for (int s = 0; s <= steps; ++s) {
      const Vec2 p = a + (b - a) * (static_cast<double>(s) / steps);
      for (int dy = -static_cast<int>(r); dy <= static_cast<int>(r); ++dy)
        for (int dx = -static_cast<int>(r); dx <= static_cast<int>(r); ++dx)
          image.set(static_cast<int>(std::floor(p.x())) + dx,
                    static_cast<int>(std::floor(p.y())) + dy, colour);
    }
  }
}

}  // namespace riskplan::plot
