#include "yaml_support.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "riskplan/core/error.hpp"
#include "riskplan/core/random.hpp"
#include "riskplan/core/types.hpp"

namespace riskplan::missions_detail {
namespace {

using ::testing::HasSubstr;

YamlValue doc(const std::string& text) {
  return YamlValue(parse_yaml_text(text, "t.yaml"), "t.yaml");
}

// The message of the InputError/FileError `action` throws.
template <typename Action>
std::string message_of(Action&& action) {
  try {
    action();
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "no riskplan::Error was thrown";
  return "";
}

TEST(YamlSupport, MessagesStartWithFileLineAndColumnOneBased) {
  const YamlValue root = doc("a: 1\nwind:\n  speed_mps: fast\n");
  const std::string message = message_of([&] { root.at("wind").number("speed_mps"); });
  EXPECT_EQ(message.rfind("t.yaml:3:14: wind.speed_mps: ", 0), 0u) << message;
  EXPECT_THAT(message, HasSubstr("'fast'"));
}

TEST(YamlSupport, SyntaxErrorIsFileErrorWithPosition) {
  try {
    parse_yaml_text("a: 1\nb: [1, 2\n", "bad.yaml");
    FAIL() << "no error";
  } catch (const FileError& e) {
    EXPECT_THAT(std::string(e.what()), HasSubstr("bad.yaml:"));
    EXPECT_THAT(std::string(e.what()), HasSubstr("YAML syntax error"));
  }
}

TEST(YamlSupport, EmptyDocumentIsRefused) {
  EXPECT_THROW(parse_yaml_text("", "e.yaml"), FileError);
  EXPECT_THROW(parse_yaml_text("# only a comment\n", "e.yaml"), FileError);
}

TEST(YamlSupport, UnknownKeySuggestsClosestAndListsAllowed) {
  const YamlValue root = doc("wind:\n  from_deg: 1\n  speed_ms: 2\n");
  const std::string message = message_of([&] {
    root.at("wind").expect_map({"from_deg", "speed_mps"});
  });
  EXPECT_EQ(message.rfind("t.yaml:3:3: ", 0), 0u) << message;
  EXPECT_THAT(message, HasSubstr("unknown key 'wind.speed_ms'"));
  EXPECT_THAT(message, HasSubstr("did you mean 'speed_mps'"));
  EXPECT_THAT(message, HasSubstr("from_deg, speed_mps"));
}

TEST(YamlSupport, DuplicateKeyIsRefused) {
  const YamlValue root = doc("a: 1\na: 2\n");
  const std::string message = message_of([&] { root.expect_map({"a"}); });
  EXPECT_THAT(message, HasSubstr("t.yaml:2:1: duplicate key 'a'"));
}

TEST(YamlSupport, MissingKeyNamesItsPath) {
  const YamlValue root = doc("wind: {from_deg: 3}\n");
  const std::string message = message_of([&] { root.at("wind").at("speed_mps"); });
  EXPECT_THAT(message, HasSubstr("t.yaml:1:7: missing required key 'wind.speed_mps'"));
}

TEST(YamlSupport, ReadsNumbersInYamlSpellings) {
  const YamlValue root = doc("a: 1e-4\nb: +5\nc: .5\nd: -2.25\ne: 7\n");
  EXPECT_EQ(root.number("a"), 1e-4);
  EXPECT_EQ(root.number("b"), 5.0);
  EXPECT_EQ(root.number("c"), 0.5);
  EXPECT_EQ(root.number("d"), -2.25);
  EXPECT_EQ(root.number("e"), 7.0);
}

TEST(YamlSupport, RefusesNonFiniteAndNonNumbers) {
  for (const char* bad : {".nan", ".NaN", ".inf", "-.inf", "+.INF", "nan", "inf"}) {
    const YamlValue root = doc(std::string("x: ") + bad + "\n");
    EXPECT_THAT(message_of([&] { root.number("x"); }), HasSubstr("must be a finite number")) << bad;
  }
  for (const char* bad : {"5 m", "true", "0x10", "[1]", "{a: 1}", "~", "--1", "1,5"}) {
    const YamlValue root = doc(std::string("x: ") + bad + "\n");
    EXPECT_THAT(message_of([&] { root.number("x"); }), HasSubstr("expected a number")) << bad;
  }
}

TEST(YamlSupport, RangeChecksNameTheBound) {
  const YamlValue root = doc("neg: -1\nzero: 0\nbig: 400\n");
  EXPECT_THAT(message_of([&] { root.non_negative("neg"); }), HasSubstr("must be >= 0, got '-1'"));
  EXPECT_EQ(root.non_negative("zero"), 0.0);
  EXPECT_THAT(message_of([&] { root.positive("zero"); }), HasSubstr("must be > 0, got '0'"));
  EXPECT_THAT(message_of([&] { root.at("big").number_in(0, 360); }),
              HasSubstr("must be in [0, 360], got '400'"));
}

TEST(YamlSupport, UnsignedIntegersAreDigitsOnly) {
  EXPECT_EQ(doc("s: 18446744073709551615\n").at("s").unsigned_integer(), 18446744073709551615ull);
  for (const char* bad : {"-1", "1.5", "18446744073709551616", "+3", "1e3"}) {
    const YamlValue root = doc(std::string("s: ") + bad + "\n");
    EXPECT_THAT(message_of([&] { root.at("s").unsigned_integer(); }),
                HasSubstr("expected a whole number"))
        << bad;
  }
}

TEST(YamlSupport, ItemsNameTheirIndex) {
  const YamlValue root = doc("list:\n  - 1\n  - x\n");
  const auto items = root.at("list").items(true);
  ASSERT_EQ(items.size(), 2u);
  EXPECT_EQ(items[1].path(), "list[1]");
  EXPECT_THAT(message_of([&] { items[1].number(); }), HasSubstr("t.yaml:3:5: list[1]: "));
  EXPECT_THAT(message_of([&] { doc("list: []\n").at("list").items(true); }),
              HasSubstr("the list is empty"));
}

TEST(YamlSupport, EditDistanceAndClosestMatch) {
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);
  EXPECT_EQ(edit_distance("", "abc"), 3u);
  EXPECT_EQ(edit_distance("same", "same"), 0u);
  EXPECT_EQ(closest_match("talon", {"Talon", "Disco"}), std::optional<std::string>("Talon"));
  EXPECT_EQ(closest_match("speed_ms", {"from_deg", "speed_mps"}),
            std::optional<std::string>("speed_mps"));
  EXPECT_EQ(closest_match("banana", {"Talon", "Disco"}), std::nullopt);
}

TEST(YamlSupport, FormatDoubleReadsBackExactly) {
  Rng rng(11);
  for (int i = 0; i < 2000; ++i) {
    const double value = std::ldexp(rng.uniform(-1.0, 1.0), static_cast<int>(rng.uniform(-60, 60)));
    const YamlValue root = doc("x: " + format_double(value) + "\n");
    EXPECT_EQ(root.number("x"), value) << format_double(value);
  }
  EXPECT_EQ(format_double(20.0), "20");
  EXPECT_EQ(format_double(0.005), "0.005");
}

TEST(YamlSupport, DegreesForRadiansGivesBackTheSameRadians) {
  Rng rng(5);
  for (int i = 0; i < 2000; ++i) {
    // Degree values as a person writes them (a few decimals) and arbitrary doubles.
    const double written = std::round(rng.uniform(-360.0, 360.0) * 1000.0) / 1000.0;
    const double radians = deg_to_rad(written);
    EXPECT_EQ(deg_to_rad(degrees_for_radians(radians)), radians) << written;
    const double arbitrary = deg_to_rad(rng.uniform(-360.0, 360.0));
    EXPECT_EQ(deg_to_rad(degrees_for_radians(arbitrary)), arbitrary);
  }
  EXPECT_EQ(format_double(degrees_for_radians(deg_to_rad(90.0))), "90");
  EXPECT_EQ(format_double(degrees_for_radians(deg_to_rad(11.5))), "11.5");
}

TEST(YamlSupport, EmittedNumbersArePlainScalars) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  emit_number(out, "a", -5.0);
  emit_number(out, "b", 1e-5);
  emit_number(out, "c", 0.1);
  out << YAML::EndMap;
  EXPECT_EQ(std::string(out.c_str()), "a: -5\nb: 1e-05\nc: 0.1");
}

}  // namespace
}  // namespace riskplan::missions_detail
