#pragma once
// Number formatting for messages and text files.

#include <optional>
#include <string>

namespace riskplan {

/// Shortest text that reads back as the same double; whole numbers in plain digits ("1000000",
/// not "1e+06"); "nan" / "inf" / "-inf" for non-finite values. Used in every error message so
/// that the value a user sees is exactly the value that was refused.
std::string format_exact(double value);

/// `value` rounded to `decimals` places (0 to 15) without trailing zeros ("61.8", not
/// "61.801056564607656" or "61.80"; "90", not "90.0"; never "-0"), for names and labels a user
/// reads; format_exact where the value must read back. Non-finite values as in format_exact;
/// throws std::invalid_argument for decimals outside 0 to 15 (a programming error).
std::string format_rounded(double value, int decimals);

/// `text` with &, <, > and " replaced by their entities, for XML and HTML text and attribute
/// values (KML export, the HTML report).
std::string escape_markup(const std::string& text);

/// The finite number `text` spells in full (std::stod's syntax: "1e-6", "0.5"; nothing may follow
/// it), or std::nullopt for anything else: empty, trailing characters, "nan", "inf", out of range.
/// For option values that name their own error.
std::optional<double> parse_finite_number(const std::string& text);

}  // namespace riskplan
