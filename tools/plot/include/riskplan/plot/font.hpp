#pragma once
// A built-in 5x7 bitmap font for the printable ASCII characters (32-126), so figures need no font
// files. Each glyph sits in a 6 x 8 cell (one column and one row of spacing), scaled by an integer.

#include <array>
#include <cstdint>
#include <string_view>

#include "riskplan/plot/png_writer.hpp"

namespace riskplan::plot {

/// Rows of a glyph, top first; bit 4 is the leftmost of the five columns. Characters outside
/// 32-126 (including every byte of a UTF-8 multi-byte sequence) get the glyph of '?', so an
/// unsupported character shows as '?' rather than vanishing.
const std::array<std::uint8_t, 7>& glyph(char c);

/// Width of `text` drawn at `scale` (>= 1) [pixels]: 6 * scale per character, the last one's
/// spacing column included.
int text_width(std::string_view text, int scale = 2);
/// Height of one line of text at `scale` [pixels]: 8 * scale.
int text_height(int scale = 2);

/// Draws `text` with its top-left corner at (x, y); pixels outside the image are clipped.
/// Throws InputError for scale < 1.
void draw_text(Image& image, int x, int y, std::string_view text, Rgb colour, int scale = 2);
/// Draws `text` turned a quarter turn anticlockwise (reading upwards, as a y-axis label), with
/// its bounding box's top-left corner at (x, y); the box is text_height wide and text_width tall.
void draw_text_up(Image& image, int x, int y, std::string_view text, Rgb colour, int scale = 2);

}  // namespace riskplan::plot
