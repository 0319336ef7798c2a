#pragma once
// Names of enumerators for options and messages, from one table per enum, so that to_string()
// and parse_*() cannot drift apart and every refusal lists the accepted names.

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "riskplan/core/error.hpp"

namespace riskplan {

/// One row of an enum's name table. A value may appear more than once: its first row is its
/// name, later rows are aliases that parse_enum also accepts.
template <typename E>
struct EnumName {
  E value;
  std::string_view name;
};

/// The name of `value` in `names`, or "unknown" when it has no row.
template <typename E, std::size_t N>
constexpr std::string_view enum_name(E value, const EnumName<E> (&names)[N]) {
  for (const auto& row : names) {
    if (row.value == value)
      return row.name;
  }
  return "unknown";
}

/// The value named `text` in `names`. Throws InputError "unknown <what> '<text>' (expected a, b
/// or c)" listing the names (not the aliases) when there is no such row.
template <typename E, std::size_t N>
E parse_enum(std::string_view text, const EnumName<E> (&names)[N], std::string_view what) {
  for (const auto& row : names) {
    if (row.name == text)
      return row.value;
  }
  std::vector<std::string_view> listed;
  for (const auto& row : names) {
    if (enum_name(row.value, names) == row.name)
      listed.push_back(row.name);  // skip aliases
  }
  std::string expected;
  for (std::size_t i = 0; i < listed.size(); ++i) {
    if (i > 0)
      expected += i + 1 == listed.size() ? " or " : ", ";
    expected += listed[i];
  }
  throw InputError("unknown " + std::string(what) + " '" + std::string(text) + "' (expected " +
                   expected + ")");
}

}  // namespace riskplan
