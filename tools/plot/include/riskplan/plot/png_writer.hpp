#pragma once
// An 8-bit RGB raster image and its PNG writer (libpng's simplified API).

#include <cstdint>
#include <filesystem>
#include <vector>

namespace riskplan::plot {

/// An 8-bit colour.
struct Rgb {
  std::uint8_t r = 0;
  std::uint8_t g = 0;
  std::uint8_t b = 0;
  bool operator==(const Rgb&) const = default;
};

/// A width x height RGB image, row 0 at the top.
class Image {
 public:
  /// Throws InputError for a zero or larger than 20000 pixel side.
  Image(int width, int height, Rgb fill = {255, 255, 255});
  int width() const { return width_; }
  int height() const { return height_; }
  /// True when (x, y) is a pixel of the image.
  bool contains(int x, int y) const { return x >= 0 && y >= 0 && x < width_ && y < height_; }
  /// The pixel at (x, y); must be inside.
  Rgb at(int x, int y) const;
  /// Sets a pixel; pixels outside the image are ignored (drawing clips to the image).
  void set(int x, int y, Rgb colour);
  /// Mixes `colour` into a pixel with opacity alpha in [0, 1]; outside pixels are ignored.
  void blend(int x, int y, Rgb colour, double alpha);
  /// Row-major RGB bytes.
  const std::vector<std::uint8_t>& bytes() const { return bytes_; }

 private:
  int width_;
  int height_;
  std::vector<std::uint8_t> bytes_;
};

/// Writes the image as an 8-bit RGB PNG. Throws FileError naming the file when it cannot be
/// written.
void write_png(const Image& image, const std::filesystem::path& file);

}  // namespace riskplan::plot
