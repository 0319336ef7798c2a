#pragma once
// Figures every mission-planner subcommand draws, so no command carries its own plotting code:
// north-up maps with a colour bar, a scale bar and a north arrow; line charts (risk against a
// varied parameter, POF against flight time as 004 Fig. 11, Pareto fronts); bar charts (risk per
// primitive). Text uses a small built-in bitmap font (font.hpp), so no font files are needed.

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
  /// the range is taken from the finite, non-negative values of the raster (positive ones with
  /// log10).
  double min = 0.0;
  double max = 0.0;
  bool log10 = false;  ///< colour by log10(value); values <= 0 get `zero_colour`
  Rgb zero_colour{255, 255, 255};
  std::string label;  ///< shown with the colour bar, e.g. "fatalities per flight hour"
};

/// A ColourScale with its range fixed: where a value sits on the palette and its colour.
class ResolvedScale {
 public:
  /// Fixes the range from `scale` (or, when scale.min >= scale.max, from the non-negative finite
  /// values; the positive ones with log10). A range that comes out empty is widened: a single
  /// value v becomes [v, 2v] ([0, 1] for v = 0) linear and [v, 10v] log; no positive value on a
  /// log scale gives [1, 10]. Throws InputError for a non-finite explicit bound, or a log scale
  /// with an explicit min <= 0.
  ResolvedScale(const ColourScale& scale, std::span<const double> values);
  double min() const { return min_; }
  double max() const { return max_; }
  bool log10() const { return log10_; }
  /// Position of `value` on the palette in [0, 1]: linear in the value, or in log10(value) with
  /// log10 (so every decade spans the same length); outside the range, the nearest end. NaN,
  /// and values <= 0 on a log scale, have no position.
  std::optional<double> position(double value) const;
  /// The palette colour of a value: zero_colour where position() is empty.
  Rgb colour(double value) const;
  /// The palette colour at position t in [0, 1].
  Rgb colour_at(double t) const;
  /// Tick values for the colour bar: round values (1, 2, 5 x 10^k) inside the range, or the
  /// decades inside it on a log scale (always at least the two ends).
  std::vector<double> ticks() const;

 private:
  ColourScale::Palette palette_;
  Rgb zero_colour_;
  bool log10_;
  double min_;
  double max_;
};

/// "1e-6", "0.25", "150": a short label for a tick value.
std::string format_tick(double value);

/// A round scale-bar length not longer than `max_m` (> 0): 1, 2 or 5 x 10^k metres [m].
double round_scale_length_m(double max_m);
/// "500 m" below 1 km, "2 km" (or "2.5 km") from 1 km on.
std::string format_length(double metres);

/// One line of a figure's legend: a swatch and its text.
struct LegendEntry {
  enum class Swatch { fill, hatch, line, marker };
  Swatch swatch = Swatch::fill;
  Rgb colour;
  std::string text;
};

/// Where the parts of a rendered MapFigure sit [pixels of the rendered image].
struct MapLayout {
  int width = 0;  ///< whole image
  int height = 0;
  int map_left = 0;  ///< top-left pixel of the map area
  int map_top = 0;
  int map_width = 0;
  int map_height = 0;
  double metres_per_pixel = 1.0;
  /// Colour bar (only with a raster): top row shows the maximum, bottom row the minimum.
  bool has_colour_bar = false;
  int colour_bar_left = 0;
  int colour_bar_top = 0;
  int colour_bar_width = 0;
  int colour_bar_height = 0;
  /// Scale bar: a black bar `scale_bar_thickness` rows high starting at scale_bar_left on row
  /// scale_bar_top, `scale_bar_pixels` long, standing for `scale_bar_m` metres.
  int scale_bar_left = 0;
  int scale_bar_top = 0;
  int scale_bar_thickness = 4;
  int scale_bar_pixels = 0;
  double scale_bar_m = 0.0;
  std::string scale_bar_label;
  /// Tip of the north arrow.
  int north_arrow_x = 0;
  int north_arrow_y = 0;

  /// Image pixel (continuous, centres at +0.5) of a map point (north, east).
  Vec2 to_pixel(const Vec2& point_ne, const GridGeometry& extent) const;
};

/// A north-up map of a grid's extent with layers drawn in the order they were added.
class MapFigure {
 public:
  /// A figure of `extent` whose map area's longer side spans `max_pixels` (>= 64). Throws
  /// InputError for an invalid extent or size.
  explicit MapFigure(const GridGeometry& extent, int max_pixels = 1000);

