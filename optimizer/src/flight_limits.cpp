#include "riskplan/optimizer/flight_limits.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "riskplan/core/error.hpp"
#include "riskplan/core/format.hpp"

namespace riskplan {
namespace {

void require_in(double value, double lo, double hi, bool hi_open, const std::string& what) {
  const bool ok = std::isfinite(value) && value >= lo && (hi_open ? value < hi : value <= hi);
  if (!ok)
    throw InputError("planning " + what + " must be in [" + format_exact(lo) + ", " +
                     format_exact(hi) + (hi_open ? ")" : "]") + ", got " + format_exact(value));
}

}  // namespace

void FlightLimits::validate() const {
  require_non_negative(min_airspeed_mps, "planning min_airspeed_mps");
  require_non_negative(max_airspeed_mps, "planning max_airspeed_mps");
  if (min_airspeed_mps > 0.0 && max_airspeed_mps > 0.0 && min_airspeed_mps > max_airspeed_mps)
    throw InputError("planning min_airspeed_mps (" + format_exact(min_airspeed_mps) +
                     ") must not exceed max_airspeed_mps (" + format_exact(max_airspeed_mps) + ")");
  require_in(power_reserve_fraction, 0.0, 1.0, true, "power_reserve_fraction");
  if (!(max_bank_deg > 0.0 && max_bank_deg < 90.0))
    throw InputError("planning max_bank_deg must be in (0, 90), got " + format_exact(max_bank_deg));
  require_positive(max_roll_rate_deg_s, "planning max_roll_rate_deg_s");
  require_positive(max_accel_mps2, "planning max_accel_mps2");
  require_positive(min_primitive_s, "planning min_primitive_s");
  require_in(max_lost_mass_fraction, 0.0, 1.0, false, "max_lost_mass_fraction");
}

double climb_rate_bound_mps(double max_climb_rate_mps, double cruise_speed_mps) {
  return max_climb_rate_mps > 0.0 ? max_climb_rate_mps : 0.25 * cruise_speed_mps;
}

double roll_transition_s(double duration_a_s, double duration_b_s) {
  return std::min({duration_a_s, duration_b_s, 1.0});
}

double bank_angle_rad(const Primitive& p, double gravity_mps2) {
  return std::atan(p.airspeed_mps * p.turn_rate_radps / gravity_mps2);
}

}  // namespace riskplan
