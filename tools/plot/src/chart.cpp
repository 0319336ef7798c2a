#include <algorithm>
#include <cmath>
#include <map>
#include <string>

#include "canvas.hpp"
#include "chart_support.hpp"
#include "riskplan/core/error.hpp"
#include "riskplan/plot/figure.hpp"

namespace riskplan::plot {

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

constexpr Rgb kGridGrey{228, 228, 228};
constexpr Rgb kReferenceGrey{70, 70, 70};
constexpr Rgb kFlagRed{200, 0, 0};
constexpr Rgb kContextGrey{205, 205, 205};
constexpr double kSmallSize = 11.0;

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

// Where the chart's parts go: the plotting areas (one, or a grid of small multiples) and the
// legend.
struct ChartPlan {
  std::vector<ChartFrame> panels;
  std::vector<std::string> panel_titles;
  int legend_left = 0;
  int legend_top = 0;
  int notes_top = 0;
};

double widest_tick(const std::vector<double>& ticks) {
  const Measure m;
  double w = 0;
  for (double t : ticks)
    w = std::max(w, m.width(format_tick(t)));
  return w;
}

// Margins around `count` plotting areas (cols x rows grid) for titles, tick labels, the legend
// (right of the plots, or below when wider than a third of the image) and notes.
ChartPlan place(int width, int height, const std::string& title, const std::string& x_label,
                const std::string& y_label, const std::vector<LegendEntry>& legend,
                std::size_t notes, const ChartFrame& axes, std::size_t count, bool panel_titles) {
  const int legend_w = legend.empty() ? 0 : legend_width(legend);
  const bool below = legend_w > width / 3;
  const int left =
      kPad + (y_label.empty() ? 0 : 22) + static_cast<int>(widest_tick(axes.y_ticks)) + 10;
  const int top = kPad + (title.empty() ? 0 : 26) + 8;
  const int axis_bottom = 24 + (x_label.empty() ? 0 : 20);
  const int legend_rows = static_cast<int>(legend.size());
  const int notes_h = static_cast<int>(notes) * 15;
  const int bottom = axis_bottom + kPad + notes_h + (below ? legend_rows * kLegendRow + 8 : 0);
  const int right = kPad + 14 + (legend_w > 0 && !below ? legend_w + 20 : 0);
  const int cols =
      count <= 1 ? 1 : static_cast<int>(std::ceil(std::sqrt(static_cast<double>(count))));
  const int rows = count <= 1 ? 1 : static_cast<int>((count + cols - 1) / cols);
  const int gap_x = count <= 1 ? 0 : 30, gap_y = count <= 1 ? 0 : (panel_titles ? 22 : 10);
  const int total_w = width - left - right, total_h = height - top - bottom - (count > 1 ? 18 : 0);
  const int w = (total_w - (cols - 1) * gap_x) / cols;
  const int h = (total_h - (rows - 1) * gap_y) / rows;
  if (w < 60 || h < 50)
    throw InputError("chart of " + std::to_string(width) + " x " + std::to_string(height) +
                     " pixels leaves no room to plot; make it larger or the labels shorter");
  ChartPlan p;
  for (std::size_t k = 0; k < std::max<std::size_t>(count, 1); ++k) {
    ChartFrame f = axes;
    f.left = left + static_cast<int>(k % cols) * (w + gap_x);
    f.top = top + (count > 1 ? 18 : 0) + static_cast<int>(k / cols) * (h + gap_y);
    f.width = w;
    f.height = h;
    p.panels.push_back(f);
  }
  const int plots_bottom = top + (count > 1 ? 18 : 0) + rows * h + (rows - 1) * gap_y;
  p.legend_left = below ? left : width - right + 20;
  p.legend_top = below ? plots_bottom + axis_bottom + 8 : top;
  p.notes_top = height - kPad - notes_h;
  for (ChartFrame& f : p.panels) {
    f.legend_left = p.legend_left;
    f.legend_top = p.legend_top;
  }
  return p;
}

// Grid, ticks, tick labels and frame of a plotting area; tick labels only on the outer panels.
void draw_panel_axes(cairo_t* cr, const ChartFrame& f, bool x_labels, bool y_labels, bool x_ticks) {
  cairo_set_line_width(cr, 1.0);
  set_font(cr, kFontSize);
  for (double t : f.y_ticks) {
    const double y = std::round(f.y_pixel(t)) + 0.5;
    set_colour(cr, kGridGrey);
    cairo_move_to(cr, f.left, y);
    cairo_line_to(cr, f.left + f.width, y);
    cairo_stroke(cr);
    set_colour(cr, kBlack);
    cairo_move_to(cr, f.left - 5, y);
    cairo_line_to(cr, f.left, y);
    cairo_stroke(cr);
    if (y_labels)
      draw_text(cr, f.left - 8, y, format_tick(t), HAlign::right, VAlign::middle);
  }
  if (x_ticks) {
    for (double t : f.x_ticks) {
      const double x = std::round(f.x_pixel(t)) + 0.5;
      set_colour(cr, kGridGrey);
      cairo_move_to(cr, x, f.top);
      cairo_line_to(cr, x, f.top + f.height);
      cairo_stroke(cr);
      set_colour(cr, kBlack);
      cairo_move_to(cr, x, f.top + f.height);
      cairo_line_to(cr, x, f.top + f.height + 5);
      cairo_stroke(cr);
      if (x_labels)
        draw_text(cr, x, f.top + f.height + 7, format_tick(t), HAlign::centre, VAlign::top);
    }
  }
  set_colour(cr, kBlack);
  cairo_rectangle(cr, f.left + 0.5, f.top + 0.5, f.width, f.height);
  cairo_stroke(cr);
}

void draw_titles(cairo_t* cr, int width, const ChartPlan& p, const std::string& title,
                 const std::string& x_label, const std::string& y_label) {
  const ChartFrame& first = p.panels.front();
  const ChartFrame& last = p.panels.back();
  const double plots_left = first.left;
  double plots_right = 0, plots_bottom = 0;
  for (const ChartFrame& f : p.panels) {
    plots_right = std::max<double>(plots_right, f.left + f.width);
    plots_bottom = std::max<double>(plots_bottom, f.top + f.height);
  }
  (void)last;
  set_colour(cr, kBlack);
  if (!title.empty()) {
    set_font(cr, kTitleSize, true);
    draw_text(
        cr, std::max<double>(kPad, std::min<double>(0.5 * (plots_left + plots_right), 0.5 * width)),
        kPad, title, HAlign::centre, VAlign::top);
  }
  set_font(cr, kFontSize);
  if (!x_label.empty())
    draw_text(cr, 0.5 * (plots_left + plots_right), plots_bottom + 26, x_label, HAlign::centre,
              VAlign::top);
  if (!y_label.empty())
    draw_text_up(cr, kPad + 8, 0.5 * (first.top + plots_bottom), y_label);
}

bool plotted(double x, double y, bool log_y) {
  return std::isfinite(x) && std::isfinite(y) && (!log_y || y > 0.0);
}

void clip_to(cairo_t* cr, const ChartFrame& f) {
  cairo_rectangle(cr, f.left, f.top, f.width + 1, f.height + 1);
  cairo_clip(cr);
}

// The line (or steps) of one series in a frame, and its point marks when `marks`.
void draw_series(cairo_t* cr, const ChartFrame& f, const Series& s, Rgb colour, double width,
                 bool marks, bool log_y) {
  cairo_save(cr);
  clip_to(cr, f);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  set_colour(cr, colour);
  cairo_set_line_width(cr, width);
  bool open = false;
  for (std::size_t i = 0; i < s.x.size(); ++i) {
    if (!plotted(s.x[i], s.y[i], log_y)) {
      open = false;
      continue;
    }
    const double x = f.x_pixel(s.x[i]), y = f.y_pixel(s.y[i]);
    if (s.steps) {
      const double x_end =
          i + 1 < s.x.size() && std::isfinite(s.x[i + 1]) ? f.x_pixel(s.x[i + 1]) : x;
      if (open)
        cairo_line_to(cr, x, y);
      else
        cairo_move_to(cr, x, y);
      cairo_line_to(cr, x_end, y);
    } else if (open) {
      cairo_line_to(cr, x, y);
    } else {
      cairo_move_to(cr, x, y);
    }
    open = true;
  }
  cairo_stroke(cr);
  // Point marks only where they stay apart (at most 40 points); dense series are lines.
  if (marks && !s.steps && s.x.size() <= 40) {
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!plotted(s.x[i], s.y[i], log_y))
        continue;
      cairo_arc(cr, f.x_pixel(s.x[i]), f.y_pixel(s.y[i]), 3.0, 0, 2 * M_PI);
      cairo_fill(cr);
    }
  }
  // Flagged points: a red cross over the point (not on the grey context lines).
  set_colour(cr, kFlagRed);
  cairo_set_line_width(cr, 2.0);
  for (std::size_t i = 0; marks && i < s.flagged.size(); ++i) {
    if (!s.flagged[i] || !plotted(s.x[i], s.y[i], log_y))
      continue;
    const double x = f.x_pixel(s.x[i]), y = f.y_pixel(s.y[i]);
    cairo_move_to(cr, x - 5, y - 5);
    cairo_line_to(cr, x + 5, y + 5);
    cairo_move_to(cr, x + 5, y - 5);
    cairo_line_to(cr, x - 5, y + 5);
  }
  cairo_stroke(cr);
  cairo_restore(cr);
  // Point labels may leave the plotting area a little (right of the last point).
  set_font(cr, kSmallSize);
  set_colour(cr, {40, 40, 40});
  for (std::size_t i = 0; i < s.point_labels.size(); ++i) {
    if (s.point_labels[i].empty() || !plotted(s.x[i], s.y[i], log_y))
      continue;
    const double x = f.x_pixel(s.x[i]), y = f.y_pixel(s.y[i]);
    const bool right = x + 6 + text_width(cr, s.point_labels[i]) < f.left + f.width;
    draw_text(cr, right ? x + 6 : x - 6, y - 6, s.point_labels[i],
              right ? HAlign::left : HAlign::right, VAlign::baseline, true);
  }
  set_font(cr, kFontSize);
}

