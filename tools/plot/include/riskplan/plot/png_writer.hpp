#pragma once
// An 8-bit RGB raster image, its PNG encoding (Cairo's PNG writer) and reading a PNG back.

#include <cstdint>
#include <filesystem>
#include <string>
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
  /// Sets a pixel; pixels outside the image are ignored.
  void set(int x, int y, Rgb colour);
  /// Row-major RGB bytes.
  const std::vector<std::uint8_t>& bytes() const { return bytes_; }

 private:
  int width_;
  int height_;
  std::vector<std::uint8_t> bytes_;
};

/// Writes the image as a PNG. Throws FileError naming the file when it cannot be written.
void write_png(const Image& image, const std::filesystem::path& file);
/// The PNG file's bytes, for embedding (a data: URI in an HTML report).
std::string encode_png(const Image& image);
/// Reads a PNG file (any PNG Cairo reads; alpha is composited onto white). Throws FileError
/// naming the file when it is missing or not a PNG.
Image read_png(const std::filesystem::path& file);

}  // namespace riskplan::plot
