#include "riskplan/core/format.hpp"

#include <charconv>
#include <cmath>
#include <stdexcept>

namespace riskplan {

std::string format_exact(double value) {
  char buffer[64];
  const bool whole = std::isfinite(value) && value == std::floor(value) && std::abs(value) < 1e15;
  const auto result =
      whole ? std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::fixed)
            : std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

std::string format_rounded(double value, int decimals) {
  if (decimals < 0 || decimals > 15)
    throw std::invalid_argument("format_rounded: decimals must be 0 to 15");
  if (!std::isfinite(value) || std::abs(value) >= 1e15)
    return format_exact(value);
  char buffer[64];
  const auto result =
      std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::fixed, decimals);
  std::string out(buffer, result.ptr);
  if (out.find('.') != std::string::npos) {
    out.erase(out.find_last_not_of('0') + 1);
    if (out.back() == '.')
      out.pop_back();
  }
  if (out.find_first_not_of("-0") == std::string::npos)
    return "0";  // -0.04 at one place is "-0.0": a user reads 0
  return out;
}

std::string escape_markup(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::optional<double> parse_finite_number(const std::string& text) {
  std::size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    return std::nullopt;
  }
  if (used == 0 || used != text.size() || !std::isfinite(v))
    return std::nullopt;
  return v;
}

}  // namespace riskplan
