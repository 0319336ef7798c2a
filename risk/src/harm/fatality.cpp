#include "riskplan/risk/harm/fatality.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "riskplan/core/error.hpp"
#include "riskplan/core/format.hpp"
#include "riskplan/core/types.hpp"

namespace riskplan {

void ShelteredEnergyParams::validate() const {
  require_positive(beta_j, "fatality beta_j");
  require_positive(alpha_j, "fatality alpha_j");
  if (!(alpha_j > beta_j)) {
    throw InputError("fatality alpha_j (" + format_exact(alpha_j) + " J) must exceed beta_j (" +
                     format_exact(beta_j) + " J)");
  }
}

namespace {

void check_energy(double energy_j) {
  require_non_negative(energy_j, "impact energy_j");
}

void check_sheltering(double s) {
  if (!(s >= 0.0 && s <= 10.0)) {
    throw InputError("sheltering must be in [0, 10], got " + format_exact(s));
  }
}

}  // namespace

double fatality_001(double energy_j, double sheltering, const ShelteredEnergyParams& p) {
  check_energy(energy_j);
  check_sheltering(sheltering);
  p.validate();
  if (energy_j <= p.beta_j)
    return 0.0;  // k = 1
  if (sheltering == 0.0)
    return 1.0;                                                      // (beta/E)^inf = 0, k = 0
  const double x = std::pow(p.beta_j / energy_j, 3.0 / sheltering);  // in (0, 1)
  return (1.0 - x) / (1.0 - 2.0 * x + std::sqrt(p.alpha_j / p.beta_j) * x);
}

double fatality_002(double energy_j, double p_s, const ShelteredEnergyParams& p) {
  check_energy(energy_j);
  if (!(p_s >= 0.0 && p_s <= 1.0)) {
    throw InputError("002 sheltering parameter p_s must be in [0, 1], got " + format_exact(p_s));
  }
  p.validate();
  if (energy_j == 0.0)
    return 0.0;
  if (p_s == 0.0) {
    if (energy_j > p.beta_j)
      return 1.0;
    if (energy_j < p.beta_j)
      return 0.0;
    return 1.0 / (1.0 + std::sqrt(p.alpha_j / p.beta_j));
  }
  const double x = std::pow(p.beta_j / energy_j, 1.0 / (4.0 * p_s));
  return 1.0 / (1.0 + std::sqrt(p.alpha_j / p.beta_j) * x);
}

Fatality001::Fatality001(const ShelteredEnergyParams& params) : params_(params) {
  params_.validate();
}
double Fatality001::probability(double e, double s) const {
  return fatality_001(e, s, params_);
}

Fatality002::Fatality002(const ShelteredEnergyParams& params) : params_(params) {
  params_.validate();
}
double Fatality002::probability(double e, double s) const {
  check_sheltering(s);
  return fatality_002(e, s / 10.0, params_);
}

void BluntCriterionParams::validate() const {
  require_positive(person_mass_kg, "blunt criterion person_mass_kg");
  require_positive(wall_factor, "blunt criterion wall_factor");
  require_positive(impact_area_m2, "blunt criterion impact_area_m2");
  for (std::size_t i = 0; i < mortality_by_ais.size(); ++i) {
    const double m = mortality_by_ais[i];
    if (!(m >= 0.0 && m <= 1.0) || (i > 0 && m < mortality_by_ais[i - 1])) {
      throw InputError("blunt criterion mortality at AIS " + std::to_string(i) +
                       " must be in [0, 1] and not below the level before, got " + format_exact(m));
    }
  }
}

double blunt_criterion(double energy_j, const BluntCriterionParams& p) {
  require_positive(energy_j, "blunt criterion energy_j");
  p.validate();
  const double w13 = std::cbrt(p.person_mass_kg);
  const double thickness_cm = p.wall_factor * w13;
  const double diameter_cm = 100.0 * 2.0 * std::sqrt(p.impact_area_m2 / kPi);
  return std::log(energy_j / (w13 * thickness_cm * diameter_cm));
}

double ais_from_blunt_criterion(double bc) {
  require_finite(bc, "blunt criterion");
  return 1.33 * bc + 0.6;
}

double mortality_from_ais(double ais, const BluntCriterionParams& p) {
  require_finite(ais, "AIS");
  const auto& m = p.mortality_by_ais;
  if (ais <= 0.0)
    return m.front();
  if (ais >= 6.0)
    return m.back();
  const auto level = static_cast<std::size_t>(ais);
  const double f = ais - static_cast<double>(level);
  return m[level] + f * (m[level + 1] - m[level]);
}

BluntCriterionFatality::BluntCriterionFatality(const BluntCriterionParams& params)
    : params_(params) {
  params_.validate();
}

double BluntCriterionFatality::probability(double energy_j, double sheltering) const {
  check_energy(energy_j);
  check_sheltering(sheltering);
  if (energy_j == 0.0)
    return params_.mortality_by_ais.front();
  return mortality_from_ais(ais_from_blunt_criterion(blunt_criterion(energy_j, params_)), params_);
}

AwkeFatality::AwkeFatality() {
  // Clamped cubic spline (first derivative 0 at both ends): solve the tridiagonal system for the
  // second derivatives M_i, h_{i-1} M_{i-1} + 2 (h_{i-1} + h_i) M_i + h_i M_{i+1} = 6 (d_i -
  // d_{i-1}) with d_i the secant slopes, and the end rows 2 h M_0 + h M_1 = 6 (d_0 - 0) etc.
  constexpr std::size_t n = kTable.size();
  std::array<double, n> h{}, d{}, a{}, b{}, c{}, r{};
  for (std::size_t i = 0; i + 1 < n; ++i) {
    h[i] = kTable[i + 1][0] - kTable[i][0];
    d[i] = (kTable[i + 1][1] - kTable[i][1]) / h[i];
  }
  b[0] = 2.0 * h[0], c[0] = h[0], r[0] = 6.0 * d[0];
  for (std::size_t i = 1; i + 1 < n; ++i) {
    a[i] = h[i - 1], b[i] = 2.0 * (h[i - 1] + h[i]), c[i] = h[i];
    r[i] = 6.0 * (d[i] - d[i - 1]);
  }
  a[n - 1] = h[n - 2], b[n - 1] = 2.0 * h[n - 2], r[n - 1] = -6.0 * d[n - 2];
  for (std::size_t i = 1; i < n; ++i) {  // Thomas algorithm
    const double w = a[i] / b[i - 1];
    b[i] -= w * c[i - 1];
    r[i] -= w * r[i - 1];
  }
  second_derivative_[n - 1] = r[n - 1] / b[n - 1];
  for (std::size_t i = n - 1; i-- > 0;) {
    second_derivative_[i] = (r[i] - c[i] * second_derivative_[i + 1]) / b[i];
  }
}

double AwkeFatality::probability(double energy_j, double sheltering) const {
  check_energy(energy_j);
  check_sheltering(sheltering);
  if (energy_j <= kTable.front()[0])
    return kTable.front()[1];
  if (energy_j >= kTable.back()[0])
    return kTable.back()[1];
  std::size_t i = 0;
  while (energy_j > kTable[i + 1][0])
    ++i;
  const double x0 = kTable[i][0], x1 = kTable[i + 1][0], h = x1 - x0;
  const double t = (energy_j - x0) / h, u = 1.0 - t;
  const double m0 = second_derivative_[i], m1 = second_derivative_[i + 1];
  return u * kTable[i][1] + t * kTable[i + 1][1] +
         h * h / 6.0 * ((u * u * u - u) * m0 + (t * t * t - t) * m1);
}

}  // namespace riskplan
