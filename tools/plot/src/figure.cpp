#include "riskplan/plot/figure.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "riskplan/core/error.hpp"
#include "riskplan/plot/draw.hpp"
#include "riskplan/plot/font.hpp"
#include "riskplan/plot/map_plot.hpp"

namespace riskplan::plot {
namespace {

constexpr int kPad = 10;
constexpr int kText = 2;  // font scale of every label
constexpr Rgb kBlack{0, 0, 0};
constexpr Rgb kWhite{255, 255, 255};
constexpr Rgb kGridGrey{225, 225, 225};
constexpr Rgb kReferenceGrey{70, 70, 70};

// The smallest round step (1, 2, 5 x 10^k) giving at most `count` intervals over `span`.
double nice_step(double span, int count) {
  const double raw = span / count;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * p >= raw * (1.0 - 1e-9))
      return m * p;
  return 10.0 * p;
}

std::vector<double> linear_ticks(double lo, double hi, int count) {
  const double step = nice_step(hi - lo, count);
  std::vector<double> out;
  for (double k = std::ceil(lo / step - 1e-9); k * step <= hi + 1e-9 * step; k += 1.0)
    out.push_back(std::abs(k) < 0.5 ? 0.0 : k * step);
  return out;
}

// Decades 10^k inside [lo, hi], thinned to at most ~8.
std::vector<double> decade_ticks(double lo, double hi) {
  const int a = static_cast<int>(std::ceil(std::log10(lo) - 1e-9));
  const int b = static_cast<int>(std::floor(std::log10(hi) + 1e-9));
  const int every = std::max(1, (b - a) / 8 + 1);
  std::vector<double> out;
  for (int k = a; k <= b; k += every)
    out.push_back(std::pow(10.0, k));
  return out;
}

Rgb palette_colour(ColourScale::Palette p, double t) {
  return p == ColourScale::Palette::heat ? heat_colour(t) : grey_colour(t);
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

void require_size(int width, int height, const std::string& what) {
  if (width < 200 || height < 150 || width > 8000 || height > 8000)
    throw InputError(what + " size " + std::to_string(width) + " x " + std::to_string(height) +
                     " must be between 200 x 150 and 8000 x 8000 pixels");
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

// ---------------------------------------------------------------------------------------------
// Map figure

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

void MapFigure::add_raster(const Grid<double>& grid, const ColourScale& scale,
                           std::optional<std::string> negative_label, Rgb negative_colour) {
  require_finite_grid(grid, "map raster");
  Layer l;
  l.kind = Kind::raster;
  l.grid = grid;
  l.scale = scale;
  l.resolved.emplace(scale, grid.values());
  l.legend = std::move(negative_label);
  l.colour = negative_colour;
  layers_.push_back(std::move(l));
}

void MapFigure::add_mask(const Grid<double>& mask, Rgb colour, std::string legend) {
  require_finite_grid(mask, "map mask '" + legend + "'");
  Layer l;
  l.kind = Kind::mask;
  l.grid = mask;
  l.colour = colour;
  l.legend = std::move(legend);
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

namespace {

constexpr int kLegendRow = 22;
constexpr int kSwatch = 24;

int legend_width(const std::vector<LegendEntry>& entries) {
  int w = 0;
  for (const LegendEntry& e : entries)
    w = std::max(w, kSwatch + 8 + text_width(e.text, kText));
  return w;
}

void draw_legend(Image& img, int x, int y, const std::vector<LegendEntry>& entries) {
  for (const LegendEntry& e : entries) {
    const int sy = y + 3;
    switch (e.swatch) {
      case LegendEntry::Swatch::fill:
        fill_rect(img, x, sy, kSwatch, 12, e.colour);
        break;
      case LegendEntry::Swatch::hatch:
        for (int v = 0; v < 12; ++v)
          for (int u = 0; u < kSwatch; ++u)
            if ((u + v) % 6 < 2)
              img.set(x + u, sy + v, e.colour);
        break;
      case LegendEntry::Swatch::line:
        fill_rect(img, x, sy + 5, kSwatch, 3, e.colour);
        break;
      case LegendEntry::Swatch::marker:
        fill_disc(img, x + kSwatch / 2.0, sy + 6.0, 5.0, e.colour);
        break;
    }
    if (e.swatch != LegendEntry::Swatch::marker)
      stroke_rect(img, x, sy, kSwatch, 12, {160, 160, 160});
    draw_text(img, x + kSwatch + 8, y + 2, e.text, kBlack, kText);
    y += kLegendRow;
  }
}

// A marker's label right of it, or left when it would leave the map; a white halo keeps it
// readable over any raster.
void draw_marker_label(Image& img, const MapLayout& m, const Vec2& p, const std::string& text) {
  if (!(p.x() >= 0.0 && p.y() >= 0.0 && p.x() <= img.width() && p.y() <= img.height()))
    return;  // the marker is off the map: no label either
  const int w = text_width(text, kText);
  int x = static_cast<int>(p.x()) + 9;
  if (x + w > m.map_left + m.map_width)
    x = static_cast<int>(p.x()) - 9 - w;
  const int y = static_cast<int>(p.y()) - text_height(kText) / 2;
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx)
      if (dx != 0 || dy != 0)
        draw_text(img, x + dx, y + dy, text, kWhite, kText);
  draw_text(img, x, y, text, kBlack, kText);
}

}  // namespace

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
      case Kind::polygon:
      case Kind::marker:  // labelled on the map itself
        break;
    }
  }
  return out;
}

