#include "riskplan/plot/png_writer.hpp"

#include <cairo.h>

#include <cstring>
#include <memory>
#include <string>

#include "canvas.hpp"
#include "riskplan/core/error.hpp"

namespace riskplan::plot {

Image::Image(int width, int height, Rgb fill) : width_(width), height_(height) {
  if (width < 1 || height < 1 || width > 20000 || height > 20000) {
    throw InputError("image size " + std::to_string(width) + " x " + std::to_string(height) +
                     " must be between 1 and 20000 pixels a side");
  }
  bytes_.resize(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 3);
  for (std::size_t i = 0; i < bytes_.size(); i += 3) {
    bytes_[i] = fill.r;
    bytes_[i + 1] = fill.g;
    bytes_[i + 2] = fill.b;
  }
}

Rgb Image::at(int x, int y) const {
  const std::size_t i = (static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) +
                         static_cast<std::size_t>(x)) *
                        3;
  return {bytes_[i], bytes_[i + 1], bytes_[i + 2]};
}

void Image::set(int x, int y, Rgb c) {
  if (!contains(x, y))
    return;
  const std::size_t i = (static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) +
                         static_cast<std::size_t>(x)) *
                        3;
  bytes_[i] = c.r;
  bytes_[i + 1] = c.g;
  bytes_[i + 2] = c.b;
}

namespace {

// An RGB24 Cairo surface holding the image.
SurfacePtr surface_of(const Image& image) {
  SurfacePtr s(cairo_image_surface_create(CAIRO_FORMAT_RGB24, image.width(), image.height()));
  cairo_surface_flush(s.get());
  unsigned char* data = cairo_image_surface_get_data(s.get());
  const int stride = cairo_image_surface_get_stride(s.get());
  for (int y = 0; y < image.height(); ++y) {
    auto* row = reinterpret_cast<std::uint32_t*>(data + static_cast<std::ptrdiff_t>(y) * stride);
    for (int x = 0; x < image.width(); ++x) {
      const Rgb c = image.at(x, y);
      row[x] = (std::uint32_t{c.r} << 16) | (std::uint32_t{c.g} << 8) | c.b;
    }
  }
  cairo_surface_mark_dirty(s.get());
  return s;
}

cairo_status_t append(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

}  // namespace

void write_png(const Image& image, const std::filesystem::path& file) {
  const SurfacePtr s = surface_of(image);
  const cairo_status_t status = cairo_surface_write_to_png(s.get(), file.string().c_str());
  if (status != CAIRO_STATUS_SUCCESS)
    throw FileError(file.string() + ": cannot write the PNG image (" +
                    cairo_status_to_string(status) + ")");
}

std::string encode_png(const Image& image) {
  const SurfacePtr s = surface_of(image);
  std::string out;
  if (cairo_surface_write_to_png_stream(s.get(), append, &out) != CAIRO_STATUS_SUCCESS)
    throw Error("cannot encode a PNG image in memory");
  return out;
}

Image read_png(const std::filesystem::path& file) {
  SurfacePtr s(cairo_image_surface_create_from_png(file.string().c_str()));
  if (cairo_surface_status(s.get()) != CAIRO_STATUS_SUCCESS)
    throw FileError(file.string() + ": cannot read the PNG image (" +
                    cairo_status_to_string(cairo_surface_status(s.get())) + ")");
  return image_of(s.get());
}

}  // namespace riskplan::plot
