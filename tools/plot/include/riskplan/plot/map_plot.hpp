#pragma once
// Drawing in map coordinates: a view of a grid geometry onto an image, colour maps, rasters,
// filled convex polygons and polylines.

#include <functional>
#include <span>
#include <vector>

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

/// Fills every pixel with the colour of the grid cell under its centre, from `colour(value)`.
void draw_raster(Image& image, const MapView& view, const Grid<double>& grid,
                 const std::function<Rgb(double)>& colour);

/// Calls visit(x, y, map point) for every pixel whose centre lies inside a convex polygon.
void for_each_pixel_in(const MapView& view, std::span<const Vec2> polygon, int width, int height,
                       const std::function<void(int, int, const Vec2&)>& visit);

/// Draws a polyline `thickness` pixels wide.
void draw_polyline(Image& image, const MapView& view, std::span<const Vec2> points, Rgb colour,
                   int thickness = 2);

}  // namespace riskplan::plot
