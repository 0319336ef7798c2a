#pragma once
// Private to the plot module: RAII holders for Cairo objects, text in DejaVu Sans, and drawing a
// figure to a PNG, SVG or PDF file or to an Image.

#include <cairo.h>

#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <string_view>

#include "riskplan/plot/png_writer.hpp"

namespace riskplan::plot {

enum class Format;

struct SurfaceDeleter {
  void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
};
struct ContextDeleter {
  void operator()(cairo_t* c) const { cairo_destroy(c); }
};
using SurfacePtr = std::unique_ptr<cairo_surface_t, SurfaceDeleter>;
using ContextPtr = std::unique_ptr<cairo_t, ContextDeleter>;

/// The pixels of an image surface (ARGB32 composited onto white, or RGB24).
Image image_of(cairo_surface_t* surface);

/// Font sizes [px] of every figure.
inline constexpr double kFontSize = 13.0;
inline constexpr double kTitleSize = 16.0;

/// Selects DejaVu Sans (bold when asked) at `size` pixels.
void set_font(cairo_t* cr, double size, bool bold = false);
/// Sets the source colour with opacity alpha.
void set_colour(cairo_t* cr, Rgb colour, double alpha = 1.0);

/// Horizontal anchor of a text: its left end, centre or right end at x.
enum class HAlign { left, centre, right };
/// Vertical anchor: the top of the line box, the middle of the capitals, or the baseline at y.
enum class VAlign { top, middle, baseline };

/// Width of `text` in the current font [px].
double text_width(cairo_t* cr, std::string_view text);
/// Draws `text` in the current font and source colour anchored at (x, y); with a halo, a white
/// outline first so the text reads over any raster.
void draw_text(cairo_t* cr, double x, double y, std::string_view text, HAlign h = HAlign::left,
               VAlign v = VAlign::top, bool halo = false);
/// Draws `text` turned a quarter turn anticlockwise (reading upwards), centred on (x, y).
void draw_text_up(cairo_t* cr, double x, double y, std::string_view text);

/// A context on a scratch surface, for measuring text before a layout is fixed.
class Measure {
 public:
  Measure();
  /// Width of `text` at `size` [px].
  double width(std::string_view text, double size = kFontSize, bool bold = false) const;

 private:
  SurfacePtr surface_;
  ContextPtr cr_;
};

/// Draws a width x height figure with `draw` onto a white page and writes it to `file` in
/// `format`. Throws FileError naming the file when Cairo cannot write it.
void write_figure(const std::filesystem::path& file, Format format, int width, int height,
                  const std::function<void(cairo_t*)>& draw);
/// The same figure as the text of an SVG document.
std::string svg_figure(int width, int height, const std::function<void(cairo_t*)>& draw);
/// The same figure as an image.
Image render_figure(int width, int height, const std::function<void(cairo_t*)>& draw);

}  // namespace riskplan::plot
