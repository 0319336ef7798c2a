#pragma once
// Flyaway (004 2.2.4, eqs 3-5; 002 eqs 2.20-2.22): the autopilot keeps flying until the fuel is
// gone. The impact density is a mix of a linear fall-off to the maximum range, stretched by the
// wind, and a near-field normal part for a (near) vertical climb-out.
//
// Eq 3 as printed adds cos(arctan(p_N/p_E) + theta) |p| / v_c to a length: that term is a time,
// and with arctan (not atan2) it is the same for p and -p, so it cannot move mass downwind. We
// read it as what the text describes: during the flight time |p| / v_c the air carries the
// aircraft |w| |p| / v_c along the wind, so the reachable range in the direction of p grows by
// the projection of that drift, f(p) = max(0, R_max - |p| + (p . w) / v_c), with w the mean wind
// velocity (the direction the air moves to). The integral of f has the closed form
// pi R^3 / (3 (1 - k^2)^(3/2)), k = |w| / v_c, so eq 5 is normalised exactly; kernels report the
// mass their grid misses.

#include "riskplan/core/random.hpp"
#include "riskplan/core/types.hpp"

namespace riskplan {

/// Parameters of the flyaway density and of the impact that ends it.
struct FlyawayParams {
  double max_range_m = 0.0;       ///< R_max, range left in the fuel [m], > 0
  double cruise_speed_mps = 0.0;  ///< v_c [m/s], > 0
  double beta = 0.5;              ///< weight of the near-field part, [0, 1] (001: 0.5; 004: 0.01)
  double sigma_va_m = 0.0;        ///< sigma_va of the near-field part [m], > 0 (004: 4000 m)
  Vec2 wind_ne = Vec2::Zero();    ///< mean wind velocity (north, east) [m/s], |w| < v_c
  double mass_kg = 1.0;           ///< for the impact energy, > 0
  /// The flyaway ends in an uncontrolled glide (001 3.4): its impact speed [m/s] (>= 0) and
  /// angle below the horizontal [rad] (in [0, pi/2]).
  double impact_speed_mps = 0.0;
  double impact_angle_rad = 0.0;

  /// Throws InputError naming the field (including a wind not slower than the cruise speed,
  /// for which eq 3 has unbounded support).
  void validate() const;
};

/// The flyaway impact density of 004 eq 5 [1/m^2] over the (north, east) offset from the event.
class FlyawayDensity {
 public:
  /// Throws InputError for invalid parameters.
  explicit FlyawayDensity(const FlyawayParams& params);

  /// f(p) of eq 3 (as read above) [m], unnormalised.
  double linear_part(const Vec2& p_ne) const;
  /// Exact integral of f over the plane [m^3].
  double linear_part_integral() const { return linear_integral_; }
  /// g(p) of eq 4 [1/m^2].
  double near_part(const Vec2& p_ne) const;
  /// P_flyaway(p) of eq 5 [1/m^2]: (1 - beta) f / int f + beta g.
  double density(const Vec2& p_ne) const;
  /// Mean distance of the impact from the event point [m] (closed form).
  double mean_distance_m() const;
  /// Largest |p| where f > 0: R_max / (1 - k).
  double max_linear_radius_m() const;
  /// One impact point drawn from the density (rejection sampling for f, exact for g).
  Vec2 sample(Rng& rng) const;
  const FlyawayParams& params() const { return params_; }

 private:
  FlyawayParams params_;
  double k_ = 0.0;  // |w| / v_c
  double linear_integral_ = 0.0;
};

}  // namespace riskplan
