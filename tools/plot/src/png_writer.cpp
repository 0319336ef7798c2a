#include "riskplan/plot/png_writer.hpp"

#include <png.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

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

void Image::blend(int x, int y, Rgb c, double alpha) {
  if (!contains(x, y))
    return;
  const double a = std::clamp(alpha, 0.0, 1.0);
  const Rgb old = at(x, y);
  auto mix = [a](std::uint8_t o, std::uint8_t n) {
    return static_cast<std::uint8_t>(std::lround((1.0 - a) * o + a * n));
  };
  set(x, y, {mix(old.r, c.r), mix(old.g, c.g), mix(old.b, c.b)});
}

void write_png(const Image& image, const std::filesystem::path& file) {
  png_image png;
  std::memset(&png, 0, sizeof png);
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(image.width());
  png.height = static_cast<png_uint_32>(image.height());
  png.format = PNG_FORMAT_RGB;
  const int ok = png_image_write_to_file(&png, file.string().c_str(), 0, image.bytes().data(),
                                         image.width() * 3, nullptr);
  if (!ok) {
    const std::string why = png.message;
    png_image_free(&png);
    throw FileError(file.string() + ": cannot write the PNG image (" + why + ")");
  }
}

}  // namespace riskplan::plot
