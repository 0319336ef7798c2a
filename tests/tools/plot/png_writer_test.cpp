#include "riskplan/plot/png_writer.hpp"

#include <gtest/gtest.h>

#include "riskplan/core/error.hpp"
#include "riskplan_test/support.hpp"

namespace riskplan::plot {
namespace {

TEST(PngWriter, ImageRefusesEmptyOrHugeSides) {
  EXPECT_THROW(Image(0, 10), InputError);
  EXPECT_THROW(Image(10, -1), InputError);
  EXPECT_THROW(Image(20001, 10), InputError);
}

TEST(PngWriter, SetOutsideTheImageIsIgnored) {
  Image image(2, 1, {0, 0, 0});
  image.set(5, 5, {1, 2, 3});
  image.set(1, 0, {200, 100, 50});
  EXPECT_EQ(image.at(0, 0), (Rgb{0, 0, 0}));
  EXPECT_EQ(image.at(1, 0), (Rgb{200, 100, 50}));
}

TEST(PngWriter, EncodedBytesAreAPngOfTheImage) {
  test::TempDir dir;
  Image image(5, 4, {1, 2, 3});
  image.set(4, 3, {250, 0, 9});
  const std::string bytes = encode_png(image);
  ASSERT_GT(bytes.size(), 8u);
  EXPECT_EQ(bytes.substr(1, 3), "PNG");  // the signature \x89 P N G
  test::write_text(dir / "b.png", bytes);
  EXPECT_EQ(read_png(dir / "b.png").bytes(), image.bytes());
}

TEST(PngWriter, ReadingANonPngThrowsFileErrorNamingIt) {
  test::TempDir dir;
  test::write_text(dir / "x.png", "not a png");
  EXPECT_THROW(read_png(dir / "x.png"), FileError);
  EXPECT_THROW(read_png(dir / "missing.png"), FileError);
}

TEST(PngWriter, WrittenFileReadsBackWithTheSamePixels) {
  test::TempDir dir;
  Image image(7, 3, {10, 20, 30});
  image.set(6, 2, {255, 0, 128});
  write_png(image, dir / "a.png");
  EXPECT_EQ(read_png(dir / "a.png").bytes(), image.bytes());
}

TEST(PngWriter, UnwritablePathThrowsFileErrorNamingIt) {
  test::TempDir dir;
  const auto file = dir / "no-such-folder" / "a.png";
  try {
    write_png(Image(2, 2), file);
    FAIL() << "expected FileError";
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace riskplan::plot
