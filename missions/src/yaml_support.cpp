#include "yaml_support.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <limits>
#include <set>
#include <utility>

#include "riskplan/core/error.hpp"
#include "riskplan/core/types.hpp"

namespace riskplan::missions_detail {
namespace {

std::string mark_prefix(const std::string& file, const YAML::Mark& mark) {
  if (mark.line < 0)
    return file + ": ";
  return file + ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1) + ": ";
}

// YAML 1.2 core-schema spellings of NaN and infinity; everything else goes to std::from_chars,
// which also reads "nan" and "inf" so that those are refused as non-finite rather than as text.
std::optional<double> parse_double(std::string_view text) {
  static constexpr std::array<std::string_view, 3> kNan = {".nan", ".NaN", ".NAN"};
  static constexpr std::array<std::string_view, 3> kInf = {".inf", ".Inf", ".INF"};
  if (std::find(kNan.begin(), kNan.end(), text) != kNan.end()) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  bool negative = false;
  std::string_view body = text;
  if (!body.empty() && (body.front() == '+' || body.front() == '-')) {
    negative = body.front() == '-';
    body.remove_prefix(1);
  }
  if (std::find(kInf.begin(), kInf.end(), body) != kInf.end()) {
    return negative ? -std::numeric_limits<double>::infinity()
                    : std::numeric_limits<double>::infinity();
  }
  if (body.empty() || body.front() == '+' || body.front() == '-')
    return std::nullopt;
  double value = 0.0;
  const auto result = std::from_chars(body.data(), body.data() + body.size(), value);
  if (result.ec != std::errc() || result.ptr != body.data() + body.size())
    return std::nullopt;
  return negative ? -value : value;
}

std::string lower(std::string_view text) {
  std::string out(text);
  for (char& c : out)
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

}  // namespace

YAML::Node parse_yaml_text(const std::string& text, const std::string& display_name) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw FileError(mark_prefix(display_name, e.mark) + "YAML syntax error: " + e.msg);
  }
  if (!root.IsDefined() || root.IsNull()) {
    throw FileError(display_name + ":1:1: the document is empty");
  }
  return root;
}

YamlValue::YamlValue(YAML::Node node, const std::string& display_name)
    : YamlValue(std::move(node), "", std::make_shared<const std::string>(display_name),
                YAML::Mark()) {}

YamlValue::YamlValue(YAML::Node node, std::string path, std::shared_ptr<const std::string> file,
                     YAML::Mark fallback_mark)
    : node_(std::move(node)), path_(std::move(path)), file_(std::move(file)), mark_(fallback_mark) {
  const YAML::Mark own = node_.Mark();
  if (own.line >= 0)
    mark_ = own;
}

std::string YamlValue::where() const {
  return mark_prefix(*file_, mark_);
}

void YamlValue::fail(const std::string& message) const {
  throw InputError(where() + (path_.empty() ? "" : path_ + ": ") + message);
}

void YamlValue::fail_file(const std::string& message) const {
  throw FileError(where() + (path_.empty() ? "" : path_ + ": ") + message);
}

