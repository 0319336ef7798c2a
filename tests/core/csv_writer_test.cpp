#include "riskplan/core/csv_writer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace riskplan {
namespace {

// A minimal RFC 4180 reader written here, independent of the writer: fields of one record.
std::vector<std::vector<std::string>> parse_rfc4180(const std::string& text) {
  std::vector<std::vector<std::string>> rows(1);
  std::string field;
  bool quoted = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        field += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      rows.back().push_back(field);
      field.clear();
    } else if (c == '\n') {
      rows.back().push_back(field);
      field.clear();
      rows.emplace_back();
    } else {
      field += c;
    }
  }
  rows.pop_back();  // after the last LF
  return rows;
}

TEST(CsvWriter, PlainFieldsAreUnchangedAndSpecialOnesQuoted) {
  EXPECT_EQ(csv_field("Talon"), "Talon");
  EXPECT_EQ(csv_field("a,b"), "\"a,b\"");
  EXPECT_EQ(csv_field("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(csv_field("two\nlines"), "\"two\nlines\"");
  EXPECT_EQ(csv_field("cr\rhere"), "\"cr\rhere\"");
  EXPECT_EQ(csv_field(""), "");
}

TEST(CsvWriter, HostileNamesReadBackAsTheyWereWritten) {
  const std::vector<std::string> names = {"A,B",      "\"quoted\"", "line\nbreak",
                                          "cr\r\nlf", ",",          "\""};
  CsvWriter csv({"name", "value"});
  for (std::size_t i = 0; i < names.size(); ++i)
    csv.text(names[i]).integer(static_cast<long long>(i)).end_row();
  const auto rows = parse_rfc4180(csv.str());
  ASSERT_EQ(rows.size(), names.size() + 1);
  EXPECT_EQ(rows[0], (std::vector<std::string>{"name", "value"}));
  for (std::size_t i = 0; i < names.size(); ++i) {
    ASSERT_EQ(rows[i + 1].size(), 2u) << names[i];
    EXPECT_EQ(rows[i + 1][0], names[i]);
    EXPECT_EQ(rows[i + 1][1], std::to_string(i));
  }
}

TEST(CsvWriter, NumbersRoundTripAndNonFiniteValuesAreEmpty) {
  CsvWriter csv({"x", "y", "z", "ok"});
  csv.number(0.1 + 0.2).number(NAN).number(1e300).boolean(true).end_row();
  const auto rows = parse_rfc4180(csv.str());
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(std::stod(rows[1][0]), 0.1 + 0.2);  // exact: the shortest round-trip text
  EXPECT_EQ(rows[1][1], "");
  EXPECT_EQ(std::stod(rows[1][2]), 1e300);
  EXPECT_EQ(rows[1][3], "true");
}

TEST(CsvWriter, ARowOfTheWrongWidthIsAProgrammingError) {
  CsvWriter csv({"a", "b"});
  csv.text("only one");
  EXPECT_THROW(csv.end_row(), std::logic_error);
}

}  // namespace
}  // namespace riskplan