MapLayout MapFigure::layout() const {
  const MapView view(extent_, max_pixels_);
  MapLayout m;
  m.metres_per_pixel = view.metres_per_pixel();
  m.map_left = kPad;
  m.map_top = kPad + (title_.empty() ? 0 : text_height(kText) + kPad);
  m.map_width = view.width();
  m.map_height = view.height();
  const int map_right = m.map_left + m.map_width;
  const int map_bottom = m.map_top + m.map_height;

  // Scale bar: a round length of at most a fifth of the map width, bottom left in the map.
  m.scale_bar_m = round_scale_length_m(0.2 * m.map_width * m.metres_per_pixel);
  m.scale_bar_pixels = static_cast<int>(std::lround(m.scale_bar_m / m.metres_per_pixel));
  m.scale_bar_label = format_length(m.scale_bar_m);
  m.scale_bar_left = m.map_left + 16;
  m.scale_bar_top = map_bottom - 14;
  // North arrow: tip near the top right corner of the map.
  m.north_arrow_x = map_right - 22;
  m.north_arrow_y = m.map_top + 12 + text_height(kText) + 4;

  int panel_w = 0, panel_bottom = m.map_top;
  if (const Layer* bar = colour_bar_layer()) {
    m.has_colour_bar = true;
    m.colour_bar_left = map_right + 20;
    m.colour_bar_top = m.map_top + (bar->scale.label.empty() ? 0 : text_height(kText) + 8) + 8;
    m.colour_bar_width = 20;
    m.colour_bar_height = std::clamp(m.map_height - 40, 120, 400);
    int tick_w = 0;
    for (double t : bar->resolved->ticks())
      tick_w = std::max(tick_w, text_width(format_tick(t), kText));
    panel_w = std::max(text_width(bar->scale.label, kText), m.colour_bar_width + 8 + tick_w);
    panel_bottom = m.colour_bar_top + m.colour_bar_height + 8 + 16;
  }
  const std::vector<LegendEntry> entries = legend();
  if (!entries.empty()) {
    panel_w = std::max(panel_w, legend_width(entries));
    panel_bottom += static_cast<int>(entries.size()) * kLegendRow + 8;
  }
  m.width = map_right + (panel_w > 0 ? 20 + panel_w : 0) + kPad;
  m.width = std::max(m.width, 2 * kPad + text_width(title_, kText));
  m.height = std::max(map_bottom, panel_bottom) + kPad;
  return m;
}

