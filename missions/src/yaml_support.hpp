#pragma once
// Internal to the missions module: reading YAML nodes with messages that say where the value is
// ("<file>:<line>:<column>: "), which key it is (a dotted path such as "wind.speed_mps"), the bad
// value and what is allowed; and writing numbers so that reading them back gives the same double.

#include <cstdint>
#include <initializer_list>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "riskplan/core/physical_ranges.hpp"

namespace riskplan::missions_detail {

/// Parses YAML text. Throws FileError "<file>:<line>:<column>: YAML syntax error: ..." for text
/// that is not YAML, and for an empty document.
YAML::Node parse_yaml_text(const std::string& text, const std::string& display_name);

/// A YAML node with its key path and the name of the file it came from. Cheap to copy.
class YamlValue {
 public:
  /// The document root of `display_name`.
  YamlValue(YAML::Node node, const std::string& display_name);

  const YAML::Node& node() const { return node_; }
  /// Dotted key path, e.g. "trajectories[1].primitives[0].duration_s"; empty for the root.
  const std::string& path() const { return path_; }
  const std::string& file() const { return *file_; }

  /// "<file>:<line>:<column>: " of this node, 1-based.
  std::string where() const;
  /// Throws InputError "<where><path>: <message>".
  [[noreturn]] void fail(const std::string& message) const;
  /// Throws FileError "<where><path>: <message>".
  [[noreturn]] void fail_file(const std::string& message) const;

  bool is_map() const { return node_.IsMap(); }
  bool is_sequence() const { return node_.IsSequence(); }
  bool is_scalar() const { return node_.IsScalar(); }

  /// Requires a mapping whose keys are scalars from `allowed`, each at most once. An unknown key
  /// is refused with the closest allowed key suggested and the full list.
  void expect_map(std::initializer_list<std::string_view> allowed) const;
  /// True when this mapping has `key`.
  bool has(std::string_view key) const;
  /// The value of a required key; a missing key is refused naming its path.
  YamlValue at(std::string_view key) const;
  /// The value of an optional key.
  std::optional<YamlValue> find(std::string_view key) const;
  /// The elements of a sequence (paths "<path>[i]"); refused when this is not a sequence or,
  /// with `non_empty`, when it has no elements.
  std::vector<YamlValue> items(bool non_empty) const;

  /// A finite number. Refuses non-numbers, NaN/inf (".nan", ".inf") and quoted scalars ("25"
  /// is text in YAML, and a number written as text is most likely a mistake) naming the value.
  double number() const;
  /// A finite number >= 0.
  double non_negative() const;
  /// A finite number > 0.
  double positive() const;
  /// A finite number in [lo, hi].
  double number_in(double lo, double hi) const;
  /// A number in a documented physical range; refused naming the key, the range and its unit.
  double in(const PhysicalRange& range) const;
  /// Optional key in a range, or `fallback` when absent.
  double in_or(std::string_view key, const PhysicalRange& range, double fallback) const;
  /// A scalar read as text. Refuses mappings, sequences and null.
  std::string text() const;
  /// A non-negative integer written in decimal digits, at most 2^64 - 1.
  std::uint64_t unsigned_integer() const;

  /// Shorthands for a required key: at(key).number() etc.
  double number(std::string_view key) const { return at(key).number(); }
  double non_negative(std::string_view key) const { return at(key).non_negative(); }
  double positive(std::string_view key) const { return at(key).positive(); }
  std::string text(std::string_view key) const { return at(key).text(); }
  /// Optional keys with a default.
  double non_negative_or(std::string_view key, double fallback) const;
  double positive_or(std::string_view key, double fallback) const;

 private:
  YamlValue(YAML::Node node, std::string path, std::shared_ptr<const std::string> file,
            YAML::Mark fallback_mark);
  std::string child_path(std::string_view key) const;
  std::string described() const;
  void refuse_quoted(const std::string& expected) const;

  YAML::Node node_;
  std::string path_;
  std::shared_ptr<const std::string> file_;
  YAML::Mark mark_;  // this node's position, or the nearest ancestor's when it has none
};

/// Levenshtein distance between two short strings (for "did you mean" suggestions).
std::size_t edit_distance(std::string_view a, std::string_view b);

/// The candidate closest to `word` when it is close enough to be a likely typo.
std::optional<std::string> closest_match(std::string_view word,
                                         const std::vector<std::string>& candidates);

/// "a, b, c".
std::string join(const std::vector<std::string>& words, std::string_view separator = ", ");

/// The shortest decimal text that reads back as exactly `value` (std::to_chars).
std::string format_double(double value);

/// A value in degrees that converts back to exactly `radians` with deg_to_rad when such a value
/// exists within a few ulps of rad_to_deg(radians) (always so for angles read from a file), so
/// that saving and loading a mission keeps angles bit for bit; otherwise rad_to_deg(radians).
double degrees_for_radians(double radians);

/// Writes `key: value` with value formatted by format_double.
void emit_number(YAML::Emitter& out, std::string_view key, double value);

}  // namespace riskplan::missions_detail
