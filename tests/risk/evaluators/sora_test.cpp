// SORA 2.5 iGRC (risk/evaluators/sora.hpp): Table 2 cell by cell against the reference
// (../shared/references/sora-2.5-igrc.md), the column and row rules at their bounds, the 250 g
// rule and the Annex F formula by hand.

#include "riskplan/risk/evaluators/sora.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <optional>

#include "riskplan/core/error.hpp"

namespace riskplan {
namespace {

// The reference table, typed in separately from the implementation's (0 = not part of SORA).
constexpr int kReference[7][5] = {{1, 1, 2, 3, 3}, {2, 3, 4, 5, 6}, {3, 4, 5, 6, 7},
                                  {4, 5, 6, 7, 8}, {5, 6, 7, 8, 9}, {6, 7, 8, 9, 10},
                                  {7, 8, 0, 0, 0}};
// A density inside each populated row [people/km^2].
constexpr double kRowDensity[7] = {0.0, 1.0, 20.0, 200.0, 2000.0, 20000.0, 1e5};

SoraInputs inputs_in(int column, int row) {
  const SoraColumn& c = kSoraColumns[static_cast<std::size_t>(column)];
  SoraInputs in;
  in.characteristic_dimension_m = c.max_dimension_m;  // the column's own bounds belong to it
  in.max_speed_mps = c.max_speed_mps;
  in.mass_kg = 2.0;
  in.max_population_density_ppkm2 = kRowDensity[row];
  in.controlled_ground_area = row == 0;
  return in;
}

TEST(SoraTable, EveryCellMatchesTheReference) {
  for (int row = 0; row < 7; ++row) {
    for (int column = 0; column < 5; ++column) {
      const SoraIgrc r = sora_igrc(inputs_in(column, row));
      const int expected = kReference[row][column];
      ASSERT_TRUE(r.column.has_value());
      EXPECT_EQ(*r.column, column);
      EXPECT_EQ(r.row, row);
      EXPECT_EQ(sora_table_cell(column, row),
                expected == 0 ? std::nullopt : std::optional<int>(expected));
      if (expected == 0) {
        EXPECT_FALSE(r.igrc.has_value()) << "row " << row << " column " << column;
      } else {
        ASSERT_TRUE(r.igrc.has_value()) << "row " << row << " column " << column;
        EXPECT_EQ(*r.igrc, expected) << "row " << row << " column " << column;
      }
    }
  }
}

TEST(SoraTable, TheLargerOfDimensionAndSpeedChoosesTheColumn) {
  SoraInputs in = inputs_in(0, 3);
  in.characteristic_dimension_m = 0.5;
  in.max_speed_mps = 36.0;  // just above the 35 m/s of column 2: column 3
  EXPECT_EQ(sora_igrc(in).column, 2);
  in.characteristic_dimension_m = 3.01;  // just above 3 m, slow: column 3 too
  in.max_speed_mps = 10.0;
  EXPECT_EQ(sora_igrc(in).column, 2);
  EXPECT_EQ(sora_igrc(in).igrc, 6);
}

TEST(SoraTable, ADensityOnABandBoundBelongsToTheNextBand) {
  SoraInputs in = inputs_in(1, 1);
  in.max_population_density_ppkm2 = 5.0;  // "< 5" is strict
  EXPECT_EQ(sora_igrc(in).row, 2);
  in.max_population_density_ppkm2 = std::nextafter(5.0, 0.0);
  EXPECT_EQ(sora_igrc(in).row, 1);
  in.max_population_density_ppkm2 = 50000.0;
  EXPECT_EQ(sora_igrc(in).row, 6);
}

TEST(SoraTable, ASmallSlowUaIsClassOneWhateverTheDensity) {
  SoraInputs in = inputs_in(0, 6);
  in.mass_kg = 0.25;
  in.max_speed_mps = 25.0;
  const SoraIgrc r = sora_igrc(in);
  EXPECT_TRUE(r.small_ua_rule);
  EXPECT_EQ(r.igrc, 1);
  in.mass_kg = 0.26;  // heavier than 250 g: the table's 7
  EXPECT_EQ(sora_igrc(in).igrc, 7);
}

TEST(SoraTable, AUaBeyondTheLastColumnHasNoClass) {
  SoraInputs in = inputs_in(4, 1);
  in.max_speed_mps = 201.0;
  const SoraIgrc r = sora_igrc(in);
  EXPECT_FALSE(r.column.has_value());
  EXPECT_FALSE(r.igrc.has_value());
  EXPECT_NE(r.describe().find("40 m / 200 m/s"), std::string::npos);
}

TEST(SoraTable, BadInputsAreRefusedByName) {
  SoraInputs in = inputs_in(1, 1);
  in.max_population_density_ppkm2 = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(sora_igrc(in), InputError);
  in = inputs_in(1, 1);
  in.characteristic_dimension_m = 0.0;
  try {
    sora_igrc(in);
    FAIL() << "a zero dimension was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("characteristic_dimension_m"), std::string::npos);
  }
  EXPECT_THROW(sora_table_cell(5, 0), InputError);
  EXPECT_THROW(sora_table_cell(0, 7), InputError);
}

TEST(SoraAnnexF, RawClassFollowsTheFormula) {
  // 1 - log10(1e-6 / (5e-6 * 5)) = 1 - log10(0.04) = 2.39794 (by hand).
  const auto raw = sora_raw_igrc(5e-6, 5.0);
  ASSERT_TRUE(raw.has_value());
  EXPECT_NEAR(*raw, 2.397940, 1e-6);
  // Ten times the density (or the area) adds exactly one class.
  EXPECT_NEAR(*sora_raw_igrc(5e-5, 5.0) - *raw, 1.0, 1e-12);
  EXPECT_NEAR(*sora_raw_igrc(5e-6, 50.0) - *raw, 1.0, 1e-12);
  // A looser target of safety lowers the class by its decades.
  EXPECT_NEAR(*sora_raw_igrc(5e-6, 5.0, 1e-5) - *raw, -1.0, 1e-12);
}

TEST(SoraAnnexF, NobodyOnTheGroundHasNoFiniteClass) {
  EXPECT_FALSE(sora_raw_igrc(0.0, 5.0).has_value());
  EXPECT_FALSE(sora_raw_igrc(1e-3, 0.0).has_value());
  EXPECT_THROW(sora_raw_igrc(-1e-6, 5.0), InputError);
  EXPECT_THROW(sora_raw_igrc(1e-6, 5.0, 0.0), InputError);
}

}  // namespace
}  // namespace riskplan
