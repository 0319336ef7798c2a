#pragma once
// The one CSV writer of riskplan (RFC 4180 fields): every CSV a tool writes is built here, so a
// name holding a comma, a quote or a line break never shifts the columns.

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace riskplan {

/// A text as one RFC 4180 field: unchanged unless it holds a comma, a double quote, CR or LF;
/// then enclosed in double quotes with every double quote doubled.
std::string csv_field(std::string_view text);

/// Builds a CSV text row by row: a header, then rows of exactly as many fields. Lines end in LF
/// (RFC 4180 writes CRLF; LF is what every reader here and common tools expect, and a quoted
/// field may still hold CR or LF).
class CsvWriter {
 public:
  /// Starts the text with the header row (column names are quoted like any field).
  explicit CsvWriter(const std::vector<std::string>& header);

  /// Appends a text field to the current row.
  CsvWriter& text(std::string_view value);
  /// Appends a number: the shortest text that reads back as the same double (format_exact);
  /// an empty field for NaN or infinities (CSV has no agreed spelling for them).
  CsvWriter& number(double value);
  /// Appends a whole number.
  CsvWriter& integer(long long value);
  /// Appends "true" or "false".
  CsvWriter& boolean(bool value);
  /// Ends the current row. Throws std::logic_error when it does not have as many fields as the
  /// header (a programming error, not bad input).
  void end_row();

  /// Number of columns (the header's).
  std::size_t columns() const { return columns_; }
  /// The CSV text so far (complete rows only once end_row was called).
  const std::string& str() const { return text_; }

 private:
  void append(std::string_view field);
  std::string text_;
  std::size_t columns_ = 0;
  std::size_t in_row_ = 0;
};

}  // namespace riskplan