std::string YamlValue::child_path(std::string_view key) const {
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

std::string YamlValue::described() const {
  if (node_.IsMap())
    return "a mapping";
  if (node_.IsSequence())
    return "a list";
  if (node_.IsScalar())
    return "'" + node_.Scalar() + "'";
  return "nothing (null)";
}

void YamlValue::expect_map(std::initializer_list<std::string_view> allowed) const {
  std::vector<std::string> names(allowed.begin(), allowed.end());
  if (!node_.IsMap())
    fail("expected a mapping with keys " + join(names) + ", got " + described());
  std::set<std::string> seen;
  for (const auto& pair : node_) {
    const YamlValue key(pair.first, path_, file_, mark_);
    if (!pair.first.IsScalar())
      key.fail("keys must be plain names, got " + key.described());
    const std::string& name = pair.first.Scalar();
    if (std::find(names.begin(), names.end(), name) == names.end()) {
      std::string message = "unknown key '" + child_path(name) + "'";
      if (auto guess = closest_match(name, names))
        message += " (did you mean '" + *guess + "'?)";
      throw InputError(key.where() + message + "; allowed keys here: " + join(names));
    }
    if (!seen.insert(name).second) {
      throw InputError(key.where() + "duplicate key '" + child_path(name) + "'");
    }
  }
}

bool YamlValue::has(std::string_view key) const {
  return find(key).has_value();
}

std::optional<YamlValue> YamlValue::find(std::string_view key) const {
  if (!node_.IsMap())
    return std::nullopt;
  for (const auto& pair : node_) {
    if (pair.first.IsScalar() && pair.first.Scalar() == key) {
      YAML::Mark key_mark = pair.first.Mark();
      if (key_mark.line < 0)
        key_mark = mark_;
      return YamlValue(pair.second, child_path(key), file_, key_mark);
    }
  }
  return std::nullopt;
}

YamlValue YamlValue::at(std::string_view key) const {
  if (!node_.IsMap())
    fail("expected a mapping, got " + described());
  if (auto value = find(key))
    return *value;
  throw InputError(where() + "missing required key '" + child_path(key) + "'");
}

std::vector<YamlValue> YamlValue::items(bool non_empty) const {
  if (!node_.IsSequence())
    fail("expected a list, got " + described());
  if (non_empty && node_.size() == 0)
    fail("the list is empty; at least one entry is needed");
  std::vector<YamlValue> out;
  out.reserve(node_.size());
  for (std::size_t i = 0; i < node_.size(); ++i) {
    out.push_back(YamlValue(node_[i], path_ + "[" + std::to_string(i) + "]", file_, mark_));
  }
  return out;
}

double YamlValue::number() const {
  if (!node_.IsScalar())
    fail("expected a number, got " + described());
  refuse_quoted("a number");
  const auto value = parse_double(node_.Scalar());
  if (!value)
    fail("expected a number, got " + described());
  if (!std::isfinite(*value))
    fail("must be a finite number, got " + described());
  return *value;
}

double YamlValue::non_negative() const {
  const double value = number();
  if (value < 0.0)
    fail("must be >= 0, got " + described());
  return value;
}

double YamlValue::positive() const {
  const double value = number();
  if (value <= 0.0)
    fail("must be > 0, got " + described());
  return value;
}

double YamlValue::number_in(double lo, double hi) const {
  const double value = number();
  if (value < lo || value > hi) {
    fail("must be in [" + format_double(lo) + ", " + format_double(hi) + "], got " + described());
  }
  return value;
}

double YamlValue::in(const PhysicalRange& range) const {
  const double value = number();
  if (!range.contains(value))
    fail("must be in " + range.describe() + ", got " + described());
  return value;
}

double YamlValue::in_or(std::string_view key, const PhysicalRange& range, double fallback) const {
  const auto value = find(key);
  return value ? value->in(range) : fallback;
}

// yaml-cpp tags a quoted scalar "!" and a plain one "?": only plain scalars are numbers.
void YamlValue::refuse_quoted(const std::string& expected) const {
  if (node_.Tag() == "!")
    fail("expected " + expected + ", got the quoted text " + described() + "; remove the quotes");
}

std::string YamlValue::text() const {
  if (!node_.IsScalar())
    fail("expected text, got " + described());
  return node_.Scalar();
}

std::uint64_t YamlValue::unsigned_integer() const {
  if (!node_.IsScalar())
    fail("expected a whole number >= 0, got " + described());
  refuse_quoted("a whole number");
  const std::string& s = node_.Scalar();
  std::uint64_t value = 0;
  const auto result = std::from_chars(s.data(), s.data() + s.size(), value);
  if (s.empty() || !std::isdigit(static_cast<unsigned char>(s.front())) ||
      result.ec != std::errc() || result.ptr != s.data() + s.size()) {
    fail("expected a whole number in [0, 18446744073709551615], got " + described());
  }
  return value;
}

double YamlValue::non_negative_or(std::string_view key, double fallback) const {
  const auto value = find(key);
  return value ? value->non_negative() : fallback;
}

double YamlValue::positive_or(std::string_view key, double fallback) const {
  const auto value = find(key);
  return value ? value->positive() : fallback;
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j)
    row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      const std::size_t substitution = diagonal + (a[i - 1] == b[j - 1] ? 0 : 1);
      row[j] = std::min({above + 1, row[j - 1] + 1, substitution});
      diagonal = above;
    }
  }
  return row[b.size()];
}

std::optional<std::string> closest_match(std::string_view word,
                                         const std::vector<std::string>& candidates) {
  const std::string needle = lower(word);
  std::optional<std::string> best;
  std::size_t best_distance = std::numeric_limits<std::size_t>::max();
  for (const auto& candidate : candidates) {
    const std::size_t d = edit_distance(needle, lower(candidate));
    if (d < best_distance) {
      best_distance = d;
      best = candidate;
    }
  }
  // A third of the word (at least 2 edits) separates typos from different words.
  const std::size_t limit = std::max<std::size_t>(2, needle.size() / 3);
  if (!best || best_distance > limit || best_distance >= needle.size())
    return std::nullopt;
  return best;
}

std::string join(const std::vector<std::string>& words, std::string_view separator) {
  std::string out;
  for (std::size_t i = 0; i < words.size(); ++i) {
    if (i > 0)
      out += separator;
    out += words[i];
  }
  return out;
}

std::string format_double(double value) {
  std::array<char, 64> buffer{};
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  return std::string(buffer.data(), result.ptr);
}

double degrees_for_radians(double radians) {
  const double direct = rad_to_deg(radians);
  if (!std::isfinite(direct))
    return direct;
  // Reading "d" gives deg_to_rad(d); the candidates near rad_to_deg(radians) that give back
  // exactly `radians` are equally right, and the shortest text is the one a person wrote.
  constexpr int kUlps = 8;
  std::optional<double> best;
  std::size_t best_length = std::numeric_limits<std::size_t>::max();
  double down = direct;
  double up = direct;
  for (int step = 0; step <= kUlps; ++step) {
    for (double candidate : {down, up}) {
      if (deg_to_rad(candidate) != radians)
        continue;
      const std::size_t length = format_double(candidate).size();
      if (length < best_length) {
        best_length = length;
        best = candidate;
      }
    }
    down = std::nextafter(down, -std::numeric_limits<double>::infinity());
    up = std::nextafter(up, std::numeric_limits<double>::infinity());
  }
  return best.value_or(direct);
}

void emit_number(YAML::Emitter& out, std::string_view key, double value) {
  out << YAML::Key << std::string(key) << YAML::Value << format_double(value);
}

}  // namespace riskplan::missions_detail