Image MapFigure::render() const {
  const MapLayout m = layout();
  const MapView view(extent_, max_pixels_);
  Image map(view.width(), view.height());
  for (const Layer& l : layers_) {
    switch (l.kind) {
      case Kind::raster: {
        const ResolvedScale& s = *l.resolved;
        draw_raster(map, view, l.grid, [&](double v) { return v < 0.0 ? l.colour : s.colour(v); });
        break;
      }
      case Kind::mask:
        for (int y = 0; y < map.height(); ++y)
          for (int x = 0; x < map.width(); ++x)
            if ((x + y) % 6 < 2 && l.grid.value_at(view.to_map(x, y)).value_or(0.0) > 0.5)
              map.set(x, y, l.colour);
        break;
      case Kind::polygon: {
        std::vector<Vec2> px;
        for (const Vec2& p : l.points)
          px.push_back(view.to_pixel(p));
        fill_polygon(map, px, l.colour, l.alpha);
        break;
      }
      case Kind::track: {
        std::vector<Vec2> px;
        for (const Vec2& p : l.points)
          px.push_back(view.to_pixel(p));
        draw_path(map, px, l.colour, l.thickness);
        break;
      }
      case Kind::marker: {
        const Vec2 p = view.to_pixel(l.points.front());
        fill_disc(map, p.x(), p.y(), 6.0, kBlack);
        fill_disc(map, p.x(), p.y(), 4.5, l.colour);
        break;
      }
    }
  }

  Image img(m.width, m.height, kWhite);
  blit(img, map, m.map_left, m.map_top);
  stroke_rect(img, m.map_left - 1, m.map_top - 1, m.map_width + 2, m.map_height + 2, kBlack);
  if (!title_.empty())
    draw_text(img, kPad, kPad, title_, kBlack, kText);
  for (const Layer& l : layers_)
    if (l.kind == Kind::marker && !l.legend->empty())
      draw_marker_label(img, m, m.to_pixel(l.points.front(), extent_), *l.legend);

  // Scale bar on a half-transparent white box, its label above it.
  const int label_w = text_width(m.scale_bar_label, kText);
  const int box_w = std::max(m.scale_bar_pixels, label_w) + 16;
  const int box_top = m.scale_bar_top - text_height(kText) - 10;
  for (int y = box_top; y < m.scale_bar_top + m.scale_bar_thickness + 6; ++y)
    for (int x = m.scale_bar_left - 8; x < m.scale_bar_left - 8 + box_w; ++x)
      img.blend(x, y, kWhite, 0.8);
  fill_rect(img, m.scale_bar_left, m.scale_bar_top, m.scale_bar_pixels, m.scale_bar_thickness,
            kBlack);
  draw_text(img, m.scale_bar_left, box_top + 4, m.scale_bar_label, kBlack, kText);

  // North arrow: a filled triangle pointing up the image, "N" above it.
  const int ax = m.north_arrow_x, ay = m.north_arrow_y;
  fill_polygon(img, std::vector<Vec2>{{ax + 0.5, ay}, {ax + 9.5, ay + 24.0}, {ax - 8.5, ay + 24.0}},
               kBlack, 1.0);
  draw_text(img, ax - 4, ay - text_height(kText) - 2, "N", kBlack, kText);

  if (m.has_colour_bar) {
    const Layer& bar = *colour_bar_layer();
    const ResolvedScale& s = *bar.resolved;
    if (!bar.scale.label.empty())
      draw_text(img, m.colour_bar_left, m.colour_bar_top - text_height(kText) - 8, bar.scale.label,
                kBlack, kText);
    for (int r = 0; r < m.colour_bar_height; ++r) {
      const double t = 1.0 - static_cast<double>(r) / (m.colour_bar_height - 1);
      fill_rect(img, m.colour_bar_left, m.colour_bar_top + r, m.colour_bar_width, 1,
                s.colour_at(t));
    }
    stroke_rect(img, m.colour_bar_left - 1, m.colour_bar_top - 1, m.colour_bar_width + 2,
                m.colour_bar_height + 2, kBlack);
    for (double t : s.ticks()) {
      const double pos = s.position(t).value_or(0.0);
      const int y =
          m.colour_bar_top + static_cast<int>(std::lround((1.0 - pos) * (m.colour_bar_height - 1)));
      fill_rect(img, m.colour_bar_left + m.colour_bar_width, y, 5, 1, kBlack);
      draw_text(img, m.colour_bar_left + m.colour_bar_width + 8, y - text_height(kText) / 2 + 1,
                format_tick(t), kBlack, kText);
    }
  }
  if (const auto legend = this->legend(); !legend.empty()) {
    const int x = m.map_left + m.map_width + 20;
    const int y = m.has_colour_bar ? m.colour_bar_top + m.colour_bar_height + 24 : m.map_top;
    draw_legend(img, x, y, legend);
  }
  return img;
}

