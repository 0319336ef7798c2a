#pragma once
// Figures every mission-planner subcommand draws, so no command carries its own plotting code:
// north-up maps with colour bars, axes in metres, a scale bar and a north arrow; line charts (risk
// against a varied parameter, POF against flight time as 004 Fig. 11, Pareto fronts, risk along a
// route); bar charts (risk per primitive). Drawn with Cairo, antialiased, text in DejaVu Sans
// (Debian fonts-dejavu-core), to PNG, SVG or PDF.

#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "riskplan/core/geo_frame.hpp"
#include "riskplan/core/grid.hpp"
#include "riskplan/core/types.hpp"
#include "riskplan/plot/png_writer.hpp"

namespace riskplan::plot {

/// File formats a figure is written in.
enum class Format { png, svg, pdf };
/// "png", "svg", "pdf".
std::string_view to_string(Format format);
/// The format named `name` ("png", "svg", "pdf"). Throws InputError naming the choices.
Format parse_format(std::string_view name);
/// `requested` when given, else the format of the file's extension (.png, .svg, .pdf, any case),
/// else PNG.
Format format_for(const std::filesystem::path& file, std::optional<Format> requested = {});

/// How raster values become colours.
struct ColourScale {
  /// heat: white-yellow-red (risk); grey: white to dark grey (population); viridis: dark blue
  /// to yellow (tracks over a heat map).
  enum class Palette { heat, grey, viridis };
  Palette palette = Palette::heat;
  /// Value range mapped onto the palette; values outside take the nearest end. When min >= max
  /// the range is taken from the finite, non-negative values of the raster (positive ones with
  /// log10).
  double min = 0.0;
  double max = 0.0;
  bool log10 = false;  ///< colour by log10(value); values <= 0 get `zero_colour`
  Rgb zero_colour{255, 255, 255};
  std::string label;  ///< shown with the colour bar, e.g. "fatalities per flight hour"
  /// Values marked across the colour bar with their labels, e.g. {1e-6, "TLS 1e-6 /h"}; marks
  /// outside the range are drawn at the nearest end with an arrow.
  std::vector<std::pair<double, std::string>> marks;
};

/// A scale for `values` labelled `label`: log10 when the positive finite values span more than
/// two decades (max / min > 100), linear otherwise; the range fixed from the data (as
/// ResolvedScale finds it), so layers drawn with the scale share it.
ColourScale scale_for(std::span<const double> values, std::string label,
                      ColourScale::Palette palette = ColourScale::Palette::heat);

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
  ColourScale::Palette palette() const { return palette_; }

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
  enum class Swatch { fill, hatch, line, marker, cross };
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
  /// The north arrow's anchor (its tip 4 px above, its disc and "N" below, 19 px around
  /// (x, y + 12)): in the panel right of the map, below the bars and legend, where it hides no
  /// map data; in the map's top right corner when the figure has no panel.
  int north_arrow_x = 0;
  int north_arrow_y = 0;
  /// Second colour bar (tracks coloured on their own scale), same conventions as the first.
  bool has_track_bar = false;
  int track_bar_left = 0;
  int track_bar_top = 0;
  int track_bar_height = 0;
  /// Top-left corner of the legend (right of the map, below the colour bars).
  int legend_left = 0;
  int legend_top = 0;

  /// Image pixel (continuous, centres at +0.5) of a map point (north, east).
  Vec2 to_pixel(const Vec2& point_ne, const GridGeometry& extent) const;
};

/// A north-up map of a grid's extent with layers drawn in the order they were added.
class MapFigure {
 public:
  /// A figure of `extent` whose map area's longer side spans `max_pixels` (>= 64). Throws
  /// InputError for an invalid extent or size.
  explicit MapFigure(const GridGeometry& extent, int max_pixels = 1000);

