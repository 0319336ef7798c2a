#include "chart_support.hpp"

#include <algorithm>
#include <cmath>

#include "canvas.hpp"
#include "riskplan/core/error.hpp"

namespace riskplan::plot {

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

std::vector<double> decade_ticks(double lo, double hi) {
  const int a = static_cast<int>(std::ceil(std::log10(lo) - 1e-9));
  const int b = static_cast<int>(std::floor(std::log10(hi) + 1e-9));
  const int every = std::max(1, (b - a) / 8 + 1);
  std::vector<double> out;
  for (int k = a; k <= b; k += every)
    out.push_back(std::pow(10.0, k));
  return out;
}

void require_size(int width, int height, const std::string& what) {
  if (width < 200 || height < 150 || width > 8000 || height > 8000)
    throw InputError(what + " size " + std::to_string(width) + " x " + std::to_string(height) +
                     " must be between 200 x 150 and 8000 x 8000 pixels");
}

int legend_width(const std::vector<LegendEntry>& entries) {
  const Measure m;
  double w = 0;
  for (const LegendEntry& e : entries)
    w = std::max(w, kSwatch + 8 + m.width(e.text));
  return static_cast<int>(std::ceil(w));
}

void draw_legend(cairo_t* cr, double x, double y, const std::vector<LegendEntry>& entries) {
  set_font(cr, kFontSize);
  for (const LegendEntry& e : entries) {
    const double sy = y + 4;
    cairo_save(cr);
    switch (e.swatch) {
      case LegendEntry::Swatch::fill:
        cairo_rectangle(cr, x, sy, kSwatch, 12);
        set_colour(cr, e.colour);
        cairo_fill_preserve(cr);
        set_colour(cr, {120, 120, 120});
        cairo_set_line_width(cr, 1.0);
        cairo_stroke(cr);
        break;
      case LegendEntry::Swatch::hatch:
        cairo_rectangle(cr, x, sy, kSwatch, 12);
        set_colour(cr, e.colour, 0.15);
        cairo_fill_preserve(cr);
        cairo_clip_preserve(cr);
        set_colour(cr, e.colour);
        cairo_set_line_width(cr, 1.5);
        cairo_stroke(cr);
        for (double u = -12; u < kSwatch; u += 6) {
          cairo_move_to(cr, x + u, sy + 12);
          cairo_line_to(cr, x + u + 12, sy);
        }
        cairo_set_line_width(cr, 1.2);
        cairo_stroke(cr);
        break;
      case LegendEntry::Swatch::line:
        cairo_move_to(cr, x, sy + 6);
        cairo_line_to(cr, x + kSwatch, sy + 6);
        set_colour(cr, e.colour);
        cairo_set_line_width(cr, 3.0);
        cairo_stroke(cr);
        break;
      case LegendEntry::Swatch::marker:
        cairo_arc(cr, x + kSwatch / 2.0, sy + 6.0, 5.0, 0, 2 * M_PI);
        set_colour(cr, e.colour);
        cairo_fill_preserve(cr);
        set_colour(cr, kBlack);
        cairo_set_line_width(cr, 1.2);
        cairo_stroke(cr);
        break;
      case LegendEntry::Swatch::cross:
        cairo_move_to(cr, x + kSwatch / 2.0 - 5, sy + 1);
        cairo_line_to(cr, x + kSwatch / 2.0 + 5, sy + 11);
        cairo_move_to(cr, x + kSwatch / 2.0 + 5, sy + 1);
        cairo_line_to(cr, x + kSwatch / 2.0 - 5, sy + 11);
        set_colour(cr, e.colour);
        cairo_set_line_width(cr, 2.0);
        cairo_stroke(cr);
        break;
    }
    cairo_restore(cr);
    set_colour(cr, kBlack);
    draw_text(cr, x + kSwatch + 8, y + 10, e.text, HAlign::left, VAlign::middle);
    y += kLegendRow;
  }
}

}  // namespace riskplan::plot