// ---------------------------------------------------------------------------------------------
// Charts

double ChartFrame::x_pixel(double x) const {
  return left + (x - x_min) / (x_max - x_min) * width;
}

double ChartFrame::y_pixel(double y) const {
  if (log_y) {
    if (y <= 0.0)
      return top + height + 1e6;
    return top + height * (1.0 - (std::log10(y) - std::log10(y_min)) /
                                     (std::log10(y_max) - std::log10(y_min)));
  }
  return top + height * (1.0 - (y - y_min) / (y_max - y_min));
}

Rgb series_colour(std::size_t index) {
  constexpr Rgb kPalette[] = {{31, 119, 180},  {255, 127, 14}, {44, 160, 44},   {214, 39, 40},
                              {148, 103, 189}, {140, 86, 75},  {227, 119, 194}, {127, 127, 127},
                              {188, 189, 34},  {23, 190, 207}};
  return kPalette[index % std::size(kPalette)];
}

namespace {

// A range [lo, hi] widened to round ticks, or to decades on a log axis.
void fit_axis(double lo, double hi, bool log, double& out_lo, double& out_hi,
              std::vector<double>& ticks) {
  if (log) {
    double a = std::floor(std::log10(lo) + 1e-9), b = std::ceil(std::log10(hi) - 1e-9);
    if (b <= a)
      b = a + 1.0;
    out_lo = std::pow(10.0, a);
    out_hi = std::pow(10.0, b);
    ticks = decade_ticks(out_lo, out_hi);
    return;
  }
  if (hi <= lo) {
    const double w = lo == 0.0 ? 1.0 : 0.5 * std::abs(lo);
    lo -= w;
    hi += w;
  }
  const double step = nice_step(hi - lo, 6);
  out_lo = std::floor(lo / step + 1e-9) * step;
  out_hi = std::ceil(hi / step - 1e-9) * step;
  ticks = linear_ticks(out_lo, out_hi, 6);
}

// Margins around the plotting area for a chart's titles and tick labels.
ChartFrame place_frame(int width, int height, const std::string& title, const std::string& x_label,
                       const std::string& y_label, int legend_w, int legend_rows, ChartFrame f) {
  int tick_w = 0;
  for (double t : f.y_ticks)
    tick_w = std::max(tick_w, text_width(format_tick(t), kText));
  const int th = text_height(kText);
  const int left = kPad + (y_label.empty() ? 0 : th + 8) + tick_w + 10;
  const int top = kPad + (title.empty() ? 0 : th + kPad) + 6;
  const bool below = legend_w > width / 3;
  const int axis_bottom = 8 + th + 6 + (x_label.empty() ? 0 : th + 8);
  const int bottom = axis_bottom + kPad + (below ? legend_rows * kLegendRow + 8 : 0);
  const int right = kPad + 10 + (legend_w > 0 && !below ? legend_w + 16 : 0);
  f.left = left;
  f.top = top;
  f.width = width - left - right;
  f.height = height - top - bottom;
  f.legend_left = below ? left : left + f.width + 16;
  f.legend_top = below ? top + f.height + axis_bottom + 8 : top;
  if (f.width < 60 || f.height < 60)
    throw InputError("chart of " + std::to_string(width) + " x " + std::to_string(height) +
                     " pixels leaves no room to plot; make it larger or the labels shorter");
  return f;
}

// Axes, grid, tick labels and titles of a frame.
void draw_axes(Image& img, const ChartFrame& f, const std::string& title,
               const std::string& x_label, const std::string& y_label, bool x_ticks_labelled) {
  const int th = text_height(kText);
  for (double t : f.y_ticks) {
    const int y = static_cast<int>(std::lround(f.y_pixel(t)));
    fill_rect(img, f.left, y, f.width, 1, kGridGrey);
    fill_rect(img, f.left - 5, y, 5, 1, kBlack);
    const std::string s = format_tick(t);
    draw_text(img, f.left - 8 - text_width(s, kText), y - th / 2 + 1, s, kBlack, kText);
  }
  if (x_ticks_labelled) {
    for (double t : f.x_ticks) {
      const int x = static_cast<int>(std::lround(f.x_pixel(t)));
      fill_rect(img, x, f.top, 1, f.height, kGridGrey);
      fill_rect(img, x, f.top + f.height, 1, 5, kBlack);
      const std::string s = format_tick(t);
      draw_text(img, x - text_width(s, kText) / 2, f.top + f.height + 8, s, kBlack, kText);
    }
  }
  stroke_rect(img, f.left, f.top, f.width + 1, f.height + 1, kBlack);
  if (!title.empty())
    draw_text(img, f.left + (f.width - text_width(title, kText)) / 2, kPad, title, kBlack, kText);
  if (!x_label.empty())
    draw_text(img, f.left + (f.width - text_width(x_label, kText)) / 2,
              f.top + f.height + 8 + th + 8, x_label, kBlack, kText);
  if (!y_label.empty())
    draw_text_up(img, kPad, f.top + (f.height - text_width(y_label, kText)) / 2, y_label, kBlack,
                 kText);
}

bool plotted(double x, double y, bool log_y) {
  return std::isfinite(x) && std::isfinite(y) && (!log_y || y > 0.0);
}

}  // namespace

