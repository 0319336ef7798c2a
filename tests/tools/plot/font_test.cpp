#include "riskplan/plot/font.hpp"

#include <gtest/gtest.h>

#include <set>

#include "riskplan/core/error.hpp"

namespace riskplan::plot {
namespace {

int lit(const std::array<std::uint8_t, 7>& rows) {
  int n = 0;
  for (auto r : rows)
    n += __builtin_popcount(r);
  return n;
}

TEST(Font, EveryPrintableGlyphButSpaceIsLitAndFitsFiveColumns) {
  EXPECT_EQ(lit(glyph(' ')), 0);
  for (int c = 33; c <= 126; ++c) {
    EXPECT_GT(lit(glyph(static_cast<char>(c))), 0) << static_cast<char>(c);
    for (auto r : glyph(static_cast<char>(c)))
      EXPECT_EQ(r & ~0x1F, 0) << static_cast<char>(c);
  }
}

TEST(Font, GlyphsAreDistinct) {
  std::set<std::array<std::uint8_t, 7>> seen;
  for (int c = 32; c <= 126; ++c)
    EXPECT_TRUE(seen.insert(glyph(static_cast<char>(c))).second) << static_cast<char>(c);
}

TEST(Font, CharactersOutsideAsciiShowAsQuestionMark) {
  EXPECT_EQ(glyph('\n'), glyph('?'));
  EXPECT_EQ(glyph(static_cast<char>(0xC3)), glyph('?'));  // first byte of UTF-8 "é"
}

TEST(Font, TextStaysInsideItsBox) {
  Image image(100, 40);
  const std::string text = "N 1e-6";
  draw_text(image, 10, 5, text, {0, 0, 0}, 2);
  int inside = 0;
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x) {
      if (image.at(x, y) == Rgb{255, 255, 255})
        continue;
      const bool in_box =
          x >= 10 && x < 10 + text_width(text, 2) && y >= 5 && y < 5 + text_height(2);
      EXPECT_TRUE(in_box) << x << "," << y;
      ++inside;
    }
  int expected = 0;  // every lit glyph pixel becomes a 2 x 2 block
  for (char c : text)
    expected += 4 * lit(glyph(c));
  EXPECT_EQ(inside, expected);
}

TEST(Font, UpwardTextIsTheQuarterTurnOfTheNormalText) {
  const std::string text = "Risk";
  Image flat(text_width(text, 1), text_height(1));
  draw_text(flat, 0, 0, text, {0, 0, 0}, 1);
  Image up(text_height(1), text_width(text, 1));
  draw_text_up(up, 0, 0, text, {0, 0, 0}, 1);
  // Anticlockwise: flat (u, v) lands on up (v, W - 1 - u).
  for (int v = 0; v < flat.height(); ++v)
    for (int u = 0; u < flat.width(); ++u)
      EXPECT_EQ(flat.at(u, v), up.at(v, flat.width() - 1 - u)) << u << "," << v;
}

TEST(Font, ScaleBelowOneIsRefused) {
  Image image(10, 10);
  EXPECT_THROW(draw_text(image, 0, 0, "a", {}, 0), InputError);
}

}  // namespace
}  // namespace riskplan::plot
