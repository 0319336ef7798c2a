#include "riskplan/core/types.hpp"

#include <cmath>

namespace riskplan {

double wrap_pi(double angle_rad) {
  double wrapped = std::remainder(angle_rad, 2.0 * kPi);  // in [-pi, pi]
  if (wrapped <= -kPi)
    wrapped += 2.0 * kPi;
  return wrapped;
}

double wrap_two_pi(double angle_rad) {
  double wrapped = std::fmod(angle_rad, 2.0 * kPi);
  if (wrapped < 0.0)
    wrapped += 2.0 * kPi;
  // fmod of a tiny negative angle can round up to exactly 2 pi.
  if (wrapped >= 2.0 * kPi)
    wrapped = 0.0;
  return wrapped;
}

}  // namespace riskplan