ChartFrame LineChart::frame(int width, int height) const {
  require_size(width, height, "line chart '" + title + "'");
  double x_lo = INFINITY, x_hi = -INFINITY, y_lo = INFINITY, y_hi = -INFINITY;
  for (const Series& s : series) {
    if (s.x.size() != s.y.size())
      throw InputError("line chart '" + title + "': series '" + s.name + "' has " +
                       std::to_string(s.x.size()) + " x values but " + std::to_string(s.y.size()) +
                       " y values");
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!plotted(s.x[i], s.y[i], log_y))
        continue;
      x_lo = std::min(x_lo, s.x[i]);
      x_hi = std::max(x_hi, s.x[i]);
      y_lo = std::min(y_lo, s.y[i]);
      y_hi = std::max(y_hi, s.y[i]);
    }
  }
  if (!(x_lo <= x_hi))
    throw InputError("line chart '" + title + "' has no finite point to draw" +
                     (log_y ? " (a log axis needs y > 0)" : ""));
  for (const auto& [value, label] : reference_lines) {
    if (!std::isfinite(value) || (log_y && value <= 0.0))
      throw InputError("line chart '" + title + "': reference line '" + label + "' at " +
                       format_tick(value) + " cannot be drawn" + (log_y ? " on a log axis" : ""));
    y_lo = std::min(y_lo, value);
    y_hi = std::max(y_hi, value);
  }
  ChartFrame f;
  f.log_y = log_y;
  if (log_y) {
    // Room around the ends, so a line on a decade (the 1e-6 target) is not hidden by the frame.
    y_lo /= 1.5;
    y_hi *= 1.5;
  }
  fit_axis(x_lo, x_hi, false, f.x_min, f.x_max, f.x_ticks);
  fit_axis(y_lo, y_hi, log_y, f.y_min, f.y_max, f.y_ticks);
  int legend_w = 0, legend_rows = 0;
  for (const Series& s : series) {
    legend_w = std::max(legend_w, s.name.empty() ? 0 : kSwatch + 8 + text_width(s.name, kText));
    legend_rows += !s.name.empty();
  }
  return place_frame(width, height, title, x_label, y_label, legend_w, legend_rows, f);
}

