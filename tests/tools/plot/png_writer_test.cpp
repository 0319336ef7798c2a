#include "riskplan/plot/png_writer.hpp"

#include <gtest/gtest.h>

#include "png_test_support.hpp"
#include "riskplan/core/error.hpp"
#include "riskplan_test/support.hpp"

namespace riskplan::plot {
namespace {

TEST(PngWriter, ImageRefusesEmptyOrHugeSides) {
  EXPECT_THROW(Image(0, 10), InputError);
  EXPECT_THROW(Image(10, -1), InputError);
  EXPECT_THROW(Image(20001, 10), InputError);
}

TEST(PngWriter, BlendMixesByOpacity) {
  Image image(2, 1, {0, 0, 0});
  image.blend(0, 0, {200, 100, 50}, 0.5);
  EXPECT_EQ(image.at(0, 0), (Rgb{100, 50, 25}));
  image.blend(5, 5, {1, 2, 3}, 1.0);  // outside: ignored, no crash
  EXPECT_EQ(image.at(1, 0), (Rgb{0, 0, 0}));
}

TEST(PngWriter, WrittenFileReadsBackWithTheSamePixels) {
  test::TempDir dir;
  Image image(7, 3, {10, 20, 30});
  image.set(6, 2, {255, 0, 128});
  write_png(image, dir / "a.png");
  const auto back = test::read_png(dir / "a.png");
  ASSERT_TRUE(back);
  EXPECT_EQ(back->bytes(), image.bytes());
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
