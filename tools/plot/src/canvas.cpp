#include "canvas.hpp"

#include <cairo-pdf.h>
#include <cairo-svg.h>

#include <cmath>
#include <string>

#include "riskplan/core/error.hpp"
#include "riskplan/plot/figure.hpp"

namespace riskplan::plot {

Image image_of(cairo_surface_t* surface) {
  cairo_surface_flush(surface);
  const int w = cairo_image_surface_get_width(surface);
  const int h = cairo_image_surface_get_height(surface);
  const int stride = cairo_image_surface_get_stride(surface);
  const bool alpha = cairo_image_surface_get_format(surface) == CAIRO_FORMAT_ARGB32;
  const unsigned char* data = cairo_image_surface_get_data(surface);
  Image out(w, h);
  for (int y = 0; y < h; ++y) {
    const auto* row =
        reinterpret_cast<const std::uint32_t*>(data + static_cast<std::ptrdiff_t>(y) * stride);
    for (int x = 0; x < w; ++x) {
      const std::uint32_t p = row[x];
      // Premultiplied: channel + (255 - a) composites onto white.
      const unsigned a = alpha ? (p >> 24) & 0xffU : 255U;
      auto ch = [&](int shift) {
        return static_cast<std::uint8_t>(((p >> shift) & 0xffU) + (255U - a));
      };
      out.set(x, y, {ch(16), ch(8), ch(0)});
    }
  }
  return out;
}

void set_font(cairo_t* cr, double size, bool bold) {
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
}

void set_colour(cairo_t* cr, Rgb c, double alpha) {
  cairo_set_source_rgba(cr, c.r / 255.0, c.g / 255.0, c.b / 255.0, alpha);
}

double text_width(cairo_t* cr, std::string_view text) {
  const std::string s(text);
  cairo_text_extents_t e;
  cairo_text_extents(cr, s.c_str(), &e);
  return e.x_advance;
}

namespace {

// Baseline y for a text anchored at y.
double baseline(cairo_t* cr, double y, VAlign v) {
  cairo_font_extents_t f;
  cairo_font_extents(cr, &f);
  switch (v) {
    case VAlign::top:
      return y + f.ascent;
    case VAlign::middle:
      return y + 0.36 * (f.ascent + f.descent);  // about half the cap height below y
    case VAlign::baseline:
      break;
  }
  return y;
}

}  // namespace

void draw_text(cairo_t* cr, double x, double y, std::string_view text, HAlign h, VAlign v,
               bool halo) {
  if (text.empty())
    return;
  const std::string s(text);
  const double w = text_width(cr, s);
  const double x0 = h == HAlign::left ? x : (h == HAlign::centre ? x - 0.5 * w : x - w);
  const double y0 = baseline(cr, y, v);
  if (halo) {
    cairo_save(cr);
    cairo_move_to(cr, x0, y0);
    cairo_text_path(cr, s.c_str());
    cairo_set_source_rgba(cr, 1, 1, 1, 0.9);
    cairo_set_line_width(cr, 3.0);
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
    cairo_stroke(cr);
    cairo_restore(cr);
  }
  cairo_move_to(cr, x0, y0);
  cairo_show_text(cr, s.c_str());
  cairo_new_path(cr);
}

void draw_text_up(cairo_t* cr, double x, double y, std::string_view text) {
  cairo_save(cr);
  cairo_translate(cr, x, y);
  cairo_rotate(cr, -M_PI / 2.0);
  draw_text(cr, 0.0, 0.0, text, HAlign::centre, VAlign::middle);
  cairo_restore(cr);
}

Measure::Measure()
    : surface_(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, 4, 4)),
      cr_(cairo_create(surface_.get())) {}

double Measure::width(std::string_view text, double size, bool bold) const {
  set_font(cr_.get(), size, bold);
  return text_width(cr_.get(), text);
}

namespace {

void paint(cairo_t* cr, const std::function<void(cairo_t*)>& draw) {
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  set_font(cr, kFontSize);
  cairo_set_source_rgb(cr, 0, 0, 0);
  draw(cr);
}

}  // namespace

void write_figure(const std::filesystem::path& file, Format format, int width, int height,
                  const std::function<void(cairo_t*)>& draw) {
  const std::string name = file.string();
  SurfacePtr s;
  switch (format) {
    case Format::png:
      s.reset(cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height));
      break;
    case Format::svg:
      s.reset(cairo_svg_surface_create(name.c_str(), width, height));
      break;
    case Format::pdf:
      // One pixel of the layout is one PDF point (1/72 in).
      s.reset(cairo_pdf_surface_create(name.c_str(), width, height));
      break;
  }
  {
    ContextPtr cr(cairo_create(s.get()));
    paint(cr.get(), draw);
    // A vector surface writes as it draws: an unwritable file shows up here.
    if (cairo_status(cr.get()) != CAIRO_STATUS_SUCCESS)
      throw FileError(name + ": cannot write the " + std::string(to_string(format)) + " figure (" +
                      cairo_status_to_string(cairo_status(cr.get())) + ")");
  }
  cairo_status_t status = CAIRO_STATUS_SUCCESS;
  if (format == Format::png)
    status = cairo_surface_write_to_png(s.get(), name.c_str());
  cairo_surface_finish(s.get());
  if (status == CAIRO_STATUS_SUCCESS)
    status = cairo_surface_status(s.get());
  if (status != CAIRO_STATUS_SUCCESS)
    throw FileError(name + ": cannot write the " + std::string(to_string(format)) + " figure (" +
                    cairo_status_to_string(status) + ")");
}

namespace {

cairo_status_t append_text(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

}  // namespace

std::string svg_figure(int width, int height, const std::function<void(cairo_t*)>& draw) {
  std::string out;
  {
    SurfacePtr s(cairo_svg_surface_create_for_stream(append_text, &out, width, height));
    {
      ContextPtr cr(cairo_create(s.get()));
      paint(cr.get(), draw);
    }
    cairo_surface_finish(s.get());
    if (cairo_surface_status(s.get()) != CAIRO_STATUS_SUCCESS)
      throw Error(std::string("cannot draw an SVG figure (") +
                  cairo_status_to_string(cairo_surface_status(s.get())) + ")");
  }
  return out;
}

Image render_figure(int width, int height, const std::function<void(cairo_t*)>& draw) {
  SurfacePtr s(cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height));
  {
    ContextPtr cr(cairo_create(s.get()));
    paint(cr.get(), draw);
  }
  return image_of(s.get());
}

}  // namespace riskplan::plot