void draw_reference(cairo_t* cr, const ChartFrame& f, double value, const std::string& label,
                    bool with_label) {
  const double y = f.y_pixel(value);
  cairo_save(cr);
  clip_to(cr, f);
  set_colour(cr, kReferenceGrey);
  cairo_set_line_width(cr, 2.0);  // two pixels: at least one row fully covered
  const double dashes[] = {7.0, 5.0};
  cairo_set_dash(cr, dashes, 2, 0.0);
  cairo_move_to(cr, f.left, y);
  cairo_line_to(cr, f.left + f.width, y);
  cairo_stroke(cr);
  cairo_restore(cr);
  if (with_label) {
    set_colour(cr, kReferenceGrey);
    draw_text(cr, f.left + f.width - 4, y - 4, label, HAlign::right, VAlign::baseline, true);
  }
}

}  // namespace

bool LineChart::small_multiples() const {
  return series.size() > 6;
}

namespace {

// Panels of a line chart: the series indices in each, with its title. Panels come in the order
// their first series appears.
std::vector<std::pair<std::string, std::vector<std::size_t>>> panels_of(const LineChart& c) {
  std::vector<std::pair<std::string, std::vector<std::size_t>>> out;
  if (!c.small_multiples()) {
    out.push_back({"", {}});
    for (std::size_t k = 0; k < c.series.size(); ++k)
      out.back().second.push_back(k);
    return out;
  }
  const bool named =
      std::ranges::any_of(c.series, [](const Series& s) { return !s.panel.empty(); });
  for (std::size_t k = 0; k < c.series.size(); ++k) {
    const std::string key = named ? c.series[k].panel : c.series[k].name;
    auto it = std::ranges::find_if(out, [&](const auto& p) { return p.first == key; });
    if (it == out.end() || !named)
      out.push_back({key, {k}});
    else
      it->second.push_back(k);
  }
  return out;
}

// Colour of each series: with named panels, one colour per distinct series name (the same
// line in every panel); otherwise its index.
std::vector<Rgb> colours_of(const LineChart& c, std::vector<std::string>& legend_names) {
  std::vector<Rgb> out;
  const bool named = c.small_multiples() && std::ranges::any_of(c.series, [](const Series& s) {
                       return !s.panel.empty();
                     });
  for (std::size_t k = 0; k < c.series.size(); ++k) {
    const Series& s = c.series[k];
    std::size_t index = k;
    if (named) {
      auto it = std::ranges::find(legend_names, s.name);
      index = static_cast<std::size_t>(it - legend_names.begin());
      if (it == legend_names.end())
        legend_names.push_back(s.name);
    } else if (!c.small_multiples() && !s.name.empty()) {
      legend_names.push_back(s.name);
    }
    out.push_back(s.colour.value_or(series_colour(index)));
  }
  return out;
}

std::vector<LegendEntry> line_legend(const LineChart& c, const std::vector<Rgb>& colours,
                                     const std::vector<std::string>& names) {
  std::vector<LegendEntry> out;
  const bool named = c.small_multiples() && std::ranges::any_of(c.series, [](const Series& s) {
                       return !s.panel.empty();
                     });
  if (named) {
    for (const std::string& n : names) {
      const auto it = std::ranges::find(c.series, n, &Series::name);
      out.push_back(
          {LegendEntry::Swatch::line, colours[static_cast<std::size_t>(it - c.series.begin())], n});
    }
  } else if (!c.small_multiples()) {
    for (std::size_t k = 0; k < c.series.size(); ++k)
      if (!c.series[k].name.empty())
        out.push_back({LegendEntry::Swatch::line, colours[k], c.series[k].name});
  }
  if (std::ranges::any_of(c.series, [](const Series& s) {
        return std::ranges::find(s.flagged, true) != s.flagged.end();
      }))
    out.push_back({LegendEntry::Swatch::cross, kFlagRed, c.flag_label});
  return out;
}

}  // namespace

