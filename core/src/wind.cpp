#include "riskplan/core/wind.hpp"

#include <cmath>

#include "riskplan/core/error.hpp"

namespace riskplan {

void Wind::validate() const {
  require_finite(from_rad, "wind.from_deg");
  require_non_negative(from_std_rad, "wind.from_std_deg");
  require_non_negative(speed_mps, "wind.speed_mps");
  require_non_negative(speed_std_mps, "wind.speed_std_mps");
}

Vec2 wind_velocity_ne(double from_rad, double speed_mps) {
  // The air moves towards from + pi; in (north, east) that is -(cos from, sin from).
  return Vec2(-speed_mps * std::cos(from_rad), -speed_mps * std::sin(from_rad));
}

double psi_from_meteorological(double from_rad) {
  // Direction of travel, clockwise from north, is from + pi; counter-clockwise from east is
  // pi/2 minus that.
  return wrap_pi(0.5 * kPi - (from_rad + kPi));
}

double meteorological_from_psi(double psi_rad) {
  return wrap_two_pi(0.5 * kPi - psi_rad - kPi);
}

}  // namespace riskplan
