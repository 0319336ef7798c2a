#include "riskplan/core/enum_names.hpp"

#include <gtest/gtest.h>

namespace riskplan {
namespace {

enum class Colour { red, green, blue };
constexpr EnumName<Colour> kColourNames[] = {
    {Colour::red, "red"}, {Colour::green, "green"}, {Colour::blue, "blue"}, {Colour::red, "rot"}};

TEST(EnumNames, NameIsTheFirstRowAndAliasesParse) {
  EXPECT_EQ(enum_name(Colour::red, kColourNames), "red");
  EXPECT_EQ(parse_enum("rot", kColourNames, "colour"), Colour::red);
  EXPECT_EQ(parse_enum("blue", kColourNames, "colour"), Colour::blue);
}

TEST(EnumNames, UnknownTextListsTheNamesButNotTheAliases) {
  try {
    parse_enum("mauve", kColourNames, "colour");
    FAIL() << "mauve accepted";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "unknown colour 'mauve' (expected red, green or blue)");
  }
}

}  // namespace
}  // namespace riskplan