  /// Title drawn above the map.
  void set_title(std::string title);
  /// A raster coloured by `scale`. Cells holding a negative value (the -1 of 001 eq 12) are
  /// drawn in `negative_colour` and listed in the legend as `negative_label` when given. The
  /// first raster added gets the colour bar. NaN cells throw InputError, as do the scale errors
  /// of ResolvedScale.
  void add_raster(const Grid<double>& grid, const ColourScale& scale,
                  std::optional<std::string> negative_label = std::nullopt,
                  Rgb negative_colour = {70, 70, 200});
  /// Cells with a value > 0.5 of a 0/1 mask, hatched in `colour` (e.g. no-fly), with a legend
  /// entry. NaN cells throw InputError.
  void add_mask(const Grid<double>& mask, Rgb colour, std::string legend);
  /// A filled polygon (corridor footprint; even-odd rule, so any simple polygon) with opacity
  /// alpha in [0, 1]. Throws InputError for fewer than 3 points, a non-finite point or alpha
  /// outside [0, 1].
  void add_polygon(std::span<const Vec2> polygon_ne, Rgb colour, double alpha);
  /// A polyline (ground track) with an optional legend entry. Throws InputError for fewer than 2
  /// points, a non-finite point or thickness outside 1..20.
  void add_track(std::span<const Vec2> points_ne, Rgb colour, int thickness = 2,
                 std::string legend = {});
  /// A small labelled marker (start, goal). Throws InputError for a non-finite point.
  void add_marker(const Vec2& point_ne, Rgb colour, std::string label);

  /// Where render() puts the map, colour bar, scale bar and north arrow.
  MapLayout layout() const;
  /// The image: title, map, colour bar with tick labels, scale bar in metres, north arrow and
  /// legend.
  Image render() const;

 private:
  enum class Kind { raster, mask, polygon, track, marker };
  struct Layer {
    Kind kind = Kind::raster;
    Grid<double> grid;
    ColourScale scale;
    std::optional<ResolvedScale> resolved;
    std::optional<std::string> legend;
    Rgb colour;
    double alpha = 1.0;
    int thickness = 2;
    std::vector<Vec2> points;
  };
  const Layer* colour_bar_layer() const;
  std::vector<LegendEntry> legend() const;

  GridGeometry extent_;
  int max_pixels_;
  std::string title_;
  std::vector<Layer> layers_;
};

/// The plotting area of a chart and its axis ranges [pixels of the rendered image].
struct ChartFrame {
  int left = 0;  ///< plotting area
  int top = 0;
  int width = 0;
  int height = 0;
  double x_min = 0.0;
  double x_max = 1.0;
  double y_min = 0.0;  ///< the value itself, also on a log axis
  double y_max = 1.0;
  bool log_y = false;
  std::vector<double> x_ticks;
  std::vector<double> y_ticks;
  /// Top-left pixel of the legend: right of the plotting area, or below it when the names are
  /// longer than a third of the image width.
  int legend_left = 0;
  int legend_top = 0;

  /// Column of an x value (continuous).
  double x_pixel(double x) const;
  /// Row of a y value (continuous; linear in log10(y) on a log axis, so decades are evenly
  /// spaced). y <= 0 on a log axis maps below the frame.
  double y_pixel(double y) const;
};

/// One line of a line chart.
struct Series {
  std::string name;
  std::vector<double> x;
  std::vector<double> y;      ///< same length as x; NaN points are left out of the line
  std::optional<Rgb> colour;  ///< default: the next colour of a fixed palette
};

/// The colour series `index` gets when it names none.
Rgb series_colour(std::size_t index);

/// A line chart with axes, ticks, labels and a legend.
struct LineChart {
  std::string title;
  std::string x_label;
  std::string y_label;
  bool log_y = false;  ///< log10 axis; non-positive points are left out
  std::vector<Series> series;
  /// Dashed horizontal reference lines (value, label), e.g. the 1e-6 per flight hour target.
  std::vector<std::pair<double, std::string>> reference_lines;

  /// Where render(width, height) puts the plotting area and which ranges it shows. Throws as
  /// render().
  ChartFrame frame(int width = 900, int height = 600) const;
  /// Throws InputError when there is no finite point, a series' x and y differ in length, a
  /// reference value is not finite (or not positive on a log axis), or the size is below
  /// 200 x 150.
  Image render(int width = 900, int height = 600) const;
};

/// A bar chart (one bar per label), e.g. risk per primitive.
struct BarChart {
  std::string title;
  std::string y_label;
  bool log_y = false;  ///< log10 axis; bars of value 0 are then not drawn
  std::vector<std::string> labels;
  std::vector<double> values;  ///< same length as labels, finite and >= 0

  /// Where render(width, height) puts the plotting area; bar i is centred on x = i.
  ChartFrame frame(int width = 900, int height = 500) const;
  /// Throws InputError for no bars, mismatched lengths, a negative or non-finite value, a log
  /// axis without a positive value, or a size below 200 x 150.
  Image render(int width = 900, int height = 500) const;
};

}  // namespace riskplan::plot
