#include "riskplan/core/format.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace riskplan {
namespace {

TEST(FormatExact, WholeNumbersInPlainDigits) {
  EXPECT_EQ(format_exact(1000000.0), "1000000");
  EXPECT_EQ(format_exact(-25.0), "-25");
}

TEST(FormatExact, ReadsBackAsTheSameDouble) {
  for (double v : {0.1, 1.0 / 3.0, 6.02214076e23, -1e-300, 55.554545030296}) {
    EXPECT_EQ(std::stod(format_exact(v)), v) << format_exact(v);
  }
}

TEST(FormatExact, NonFiniteValuesAreNamed) {
  EXPECT_EQ(format_exact(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(format_exact(std::nan("")), "nan");
}

}  // namespace
}  // namespace riskplan

namespace riskplan {
namespace {

TEST(EscapeMarkup, ReplacesTheFourMarkupCharactersAndKeepsTheRest) {
  EXPECT_EQ(escape_markup(R"(a<b & "c">d)"), "a&lt;b &amp; &quot;c&quot;&gt;d");
  EXPECT_EQ(escape_markup("no-fly 1 \xc2\xb0"), "no-fly 1 \xc2\xb0");  // UTF-8 passes through
  EXPECT_EQ(escape_markup(""), "");
}

}  // namespace
}  // namespace riskplan

namespace riskplan {
namespace {

TEST(ParseFiniteNumber, TakesWholeFiniteNumbersOnly) {
  EXPECT_EQ(parse_finite_number("1e-6"), 1e-6);
  EXPECT_EQ(parse_finite_number("-0.5"), -0.5);
  for (const char* bad : {"", "1e-6x", "5 m", "nan", "inf", "-inf", "1e999", "x", "0x"})
    EXPECT_FALSE(parse_finite_number(bad).has_value()) << bad;
}

}  // namespace
}  // namespace riskplan

namespace riskplan {
namespace {

TEST(FormatRounded, RoundsToTheGivenPlacesWithoutTrailingZeros) {
  EXPECT_EQ(format_rounded(61.801056564607656, 1), "61.8");
  EXPECT_EQ(format_rounded(89.46, 1), "89.5");
  EXPECT_EQ(format_rounded(90.0, 1), "90");     // not "90.0"
  EXPECT_EQ(format_rounded(100.04, 1), "100");  // the zeros of the whole part stay
  EXPECT_EQ(format_rounded(0.25, 2), "0.25");
  EXPECT_EQ(format_rounded(-2.46, 1), "-2.5");
  EXPECT_EQ(format_rounded(-0.04, 1), "0");  // never "-0"
}

TEST(FormatRounded, NonFiniteValuesAndBadPlacesAreNamed) {
  EXPECT_EQ(format_rounded(std::numeric_limits<double>::infinity(), 1), "inf");
  EXPECT_EQ(format_rounded(std::nan(""), 1), "nan");
  EXPECT_THROW(format_rounded(1.0, -1), std::invalid_argument);
  EXPECT_THROW(format_rounded(1.0, 16), std::invalid_argument);
}

}  // namespace
}  // namespace riskplan
