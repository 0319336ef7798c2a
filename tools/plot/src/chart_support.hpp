#pragma once
// Private to the plot module: ticks, sizes and the legend shared by maps and charts.

#include <cairo.h>

#include <string>
#include <vector>

#include "riskplan/plot/figure.hpp"

namespace riskplan::plot {

inline constexpr int kPad = 12;
inline constexpr int kLegendRow = 20;
inline constexpr int kSwatch = 24;
inline constexpr Rgb kBlack{0, 0, 0};
inline constexpr Rgb kWhite{255, 255, 255};

/// The smallest round step (1, 2, 5 x 10^k) giving at most `count` intervals over `span`.
double nice_step(double span, int count);
/// Multiples of nice_step(hi - lo, count) inside [lo, hi].
std::vector<double> linear_ticks(double lo, double hi, int count);
/// Decades 10^k inside [lo, hi], thinned to at most ~8.
std::vector<double> decade_ticks(double lo, double hi);
/// Throws InputError unless 200 x 150 <= width x height <= 8000 x 8000.
void require_size(int width, int height, const std::string& what);

/// Width of a legend of these entries [px].
int legend_width(const std::vector<LegendEntry>& entries);
/// Draws the legend with its top-left corner at (x, y), one kLegendRow per entry.
void draw_legend(cairo_t* cr, double x, double y, const std::vector<LegendEntry>& entries);

}  // namespace riskplan::plot