Image LineChart::render(int width, int height) const {
  const ChartFrame f = frame(width, height);
  Image img(width, height, kWhite);
  draw_axes(img, f, title, x_label, y_label, true);
  const ClipRect clip{f.left, f.top, f.left + f.width, f.top + f.height};
  for (const auto& [value, label] : reference_lines) {
    const double y = f.y_pixel(value);
    draw_dashed(img, {static_cast<double>(f.left), y}, {static_cast<double>(f.left + f.width), y},
                kReferenceGrey, 2, clip);
    draw_text(img, f.left + f.width - text_width(label, kText) - 4,
              static_cast<int>(y) - text_height(kText) - 2, label, kReferenceGrey, kText);
  }
  std::vector<LegendEntry> legend;
  for (std::size_t k = 0; k < series.size(); ++k) {
    const Series& s = series[k];
    const Rgb c = s.colour.value_or(series_colour(k));
    std::vector<Vec2> run;
    auto flush = [&] {
      if (run.size() >= 2)
        draw_path(img, run, c, 2, clip);
      run.clear();
    };
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!plotted(s.x[i], s.y[i], log_y)) {
        flush();
        continue;
      }
      const Vec2 p(f.x_pixel(s.x[i]), f.y_pixel(s.y[i]));
      fill_rect(img, static_cast<int>(p.x()) - 2, static_cast<int>(p.y()) - 2, 5, 5, c);
      run.push_back(p);
    }
    flush();
    if (!s.name.empty())
      legend.push_back({LegendEntry::Swatch::line, c, s.name});
  }
  draw_legend(img, f.legend_left, f.legend_top, legend);
  return img;
}

ChartFrame BarChart::frame(int width, int height) const {
  require_size(width, height, "bar chart '" + title + "'");
  if (values.empty() || labels.size() != values.size())
    throw InputError(
        "bar chart '" + title + "' needs one label per value and at least one bar, got " +
        std::to_string(labels.size()) + " labels and " + std::to_string(values.size()) + " values");
  double lo = INFINITY, hi = 0.0;
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i]) || values[i] < 0.0)
      throw InputError("bar chart '" + title + "': bar '" + labels[i] + "' has value " +
                       format_tick(values[i]) + "; bars need finite values >= 0");
    if (values[i] > 0.0)
      lo = std::min(lo, values[i]);
    hi = std::max(hi, values[i]);
  }
  if (log_y && hi <= 0.0)
    throw InputError("bar chart '" + title + "' on a log axis needs a positive value");
  ChartFrame f;
  f.log_y = log_y;
  f.x_min = -0.5;
  f.x_max = static_cast<double>(values.size()) - 0.5;
  fit_axis(log_y ? lo : 0.0, hi, log_y, f.y_min, f.y_max, f.y_ticks);
  for (std::size_t i = 0; i < values.size(); ++i)
    f.x_ticks.push_back(static_cast<double>(i));
  return place_frame(width, height, title, "", y_label, 0, 0, f);
}

Image BarChart::render(int width, int height) const {
  const ChartFrame f = frame(width, height);
  Image img(width, height, kWhite);
  draw_axes(img, f, title, "", y_label, false);
  const double pitch = static_cast<double>(f.width) / static_cast<double>(values.size());
  int widest = 0;
  for (const std::string& l : labels)
    widest = std::max(widest, text_width(l, kText));
  // Label every k-th bar so neighbouring labels never overlap.
  const auto every = static_cast<std::size_t>(std::max(1.0, std::ceil((widest + 6) / pitch)));
  const int base = f.top + f.height;
  for (std::size_t i = 0; i < values.size(); ++i) {
    const double cx = f.x_pixel(static_cast<double>(i));
    const int x0 = static_cast<int>(std::lround(cx - 0.35 * pitch));
    const int x1 = std::max(x0 + 1, static_cast<int>(std::lround(cx + 0.35 * pitch)));
    if (values[i] > 0.0 || !log_y) {
      const int y0 = static_cast<int>(std::lround(std::max<double>(f.top, f.y_pixel(values[i]))));
      fill_rect(img, x0, y0, x1 - x0, base - y0, series_colour(0));
    }
    if (i % every == 0) {
      fill_rect(img, static_cast<int>(cx), base, 1, 5, kBlack);
      draw_text(img, static_cast<int>(cx) - text_width(labels[i], kText) / 2, base + 8, labels[i],
                kBlack, kText);
    }
  }
  stroke_rect(img, f.left, f.top, f.width + 1, f.height + 1, kBlack);
  return img;
}

}  // namespace riskplan::plot
