#pragma once
// Figures every mission-planner subcommand draws, so no command carries its own plotting code:
// north-up maps with a colour bar, a scale bar and a north arrow; line charts (risk against a
// varied parameter, POF against flight time as 004 Fig. 11, Pareto fronts); bar charts (risk per
// primitive). Text uses a small built-in bitmap font, so no font files are needed.

#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "riskplan/core/grid.hpp"
#include "riskplan/core/types.hpp"
#include "riskplan/plot/png_writer.hpp"

namespace riskplan::plot {

/// How raster values become colours.
struct ColourScale {
  enum class Palette { heat, grey };
  Palette palette = Palette::heat;
  /// Value range mapped onto the palette; values outside take the nearest end. When min >= max
  /// the range is taken from the finite, non-negative values of the raster.
  double min = 0.0;
  double max = 0.0;
  bool log10 = false;  ///< colour by log10(value); values <= 0 get `zero_colour`
  Rgb zero_colour{255, 255, 255};
  std::string label;  ///< shown with the colour bar, e.g. "fatalities per flight hour"
};

/// A north-up map of a grid's extent with layers drawn in the order they were added.
class MapFigure {
 public:
  /// A figure of `extent` whose map area's longer side spans `max_pixels` (>= 64). Throws
  /// InputError for an invalid extent or size.
  explicit MapFigure(const GridGeometry& extent, int max_pixels = 1000);

  /// Title drawn above the map.
  void set_title(std::string title);
  /// A raster coloured by `scale`. Cells holding a negative value (the −1 of 001 eq 12) are
  /// drawn in `negative_colour` and listed in the legend as `negative_label` when given. The
  /// first raster added gets the colour bar. NaN cells throw InputError.
  void add_raster(const Grid<double>& grid, const ColourScale& scale,
                  std::optional<std::string> negative_label = std::nullopt,
                  Rgb negative_colour = {70, 70, 200});
  /// Cells with a value > 0.5 of a 0/1 mask, hatched in `colour` (e.g. no-fly), with a legend
  /// entry.
  void add_mask(const Grid<double>& mask, Rgb colour, std::string legend);
  /// A filled polygon (corridor footprint) with opacity alpha in [0, 1].
  void add_polygon(std::span<const Vec2> polygon_ne, Rgb colour, double alpha);
  /// A polyline (ground track) with an optional legend entry.
  void add_track(std::span<const Vec2> points_ne, Rgb colour, int thickness = 2,
                 std::string legend = {});
  /// A small labelled marker (start, goal).
  void add_marker(const Vec2& point_ne, Rgb colour, std::string label);

  /// The image: title, map, colour bar with tick labels, scale bar in metres, north arrow and
  /// legend.
  Image render() const;

 private:
  struct Impl;
  GridGeometry extent_;
  int max_pixels_;
  std::string title_;
  struct Layer;
  std::vector<Layer> layers_;
};

/// One line of a line chart.
struct Series {
  std::string name;
  std::vector<double> x;
  std::vector<double> y;  ///< same length as x; NaN points are left out of the line
  std::optional<Rgb> colour;  ///< default: the next colour of a fixed palette
};

/// A line chart with axes, ticks, labels and a legend.
struct LineChart {
  std::string title;
  std::string x_label;
  std::string y_label;
  bool log_y = false;  ///< log10 axis; non-positive points are left out
  std::vector<Series> series;
  /// Dashed horizontal reference lines (value, label), e.g. the 1e-6 per flight hour target.
  std::vector<std::pair<double, std::string>> reference_lines;

  /// Throws InputError when there is no finite point or a series' x and y differ in length.
  Image render(int width = 900, int height = 600) const;
};

/// A bar chart (one bar per label), e.g. risk per primitive.
struct BarChart {
  std::string title;
  std::string y_label;
  bool log_y = false;
  std::vector<std::string> labels;
  std::vector<double> values;  ///< same length as labels, finite and >= 0

  /// Throws InputError for mismatched lengths or a negative or non-finite value.
  Image render(int width = 900, int height = 500) const;
};

}  // namespace riskplan::plot
