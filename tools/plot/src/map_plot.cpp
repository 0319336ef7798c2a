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

Rgb viridis_colour(double t) {
  const double u = std::clamp(std::isnan(t) ? 0.0 : t, 0.0, 1.0);
  constexpr Rgb stops[] = {
      {68, 1, 84}, {59, 82, 139}, {33, 145, 140}, {94, 201, 98}, {253, 231, 37}};
  const double pos = u * 4.0;
  const int i = std::min(3, static_cast<int>(pos));
  return lerp(stops[i], stops[i + 1], pos - i);
}

}  // namespace riskplan::plot
