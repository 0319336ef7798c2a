#include "riskplan/risk/descent/flyaway.hpp"

#include <cmath>
#include <string>

#include "riskplan/core/error.hpp"
#include "riskplan/core/format.hpp"

namespace riskplan {

void FlyawayParams::validate() const {
  require_positive(max_range_m, "flyaway max_range_m");
  require_positive(cruise_speed_mps, "flyaway cruise_speed_mps");
  if (!(beta >= 0.0 && beta <= 1.0)) {
    throw InputError("flyaway beta must be in [0, 1], got " + format_exact(beta));
  }
  require_positive(sigma_va_m, "flyaway sigma_va_m");
  require_finite(wind_ne.x(), "flyaway wind north");
  require_finite(wind_ne.y(), "flyaway wind east");
  if (!(wind_ne.norm() < cruise_speed_mps)) {
    throw InputError("flyaway: the mean wind speed " + format_exact(wind_ne.norm()) +
                     " m/s (a mission's wind.speed_mps) must be below the cruise speed " +
                     format_exact(cruise_speed_mps) +
                     " m/s (the vehicle's cruise_speed_mps): a vehicle flying away slower than "
                     "the wind has no bounded reachable area (004 eqs 3-5)");
  }
  require_positive(mass_kg, "flyaway mass_kg");
  require_non_negative(impact_speed_mps, "flyaway impact_speed_mps");
  if (!(impact_angle_rad >= 0.0 && impact_angle_rad <= 0.5 * kPi)) {
    throw InputError("flyaway impact_angle_rad must be in [0, pi/2], got " +
                     format_exact(impact_angle_rad));
  }
}

FlyawayDensity::FlyawayDensity(const FlyawayParams& params) : params_(params) {
  params_.validate();
  k_ = params_.wind_ne.norm() / params_.cruise_speed_mps;
  const double r = params_.max_range_m;
  // In polar coordinates f = R - r (1 - k cos phi) vanishes at r = R / (1 - k cos phi); the
  // radial integral is R^3 / (6 (1 - k cos phi)^2) and the angular one 2 pi / (1 - k^2)^(3/2).
  linear_integral_ = kPi * r * r * r / (3.0 * std::pow(1.0 - k_ * k_, 1.5));
}

double FlyawayDensity::linear_part(const Vec2& p) const {
  return std::max(
      0.0, params_.max_range_m - p.norm() + p.dot(params_.wind_ne) / params_.cruise_speed_mps);
}

double FlyawayDensity::near_part(const Vec2& p) const {
  const double s2 = params_.sigma_va_m * params_.sigma_va_m;
  return std::exp(-0.5 * p.squaredNorm() / s2) / (2.0 * kPi * s2);
}

double FlyawayDensity::density(const Vec2& p) const {
  return (1.0 - params_.beta) * linear_part(p) / linear_integral_ + params_.beta * near_part(p);
}

double FlyawayDensity::mean_distance_m() const {
  // int r f = pi R^4 (2 + k^2) / (12 (1 - k^2)^(5/2)); Rayleigh mean sigma sqrt(pi/2) for g.
  const double linear_mean = params_.max_range_m * (2.0 + k_ * k_) / (4.0 * (1.0 - k_ * k_));
  return (1.0 - params_.beta) * linear_mean +
         params_.beta * params_.sigma_va_m * std::sqrt(0.5 * kPi);
}

double FlyawayDensity::max_linear_radius_m() const {
  return params_.max_range_m / (1.0 - k_);
}

Vec2 FlyawayDensity::sample(Rng& rng) const {
  if (rng.uniform() < params_.beta) {
    return Vec2(rng.normal(0.0, params_.sigma_va_m), rng.normal(0.0, params_.sigma_va_m));
  }
  // f <= R_max everywhere, so uniform proposals in the disk of radius R_max / (1 - k) accepted
  // with probability f / R_max are draws from f (acceptance (1-k)^2 / (3 (1-k^2)^1.5): 1/3 in
  // calm air, 0.17 for k = 1/3 as in the Penguin C example).
  const double radius = max_linear_radius_m();
  while (true) {
    const double r = radius * std::sqrt(rng.uniform());
    const double phi = 2.0 * kPi * rng.uniform();
    const Vec2 p(r * std::cos(phi), r * std::sin(phi));
    if (rng.uniform() * params_.max_range_m < linear_part(p))
      return p;
  }
}

}  // namespace riskplan