ChartFrame LineChart::frame(int width, int height) const {
  require_size(width, height, "line chart '" + title + "'");
  double x_lo = INFINITY, x_hi = -INFINITY, y_lo = INFINITY, y_hi = -INFINITY;
  for (const Series& s : series) {
    const auto bad = [&](std::size_t n, const char* what) {
      return InputError("line chart '" + title + "': series '" + s.name + "' has " +
                        std::to_string(s.x.size()) + " x values but " + std::to_string(n) + " " +
                        what);
    };
    if (s.x.size() != s.y.size())
      throw bad(s.y.size(), "y values");
    if (!s.flagged.empty() && s.flagged.size() != s.x.size())
      throw bad(s.flagged.size(), "flags");
    if (!s.point_labels.empty() && s.point_labels.size() != s.x.size())
      throw bad(s.point_labels.size(), "point labels");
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
  std::vector<std::string> names;
  const auto colours = colours_of(*this, names);
  const auto panels = panels_of(*this);
  const ChartPlan p =
      place(width, height, title, x_label, y_label, line_legend(*this, colours, names),
            notes.size(), f, panels.size(), small_multiples());
  return p.panels.front();
}

namespace {

void draw_line_chart(cairo_t* cr, const LineChart& c, int width, int height) {
  const ChartFrame axes = c.frame(width, height);
  std::vector<std::string> names;
  const auto colours = colours_of(c, names);
  const auto legend = line_legend(c, colours, names);
  const auto panels = panels_of(c);
  const ChartPlan p = place(width, height, c.title, c.x_label, c.y_label, legend, c.notes.size(),
                            axes, panels.size(), c.small_multiples());
  const int cols = static_cast<int>(
      p.panels.size() <= 1 ? 1 : std::ceil(std::sqrt(static_cast<double>(p.panels.size()))));
  for (std::size_t k = 0; k < panels.size(); ++k) {
    const ChartFrame& f = p.panels[k];
    const bool bottom_row = k + cols >= panels.size();
    const bool left_col = k % cols == 0;
    draw_panel_axes(cr, f, bottom_row, left_col, true);
    for (const auto& [value, label] : c.reference_lines)
      draw_reference(cr, f, value, label, k == 0);
    if (c.small_multiples()) {
      // Every other panel's lines in light grey behind, for comparison.
      for (std::size_t j = 0; j < c.series.size(); ++j)
        if (std::ranges::find(panels[k].second, j) == panels[k].second.end())
          draw_series(cr, f, c.series[j], kContextGrey, 1.0, false, c.log_y);
      set_font(cr, kFontSize, true);
      set_colour(cr, kBlack);
      draw_text(cr, f.left + 0.5 * f.width, f.top - 4, panels[k].first, HAlign::centre,
                VAlign::baseline);
      set_font(cr, kFontSize);
    }
    for (std::size_t j : panels[k].second)
      draw_series(cr, f, c.series[j], colours[j], 2.0, true, c.log_y);
  }
  draw_titles(cr, width, p, c.title, c.x_label, c.y_label);
  draw_legend(cr, p.legend_left, p.legend_top, legend);
  set_font(cr, kSmallSize);
  set_colour(cr, {50, 50, 50});
  for (std::size_t i = 0; i < c.notes.size(); ++i) {
    // A note too long for the image is cut at a word and ends in an ellipsis.
    std::string note = c.notes[i];
    const double room = width - 2.0 * kPad;
    if (text_width(cr, note) > room) {
      while (!note.empty() && text_width(cr, note + " …") > room) {
        const auto cut = note.find_last_of(' ');
        note.resize(cut == std::string::npos || cut == 0 ? note.size() - 1 : cut);
      }
      note += " …";
    }
    draw_text(cr, kPad, p.notes_top + 15.0 * static_cast<double>(i), note);
  }
}

}  // namespace

Image LineChart::render(int width, int height) const {
  frame(width, height);  // throws before drawing
  return render_figure(width, height,
                       [&](cairo_t* cr) { draw_line_chart(cr, *this, width, height); });
}

void LineChart::save(const std::filesystem::path& file, Format format, int width,
                     int height) const {
  frame(width, height);
  write_figure(file, format, width, height,
               [&](cairo_t* cr) { draw_line_chart(cr, *this, width, height); });
}

std::string LineChart::svg(int width, int height) const {
  frame(width, height);
  return svg_figure(width, height, [&](cairo_t* cr) { draw_line_chart(cr, *this, width, height); });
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
  return place(width, height, title, "", y_label, {}, 0, f, 1, false).panels.front();
}

namespace {

void draw_bar_chart(cairo_t* cr, const BarChart& c, int width, int height) {
  const ChartFrame f = c.frame(width, height);
  draw_panel_axes(cr, f, false, true, false);
  ChartPlan p;
  p.panels = {f};
  draw_titles(cr, width, p, c.title, "", c.y_label);
  const double pitch = static_cast<double>(f.width) / static_cast<double>(c.values.size());
  double widest = 0;
  for (const std::string& l : c.labels)
    widest = std::max(widest, text_width(cr, l));
  // Label every k-th bar so neighbouring labels never overlap.
  const auto every = static_cast<std::size_t>(std::max(1.0, std::ceil((widest + 6) / pitch)));
  const double base = f.top + f.height;
  for (std::size_t i = 0; i < c.values.size(); ++i) {
    const double cx = f.x_pixel(static_cast<double>(i));
    if (c.values[i] > 0.0 || !c.log_y) {
      const double y0 = std::max<double>(f.top, f.y_pixel(c.values[i]));
      cairo_rectangle(cr, cx - 0.35 * pitch, y0, std::max(1.0, 0.7 * pitch), base - y0);
      set_colour(cr, series_colour(0));
      cairo_fill(cr);
    }
    if (i % every == 0) {
      set_colour(cr, kBlack);
      cairo_move_to(cr, cx, base);
      cairo_line_to(cr, cx, base + 5);
      cairo_stroke(cr);
      draw_text(cr, cx, base + 7, c.labels[i], HAlign::centre, VAlign::top);
    }
  }
}

}  // namespace

Image BarChart::render(int width, int height) const {
  frame(width, height);
  return render_figure(width, height,
                       [&](cairo_t* cr) { draw_bar_chart(cr, *this, width, height); });
}

void BarChart::save(const std::filesystem::path& file, Format format, int width, int height) const {
  frame(width, height);
  write_figure(file, format, width, height,
               [&](cairo_t* cr) { draw_bar_chart(cr, *this, width, height); });
}

}  // namespace riskplan::plot
