// SORA 2.5 iGRC: Main Body Table 2 and Annex F (risk/evaluators/sora.hpp).

#include "riskplan/risk/evaluators/sora.hpp"

#include <cmath>
#include <sstream>
#include <string>

#include "riskplan/core/error.hpp"

namespace riskplan {
namespace {

// SORA 2.5 Main Body Table 2, rows as kSoraRows, columns as kSoraColumns; 0 = "not part of SORA".
constexpr int kTable[7][5] = {
    {1, 1, 2, 3, 3},   // controlled ground area
    {2, 3, 4, 5, 6},   // < 5 people/km^2
    {3, 4, 5, 6, 7},   // < 50
    {4, 5, 6, 7, 8},   // < 500
    {5, 6, 7, 8, 9},   // < 5 000
    {6, 7, 8, 9, 10},  // < 50 000
    {7, 8, 0, 0, 0},   // >= 50 000
};

// Upper (strict) bounds of the populated rows 1-5 [people/km^2]; above the last: row 6.
constexpr double kRowBounds_ppkm2[] = {5.0, 50.0, 500.0, 5000.0, 50000.0};

void require_finite_at_least(double value, double lo, bool open, const char* field) {
  if (!std::isfinite(value) || value < lo || (open && value == lo)) {
    std::ostringstream m;
    m << "SORA iGRC: " << field << " must be a finite number " << (open ? "> " : ">= ") << lo
      << ", got " << value;
    throw InputError(m.str());
  }
}

int density_row(double density_ppkm2) {
  int row = 1;
  for (double bound : kRowBounds_ppkm2) {
    if (density_ppkm2 < bound)
      return row;
    ++row;
  }
  return row;
}

std::optional<int> column_of(double dimension_m, double speed_mps) {
  for (int c = 0; c < static_cast<int>(kSoraColumns.size()); ++c) {
    const SoraColumn& col = kSoraColumns[static_cast<std::size_t>(c)];
    if (dimension_m <= col.max_dimension_m && speed_mps <= col.max_speed_mps)
      return c;
  }
  return std::nullopt;
}

}  // namespace

void SoraInputs::validate() const {
  require_finite_at_least(characteristic_dimension_m, 0.0, true, "characteristic_dimension_m");
  require_finite_at_least(max_speed_mps, 0.0, true, "max_speed_mps");
  require_finite_at_least(mass_kg, 0.0, true, "mass_kg");
  require_finite_at_least(max_population_density_ppkm2, 0.0, false, "max_population_density_ppkm2");
}

std::optional<int> sora_table_cell(int column, int row) {
  if (column < 0 || column >= static_cast<int>(kSoraColumns.size()) || row < 0 ||
      row >= static_cast<int>(kSoraRows.size())) {
    throw InputError("SORA iGRC table has no cell at column " + std::to_string(column) + ", row " +
                     std::to_string(row));
  }
  const int value = kTable[row][column];
  return value == 0 ? std::nullopt : std::optional<int>(value);
}

SoraIgrc sora_igrc(const SoraInputs& in) {
  in.validate();
  SoraIgrc out;
  out.row = in.controlled_ground_area ? 0 : density_row(in.max_population_density_ppkm2);
  out.column = column_of(in.characteristic_dimension_m, in.max_speed_mps);
  if (in.mass_kg <= 0.25 && in.max_speed_mps <= 25.0) {
    out.small_ua_rule = true;
    out.igrc = 1;
    return out;
  }
  if (out.column)
    out.igrc = sora_table_cell(*out.column, out.row);
  return out;
}

std::string SoraIgrc::describe() const {
  const std::string row_text(kSoraRows[static_cast<std::size_t>(row)]);
  if (small_ua_rule)
    return "iGRC 1 (at most 250 g and 25 m/s)";
  if (!column)
    return "no iGRC: the UA is larger or faster than SORA 2.5 Table 2's last column (40 m / 200 "
           "m/s)";
  const std::string col_text(kSoraColumns[static_cast<std::size_t>(*column)].label);
  if (!igrc)
    return "no iGRC: not part of SORA (column " + col_text + ", row " + row_text + ")";
  return "iGRC " + std::to_string(*igrc) + " (column " + col_text + ", row " + row_text + ")";
}

std::optional<double> sora_raw_igrc(double density_ppm2, double critical_area_m2,
                                    double tlos_per_h) {
  require_finite_at_least(density_ppm2, 0.0, false, "density_ppm2");
  require_finite_at_least(critical_area_m2, 0.0, false, "critical_area_m2");
  require_finite_at_least(tlos_per_h, 0.0, true, "tlos_per_h");
  const double exposure = density_ppm2 * critical_area_m2;
  if (!(exposure > 0.0))
    return std::nullopt;
  return 1.0 - std::log10(tlos_per_h / exposure);
}

}  // namespace riskplan