  /// Title drawn above the map (mission, vehicle, method).
  void set_title(std::string title);
  /// A smaller second title line (what the colours show and their units).
  void set_subtitle(std::string subtitle);
  /// The mission frame: the map corners are labelled with their latitude and longitude.
  void set_geo_frame(const GeoFrame& frame);
  /// A raster coloured by `scale`. Cells holding a negative value (the -1 of 001 eq 12) are
  /// drawn in `negative_colour` and listed in the legend as `negative_label` when given. The
  /// first raster added gets the colour bar. NaN cells throw InputError, as do the scale errors
  /// of ResolvedScale.
  void add_raster(const Grid<double>& grid, const ColourScale& scale,
                  std::optional<std::string> negative_label = std::nullopt,
                  Rgb negative_colour = {70, 70, 200});
  /// Cells with a value > 0.5 of a 0/1 mask, hatched in `colour` (e.g. no-fly) and outlined,
  /// with a legend entry. With a `name`, each connected region (4-neighbours) covering at least
  /// 20 x 20 pixels is named on the map ("no-fly 1", "no-fly 2"; just the name for a
  /// single region; at most 12). NaN
  /// cells throw InputError; a mask with no cell set draws nothing and has no legend entry.
  void add_mask(const Grid<double>& mask, Rgb colour, std::string legend, std::string name = {});
  /// A filled polygon (corridor footprint; even-odd rule, so any simple polygon) with opacity
  /// alpha in [0, 1]. Throws InputError for fewer than 3 points, a non-finite point or alpha
  /// outside [0, 1].
  void add_polygon(std::span<const Vec2> polygon_ne, Rgb colour, double alpha);
  /// A polyline (ground track) with an optional legend entry. Throws InputError for fewer than 2
  /// points, a non-finite point or thickness outside 1..20.
  void add_track(std::span<const Vec2> points_ne, Rgb colour, int thickness = 2,
                 std::string legend = {});
  /// A track in pieces (one per primitive, each at least 2 points), each piece coloured by its
  /// value (e.g. the primitive's fatalities per flight hour) on `scale`, or on the first
  /// raster's scale when none is given; drawn over a dark casing so it reads over any raster,
  /// and named at its middle. The first track with its own scale gets the second colour bar.
  /// Throws InputError for no pieces, a piece of fewer than 2 or non-finite points, one value
  /// per piece missing, or a NaN value.
  void add_risk_track(std::vector<std::vector<Vec2>> pieces_ne, std::vector<double> values,
                      std::optional<ColourScale> scale, std::string name, int thickness = 4);
  /// A small labelled marker (start, goal). Throws InputError for a non-finite point.
  void add_marker(const Vec2& point_ne, Rgb colour, std::string label);

  /// Where render() puts the map, colour bar, scale bar and north arrow.
  MapLayout layout() const;
  /// The image: title, map with axes in metres (lat/lon at the corners with a geo frame), colour
  /// bars with tick labels, range and marks, scale bar, north arrow and legend.
  Image render() const;
  /// The same figure written to `file` in `format` (vector for SVG and PDF). Throws FileError.
  void save(const std::filesystem::path& file, Format format) const;

 private:
  enum class Kind { raster, mask, polygon, track, risk_track, marker };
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
    std::vector<std::vector<Vec2>> pieces;            // risk track
    std::vector<double> values;                       // risk track: one per piece
    std::vector<std::pair<Vec2, std::string>> names;  // mask: region labels
  };
  const Layer* colour_bar_layer() const;
  const Layer* track_bar_layer() const;
  std::vector<LegendEntry> legend() const;
  void draw(void* cairo_context) const;

  GridGeometry extent_;
  int max_pixels_;
  std::string title_;
  std::string subtitle_;
  std::optional<GeoFrame> frame_;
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
  /// Top-left pixel of the legend: right of the plotting area (outside it), or below it when the
  /// names are longer than a third of the image width.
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
  /// Empty, or one per point: points marked with a red cross (e.g. infeasible); the chart's
  /// flag_label explains the mark in the legend.
  std::vector<bool> flagged = {};
  /// Empty, or one per point: a text written next to the point (e.g. "λ = 1e3"); empty strings
  /// write nothing.
  std::vector<std::string> point_labels = {};
  /// Small multiples: series with the same panel share one small chart, named by the panel.
  std::string panel = {};
  bool steps = false;  ///< draw as steps: y[i] holds from x[i] to x[i + 1] (per primitive)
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
  /// Legend text of the flagged-point mark (Series::flagged), e.g. "infeasible (see notes)".
  std::string flag_label = "infeasible";
  /// Lines written under the chart (explanations, e.g. why points are infeasible).
  std::vector<std::string> notes;

  /// Whether the chart is drawn as small multiples: more than six series. Each distinct
  /// Series::panel is one small chart (each series its own panel when none is named), the
  /// other panels' lines in light grey behind, axes shared.
  bool small_multiples() const;
  /// Where render(width, height) puts the plotting area and which ranges it shows (the first
  /// panel with small multiples). Throws as render().
  ChartFrame frame(int width = 900, int height = 600) const;
  /// Throws InputError when there is no finite point, a series' x and y (or flagged or
  /// point_labels) differ in length, a reference value is not finite (or not positive on a log
  /// axis), or the size is below 200 x 150.
  Image render(int width = 900, int height = 600) const;
  /// The same chart written to `file` in `format`. Throws as render() and FileError.
  void save(const std::filesystem::path& file, Format format, int width = 900,
            int height = 600) const;
  /// The chart as the text of an SVG document (to inline in HTML). Throws as render().
  std::string svg(int width = 900, int height = 600) const;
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
  /// The same chart written to `file` in `format`. Throws as render() and FileError.
  void save(const std::filesystem::path& file, Format format, int width = 900,
            int height = 500) const;
};

}  // namespace riskplan::plot
