#include "riskplan/core/csv_writer.hpp"

#include <cmath>
#include <stdexcept>

#include "riskplan/core/format.hpp"

namespace riskplan {

std::string csv_field(std::string_view text) {
  if (text.find_first_of(",\"\r\n") == std::string_view::npos)
    return std::string(text);
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"')
      out += '"';
    out += c;
  }
  out += '"';
  return out;
}

CsvWriter::CsvWriter(const std::vector<std::string>& header) : columns_(header.size()) {
  for (const std::string& name : header)
    text(name);
  end_row();
}

void CsvWriter::append(std::string_view field) {
  if (in_row_ > 0)
    text_ += ',';
  text_ += field;
  ++in_row_;
}

CsvWriter& CsvWriter::text(std::string_view value) {
  append(csv_field(value));
  return *this;
}

CsvWriter& CsvWriter::number(double value) {
  append(std::isfinite(value) ? format_exact(value) : std::string());
  return *this;
}

CsvWriter& CsvWriter::integer(long long value) {
  append(std::to_string(value));
  return *this;
}

CsvWriter& CsvWriter::boolean(bool value) {
  append(value ? "true" : "false");
  return *this;
}

void CsvWriter::end_row() {
  if (in_row_ != columns_) {
    throw std::logic_error("CSV row with " + std::to_string(in_row_) + " fields, the header has " +
                           std::to_string(columns_));
  }
  text_ += '\n';
  in_row_ = 0;
}

}  // namespace riskplan
