#pragma once
// A view of a grid geometry onto image pixels (north up) and the colour palettes of the figures.

#include "riskplan/core/grid.hpp"
#include "riskplan/core/types.hpp"
#include "riskplan/plot/png_writer.hpp"

namespace riskplan::plot {

/// Maps the local frame (north, east) of a grid's extent onto image pixels, north up.
class MapView {
 public:
  /// A view of the whole grid whose longer side spans `max_pixels` pixels (>= 16). Throws
  /// InputError for an invalid geometry or max_pixels < 16.
  MapView(const GridGeometry& geometry, int max_pixels);
  int width() const { return width_; }
  int height() const { return height_; }
  double metres_per_pixel() const { return metres_per_pixel_; }
  /// Pixel coordinates (x east, y south, continuous; pixel centres at +0.5) of a point.
  Vec2 to_pixel(const Vec2& point_ne) const;
  /// The map point at the centre of pixel (x, y).
  Vec2 to_map(int x, int y) const;
  const GridGeometry& geometry() const { return geometry_; }

 private:
  GridGeometry geometry_;
  double metres_per_pixel_;
  int width_;
  int height_;
};

/// A colour for t in [0, 1] (values outside are taken as the nearest end): white through
/// yellow and orange to dark red, for risk.
Rgb heat_colour(double t);
/// Grey for t in [0, 1]: white (0) to dark grey (1), for population.
Rgb grey_colour(double t);
/// Viridis for t in [0, 1] (dark blue, green, yellow; 5 stops of matplotlib's map, linear in
/// between): tracks drawn over a heat map.
Rgb viridis_colour(double t);

}  // namespace riskplan::plot
