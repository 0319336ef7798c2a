#pragma once
// Reads a PNG back with libpng, for the plot tests that check what write_png wrote.

#include <png.h>

#include <cstring>
#include <filesystem>
#include <optional>
#include <vector>

#include "riskplan/plot/png_writer.hpp"

namespace riskplan::test {

/// The image in an 8-bit RGB PNG file; std::nullopt when libpng cannot read it.
inline std::optional<plot::Image> read_png(const std::filesystem::path& file) {
  png_image png;
  std::memset(&png, 0, sizeof png);
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&png, file.string().c_str()))
    return std::nullopt;
  png.format = PNG_FORMAT_RGB;
  std::vector<png_byte> bytes(PNG_IMAGE_SIZE(png));
  if (!png_image_finish_read(&png, nullptr, bytes.data(), 0, nullptr)) {
    png_image_free(&png);
    return std::nullopt;
  }
  plot::Image image(static_cast<int>(png.width), static_cast<int>(png.height));
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x) {
      const std::size_t i = (static_cast<std::size_t>(y) * png.width + x) * 3;
      image.set(x, y, {bytes[i], bytes[i + 1], bytes[i + 2]});
    }
  return image;
}

}  // namespace riskplan::test
