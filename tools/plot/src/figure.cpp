#include "riskplan/plot/figure.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <deque>
#include <string>

#include "canvas.hpp"
#include "chart_support.hpp"
#include "riskplan/core/error.hpp"
#include "riskplan/plot/map_plot.hpp"

namespace riskplan::plot {
namespace {

Rgb palette_colour(ColourScale::Palette p, double t) {
  switch (p) {
    case ColourScale::Palette::heat:
      return heat_colour(t);
    case ColourScale::Palette::grey:
      return grey_colour(t);
    case ColourScale::Palette::viridis:
      break;
  }
  return viridis_colour(t);
}

void require_finite_points(std::span<const Vec2> points, const std::string& what) {
  for (std::size_t i = 0; i < points.size(); ++i)
    if (!points[i].allFinite())
      throw InputError(what + " point " + std::to_string(i) + " is not finite");
}

void require_finite_grid(const Grid<double>& grid, const std::string& what) {
  const auto& v = grid.values();
  for (std::size_t i = 0; i < v.size(); ++i)
    if (std::isnan(v[i]))
      throw InputError(what + " cell (row " + std::to_string(i / grid.cols()) + ", column " +
                       std::to_string(i % grid.cols()) + ") is NaN");
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Scales and labels

ResolvedScale::ResolvedScale(const ColourScale& s, std::span<const double> values)
    : palette_(s.palette), zero_colour_(s.zero_colour), log10_(s.log10), min_(s.min), max_(s.max) {
  if (s.min < s.max) {
    require_finite(s.min, "colour scale min");
    require_finite(s.max, "colour scale max");
    if (log10_ && s.min <= 0.0)
      throw InputError("a log10 colour scale needs min > 0, got " + format_tick(s.min));
    return;
  }
  double lo = INFINITY, hi = -INFINITY;
  for (double v : values) {
    if (std::isfinite(v) && (log10_ ? v > 0.0 : v >= 0.0)) {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  }
  if (!(lo <= hi)) {
    lo = log10_ ? 1.0 : 0.0;
    hi = lo;
  }
  if (hi <= lo)
    hi = log10_ ? 10.0 * lo : (lo == 0.0 ? 1.0 : 2.0 * lo);
  min_ = lo;
  max_ = hi;
}

std::optional<double> ResolvedScale::position(double value) const {
  if (std::isnan(value) || (log10_ && value <= 0.0))
    return std::nullopt;
  const double t =
      log10_ ? (std::log10(value) - std::log10(min_)) / (std::log10(max_) - std::log10(min_))
             : (value - min_) / (max_ - min_);
  return std::clamp(t, 0.0, 1.0);
}

Rgb ResolvedScale::colour(double value) const {
  const auto t = position(value);
  return t ? colour_at(*t) : zero_colour_;
}

Rgb ResolvedScale::colour_at(double t) const {
  return palette_colour(palette_, t);
}

std::vector<double> ResolvedScale::ticks() const {
  std::vector<double> out = log10_ ? decade_ticks(min_, max_) : linear_ticks(min_, max_, 5);
  if (out.size() < 2)
    out = {min_, max_};
  return out;
}

std::string format_tick(double value) {
  if (value == 0.0)
    return "0";
  char buf[32];
  const double a = std::abs(value);
  if (a >= 1e-3 && a < 1e5) {
    std::snprintf(buf, sizeof buf, "%.4g", value);
    return buf;
  }
  std::snprintf(buf, sizeof buf, "%.2e", value);
  // "1.50e-06" -> "1.5e-6": drop trailing mantissa zeros, the exponent's '+' and leading zeros.
  std::string s = buf;
  const auto e = s.find('e');
  std::string mant = s.substr(0, e), ex = s.substr(e + 1);
  if (mant.find('.') != std::string::npos) {
    while (mant.back() == '0')
      mant.pop_back();
    if (mant.back() == '.')
      mant.pop_back();
  }
  const bool negative = ex[0] == '-';
  ex = ex.substr(1);
  while (ex.size() > 1 && ex[0] == '0')
    ex.erase(0, 1);
  return mant + "e" + (negative ? "-" : "") + ex;
}

double round_scale_length_m(double max_m) {
  require_positive(max_m, "scale bar length");
  const double p = std::pow(10.0, std::floor(std::log10(max_m)));
  for (double m : {5.0, 2.0, 1.0})
    if (m * p <= max_m * (1.0 + 1e-12))
      return m * p;
  return p;
}

std::string format_length(double metres) {
  return metres < 1000.0 ? format_tick(metres) + " m" : format_tick(metres / 1000.0) + " km";
}

std::string_view to_string(Format format) {
  switch (format) {
    case Format::png:
      return "png";
    case Format::svg:
      return "svg";
    case Format::pdf:
      break;
  }
  return "pdf";
}

Format parse_format(std::string_view name) {
  for (Format f : {Format::png, Format::svg, Format::pdf})
    if (name == to_string(f))
      return f;
  throw InputError("unknown figure format '" + std::string(name) + "': choose png, svg or pdf");
}

Format format_for(const std::filesystem::path& file, std::optional<Format> requested) {
  if (requested)
    return *requested;
  std::string ext = file.extension().string();
  for (char& c : ext)
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".svg")
    return Format::svg;
  if (ext == ".pdf")
    return Format::pdf;
  return Format::png;
}

ColourScale scale_for(std::span<const double> values, std::string label,
                      ColourScale::Palette palette) {
  double lo = INFINITY, hi = 0.0;
  for (double v : values) {
    if (std::isfinite(v) && v > 0.0) {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  }
  ColourScale s;
  s.palette = palette;
  s.label = std::move(label);
  s.log10 = hi > 0.0 && hi > 100.0 * lo;
  // The range fixed here, so every layer drawn with this scale (several tracks) shares it.
  const ResolvedScale resolved(s, values);
  s.min = resolved.min();
  s.max = resolved.max();
  return s;
}

// ---------------------------------------------------------------------------------------------
// Map figure

namespace {

constexpr int kBarWidth = 18;
constexpr double kSmallSize = 11.0;
// The north arrow's disc: its radius, and how far its centre lies below the layout's anchor.
constexpr int kArrowDiscRadius = 19;
constexpr int kArrowDiscDrop = 12;
constexpr Rgb kCasing{30, 30, 30};

// Pixel point of a map point.
Vec2 px_of(const MapLayout& m, const GridGeometry& extent, const Vec2& p) {
  return m.to_pixel(p, extent);
}

// Connected regions (4-neighbours) of the cells > 0.5 of a mask: the map point of each region's
// cell nearest its centroid, for regions of at least `min_cells` cells, largest first.
std::vector<std::pair<Vec2, std::size_t>> mask_regions(const Grid<double>& mask,
                                                       std::size_t min_cells) {
  const std::size_t rows = mask.rows(), cols = mask.cols();
  std::vector<int> seen(rows * cols, 0);
  std::vector<std::pair<Vec2, std::size_t>> out;
  for (std::size_t start = 0; start < rows * cols; ++start) {
    if (seen[start] || !(mask.values()[start] > 0.5))
      continue;
    std::vector<std::size_t> cells;
    std::deque<std::size_t> queue{start};
    seen[start] = 1;
    while (!queue.empty()) {
      const std::size_t i = queue.front();
      queue.pop_front();
      cells.push_back(i);
      const std::size_t r = i / cols, c = i % cols;
      const auto visit = [&](std::size_t j) {
        if (!seen[j] && mask.values()[j] > 0.5) {
          seen[j] = 1;
          queue.push_back(j);
        }
      };
      if (r > 0)
        visit(i - cols);
      if (r + 1 < rows)
        visit(i + cols);
      if (c > 0)
        visit(i - 1);
      if (c + 1 < cols)
        visit(i + 1);
    }
    if (cells.size() < min_cells)
      continue;
    Vec2 centroid = Vec2::Zero();
    for (std::size_t i : cells)
      centroid += mask.geometry().cell_center({i / cols, i % cols});
    centroid /= static_cast<double>(cells.size());
    Vec2 best = centroid;
    double best_d = INFINITY;
    for (std::size_t i : cells) {
      const Vec2 p = mask.geometry().cell_center({i / cols, i % cols});
      if ((p - centroid).squaredNorm() < best_d) {
        best_d = (p - centroid).squaredNorm();
        best = p;
      }
    }
    out.push_back({best, cells.size()});
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const auto& a, const auto& b) { return a.second > b.second; });
  return out;
}

std::string format_degrees(double value, char positive, char negative) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.5f°%c", std::abs(value), value >= 0.0 ? positive : negative);
  return buf;
}

// Whether two corner labels ("57.12028°N 9.37612°E") overlap side by side on a map this wide.
bool narrow_corners(int map_width_px) {
  const Measure m;
  return 2.0 * m.width("00.00000°N 000.00000°E", kSmallSize) + 16.0 > map_width_px;
}

// Ticks of a colour bar, its marks' widest label and the range line under it.
struct BarText {
  double tick_w = 0.0;
  double mark_w = 0.0;
  std::string range;
};

BarText bar_text(const ResolvedScale& s, const ColourScale& scale) {
  const Measure m;
  BarText t;
  for (double v : s.ticks())
    t.tick_w = std::max(t.tick_w, m.width(format_tick(v)));
  for (const auto& mark : scale.marks)
    t.mark_w = std::max(t.mark_w, m.width(mark.second, kFontSize, true));
  t.range = "range " + format_tick(s.min()) + " to " + format_tick(s.max()) +
            (s.log10() ? ", log scale" : ", linear");
  return t;
}

int bar_panel_width(const ResolvedScale& s, const ColourScale& scale) {
  const Measure m;
  const BarText t = bar_text(s, scale);
  const double w = std::max({m.width(scale.label), m.width(t.range, kSmallSize),
                             kBarWidth + 8 + t.tick_w + (t.mark_w > 0 ? 10 + t.mark_w : 0.0)});
  return static_cast<int>(std::ceil(w));
}

// A colour bar with its label above, ticks and marks to the right and the range below.
void draw_colour_bar(cairo_t* cr, int left, int top, int height, const ResolvedScale& s,
                     const ColourScale& scale) {
  const BarText t = bar_text(s, scale);
  set_font(cr, kFontSize);
  set_colour(cr, kBlack);
  draw_text(cr, left, top - 8, scale.label, HAlign::left, VAlign::baseline);
  for (int r = 0; r < height; ++r) {
    const double pos = 1.0 - static_cast<double>(r) / std::max(1, height - 1);
    set_colour(cr, s.colour_at(pos));
    cairo_rectangle(cr, left, top + r, kBarWidth, 1.0);
    cairo_fill(cr);
  }
  set_colour(cr, kBlack);
  cairo_set_line_width(cr, 1.0);
  cairo_rectangle(cr, left - 0.5, top - 0.5, kBarWidth + 1, height + 1);
  cairo_stroke(cr);
  const auto row = [&](double value) {
    return top + (1.0 - s.position(value).value_or(0.0)) * (height - 1) + 0.5;
  };
  for (double v : s.ticks()) {
    const double y = row(v);
    cairo_move_to(cr, left + kBarWidth, y);
    cairo_line_to(cr, left + kBarWidth + 5, y);
    cairo_stroke(cr);
    draw_text(cr, left + kBarWidth + 8, y, format_tick(v), HAlign::left, VAlign::middle);
  }
  for (const auto& [value, label] : scale.marks) {
    const double y = row(value);
    cairo_save(cr);
    cairo_set_line_width(cr, 2.5);
    set_colour(cr, kWhite);
    cairo_move_to(cr, left - 4, y);
    cairo_line_to(cr, left + kBarWidth + 4, y);
    cairo_stroke(cr);
    set_colour(cr, kBlack);
    cairo_set_line_width(cr, 1.5);
    const double dashes[] = {3.0, 2.0};
    cairo_set_dash(cr, dashes, 2, 0.0);
    cairo_move_to(cr, left - 4, y);
    cairo_line_to(cr, left + kBarWidth + 4, y);
    cairo_stroke(cr);
    cairo_restore(cr);
    // A triangle left of the bar points at the mark; outside the range it sits at the end.
    cairo_move_to(cr, left - 4, y);
    cairo_line_to(cr, left - 11, y - 5);
    cairo_line_to(cr, left - 11, y + 5);
    cairo_close_path(cr);
    cairo_fill(cr);
    set_font(cr, kFontSize, true);
    const bool outside = !(value >= s.min() && value <= s.max());
    draw_text(cr, left + kBarWidth + 8 + t.tick_w + 10, y,
              outside ? label + (value > s.max() ? " (above)" : " (below)") : label, HAlign::left,
              VAlign::middle);
    set_font(cr, kFontSize);
  }
  set_font(cr, kSmallSize);
  draw_text(cr, left, top + height + 6, t.range);
  set_font(cr, kFontSize);
}

}  // namespace

Vec2 MapLayout::to_pixel(const Vec2& p, const GridGeometry& extent) const {
  return {map_left + (p.y() - extent.west_m) / metres_per_pixel,
          map_top + (extent.north_m - p.x()) / metres_per_pixel};
}

MapFigure::MapFigure(const GridGeometry& extent, int max_pixels)
    : extent_(extent), max_pixels_(max_pixels) {
  extent_.validate();
  if (max_pixels < 64 || max_pixels > 8000)
    throw InputError("map figure size must be 64 to 8000 pixels, got " +
                     std::to_string(max_pixels));
}

void MapFigure::set_title(std::string title) {
  title_ = std::move(title);
}

void MapFigure::set_subtitle(std::string subtitle) {
  subtitle_ = std::move(subtitle);
}

void MapFigure::set_geo_frame(const GeoFrame& frame) {
  frame_ = frame;
}

void MapFigure::add_raster(const Grid<double>& grid, const ColourScale& scale,
                           std::optional<std::string> negative_label, Rgb negative_colour) {
  require_finite_grid(grid, "map raster");
  Layer l;
  l.kind = Kind::raster;
  l.grid = grid;
  l.scale = scale;
  l.resolved.emplace(scale, grid.values());
  // A legend entry for negative cells only where there are some.
  if (std::ranges::any_of(grid.values(), [](double v) { return v < 0.0; }))
    l.legend = std::move(negative_label);
  l.colour = negative_colour;
  layers_.push_back(std::move(l));
}

void MapFigure::add_mask(const Grid<double>& mask, Rgb colour, std::string legend,
                         std::string name) {
  require_finite_grid(mask, "map mask '" + legend + "'");
  if (std::ranges::none_of(mask.values(), [](double v) { return v > 0.5; }))
    return;
  Layer l;
  l.kind = Kind::mask;
  l.grid = mask;
  l.colour = colour;
  l.legend = std::move(legend);
  if (!name.empty()) {
    // Regions too small to hold a label on the map (under 20 x 20 pixels) are named by the
    // legend alone, so a city of small buildings does not bury the map in labels.
    const double cell_px =
        mask.geometry().cell_m / MapView(extent_, max_pixels_).metres_per_pixel();
    const auto min_cells =
        static_cast<std::size_t>(std::max(1.0, std::ceil(400.0 / (cell_px * cell_px))));
    const auto regions = mask_regions(mask, min_cells);
    for (std::size_t k = 0; k < regions.size() && k < 12; ++k)
      l.names.push_back(
          {regions[k].first, regions.size() == 1 ? name : name + " " + std::to_string(k + 1)});
  }
  layers_.push_back(std::move(l));
}

void MapFigure::add_polygon(std::span<const Vec2> polygon, Rgb colour, double alpha) {
  if (polygon.size() < 3)
    throw InputError("map polygon needs at least 3 points, got " + std::to_string(polygon.size()));
  require_finite_points(polygon, "map polygon");
  if (!(alpha >= 0.0 && alpha <= 1.0))
    throw InputError("map polygon opacity must be in [0, 1], got " + format_tick(alpha));
  Layer l;
  l.kind = Kind::polygon;
  l.points.assign(polygon.begin(), polygon.end());
  l.colour = colour;
  l.alpha = alpha;
  layers_.push_back(std::move(l));
}

void MapFigure::add_track(std::span<const Vec2> points, Rgb colour, int thickness,
                          std::string legend) {
  if (points.size() < 2)
    throw InputError("map track needs at least 2 points, got " + std::to_string(points.size()));
  require_finite_points(points, "map track");
  if (thickness < 1 || thickness > 20)
    throw InputError("map track thickness must be 1 to 20 pixels, got " +
                     std::to_string(thickness));
  Layer l;
  l.kind = Kind::track;
  l.points.assign(points.begin(), points.end());
  l.colour = colour;
  l.thickness = thickness;
  if (!legend.empty())
    l.legend = std::move(legend);
  layers_.push_back(std::move(l));
}

void MapFigure::add_risk_track(std::vector<std::vector<Vec2>> pieces, std::vector<double> values,
                               std::optional<ColourScale> scale, std::string name, int thickness) {
  const std::string what = "map track '" + name + "'";
  if (pieces.empty())
    throw InputError(what + " has no pieces");
  if (values.size() != pieces.size())
    throw InputError(what + " has " + std::to_string(pieces.size()) + " pieces but " +
                     std::to_string(values.size()) + " values");
  for (std::size_t k = 0; k < pieces.size(); ++k) {
    if (pieces[k].size() < 2)
      throw InputError(what + " piece " + std::to_string(k) + " has fewer than 2 points");
    require_finite_points(pieces[k], what + " piece " + std::to_string(k));
    if (std::isnan(values[k]))
      throw InputError(what + " piece " + std::to_string(k) + " has a NaN value");
  }
  if (thickness < 1 || thickness > 20)
    throw InputError(what + " thickness must be 1 to 20 pixels, got " + std::to_string(thickness));
  Layer l;
  l.kind = Kind::risk_track;
  l.pieces = std::move(pieces);
  l.values = std::move(values);
  l.thickness = thickness;
  l.legend = std::move(name);
  if (scale) {
    l.scale = *scale;
    l.resolved.emplace(*scale, l.values);
  }
  layers_.push_back(std::move(l));
}

void MapFigure::add_marker(const Vec2& point, Rgb colour, std::string label) {
  require_finite_points(std::span<const Vec2>(&point, 1), "map marker '" + label + "'");
  Layer l;
  l.kind = Kind::marker;
  l.points = {point};
  l.colour = colour;
  l.legend = std::move(label);
  layers_.push_back(std::move(l));
}

const MapFigure::Layer* MapFigure::colour_bar_layer() const {
  for (const Layer& l : layers_)
    if (l.kind == Kind::raster)
      return &l;
  return nullptr;
}

const MapFigure::Layer* MapFigure::track_bar_layer() const {
  for (const Layer& l : layers_)
    if (l.kind == Kind::risk_track && l.resolved)
      return &l;
  return nullptr;
}

std::vector<LegendEntry> MapFigure::legend() const {
  std::vector<LegendEntry> out;
  for (const Layer& l : layers_) {
    switch (l.kind) {
      case Kind::raster:
        if (l.legend)
          out.push_back({LegendEntry::Swatch::fill, l.colour, *l.legend});
        // Zero cells of a log scale are off the colour bar: say what their colour means.
        if (l.scale.log10 && std::ranges::find(l.grid.values(), 0.0) != l.grid.values().end())
          out.push_back({LegendEntry::Swatch::fill, l.scale.zero_colour, "0"});
        break;
      case Kind::mask:
        out.push_back({LegendEntry::Swatch::hatch, l.colour, *l.legend});
        break;
      case Kind::track:
        if (l.legend)
          out.push_back({LegendEntry::Swatch::line, l.colour, *l.legend});
        break;
      case Kind::marker:
        out.push_back({LegendEntry::Swatch::marker, l.colour, *l.legend});
        break;
      case Kind::polygon:
      case Kind::risk_track:  // named on the map, coloured by the bar
        break;
    }
  }
  return out;
}

namespace {

// Room left of and below the map for the axes (tick labels and titles) [px].
struct AxisRoom {
  int left = 0;
  int bottom = 0;
  std::vector<double> east_ticks;  // [m]
  std::vector<double> north_ticks;
  double unit_m = 1.0;  // tick labels in metres, or in km from a 20 km extent on
  std::string unit = "m";
  std::string label(double t) const { return format_tick(t / unit_m); }
};

AxisRoom axis_room(const GridGeometry& e) {
  AxisRoom a;
  a.east_ticks = linear_ticks(e.west_m, e.east_m(), 6);
  a.north_ticks = linear_ticks(e.south_m(), e.north_m, 6);
  if (std::max(e.east_m() - e.west_m, e.north_m - e.south_m()) >= 20000.0) {
    a.unit_m = 1000.0;
    a.unit = "km";
  }
  const Measure m;
  double w = 0;
  for (double t : a.north_ticks)
    w = std::max(w, m.width(a.label(t)));
  a.left = static_cast<int>(std::ceil(w)) + 8 + 20;
  a.bottom = 20 + 20;
  return a;
}

}  // namespace

MapLayout MapFigure::layout() const {
  const MapView view(extent_, max_pixels_);
  const AxisRoom axes = axis_room(extent_);
  const Measure measure;
  MapLayout m;
  m.metres_per_pixel = view.metres_per_pixel();
  m.map_left = kPad + axes.left;
  int top = kPad;
  if (!title_.empty())
    top += 24;
  if (!subtitle_.empty())
    top += 20;
  const bool corner_rows = frame_ && narrow_corners(view.width());
  if (frame_)
    top += corner_rows ? 34 : 18;  // corner coordinates above the map
  m.map_top = top + 4;
  m.map_width = view.width();
  m.map_height = view.height();
  const int map_right = m.map_left + m.map_width;
  const int map_bottom = m.map_top + m.map_height;

  // Scale bar: a round length of at most a fifth of the map width, bottom left in the map.
  m.scale_bar_m = round_scale_length_m(0.2 * m.map_width * m.metres_per_pixel);
  m.scale_bar_pixels = static_cast<int>(std::lround(m.scale_bar_m / m.metres_per_pixel));
  m.scale_bar_label = format_length(m.scale_bar_m);
  m.scale_bar_left = m.map_left + 14;
  m.scale_bar_top = map_bottom - 14;

  const Layer* bar = colour_bar_layer();
  const Layer* track_bar = track_bar_layer();
  const int bars = (bar ? 1 : 0) + (track_bar ? 1 : 0);
  const int bar_h = bars == 2 ? std::clamp((m.map_height - 160) / 2, 90, 260)
                              : std::clamp(m.map_height - 120, 110, 360);
  int panel_w = 0, y = m.map_top;
  const int panel_left = map_right + 36;
  if (bar) {
    m.has_colour_bar = true;
    m.colour_bar_left = panel_left;
    m.colour_bar_top = y + 26;
    m.colour_bar_width = kBarWidth;
    m.colour_bar_height = bar_h;
    panel_w = std::max(panel_w, bar_panel_width(*bar->resolved, bar->scale));
    y = m.colour_bar_top + bar_h + 26;
  }
  if (track_bar) {
    m.has_track_bar = true;
    m.track_bar_left = panel_left;
    m.track_bar_top = y + 26;
    m.track_bar_height = bar_h;
    panel_w = std::max(panel_w, bar_panel_width(*track_bar->resolved, track_bar->scale));
    y = m.track_bar_top + bar_h + 26;
  }
  const std::vector<LegendEntry> entries = legend();
  m.legend_left = panel_left;
  m.legend_top = y + (bars > 0 ? 4 : 0);
  if (!entries.empty()) {
    panel_w = std::max(panel_w, legend_width(entries));
    y = m.legend_top + static_cast<int>(entries.size()) * kLegendRow;
  }
  // North arrow: in the panel below the bars and legend, where it hides nothing of the map (in
  // the map's top right corner it covered Aalborg's risk on the Kolding-Aalborg map); in that
  // corner only when the figure has no panel.
  if (panel_w > 0) {
    m.north_arrow_x = panel_left + kArrowDiscRadius + 1;
    m.north_arrow_y = y + 16;
    y = m.north_arrow_y + kArrowDiscDrop + kArrowDiscRadius + 5;
    panel_w = std::max(panel_w, 2 * kArrowDiscRadius + 2);
  } else {
    m.north_arrow_x = map_right - 24;
    m.north_arrow_y = m.map_top + 28;
  }
  m.width = map_right + (panel_w > 0 ? 36 + panel_w : 0) + kPad;
  m.width = std::max(m.width, 2 * kPad + static_cast<int>(measure.width(title_, kTitleSize, true)));
  m.width = std::max(m.width, 2 * kPad + static_cast<int>(measure.width(subtitle_)));
  m.height = std::max(map_bottom + axes.bottom + (frame_ ? (corner_rows ? 34 : 18) : 0), y) + kPad;
  return m;
}

void MapFigure::draw(void* context) const {
  auto* cr = static_cast<cairo_t*>(context);
  const MapLayout m = layout();
  const AxisRoom axes = axis_room(extent_);
  const auto px = [&](const Vec2& p) { return px_of(m, extent_, p); };

  cairo_save(cr);
  cairo_rectangle(cr, m.map_left, m.map_top, m.map_width, m.map_height);
  cairo_clip(cr);
  set_colour(cr, kWhite);
  cairo_paint(cr);
  const ResolvedScale* raster_scale = nullptr;
  for (const Layer& l : layers_) {
    switch (l.kind) {
      case Kind::raster: {
        const ResolvedScale& s = *l.resolved;
        if (!raster_scale)
          raster_scale = &s;
        const GridGeometry& g = l.grid.geometry();
        SurfacePtr img(cairo_image_surface_create(CAIRO_FORMAT_RGB24, static_cast<int>(g.cols),
                                                  static_cast<int>(g.rows)));
        cairo_surface_flush(img.get());
        unsigned char* data = cairo_image_surface_get_data(img.get());
        const int stride = cairo_image_surface_get_stride(img.get());
        for (std::size_t r = 0; r < g.rows; ++r) {
          auto* row =
              reinterpret_cast<std::uint32_t*>(data + static_cast<std::ptrdiff_t>(r) * stride);
          for (std::size_t c = 0; c < g.cols; ++c) {
            const double v = l.grid(r, c);
            const Rgb k = v < 0.0 ? l.colour : s.colour(v);
            row[c] = (std::uint32_t{k.r} << 16) | (std::uint32_t{k.g} << 8) | k.b;
          }
        }
        cairo_surface_mark_dirty(img.get());
        cairo_save(cr);
        const Vec2 corner = px(Vec2(g.north_m, g.west_m));
        cairo_translate(cr, corner.x(), corner.y());
        cairo_scale(cr, g.cell_m / m.metres_per_pixel, g.cell_m / m.metres_per_pixel);
        cairo_set_source_surface(cr, img.get(), 0, 0);
        cairo_pattern_set_filter(cairo_get_source(cr), CAIRO_FILTER_NEAREST);
        cairo_rectangle(cr, 0, 0, static_cast<double>(g.cols), static_cast<double>(g.rows));
        cairo_fill(cr);
        cairo_restore(cr);
        break;
      }
      case Kind::mask: {
        const GridGeometry& g = l.grid.geometry();
        const auto set = [&](long r, long c) {
          return r >= 0 && c >= 0 && r < static_cast<long>(g.rows) &&
                 c < static_cast<long>(g.cols) &&
                 l.grid(static_cast<std::size_t>(r), static_cast<std::size_t>(c)) > 0.5;
        };
        const double cell = g.cell_m / m.metres_per_pixel;
        const Vec2 origin = px(Vec2(g.north_m, g.west_m));
        // The cells, as runs along each row.
        for (long r = 0; r < static_cast<long>(g.rows); ++r) {
          for (long c = 0; c < static_cast<long>(g.cols);) {
            if (!set(r, c)) {
              ++c;
              continue;
            }
            long e = c;
            while (set(r, e))
              ++e;
            cairo_rectangle(cr, origin.x() + c * cell, origin.y() + r * cell, (e - c) * cell, cell);
            c = e;
          }
        }
        cairo_save(cr);
        set_colour(cr, l.colour, 0.3);
        cairo_fill_preserve(cr);
        cairo_clip(cr);
        set_colour(cr, l.colour, 0.9);
        cairo_set_line_width(cr, 1.3);
        for (double u = -m.map_height; u < m.map_width; u += 8.0) {
          cairo_move_to(cr, m.map_left + u, m.map_top + m.map_height);
          cairo_line_to(cr, m.map_left + u + m.map_height, m.map_top);
        }
        cairo_stroke(cr);
        cairo_restore(cr);
        // The outline: cell edges between a set cell and an unset one.
        for (long r = 0; r < static_cast<long>(g.rows); ++r) {
          for (long c = 0; c < static_cast<long>(g.cols); ++c) {
            if (!set(r, c))
              continue;
            const double x0 = origin.x() + c * cell, y0 = origin.y() + r * cell;
            const auto edge = [&](double ax, double ay, double bx, double by) {
              cairo_move_to(cr, ax, ay);
              cairo_line_to(cr, bx, by);
            };
            if (!set(r - 1, c))
              edge(x0, y0, x0 + cell, y0);
            if (!set(r + 1, c))
              edge(x0, y0 + cell, x0 + cell, y0 + cell);
            if (!set(r, c - 1))
              edge(x0, y0, x0, y0 + cell);
            if (!set(r, c + 1))
              edge(x0 + cell, y0, x0 + cell, y0 + cell);
          }
        }
        set_colour(cr, l.colour);
        cairo_set_line_width(cr, 1.6);
        cairo_stroke(cr);
        break;
      }
      case Kind::polygon: {
        for (const Vec2& p : l.points)
          cairo_line_to(cr, px(p).x(), px(p).y());
        cairo_close_path(cr);
        cairo_set_fill_rule(cr, CAIRO_FILL_RULE_EVEN_ODD);
        set_colour(cr, l.colour, l.alpha);
        cairo_fill(cr);
        break;
      }
      case Kind::track: {
        for (const Vec2& p : l.points)
          cairo_line_to(cr, px(p).x(), px(p).y());
        cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
        cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
        set_colour(cr, l.colour);
        cairo_set_line_width(cr, l.thickness);
        cairo_stroke(cr);
        break;
      }
      case Kind::risk_track: {
        cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
        cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
        for (const auto& piece : l.pieces)
          for (const Vec2& p : piece)
            cairo_line_to(cr, px(p).x(), px(p).y());
        set_colour(cr, kCasing);
        cairo_set_line_width(cr, l.thickness + 3.0);
        cairo_stroke(cr);
        const ResolvedScale* s = l.resolved ? &*l.resolved : raster_scale;
        for (std::size_t k = 0; k < l.pieces.size(); ++k) {
          for (const Vec2& p : l.pieces[k])
            cairo_line_to(cr, px(p).x(), px(p).y());
          set_colour(cr, s ? s->colour(l.values[k]) : Rgb{0, 70, 160});
          cairo_set_line_width(cr, l.thickness);
          cairo_stroke(cr);
        }
        break;
      }
      case Kind::marker: {
        const Vec2 p = px(l.points.front());
        cairo_arc(cr, p.x(), p.y(), 6.5, 0, 2 * M_PI);
        set_colour(cr, l.colour);
        cairo_fill_preserve(cr);
        set_colour(cr, kWhite);
        cairo_set_line_width(cr, 2.0);
        cairo_stroke_preserve(cr);
        set_colour(cr, kBlack);
        cairo_set_line_width(cr, 0.8);
        cairo_stroke(cr);
        break;
      }
    }
  }
  // Names on the map, over every layer: zones, tracks, markers.
  set_font(cr, kFontSize, true);
  std::size_t track_index = 0;
  for (const Layer& l : layers_) {
    if (l.kind == Kind::mask) {
      for (const auto& [p, name] : l.names) {
        set_colour(cr, l.colour);
        draw_text(cr, px(p).x(), px(p).y(), name, HAlign::centre, VAlign::middle, true);
      }
    } else if (l.kind == Kind::risk_track && l.legend && !l.legend->empty()) {
      // The j-th of n tracks is named at (j + 1) / (n + 1) of its length (in points), so routes
      // that run side by side do not write their names over each other.
      std::vector<Vec2> points;
      for (const auto& piece : l.pieces)
        points.insert(points.end(), piece.begin(), piece.end());
      const std::size_t n = static_cast<std::size_t>(std::ranges::count_if(
          layers_, [](const Layer& x) { return x.kind == Kind::risk_track; }));
      const std::size_t at = (track_index + 1) * points.size() / (n + 1);
      ++track_index;
      const Vec2 p = px(points[std::min(at, points.size() - 1)]);
      set_colour(cr, kBlack);
      draw_text(cr, p.x() + 8, p.y() - 8, *l.legend, HAlign::left, VAlign::baseline, true);
    } else if (l.kind == Kind::marker && !l.legend->empty()) {
      const Vec2 p = px(l.points.front());
      const bool right = p.x() + 10 + text_width(cr, *l.legend) < m.map_left + m.map_width;
      set_colour(cr, kBlack);
      draw_text(cr, right ? p.x() + 10 : p.x() - 10, p.y(), *l.legend,
                right ? HAlign::left : HAlign::right, VAlign::middle, true);
    }
  }
  set_font(cr, kFontSize);

  // Scale bar on a half-transparent white box, its label above it.
  const double label_w = text_width(cr, m.scale_bar_label);
  const double box_w = std::max<double>(m.scale_bar_pixels, label_w) + 16;
  const double box_top = m.scale_bar_top - 24;
  cairo_rectangle(cr, m.scale_bar_left - 8, box_top, box_w, m.scale_bar_top + 10 - box_top);
  set_colour(cr, kWhite, 0.8);
  cairo_fill(cr);
  set_colour(cr, kBlack);
  cairo_rectangle(cr, m.scale_bar_left, m.scale_bar_top, m.scale_bar_pixels, m.scale_bar_thickness);
  cairo_fill(cr);
  draw_text(cr, m.scale_bar_left, m.scale_bar_top - 4, m.scale_bar_label, HAlign::left,
            VAlign::baseline);

  cairo_restore(cr);  // end of the map clip

  // North arrow: a white disc, a black triangle pointing up the image, "N" below.
  const double ax = m.north_arrow_x, ay = m.north_arrow_y;
  cairo_arc(cr, ax, ay + kArrowDiscDrop, kArrowDiscRadius, 0, 2 * M_PI);
  set_colour(cr, kWhite, 0.8);
  cairo_fill(cr);
  set_colour(cr, kBlack);
  cairo_move_to(cr, ax, ay - 4);
  cairo_line_to(cr, ax + 7, ay + 14);
  cairo_line_to(cr, ax, ay + 9);
  cairo_line_to(cr, ax - 7, ay + 14);
  cairo_close_path(cr);
  cairo_fill(cr);
  set_font(cr, kFontSize, true);
  draw_text(cr, ax, ay + 24, "N", HAlign::centre, VAlign::middle);
  set_font(cr, kFontSize);

  // Frame and axes in metres of the mission frame.
  set_colour(cr, kBlack);
  cairo_set_line_width(cr, 1.0);
  cairo_rectangle(cr, m.map_left - 0.5, m.map_top - 0.5, m.map_width + 1, m.map_height + 1);
  cairo_stroke(cr);
  const int map_bottom = m.map_top + m.map_height;
  for (double t : axes.east_ticks) {
    const double x = px(Vec2(extent_.north_m, t)).x();
    cairo_move_to(cr, x, map_bottom);
    cairo_line_to(cr, x, map_bottom + 5);
    cairo_stroke(cr);
    draw_text(cr, x, map_bottom + 7, axes.label(t), HAlign::centre, VAlign::top);
  }
  for (double t : axes.north_ticks) {
    const double y = px(Vec2(t, extent_.west_m)).y();
    cairo_move_to(cr, m.map_left, y);
    cairo_line_to(cr, m.map_left - 5, y);
    cairo_stroke(cr);
    draw_text(cr, m.map_left - 8, y, axes.label(t), HAlign::right, VAlign::middle);
  }
  draw_text(cr, m.map_left + m.map_width / 2.0, map_bottom + 24, "east [" + axes.unit + "]",
            HAlign::centre, VAlign::top);
  draw_text_up(cr, kPad + 7, m.map_top + m.map_height / 2.0, "north [" + axes.unit + "]");

  int y = kPad;
  if (!title_.empty()) {
    set_font(cr, kTitleSize, true);
    draw_text(cr, kPad, y, title_);
    y += 24;
  }
  set_font(cr, kFontSize);
  if (!subtitle_.empty()) {
    draw_text(cr, kPad, y, subtitle_);
    y += 20;
  }
  if (frame_) {
    // The corners' WGS84 coordinates: north-west and north-east above, south-west and
    // south-east below the axis title.
    const auto corner = [&](double north, double east) {
      const GeoPoint g = frame_->to_geo(Vec3(north, east, 0.0));
      return format_degrees(g.lat_deg, 'N', 'S') + " " + format_degrees(g.lon_deg, 'E', 'W');
    };
    set_font(cr, kSmallSize);
    set_colour(cr, {60, 60, 60});
    // On a map too narrow for two labels side by side, the east corners take a row of their own.
    const bool rows = narrow_corners(m.map_width);
    const double top_y = m.map_top - 4, bottom_y = map_bottom + 42;
    const double west = extent_.west_m, east = extent_.east_m();
    draw_text(cr, m.map_left, top_y - (rows ? 16 : 0), corner(extent_.north_m, west), HAlign::left,
              VAlign::baseline);
    draw_text(cr, m.map_left + m.map_width, top_y, corner(extent_.north_m, east), HAlign::right,
              VAlign::baseline);
    draw_text(cr, m.map_left, bottom_y, corner(extent_.south_m(), west), HAlign::left, VAlign::top);
    draw_text(cr, m.map_left + m.map_width, bottom_y + (rows ? 16 : 0),
              corner(extent_.south_m(), east), HAlign::right, VAlign::top);
    set_font(cr, kFontSize);
    set_colour(cr, kBlack);
  }

  if (const Layer* bar = colour_bar_layer())
    draw_colour_bar(cr, m.colour_bar_left, m.colour_bar_top, m.colour_bar_height, *bar->resolved,
                    bar->scale);
  if (const Layer* bar = track_bar_layer())
    draw_colour_bar(cr, m.track_bar_left, m.track_bar_top, m.track_bar_height, *bar->resolved,
                    bar->scale);
  if (const auto entries = legend(); !entries.empty())
    draw_legend(cr, m.legend_left, m.legend_top, entries);
}

Image MapFigure::render() const {
  const MapLayout m = layout();
  return render_figure(m.width, m.height, [this](cairo_t* cr) { draw(cr); });
}

void MapFigure::save(const std::filesystem::path& file, Format format) const {
  const MapLayout m = layout();
  write_figure(file, format, m.width, m.height, [this](cairo_t* cr) { draw(cr); });
}

}  // namespace riskplan::plot
