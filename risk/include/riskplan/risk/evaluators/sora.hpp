#pragma once
// The intrinsic ground risk class (iGRC) of JARUS SORA 2.5: the table of the Main Body (Table 2)
// and its quantitative basis in Annex F. The table is stated here cell by cell with its source
// (../shared/references/sora-2.5-igrc.md); riskplan's own critical area feeds the Annex F form.

#include <array>
#include <optional>
#include <string>
#include <string_view>

namespace riskplan {

/// One column of SORA 2.5 Table 2: the largest characteristic dimension [m] and maximum speed
/// [m/s] a UA may have to fall in it.
struct SoraColumn {
  double max_dimension_m = 0.0;
  double max_speed_mps = 0.0;
  std::string_view label;  ///< "1 m / 25 m/s"
};

/// The five columns of SORA 2.5 Table 2, smallest first.
inline constexpr std::array<SoraColumn, 5> kSoraColumns{{{1.0, 25.0, "1 m / 25 m/s"},
                                                         {3.0, 35.0, "3 m / 35 m/s"},
                                                         {8.0, 75.0, "8 m / 75 m/s"},
                                                         {20.0, 120.0, "20 m / 120 m/s"},
                                                         {40.0, 200.0, "40 m / 200 m/s"}}};

/// The rows of SORA 2.5 Table 2: a controlled ground area, then maximum population densities in
/// the iGRC footprint [people/km^2]: < 5, < 50, < 500, < 5 000, < 50 000, >= 50 000.
inline constexpr std::array<std::string_view, 7> kSoraRows{
    "controlled ground area", "< 5", "< 50", "< 500", "< 5 000", "< 50 000", ">= 50 000"};

/// What the classification used and found.
struct SoraIgrc {
  /// The iGRC, or empty where Table 2 says "not part of SORA" (a dense area for a large UA) or the
  /// UA is beyond the last column (then `column` is empty too).
  std::optional<int> igrc;
  std::optional<int> column;   ///< index into kSoraColumns: the larger of the two criteria
  int row = 0;                 ///< index into kSoraRows
  bool small_ua_rule = false;  ///< at most 250 g and 25 m/s: iGRC 1 whatever the density
  /// "iGRC 5 (column 3 m / 35 m/s, row < 500)" or why there is none.
  std::string describe() const;
};

/// Inputs of the table lookup.
struct SoraInputs {
  double characteristic_dimension_m = 0.0;  ///< wingspan or rotor-tip to rotor-tip, > 0
  double max_speed_mps = 0.0;               ///< the UA's maximum speed, > 0
  double mass_kg = 0.0;                     ///< take-off mass, > 0 (the 250 g rule)
  /// Highest population density over the iGRC footprint [people/km^2], >= 0.
  double max_population_density_ppkm2 = 0.0;
  bool controlled_ground_area = false;  ///< the operator controls who is on the ground
  /// Throws InputError naming the field when a value is negative, zero where it must be > 0, or
  /// not finite.
  void validate() const;
};

/// SORA 2.5 Main Body Table 2 (and its 250 g rule): the column is the first that holds both the
/// dimension and the speed, the row the density band (a density equal to a band's bound belongs
/// to the next band: the table's bounds are strict). Throws InputError for invalid inputs.
SoraIgrc sora_igrc(const SoraInputs& inputs);

/// SORA 2.5 Table 2 by column and row index, empty for "not part of SORA". Throws InputError for
/// an index out of range.
std::optional<int> sora_table_cell(int column, int row);

/// Annex F: raw iGRC = 1 - log10(TLOS / (D A_c)) with D [people/m^2], A_c the critical area
/// [m^2] and TLOS [fatalities per flight hour]. Empty when D A_c = 0 (nobody can be hit: the
/// formula has no finite value). Throws InputError for negative or non-finite inputs or TLOS <= 0.
std::optional<double> sora_raw_igrc(double density_ppm2, double critical_area_m2,
                                    double tlos_per_h = 1e-6);

}  // namespace riskplan
