#pragma once
// Probability of fatality given that a person is hit, as a function of the impact energy (and,
// for the 001/002 models, of sheltering). Selectable per event behind FatalityModel.
//
// 001 eq 8 as printed puts alpha/beta and (beta/E)^(3/S) together under the square root. Then
// E = alpha at S = 6 gives (1 - k) / (1 - 2k + (alpha/beta)^(1/4)), k = sqrt(beta/alpha), instead
// of the 1/2 the text defines alpha by, and 001's own numbers (0.38 at 250 J and S = 2, 0.025 at S
// = 10) cannot both hold. With the root over alpha/beta only (Dalamagkidis et al., the source 001
// cites) both hold to their printed precision for alpha near 35.7 kJ, and alpha is again the 50%
// energy at S = 6: that form is implemented (tests/risk/harm/fatality_test.cpp checks both claims).

#include <array>
#include <string_view>

namespace riskplan {

/// A fatality model. `sheltering` is on 001's scale S in [0, 10] (001 Table 1); models without
/// sheltering ignore it. Immutable, thread-safe.
class FatalityModel {
 public:
  virtual ~FatalityModel() = default;
  /// P(fatality | person hit) in [0, 1] for impact energy [J] >= 0 and sheltering in [0, 10];
  /// throws InputError outside those ranges.
  virtual double probability(double energy_j, double sheltering) const = 0;
  virtual std::string_view name() const = 0;
};

/// alpha and beta of the sheltered-energy models (001 eq 8, 002 eq 2.28).
struct ShelteredEnergyParams {
  double alpha_j = 1e6;  ///< 50% energy at the reference sheltering [J], > beta_j
  double beta_j = 34.0;  ///< energy that kills without sheltering [J] (001: 34 J), > 0
  /// Throws InputError naming the field.
  void validate() const;
};

/// 001 eq 8 (root over alpha/beta only, see above): with k = min(1, (beta/E)^(3/S)),
/// P = (1 - k) / (1 - 2k + sqrt(alpha/beta) (beta/E)^(3/S)). 0 for E <= beta; S = 0 is the
/// limit (1 above beta). P = 1/2 at E = alpha, S = 6.
double fatality_001(double energy_j, double sheltering, const ShelteredEnergyParams& params = {});

/// 002 eq 2.28: P = 1 / (1 + sqrt(alpha/beta) (beta/E)^(1 / (4 p_s))), p_s in [0, 1]; P = 1/2 at
/// E = alpha, p_s = 1/2. p_s = 0 is the limit (1 above beta, 0 below). E = 0 gives 0.
double fatality_002(double energy_j, double p_s, const ShelteredEnergyParams& params = {});

/// 001 eq 8 as a FatalityModel.
class Fatality001 final : public FatalityModel {
 public:
  explicit Fatality001(const ShelteredEnergyParams& params = {});
  double probability(double energy_j, double sheltering) const override;
  std::string_view name() const override { return "001"; }

 private:
  ShelteredEnergyParams params_;
};

/// 002 eq 2.28 as a FatalityModel: 001's S in [0, 10] is normalised to p_s = S / 10 (002 2.9).
class Fatality002 final : public FatalityModel {
 public:
  explicit Fatality002(const ShelteredEnergyParams& params = {});
  double probability(double energy_j, double sheltering) const override;
  std::string_view name() const override { return "002"; }

 private:
  ShelteredEnergyParams params_;
};

/// The blunt criterion of 004 2.7.1: BC = ln(E / (W^(1/3) T D)), T = k W^(1/3) [cm], D the
/// impactor diameter [cm]; AIS = 1.33 BC + 0.6; fatality by linear interpolation of the usual
/// mortality per AIS level (004 cites the AIS manual without numbers, so they are parameters).
struct BluntCriterionParams {
  double person_mass_kg = 75.0;   ///< W, > 0 (an adult; assumption)
  double wall_factor = 0.7;       ///< k: 0.7 male, 0.6 female (004), > 0
  double impact_area_m2 = 0.005;  ///< contact area; D = 2 sqrt(A / pi) (004 Table 2: 50 cm^2)
  /// Mortality at AIS 0..6 (AIS 1 minor 0%, 2 1-2%, 3 8-10%, 4 and 5 "5-50%", 6 100%, taken at
  /// 1.5%, 9%, 27.5% and 50% to keep the curve increasing). Non-decreasing, in [0, 1].
  std::array<double, 7> mortality_by_ais{0.0, 0.0, 0.015, 0.09, 0.275, 0.5, 1.0};
  /// Throws InputError naming the field.
  void validate() const;
};

/// BC of 004 eq 8 for an impact energy [J] > 0.
double blunt_criterion(double energy_j, const BluntCriterionParams& params = {});
/// AIS = 1.33 BC + 0.6 (004 2.7.1).
double ais_from_blunt_criterion(double bc);
/// Mortality for a (fractional) AIS: linear between levels, the end values outside [0, 6] (the
/// scale ends there).
double mortality_from_ais(double ais, const BluntCriterionParams& params = {});

/// Blunt criterion fatality (ignores sheltering; 004 counts sheltering in eq 7).
class BluntCriterionFatality final : public FatalityModel {
 public:
  explicit BluntCriterionFatality(const BluntCriterionParams& params = {});
  double probability(double energy_j, double sheltering) const override;
  std::string_view name() const override { return "blunt_criterion"; }

 private:
  BluntCriterionParams params_;
};

/// Area weighted kinetic energy (004 2.7.2): the cubic spline with zero slope at both end knots
/// through 004 Table 1 (0.01 at 43 J, 0.10 at 66 J, 0.30 at 92 J, 0.50 at 114 J, 0.90 at 194 J),
/// held at the end values outside [43, 194] J (the zero end slopes make that the C1
/// continuation; the table says nothing beyond). Ignores sheltering.
class AwkeFatality final : public FatalityModel {
 public:
  AwkeFatality();
  double probability(double energy_j, double sheltering) const override;
  std::string_view name() const override { return "awke"; }
  /// 004 Table 1: (energy [J], POF).
  static constexpr std::array<std::array<double, 2>, 5> kTable{
      {{43.0, 0.01}, {66.0, 0.10}, {92.0, 0.30}, {114.0, 0.50}, {194.0, 0.90}}};

 private:
  std::array<double, 5> second_derivative_{};
};

}  // namespace riskplan
